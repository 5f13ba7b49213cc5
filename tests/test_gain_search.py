"""NS-AID's gain search: the cost and the greedy search (fdi_drake.fdi.gain_search) and
``fdi-drake explore-gains`` (fdi_drake.app.gain_exploration)."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from fdi_drake.app import gain_exploration as explore
from fdi_drake.config.scenario import load_scenario, load_scenario_text, scenario_to_yaml
from fdi_drake.fdi import gain_search

BLOCKS = tuple(SimpleNamespace(name=name, slice=part) for name, part in
               (("m", slice(0, 2)), ("a", slice(2, 4)), ("z", slice(4, 5))))


def test_block_errors_are_after_the_best_scale_over_the_blocks_norm():
    theta = np.array([3.0, 4.0, 1.0, 0.0, 0.0])
    assert gain_search.block_errors(2.0 * theta, theta, BLOCKS) == {"m": 0.0, "a": 0.0}
    estimate = np.array([3.0, 4.0, 1.5, 0.0, 0.0])
    s = (9 + 16 + 1.5) / 26                      # theta_hat . theta / theta . theta
    errors = gain_search.block_errors(estimate, theta, BLOCKS)
    assert errors["m"] == pytest.approx(max(abs(3 / s - 3), abs(4 / s - 4)) / 5.0)
    assert errors["a"] == pytest.approx(abs(1.5 / s - 1.0) / 1.0)
    assert "z" not in errors                     # no true norm: no error of its own


def test_the_cost_is_taken_before_each_time_and_a_stopped_run_costs_infinity():
    times = np.array([0.0, 10.0, 20.0, 30.0])
    truth = np.array([[3.0, 4.0, 1.0, 0.0, 0.0]] * 2 + [[3.0, 4.0, 0.5, 0.0, 0.0]] * 2)
    theta_hat = truth.copy()
    theta_hat[1, 2] = 2.0                         # wrong just before the fault at 20 s
    cost = gain_search.worst_block_error(times, theta_hat, times, truth, BLOCKS, [20.0, 30.0])
    assert cost == pytest.approx(gain_search.block_errors(theta_hat[1], truth[1],
                                                          BLOCKS)["a"])
    assert cost > 0.5
    assert gain_search.worst_block_error(times, truth, times, truth, BLOCKS, [20.0, 30.0]) == 0
    assert gain_search.worst_block_error(times[:2], truth[:2], times, truth, BLOCKS,
                                         [20.0, 30.0]) == math.inf
    bad = truth.copy()
    bad[2, 0] = np.nan
    assert gain_search.worst_block_error(times, bad, times, truth, BLOCKS, [30.0]) == math.inf


def test_greedy_search_steps_one_gain_at_a_time_and_stops_when_nothing_improves():
    calls = []

    def costs(batch):
        calls.append(len(batch))
        return [abs(math.log10(g["a"] / 9.0)) + abs(math.log10(g["b"])) for g in batch]

    steps = []
    best, cost, history = gain_search.greedy_search(costs, {"a": 1.0, "b": 1.0}, ["a", "b"],
                                                    [0.3, 3.0], 5, steps.append)
    assert best["a"] == pytest.approx(9.0) and best["b"] == 1.0 and cost < 1e-12
    # round 1 takes a to 3 then b stays; round 2 a to 9; round 3 improves nothing
    assert steps[1:] == ["round 1: a x3 -> 0.4771", "round 2: a x3 -> 0"]
    assert calls == [1] + [2] * 6 and len(history) == 13


SHORT = """\
model: uuv3dof
duration: 300.0
faults:
  - {time: 150.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}
detection: {arm_time: 100.0}
"""


def test_explore_gains_keeps_the_cheaper_trial_and_its_cost_is_the_runs_own(tmp_path, capsys):
    from fdi_drake.app.calibration import merge_fragment
    from fdi_drake.app.cli import main
    from fdi_drake.app.run import simulate

    source = tmp_path / "short.yaml"
    source.write_text(SHORT)
    out = tmp_path / "gains"
    assert main(["explore-gains", str(source), "--gains", "gamma_a", "--rounds", "1",
                 "--out", str(out), "--workers", "1", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert sorted(p.name for p in out.iterdir()) == sorted(explore.OUTPUT_FILES)
    numbers = json.loads((out / "gains.json").read_text())
    assert numbers["cost_times"] == [150.0, 300.0]
    trials = numbers["trials"]
    assert [t["gains"]["gamma_a"] for t in trials] == pytest.approx([50.0, 15.0, 150.0])
    cheapest = min(trials, key=lambda t: t["cost"])
    assert numbers["best"] == cheapest["gains"] and numbers["best_cost"] == cheapest["cost"]
    assert cheapest["cost"] < trials[0]["cost"]
    scenario = load_scenario(source)
    merged = merge_fragment(scenario, numbers["fragment"])
    assert merged.gains.gamma_a == pytest.approx(cheapest["gains"]["gamma_a"])
    assert captured.out.splitlines()[-1].startswith("paste into the scenario: gains: {alpha: ")

    # the start's cost by hand, from the same run's own logs
    result = simulate(load_scenario_text(scenario_to_yaml(
        explore.with_gains(scenario, numbers["start"]))))
    times, theta_hat = result.logs["theta_hat"]
    _, truth = result.logs["theta_pa"]
    worst = 0.0
    for t in (150.0, 300.0):
        i = np.flatnonzero(times < t - 1e-9)[-1]
        s = theta_hat[i] @ truth[i] / (truth[i] @ truth[i])
        for b in scenario.vehicle().blocks:
            worst = max(worst, np.max(np.abs(theta_hat[i, b.slice] / s - truth[i, b.slice]))
                        / np.linalg.norm(truth[i, b.slice]))
    result.logs.close()
    assert trials[0]["cost"] == pytest.approx(worst, rel=1e-12)


@pytest.mark.parametrize("extra, message", [
    (["--gains", "gamma_x"], "--gains: gamma_x: not gains of uuv3dof"),
    (["--gains", "alpha", "alpha"], "--gains: each gain once"),
    (["--factors", "1"], "--factors: expected finite numbers > 0 other than 1"),
    (["--factors", "x"], "--factors: expected a number, got 'x'"),
    (["--rounds", "0"], "--rounds: expected an integer >= 1"),
    (["--workers", "0"], "--workers: must be"),
])
def test_explore_gains_mistakes_are_one_line_and_write_nothing(tmp_path, capsys, extra,
                                                               message):
    from fdi_drake.app.cli import main

    source = tmp_path / "short.yaml"
    source.write_text(SHORT)
    assert main(["explore-gains", str(source), "--out", str(tmp_path / "gains"), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fdi-drake: error: ") and message in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == [source]
