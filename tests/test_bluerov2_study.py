"""The 6-DOF BlueROV2 Heavy study (scenarios/bluerov2_heavy.yaml): the file, its diagram,
and (slow, ~20 s and ~60 s) the whole noise-free and noisy runs' detection and isolation."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from fdi_drake.app.run import simulate
from fdi_drake.config.scenario import load_scenario
from fdi_drake.fdi.metrics import changed_parameters, run_metrics
from fdi_drake.systems.diagram import build_fdi_diagram

STUDY = Path(__file__).resolve().parents[1] / "scenarios" / "bluerov2_heavy.yaml"
NOISY = STUDY.with_name("bluerov2_heavy_noisy.yaml")
SAMPLED = STUDY.with_name("bluerov2_heavy_sampled.yaml")
DOCS = STUDY.parents[1] / "docs" / "bluerov2"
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


def run_study(path):
    scenario = load_scenario(path)
    result = simulate(scenario)
    assert result.error is None
    return scenario, result


@pytest.fixture(scope="module")
def study():
    return run_study(STUDY)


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
    # The gate waits isolation.settle_time (900 s) after the last detection onset, so the
    # first report comes 1250 s after the fault, as measured; from then on every report is
    # exactly T5's changed entries (75 of them).
    assert all(set(r["faulty"]) == T5_CHANGED for r in after_t5), after_t5
    assert after_t5[0]["time"] <= 3400.0 and len(after_t5) >= 60
    last = reports(result, 3900.0, 4000.0)
    assert last and all(set(r["faulty"]) == T5_CHANGED for r in last), last
    payload_truth = changed_parameters(scenario, 4000.5)
    after_payload = [r for r in reports(result, 4000.0, 6001.0) if r["status"] == "fault"]
    assert after_payload
    for r in after_payload:
        assert set(r["faulty"]) <= payload_truth, r  # no parameter that did not change
    # The payload's 15 changes, less those its tolerances cannot resolve (m66, dq4, dq5,
    # dq6): 11 named in 103 of the 108 reports, 10 in the last, as measured.
    final = set(reports(result, 5900.0, 6001.0)[-1]["faulty"])
    assert T5_CHANGED < final and len(final - T5_CHANGED) >= 10, final
    largest = max(len(set(r["faulty"]) - T5_CHANGED) for r in after_payload)
    assert largest >= 11
    assert all(name in index for name in final)
    # Read as the vehicle's parts, every decided report is exactly what changed: thruster
    # T5, then T5 and the payload's mass and drag (75 and 108 reports, as measured).
    assert_components(result, 2001.0, 4000.0, {"t5"}, at_least=60)
    assert_components(result, 4001.0, 6001.0, {"t5", "mass", "drag"}, at_least=100)


def assert_components(result, start, end, truth, at_least):
    """Every decided component report in [start, end) names exactly `truth`, and there
    are at least `at_least` of them (the last one included)."""
    decided = [r for r in reports(result, start, end) if r["component_status"] == "fault"]
    assert all(set(r["components"]) == truth for r in decided), [
        (r["time"], r["components"]) for r in decided if set(r["components"]) != truth]
    assert len(decided) >= at_least, len(decided)
    assert set(reports(result, start, end)[-1]["components"]) == truth


def test_study_holds_the_committed_isolation_calibration():
    """settle_time and the tolerances are `fdi-drake calibrate-isolation`'s fragment,
    committed with its held-out table (re-made by make calibrate-bluerov2)."""
    scenario = load_scenario(STUDY)
    committed = json.loads((DOCS / "isolation_calibration" / "isolation_tolerances.json")
                           .read_text())
    fragment = committed["tolerances"]
    assert scenario.isolation.settle_time == fragment["settle_time"]
    assert scenario.isolation.rel_tols == fragment["rel_tols"]
    assert scenario.isolation.zero_floors == fragment["zero_floors"]
    # the chosen settle time is the first with no wrong held-out report
    held_out = committed["held_out"]
    passing = [float(t) for t, runs in held_out.items()
               if all(r["wrong"] == 0 for r in runs.values())]
    assert min(passing) == fragment["settle_time"]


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
    noisy = load_scenario(NOISY)
    assert noisy.sensors.enabled() and not study.sensors.enabled()
    assert noisy.sensors.noise_std.v == [0.01] * 3 + [0.002] * 3
    for name in ("faults", "duration", "integrator", "current"):
        assert getattr(noisy, name) == getattr(study, name), name
    # NS-AID: compensated for the sensors' noise, the study's gammas x0.3
    assert noisy.gains.velocity_noise_std == noisy.sensors.noise_std.v
    assert noisy.gains.alpha == study.gains.alpha
    for name in study.vehicle().gain_names[1:]:
        assert getattr(noisy.gains, name) == pytest.approx(0.3 * getattr(study.gains, name))
    # the study's four input rows, and three more on the vertical thrusters only
    rows, study_rows = noisy.inputs.rows(), study.inputs.rows()
    for mine, theirs in zip(rows, study_rows):
        np.testing.assert_array_equal(mine[:4], theirs)
    assert rows[0].shape == (7, 8) and not rows[0][4:, :4].any()
    assert noisy.detection.statistic == "cusum"
    assert noisy.isolation.nominal == "latched"


def test_sampled_study_is_the_noisy_one_sampled_with_its_own_calibration():
    noisy, sampled = load_scenario(NOISY), load_scenario(SAMPLED)
    assert sampled.sensors.sampled and not noisy.sensors.sampled
    assert sampled.sensors.period == sampled.log_period
    for name in ("faults", "duration", "integrator", "current", "inputs", "model"):
        assert getattr(sampled, name) == getattr(noisy, name), name
    assert {k: v for k, v in vars(sampled.sensors).items() if k != "sampled"} == \
        {k: v for k, v in vars(noisy.sensors).items() if k != "sampled"}
    # compensated for the interpolated noise: variance 2/3 of the samples' on average
    np.testing.assert_allclose(sampled.gains.velocity_noise_std,
                               np.sqrt(2 / 3) * np.array(noisy.sensors.noise_std.v), rtol=1e-4)
    for name in noisy.vehicle().gain_names:
        assert getattr(sampled.gains, name) == getattr(noisy.gains, name), name
    # detection and isolation: the committed calibration of the sampled study
    fragment = yaml.safe_load((DOCS / "sampled" / "calibration" / "calibration.yaml").read_text())
    for section in ("detection", "isolation"):
        for key, value in fragment[section].items():
            assert getattr(getattr(sampled, section), key) == value, f"{section}.{key}"
    assert sampled.isolation.nominal == noisy.isolation.nominal == "latched"


@pytest.fixture(scope="module")
def noisy_study():
    return run_study(NOISY)


@pytest.mark.slow
def test_noisy_study_detects_and_isolates_the_thruster(noisy_study):
    """At DVL-grade noise, evaluation seed 1 (the settings are from seeds 1001-1004):
    both faults detected, T5 isolated exactly, the payload by changed parameters only."""
    scenario, result = noisy_study
    metrics = run_metrics(scenario, result.logs)
    assert metrics["false_alarm_times"] == []
    t5, payload = metrics["detection"]
    assert t5["detected"] and t5["delay_s"] <= 1.0            # 0.4 s measured
    assert payload["detected"] and payload["delay_s"] <= 1.0  # 0.6 s measured
    times, theta_hat = result.logs["theta_hat"]
    before = np.asarray(theta_hat)[np.searchsorted(times, 1999.0)]
    truth = scenario.theta_true()
    # compensated: normalised error 0.10 measured (0.65 uncompensated, 0.013 noise-free)
    error = np.linalg.norm(before / np.linalg.norm(before) - truth / np.linalg.norm(truth))
    assert error < 0.15
    for r in reports(result, scenario.detection.arm_time, 2000.0):
        assert r["faulty"] == [], r
    after_t5 = [r for r in reports(result, 2000.0, 4000.0) if r["status"] == "fault"]
    exact = [r for r in after_t5 if set(r["faulty"]) == T5_CHANGED]
    # 160 of the 161 decided reports exactly T5's entries (from 2360 s), one more with
    # them (dl4, a38 at 2250 s), as measured
    assert len(exact) >= 150 and exact[0]["time"] <= 2500.0
    assert len(after_t5) - len(exact) <= 1
    last = reports(result, 3800.0, 4000.0)
    assert last and all(set(r["faulty"]) == T5_CHANGED for r in last), last
    payload_truth = changed_parameters(scenario, 4000.5)
    after_payload = [r for r in reports(result, 4000.0, 6001.0) if r["status"] == "fault"]
    assert len(after_payload) >= 50
    for r in after_payload:
        assert set(r["faulty"]) <= payload_truth, r  # no parameter that did not change
    final = set(after_payload[-1]["faulty"])
    assert T5_CHANGED < final and len(final - T5_CHANGED) >= 4, final
    # By component: after the payload all 191 decided reports are exactly T5, mass and
    # drag (from 4090 s), though 6-8 of the payload's 15 parameters are named; after T5,
    # 160 of 161 are exactly t5 (the other adds drag and t8, at 2250 s), as measured.
    assert_components(result, 4001.0, 6001.0, {"t5", "mass", "drag"}, at_least=150)
    assert next(r["time"] for r in reports(result, 4001.0, 6001.0)
                if r["component_status"] == "fault") <= 4300.0
    after_t5 = [r for r in reports(result, 2001.0, 4000.0) if r["component_status"] == "fault"]
    assert sum(set(r["components"]) == {"t5"} for r in after_t5) >= len(after_t5) - 1
