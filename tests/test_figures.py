"""The run's figures (fdi_drake.app.figures): every axis says its unit; the isolation
figure's k axis has integer ticks and says what its marks under 0 are. Drawn from
hand-made logs (no simulation)."""

import dataclasses

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from fdi_drake.app.figures import (  # noqa: E402
    figure_isolation_flags,
    figure_parameter_estimates,
    figure_velocity_errors,
)
from fdi_drake.config.scenario import Detection, Fault, Scenario, new_scenario  # noqa: E402
from fdi_drake.fdi.detection import DETECTION_FIELDS, INITIAL_DETECTION  # noqa: E402
from fdi_drake.fdi.isolation import UNEXPLAINED  # noqa: E402


def hand_logs(scenario):
    """Logs of a 100 s run: isolation every 10 s with k = undecided, 0, 2, unexplained."""
    model = scenario.vehicle()
    n, t = len(model.parameter_names), np.arange(0.0, 100.0, 0.5)
    rng = np.random.default_rng(0)
    theta = np.tile(scenario.theta_true(), (len(t), 1))
    stamps = np.floor(t / 10.0) * 10.0
    ks = np.array([-1, -1, 0, 0, 2, 2, 2, UNEXPLAINED, UNEXPLAINED, 2])[
        (stamps // 10).astype(int)]
    flags = np.where(ks[:, None] >= 0, 0.0, -1.0) * np.ones((1, n))  # healthy or no flag
    flags[ks == 2, :2] = 2  # the first two parameters: a 2-parameter fault
    detection = np.tile(INITIAL_DETECTION, (len(t), 1))
    detection[t >= 40, DETECTION_FIELDS.index("velocity_onset_time")] = 40.0
    v = rng.normal(0, 0.01, (len(t), model.nv))
    return {"dv": (t, v), "dv_nominal": (t, v), "fault_signals": (t, np.abs(v[:, :2]) + 1e-3),
            "detection": (t, detection), "theta_hat": (t, theta * 1.1), "theta_pa": (t, theta),
            "isolation": (t, np.column_stack([stamps, ks, flags]))}


SCENARIO = Scenario(duration=100.0, faults=[Fault(time=40.0, scale={"a11": 0.5})])


def labelled_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible() and ax.get_ylabel()]


@pytest.mark.parametrize("statistic, unit", [("instantaneous", "(m/s, rad/s)"),
                                             ("rms", "(normalised, no unit)")])
def test_velocity_error_axes_have_units(statistic, unit):
    scenario = dataclasses.replace(SCENARIO, detection=Detection(statistic=statistic))
    fig = figure_velocity_errors(scenario, hand_logs(scenario))
    errors, nominal, signals = fig.axes[:3]
    assert errors.get_ylabel() == nominal.get_ylabel() == "velocity error (m/s, rad/s)"
    assert signals.get_ylabel() == f"fault signal {unit}"
    assert signals.get_xlabel() == "time (s)"


@pytest.mark.parametrize("scenario, count", [
    (SCENARIO, 6),  # the 3-DOF's six blocks, in two full columns
    (new_scenario("bluerov2_heavy", duration=100.0), 9)])  # M and A in parts: 5 + 4
def test_parameter_estimate_axes_say_their_unit(scenario, count):
    fig = figure_parameter_estimates(scenario, hand_logs(scenario))
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == count
    assert all(ax.get_ylabel() == "value (per-parameter unit)" for ax in panels)
    # Time under the lowest panel of each column, with its tick labels.
    lowest = [ax for ax in panels if ax.get_xlabel()]
    assert [ax.get_xlabel() for ax in lowest] == ["time (s)", "time (s)"]
    assert all(any(label.get_visible() for label in ax.get_xticklabels()) for ax in lowest)
    assert len({ax.get_position().x0 for ax in lowest}) == 2  # one per column


def test_isolation_k_axis_has_integer_ticks_and_explains_its_marks():
    fig = figure_isolation_flags(SCENARIO, hand_logs(SCENARIO))
    ax_k = fig.axes[1]  # flags, k (the colorbar's axes come after)
    assert ax_k.get_ylabel() == "k (count)" and ax_k.get_xlabel() == "time (s)"
    ticks = ax_k.get_yticks()
    k_max = SCENARIO.isolation.k_max
    assert ticks[0] == 0 and ticks[-1] <= k_max and np.all(ticks == np.round(ticks))
    assert "grey undecided" in ax_k.get_title() and "orange unexplained" in ax_k.get_title()
    marks = {line.get_label(): line.get_xdata() for line in ax_k.get_lines()}
    np.testing.assert_array_equal(marks["undecided"], [0.0, 10.0])
    np.testing.assert_array_equal(marks["unexplained"], [70.0, 80.0])
    assert all(line.get_ydata()[0] == -0.5 for line in ax_k.get_lines()
               if line.get_label() in ("undecided", "unexplained"))
    assert labelled_axes(fig)[0].get_ylabel() == "parameter"
