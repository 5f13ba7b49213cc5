"""Baseline tuning: the criterion and choice (fdi_drake.fdi.baseline_tuning), the tuning
runs (fdi_drake.app.baseline_tuning) and ``fdi-drake tune-baseline``."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app import baseline_tuning as tb
from fdi_drake.config.scenario import load_scenario, load_scenario_text, scenario_to_yaml
from fdi_drake.fdi import baseline_tuning as tuning

ROOT = Path(__file__).resolve().parents[1]


# ------------------------------------------------------------------ the numbers, by hand

def test_errors_are_taken_at_the_last_row_before_each_time_and_the_ratio_follows_the_column():
    times = np.array([0.0, 1.0, 2.0, 3.0])
    truth = np.array([[3.0, 4.0, 1.0]] * 2 + [[3.0, 4.0, 0.5]] * 2)   # column 2 halved at 2 s
    theta_hat = np.array([[3.0, 4.0, 1.0], [6.0, 8.0, 2.0], [3.0, 4.0, 1.0], [3.0, 4.0, 0.5]])
    n = tuning.run_numbers(times, theta_hat, times, truth, [2], 1.0, (1.0, 2.5, 3.0))
    # 1 s: the same direction; 2.5 s: the 2 s row, [3, 4, 1] against [3, 4, 0.5]
    a, b = np.array([3.0, 4.0, 1.0]), np.array([3.0, 4.0, 0.5])
    by_hand = np.linalg.norm(a / np.linalg.norm(a) - b / np.linalg.norm(b))
    assert n["errors"] == pytest.approx([0.0, by_hand, 0.0], abs=1e-15)
    # the ratio of column 2's direction to the 1 s one: 1 at 2.5 s, then the truth's
    half = (0.5 / np.linalg.norm(b)) / (2.0 / np.linalg.norm([6.0, 8.0, 2.0]))
    assert n["ratios"] == pytest.approx([1.0, half])
    assert n["true_ratios"] == pytest.approx([half, half])
    assert 0.5 < half < 0.52          # the norm shrinks too: not exactly the factor


def test_a_run_that_stopped_or_went_non_finite_scores_infinity():
    times = np.array([0.0, 1.0])
    theta = np.array([[1.0, 1.0], [1.0, np.nan]])
    n = tuning.run_numbers(times, theta, times, np.ones((2, 2)), [1], 0.0, (0.5, 1.0, 2.0))
    assert n["errors"][0] == 0.0 and n["errors"][1:] == [math.inf, math.inf]
    assert all(math.isnan(r) for r in n["ratios"] + n["true_ratios"][1:])
    runs = [n, {"errors": [0.1, 0.2, 0.3], "ratios": [0.4, 0.5], "true_ratios": [0.5, 0.5]}]
    assert tuning.criterion(runs) == math.inf and tuning.ratio_offset(runs) == math.inf
    assert tuning.criterion(runs[1:]) == 0.3 and tuning.ratio_offset(runs[1:]) == 0.0


def test_lowest_criterion_wins_near_ties_go_to_the_better_followed_component():
    assert tuning.chosen({1: 0.30, 2: 0.10, 3: 0.20}, {1: 0.0, 2: 0.4, 3: 0.0}) == 2
    # the BlueROV2 EKF's: 1e-4 and 3e-4 within 0.001, 3e-4 follows T6 closer; 1e-3 follows
    # it closest but its criterion is 0.0035 worse
    criteria = {3e-5: 0.0585, 1e-4: 0.0475, 3e-4: 0.0476, 1e-3: 0.0510}
    offsets = {3e-5: 0.30, 1e-4: 0.14, 3e-4: 0.03, 1e-3: 0.01}
    assert tuning.chosen(criteria, offsets) == 3e-4
    assert tuning.chosen({1: math.inf, 2: math.inf}, {1: 0.0, 2: 0.0}) is None


# ------------------------------------------------------------------ the runs

PAPER = load_scenario(ROOT / "scenarios" / "paper_3dof.yaml")


def test_the_default_fault_is_a_thruster_the_scenario_leaves_alone_at_its_first_fault_time():
    assert tb.fault_component(PAPER) == "t2"           # its faults: t1 and the drag
    assert tb.fault_time_of(PAPER) == 1200.0
    fault = tb.component_fault(PAPER, "t2", 1200.0)
    s = tb.tuning_scenario(PAPER, "rls", "forgetting_factor", 0.999, 1002, fault)
    assert [(f.time, f.scale) for f in s.faults] == [(1200.0, {"a12": 0.5, "a22": 0.5,
                                                               "a32": 0.5})]
    assert s.estimator.method == "rls" and s.estimator.forgetting_factor == 0.999
    assert s.sensors.seed == 1002 and s.current.seed == 1002
    assert tb.ratio_columns(PAPER, "t2") == [PAPER.vehicle().index[p] for p in ("a12", "a32")]
    assert tb.reference_time(PAPER, 1200.0) == 1200.0  # given nominal: the fault time
    for message, component in (("changed by the scenario's own faults", "t1"),
                               ("has no component 't9'", "t9")):
        with pytest.raises(ValueError, match=message):
            tb.fault_component(PAPER, component)


def test_the_ekf_tunes_the_relative_random_walk_where_the_scenario_uses_it():
    rov = load_scenario(ROOT / "scenarios" / "bluerov2_heavy_baselines.yaml")
    assert tb.tuned_setting(rov, "ekf") == "process_noise_theta_relative"
    assert tb.tuned_setting(PAPER, "ekf") == "process_noise_theta"
    assert tb.tuned_setting(PAPER, "rls") == "forgetting_factor"
    # latched at 1900 s, before its 2000 s fault: the ratio is against the latched estimate
    assert tb.reference_time(rov, 2000.0) == 1900.0
    assert tb.reference_time(rov, 1800.0) == 1800.0


# ------------------------------------------------------------------ the command

NOISY_SHORT = """\
model: uuv3dof
duration: 300.0
faults:
  - {time: 150.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}
detection: {arm_time: 100.0}
sensors:
  noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}
"""


def test_tune_baseline_scores_each_value_from_its_runs_and_a_diverging_one_infinity(
        tmp_path, capsys):
    from fdi_drake.app.calibration import merge_fragment
    from fdi_drake.app.cli import main
    from fdi_drake.app.run import simulate

    source = tmp_path / "short.yaml"
    source.write_text(NOISY_SHORT)
    out = tmp_path / "tuning"
    # q 10 per update: the EKF's estimate blows up within 2 s at this noise
    assert main(["tune-baseline", str(source), "--estimator", "ekf", "--values", "0.003",
                 "10", "--seeds", "1001", "--out", str(out), "--workers", "1",
                 "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert sorted(p.name for p in out.iterdir()) == sorted(tb.OUTPUT_FILES)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["short.yaml", "tuning"]
    numbers = json.loads((out / "tuning.json").read_text())
    assert numbers["setting"] == "process_noise_theta"
    assert numbers["fault"]["component"] == "t2" and numbers["fault"]["time"] == 150.0
    assert numbers["error_times"] == [150.0, 225.0, 300.0]
    good, bad = numbers["runs"]
    assert bad["value"] == 10 and bad["error"] and bad["errors"] == [None] * 3  # inf
    assert numbers["values"][1]["criterion"] is None
    assert good["error"] is None and numbers["chosen"] == 0.003
    assert captured.out.splitlines()[-2:] == [
        "chosen: process_noise_theta 0.003",
        "paste into the scenario: estimator: {method: ekf, process_noise_theta: 0.003}"]
    scenario = load_scenario(source)
    assert merge_fragment(scenario, numbers["fragment"]).estimator.method == "ekf"

    # the criterion by hand, from the same run's own logs
    run = tb.tuning_scenario(scenario, "ekf", "process_noise_theta", 0.003, 1001,
                             tb.component_fault(scenario, "t2", 150.0))
    result = simulate(load_scenario_text(scenario_to_yaml(run)))
    times, theta_hat = result.logs["theta_hat"]
    _, truth = result.logs["theta_pa"]
    errors = []
    for t in (150.0, 225.0, 300.0):
        i = np.flatnonzero(times <= t + 1e-9)[-1]
        a, b = theta_hat[i], truth[i]
        errors.append(np.linalg.norm(a / np.linalg.norm(a) - b / np.linalg.norm(b)))
    result.logs.close()
    assert good["errors"] == pytest.approx(errors, rel=1e-12)
    assert numbers["values"][0]["criterion"] == pytest.approx(max(errors), rel=1e-12)
    assert "| 10 | 1001 | inf | inf | inf |" in (out / "tuning.md").read_text()


NO_FAULTS = NOISY_SHORT.replace(
    "faults:\n  - {time: 150.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}", "faults: []")


@pytest.mark.parametrize("changed, scenario_text, message", [
    ({"--estimator": ["nsaid"]}, NOISY_SHORT, "--estimator: expected rls or ekf"),
    ({"--values": ["x"]}, NOISY_SHORT, "--values: expected a number, got 'x'"),
    ({"--values": ["0.99", "1.5"]}, NOISY_SHORT,
     "--values: RLS forgetting factors must be in"),
    ({"--estimator": ["ekf"], "--values": ["0"]}, NOISY_SHORT, "--values: EKF random walks q"),
    ({"--values": ["0.99", "0.99"]}, NOISY_SHORT, "--values: each value once"),
    ({"--seeds": ["1001", "3"]}, NOISY_SHORT, "--seeds: calibration seeds only"),
    ({"--fault": ["t1"]}, NOISY_SHORT, "--fault: t1 is changed by the scenario's own faults"),
    ({"--fault": ["t9"]}, NOISY_SHORT, "--fault: uuv3dof has no component 't9'"),
    ({"--fault-time": ["500"]}, NOISY_SHORT, "--fault-time: 500 s is not within"),
    ({}, NO_FAULTS, "give --fault-time"),
    ({"--workers": ["0"]}, NOISY_SHORT, "--workers: must be"),
])
def test_tune_baseline_mistakes_are_one_line_and_write_nothing(tmp_path, capsys, changed,
                                                              scenario_text, message):
    from fdi_drake.app.cli import main

    source = tmp_path / "short.yaml"
    source.write_text(scenario_text)
    args = {"--estimator": ["rls"], "--values": ["0.99"], "--seeds": ["1001"], **changed}
    argv = ["tune-baseline", str(source), "--out", str(tmp_path / "tuning")]
    for option, values in args.items():
        argv += [option, *values]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("fdi-drake: error: ") and message in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == [source]
