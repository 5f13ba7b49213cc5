"""The paper's 3-DOF study, end to end: what a correct implementation reproduces
(issue 2; PAPER-NOTES section 5)."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.fdi.isolation_report import replay
from fdi_drake.models.uuv3dof.parameters import PARAMETER_NAMES
from fdi_drake.app.run import simulate
from fdi_drake.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
ACTUATOR_FAULT = {"a11", "a31"}
BOTH_FAULTS = {"a11", "a31", "d2_11", "d2_22", "d2_33"}


@pytest.fixture(scope="module")
def study():
    result = simulate(load_scenario(ROOT / "scenarios" / "paper_3dof.yaml"))
    assert result.error is None
    return result


def reports_between(summary, start, end):
    reports = [r for r in summary["isolations"] if start <= r["time"] <= end]
    assert len(reports) >= 10
    return reports


@pytest.mark.slow
def test_isolation_reproduces_fig4(study):
    s = study.summary
    for r in reports_between(s, 1100.0, 1200.0):
        assert r["k"] == 0 and r["faulty"] == [], r
    for r in reports_between(s, 2300.0, 2400.0):
        assert set(r["faulty"]) == ACTUATOR_FAULT and r["k"] == 2, r
    for r in reports_between(s, 3500.0, 3600.0):
        assert set(r["faulty"]) == BOTH_FAULTS and r["k"] == 5, r


@pytest.mark.slow
def test_detection_onsets(study):
    scenario = study.scenario
    onsets = study.summary["detections"]
    armed_before_fault = [d for d in onsets
                          if scenario.detection.arm_time <= d["time"] < 1200.0]
    assert armed_before_fault == []
    for fault_time in (1200.0, 2400.0):
        assert any(d["signal"] == "velocity_error" and fault_time <= d["time"] <= fault_time + 60
                   for d in onsets), onsets
    assert any(d["signal"] == "nominal_error" and 1200.0 <= d["time"] <= 1260.0 for d in onsets)


@pytest.mark.slow
def test_convergence_as_the_notes_report(study):
    t, theta_hat = study.logs["theta_hat"]
    truth = study.scenario.theta_true()

    def normalised_error(time):
        h = theta_hat[np.searchsorted(t, time)]
        return np.linalg.norm(h / np.linalg.norm(h) - truth / np.linalg.norm(truth))

    assert normalised_error(600.0) < 0.05     # notes: about 0.03
    assert normalised_error(1190.0) < 0.01    # notes: below 0.01
    ts, signals = study.logs["fault_signals"]
    before = ts < 1200.0
    assert np.max(signals[before, 1]) < 1e-9          # nominal observer exact while healthy
    settled = (ts > 1100) & before
    assert np.median(signals[settled, 0]) < 1e-3      # notes: ||dv|| falls to about 1e-3
    assert np.max(signals[settled, 0]) < 0.5 * study.scenario.detection.velocity_error_threshold
    assert np.median(signals[(ts > 1300) & (ts < 2400), 1]) > 0.5  # persists under the fault


def truth_at(t):
    # An evaluation at a fault's time sees the estimate from before the fault.
    return set() if t <= 1200.0 else ACTUATOR_FAULT if t <= 2400.0 else BOTH_FAULTS


@pytest.mark.slow
def test_replay_of_the_logs_gives_the_isolator_reports(study):
    settings = study.scenario.isolation
    replayed = replay(settings, study.logs)
    logged = study.summary["isolations"]
    assert [t for t, _ in replayed] == [r["time"] for r in logged]
    for (t, result), r in zip(replayed, logged):
        assert result.k == r["k"]
        assert [PARAMETER_NAMES[i] for i in result.faulty] == r["faulty"], t


@pytest.mark.slow
@pytest.mark.parametrize("method", ["exhaustive", "relative"])
def test_settling_gate_leaves_no_wrong_report(study, method):
    settings = dataclasses.replace(study.scenario.isolation, method=method, gate=True)
    reports = replay(settings, study.logs)
    decided = [(t, r) for t, r in reports if r.k is not None]
    for t, r in decided:
        assert {PARAMETER_NAMES[i] for i in r.faulty} == truth_at(t), (t, r)
        assert r.k == len(truth_at(t)), (t, r)
    # ... and it still reports each interval's fault set, not just "undecided".
    for start, end in ((1100.0, 1200.0), (2300.0, 2400.0), (3500.0, 3600.0)):
        assert sum(1 for t, _ in decided if start <= t <= end) >= 9


@pytest.mark.slow
def test_relative_method_flags_nothing_once_converged_and_reproduces_the_paper(study):
    settings = dataclasses.replace(study.scenario.isolation, method="relative")
    reports = replay(settings, study.logs)
    healthy = [r for t, r in reports if study.scenario.detection.arm_time <= t <= 1200.0]
    assert len(healthy) >= 60 and all(r.k == 0 for r in healthy)
    for start, end, truth in ((2300.0, 2400.0, ACTUATOR_FAULT), (3500.0, 3600.0, BOTH_FAULTS)):
        for t, r in reports:
            if start <= t <= end:
                assert {PARAMETER_NAMES[i] for i in r.faulty} == truth, (t, r)


@pytest.mark.slow
def test_gated_scenario_runs_the_gate_in_the_isolator_system():
    gated = simulate(load_scenario(ROOT / "scenarios" / "paper_3dof_gated.yaml"))
    assert gated.error is None
    iso = gated.scenario.isolation
    assert iso.gate and iso.method == "relative"
    logged = gated.summary["isolations"]
    replayed = replay(iso, gated.logs)
    assert [(r["time"], r["k"], r["faulty"]) for r in logged] == [
        (t, r.k, [PARAMETER_NAMES[i] for i in r.faulty]) for t, r in replayed]
    decided = [r for r in logged if r["k"] is not None]
    assert len(decided) > 150
    for r in decided:
        assert set(r["faulty"]) == truth_at(r["time"]) and r["k"] == len(truth_at(r["time"])), r


@pytest.mark.slow
def test_fault_free_run_flags_nothing_after_convergence():
    # Issue 3, item 3: over a whole fault-free run, once the estimator has converged
    # (arming, 600 s), no method reports a fault and no detector raises an alarm.
    healthy = simulate(load_scenario(ROOT / "scenarios" / "no_fault.yaml"))
    assert healthy.error is None and healthy.summary["detections"] == []
    arm = healthy.scenario.detection.arm_time
    for method, gate in (("relative", False), ("relative", True), ("exhaustive", False)):
        settings = dataclasses.replace(healthy.scenario.isolation, method=method, gate=gate)
        after = [r for t, r in replay(settings, healthy.logs) if t >= arm]
        assert len(after) == 300, method
        assert all(r.k == 0 and not r.faulty.size for r in after), (method, gate)
