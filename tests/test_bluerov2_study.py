"""The 6-DOF BlueROV2 Heavy study (scenarios/bluerov2_heavy.yaml): the file, its diagram,
and (slow, ~20 s) the whole noise-free run's detection and isolation."""

from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app.run import simulate
from fdi_drake.app.scenario import load_scenario
from fdi_drake.fdi.metrics import changed_parameters, run_metrics
from fdi_drake.systems.diagram import build_fdi_diagram

STUDY = Path(__file__).resolve().parents[1] / "scenarios" / "bluerov2_heavy.yaml"
T5_CHANGED = {"a35", "a45", "a55"}  # a15, a25, a65 are 0: halving them changes nothing


def test_study_loads_and_its_diagram_has_the_model_sizes():
    scenario = load_scenario(STUDY)
    model = scenario.vehicle()
    assert (model.nq, model.nv, model.nu, model.num_parameters) == (7, 6, 8, 85)
    amplitude, _, _ = scenario.inputs.rows()
    assert amplitude.shape == (4, 8)  # four sinusoids per thruster, summed
    fdi = build_fdi_diagram(scenario)
    assert fdi.input_sinusoids.get_output_port(0).size() == 32
    assert fdi.control_input.get_output_port(0).size() == 8
    assert fdi.plant.GetOutputPort("q").size() == 7
    assert fdi.plant.GetOutputPort("v").size() == 6
    assert fdi.estimator.GetOutputPort("theta_hat").size() == 85
    assert fdi.plant.GetInputPort("xi").size() == 8
    # the scenario's faults change exactly the parameters its comments say
    assert changed_parameters(scenario, 2000.5) == T5_CHANGED
    assert len(changed_parameters(scenario, 4000.5) - T5_CHANGED) == 15


@pytest.fixture(scope="module")
def study():
    scenario = load_scenario(STUDY)
    result = simulate(scenario)
    assert result.error is None
    return scenario, result


def reports(result, start, end):
    return [r for r in result.summary["isolations"] if start <= r["time"] < end]


@pytest.mark.slow
def test_study_converges_and_detects_both_faults(study):
    scenario, result = study
    metrics = run_metrics(scenario, result.logs)
    assert metrics["false_alarm_times"] == []
    t5, payload = metrics["detection"]
    # T5: the nominal-model residual, at the first sample after the fault (0.1 s)
    assert t5["detected"] and t5["delay_s"] <= 0.3 and "nominal_error" in t5["signals"]
    # the payload: the nominal alarm is still on from T5, so the NS-AID residual (its
    # threshold calibrated fault-free) raises it, 11.1 s after the fault as measured
    assert payload["detected"] and payload["delay_s"] <= 30.0
    times, theta_hat = result.logs["theta_hat"]
    before = np.asarray(theta_hat)[np.searchsorted(times, 1999.0)]
    truth = scenario.theta_true()
    # all 85 estimates converged before the first fault: normalised error 0.013 measured
    error = np.linalg.norm(before / np.linalg.norm(before) - truth / np.linalg.norm(truth))
    assert error < 0.02


@pytest.mark.slow
def test_study_isolates_the_thruster_and_no_wrong_parameter(study):
    scenario, result = study
    index = scenario.vehicle().index
    for r in reports(result, scenario.detection.arm_time, 2000.0):
        assert r["faulty"] == [], r  # fault-free and armed: never a fault
    after_t5 = [r for r in reports(result, 2000.0, 4000.0) if r["status"] == "fault"]
    assert after_t5, "T5 never isolated"
    # While re-converging, nearly every report names only T5's changed entries (some of
    # them, then all): 2 of the 155 (a47 at 2400 s, a17 at 3080 s) also name a parameter
    # that did not change, as measured ...
    stray = [r for r in after_t5 if not set(r["faulty"]) <= T5_CHANGED]
    assert len(stray) <= 2, stray
    assert len(after_t5) >= 100
    last = reports(result, 3900.0, 4000.0)  # ... and, re-converged, all of them
    assert last and all(set(r["faulty"]) == T5_CHANGED for r in last), last
    payload_truth = changed_parameters(scenario, 4000.5)
    after_payload = [r for r in reports(result, 4000.0, 6001.0) if r["status"] == "fault"]
    assert after_payload
    for r in after_payload:
        assert set(r["faulty"]) <= payload_truth, r  # no parameter that did not change
    final = set(reports(result, 5900.0, 6001.0)[-1]["faulty"])
    assert T5_CHANGED < final and len(final - T5_CHANGED) >= 2, final
    assert all(name in index for name in final)


def test_parameter_figure_splits_only_large_blocks():
    from fdi_drake.app.figures import MAX_PER_PANEL, _parameter_panels
    from fdi_drake.models import get_model

    for name in ("uuv3dof", "bluerov2_heavy"):
        model = get_model(name)
        panels = _parameter_panels(model)
        covered = [i for _, indices, _ in panels for i in indices]
        assert covered == list(range(model.num_parameters))  # each once, in order
        assert all(len(indices) <= MAX_PER_PANEL for _, indices, _ in panels)
        small = all(b.stop - b.start <= MAX_PER_PANEL for b in model.blocks)
        assert (len(panels) == len(model.blocks)) == small
    # the 6-DOF: M (21) in 2 parts, A (48) in 4, the other three blocks whole
    assert len(_parameter_panels(get_model("bluerov2_heavy"))) == 9


def test_noisy_study_differs_from_the_study_only_in_sensing_and_fdi_settings():
    study = load_scenario(STUDY)
    noisy = load_scenario(STUDY.with_name("bluerov2_heavy_noisy.yaml"))
    assert noisy.sensors.enabled() and not study.sensors.enabled()
    assert noisy.sensors.noise_std.v == [0.01] * 3 + [0.002] * 3
    for name in ("inputs", "faults", "gains", "duration", "integrator", "current"):
        assert getattr(noisy, name) == getattr(study, name), name
    assert noisy.detection.statistic == "cusum"
