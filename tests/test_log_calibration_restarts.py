"""calibrate --logs --restarts N: the isolation's settle time from restarted replays of
healthy logs (fdi_drake.app.restart_calibration)."""

import json
import math

import numpy as np
import pytest
import yaml

from fdi_drake.app import calibration, log_calibration
from fdi_drake.app import restart_calibration as rc
from fdi_drake.app.cli import main
from fdi_drake.app.recorded_log import RecordedLog, write_csv
from fdi_drake.config.scenario import load_scenario_text
from fdi_drake.fdi.metrics import changed_parameters
from fdi_drake.models import get_model

# The paper's 3-DOF UUV with forward and reverse thrust and the scale held (m11, m33),
# as the real-vehicle study: nominal A = [[5, 5, 0], [0, 0, 5], [5, -5, 5]].
HELD = """\
name: restarts
duration: 1000.0
gains: {hold_scale: true}
actuator: {asymmetric: true}
detection: {arm_time: 100.0, statistic: cusum}
isolation: {method: relative, gate: true}
"""


def test_a_restart_displaces_the_moved_non_zero_parameters_of_one_component():
    scenario = load_scenario_text(HELD)
    nominal = dict(zip(scenario.vehicle().parameter_names, scenario.theta_nominal()))
    assert rc.held_parameters(scenario) == {"m11", "m33"}
    # mass: m11, m33 held, m12 zero: only m22 moves
    assert rc.perturbed_parameters(scenario, "mass") == ["m22"]
    # thruster 1: column [5, 0, 5] forward and reverse, a21 and a21_rev zero
    assert rc.perturbed_parameters(scenario, "t1") == ["a11", "a31", "a11_rev", "a31_rev"]
    case = rc.restart_case(scenario, "t1")
    assert [f.time for f in case.faults] == [0.0]
    assert case.faults[0].scale == {"a11": 0.5, "a31": 0.5}   # on the plant's names
    assert changed_parameters(case, math.inf) == {"a11", "a31", "a11_rev", "a31_rev"}
    assert changed_parameters(case, 10.0) == {"a11", "a31", "a11_rev", "a31_rev"}
    estimate = rc.restart_estimate(scenario, case)
    assert set(estimate) == set(nominal)
    assert estimate["a11"] == 7.5 and estimate["a31"] == 7.5 and estimate["a11_rev"] == 7.5
    assert estimate["a21"] == 0.0 and estimate["a12"] == 5.0 and estimate["a32"] == -5.0
    assert all(estimate[p] == nominal[p] for p in nominal
               if p not in {"a11", "a31", "a11_rev", "a31_rev"})
    mass = rc.restart_estimate(scenario, rc.restart_case(scenario, "mass"))
    assert mass["m22"] == 1.5 * nominal["m22"]
    assert mass["m11"] == nominal["m11"] and mass["m33"] == nominal["m33"]
    assert changed_parameters(rc.restart_case(scenario, "mass"), math.inf) == {"m22"}
    assert rc.restart_estimate(scenario, None) == nominal   # the fault-free replay


def test_without_hold_scale_m11_and_m33_move_too():
    scenario = load_scenario_text(HELD.replace("hold_scale: true", "hold_scale: false"))
    assert rc.perturbed_parameters(scenario, "mass") == ["m11", "m22", "m33"]


def test_the_cases_are_a_fault_free_one_per_log_and_a_restart_per_component():
    scenario = load_scenario_text(HELD.replace("actuator: {asymmetric: true}\n", ""))
    model = get_model("uuv3dof")
    logs = [RecordedLog(np.arange(3.0), np.zeros((3, 3)), np.zeros((3, 3)),
                        np.zeros((3, 3)), name) for name in ("a.csv", "b.csv")]
    cases = rc.restart_cases(scenario, logs, 1)
    components = [name for name, _ in model.component_list]
    assert list(cases) == (["a.csv: healthy", "b.csv: healthy"]
                           + [f"a.csv: {c} x1.5" for c in components])
    for label, (case, j, component) in cases.items():
        assert case.detection.arm_time == rc.RESTART_ARM_TIME
        assert case.isolation.rel_tols == {} and case.isolation.zero_floors == {}
        if component is None:
            assert case.faults == [] and j == label.startswith("b.csv")
        else:
            assert j == 0 and changed_parameters(case, 1.0) == set(
                rc.perturbed_parameters(scenario, component))


# The DVL-grade 3-DOF as a digital vehicle (sensors.sampled), on a fixed step, armed early
# and short: the cheapest log calibration (test_log_calibration's SAMPLED, 400 s long).
SHORT = """\
name: short_sampled
duration: 400.0
detection: {arm_time: 100.0, statistic: cusum}
sensors: {seed: 1, sampled: true, noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}}
isolation: {method: relative, gate: true, average_window: 30.0}
integrator: {use_error_control: false, max_step_size: 0.05}
"""


def _zero_log(path, duration):
    model = get_model("uuv3dof")
    n = int(round(duration / 0.1)) + 1
    write_csv(path, model, RecordedLog(np.arange(n) * 0.1, np.zeros((n, 3)),
                                       np.zeros((n, 3)), np.zeros((n, 3))))


@pytest.mark.parametrize("restarts, message", [
    ("-1", "--restarts: expected an integer >= 0, got '-1'"),
    ("x", "--restarts: expected an integer >= 0, got 'x'"),
    ("2", "--restarts: must be a whole number 0..1 (the number of logs), got 2"),
])
def test_bad_restarts_are_one_line_exit_2_and_nothing_written(tmp_path, capsys, restarts,
                                                               message):
    source, log, out = tmp_path / "s.yaml", tmp_path / "h.csv", tmp_path / "cal"
    source.write_text(SHORT)
    _zero_log(log, 2000.0)
    assert main(["calibrate", str(source), "--logs", str(log), "--restarts", restarts,
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"fdi-drake: error: {message}\n"
    assert not out.exists()


def test_restarts_need_logs_and_the_gated_relative_isolator(tmp_path, capsys):
    source, log, out = tmp_path / "s.yaml", tmp_path / "h.csv", tmp_path / "cal"
    source.write_text(SHORT)
    _zero_log(log, 2000.0)
    assert main(["calibrate", str(source), "--restarts", "1", "--out", str(out)]) == 2
    assert capsys.readouterr().err == "fdi-drake: error: --restarts: only with --logs\n"
    source.write_text(SHORT.replace("gate: true", "gate: false"))
    assert main(["calibrate", str(source), "--logs", str(log), "--restarts", "1",
                 "--out", str(out)]) == 2
    assert capsys.readouterr().err == ("fdi-drake: error: --restarts: needs isolation.method "
                                       "relative with gate: true (the settle time is the "
                                       "gate's)\n")
    assert not out.exists()


@pytest.mark.slow
def test_calibrate_logs_with_restarts_writes_the_settle_time_and_its_table(tmp_path,
                                                                           capsys,
                                                                           monkeypatch):
    """One 400 s healthy log: the healthy calibration, then 6 restarted replays of it (one
    per component) and the fault-free one, with candidates 0, 100, 200 and 300 s."""
    from fdi_drake.app.run import simulate

    # 60 s blocks: one 300 s armed log gives the fit its 5 maxima (a speed trick: the
    # thresholds are not what this test is about)
    monkeypatch.setattr(calibration, "BLOCK_S", 60.0)
    monkeypatch.setattr(log_calibration, "BLOCK_S", 60.0)
    monkeypatch.setattr(rc, "SETTLE_TIMES", (0.0, 100.0, 200.0, 300.0))
    source = tmp_path / "short.yaml"
    source.write_text(SHORT)
    scenario = load_scenario_text(SHORT)
    result = simulate(calibration.calibration_scenario(scenario, 1001))
    assert result.error is None
    from fdi_drake.app.recorded_log import run_log
    log = tmp_path / "healthy.csv"
    write_csv(log, scenario.vehicle(), run_log(result.logs, scenario.vehicle()))
    result.logs.close()

    out = tmp_path / "cal"
    assert main(["calibrate", str(source), "--logs", str(log), "--restarts", "1",
                 "--nominal", "given", "--workers", "1", "--quiet", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    text = (out / "calibration.yaml").read_text()
    numbers = json.loads((out / "calibration.json").read_text())
    r = numbers["restarts"]
    components = [name for name, _ in scenario.vehicle().component_list]
    assert list(r["cases"]) == ([f"{log}: healthy"]
                                + [f"{log}: {c} x1.5" for c in components])
    assert r["cases"][f"{log}: t1 x1.5"]["perturbed"] == ["a11", "a31"]
    assert list(r["held_out"]) == ["0", "100", "200", "300"]
    assert set(r["held_out"]["0"]) == {f"{log}: {c} x1.5" for c in components}
    for row in r["held_out"].values():
        for h in row.values():
            assert 0 <= h["wrong"] <= h["decided"]
    # the gate shuts longer with a longer settle time: fewer decided reports
    decided = [sum(h["decided"] for h in row.values()) for row in r["held_out"].values()]
    assert decided == sorted(decided, reverse=True) and decided[-1] < decided[0]
    passed = [float(t) for t, row in r["held_out"].items()
              if all(h["wrong"] == 0 and h["decided"] > 0 for h in row.values())]
    # 400 s are too short for the restoring parameters (gamma_G = 1) to re-converge: their
    # held-out restart names other parameters at every candidate, and nothing passes
    assert passed == [] and r["settle_time"] is None
    assert all(row[f"{log}: restoring x1.5"]["wrong"] > 0 for row in r["held_out"].values())
    assert r["problem"] == ("no settle time of 0, 100, 200, 300 s gives the held-out "
                            "restarts no wrong report")
    assert (f"# restarted replays (6 on 1 log(s), NS-AID started at the nominal with one "
            f"component x1.5, armed from 0 s): no settle time ({r['problem']}); isolation "
            "keeps the healthy logs' tolerances and no settle_time\n") in text
    # also on stderr, with --quiet
    assert f"fdi-drake: warning: --restarts: restarted replays (6 on 1 log(s)" in err
    assert err.rstrip().endswith("isolation keeps the healthy logs' tolerances and no "
                                 "settle_time")
    # ... so the fragment is the one without restarts
    plain = tmp_path / "plain"
    assert main(["calibrate", str(source), "--logs", str(log), "--nominal", "given",
                 "--workers", "1", "--quiet", "--out", str(plain)]) == 0
    without = yaml.safe_load((plain / "calibration.yaml").read_text())
    assert yaml.safe_load(text) == without and "settle_time" not in without["isolation"]
    assert "restarts" not in json.loads((plain / "calibration.json").read_text())


def _restart_numbers(settle_time, problem=None):
    return {"restarted_logs": ["a.csv"], "factor": 1.5, "arm_time_s": 0.0,
            "settle_time": settle_time, "problem": problem,
            "cases": {"a.csv: healthy": {"component": None},
                      "a.csv: t1 x1.5": {"component": "t1"},
                      "a.csv: t2 x1.5": {"component": "t2"}}}


def test_the_restart_statement_says_the_settle_time_or_why_there_is_none():
    assert log_calibration.restart_statement(_restart_numbers(300.0)) == (
        "restarted replays (2 on 1 log(s), NS-AID started at the nominal with one component "
        "x1.5, armed from 0 s): settle_time 300 s, the smallest candidate with no wrong "
        "report in any held-out restart; rel_tols and zero_floors from the restarts and the "
        "unperturbed replays with it")
    assert log_calibration.restart_statement(_restart_numbers(None, "nothing passed")) \
        .endswith(": no settle time (nothing passed); isolation keeps the healthy logs' "
                  "tolerances and no settle_time")
