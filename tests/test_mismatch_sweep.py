"""fdi-drake sweep: one mismatch at a time, each row calibrated from its own healthy logs."""

import dataclasses
import json

import numpy as np
import pytest

from fdi_drake.app import mismatch_sweep as sweep, mismatch_sweep_report
from fdi_drake.app.calibration import merge_fragment
from fdi_drake.app.cli import main
from fdi_drake.app.logstore import LogStore, write_npz
from fdi_drake.app.recorded_log import LogError, read_log, run_log
from fdi_drake.config.scenario import (ScenarioError, load_scenario, load_scenario_text,
                                    scenario_to_yaml)
from fdi_drake.models import get_model

NOISY = "scenarios/paper_3dof_noisy.yaml"

# The DVL-grade 3-DOF, short: armed from 100 s, so that two healthy runs of 1000 s give
# the calibration's fit 6 blocks of 300 s (the fewest it takes is 5); one fault.
TINY = """\
name: tiny_sweep
duration: 1000.0
detection: {arm_time: 100.0, statistic: cusum}
sensors: {seed: 1, noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}}
isolation: {method: relative, gate: true, average_window: 30.0}
faults: [{time: 600.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}]
"""


def _real_like(scenario):
    """A vehicle as issue 16's `_real` scenarios: plant lag 0.15 s told as 0.18 s (20 %
    off), reverse thrust 0.8, a 0.2 m/s current."""
    return dataclasses.replace(
        scenario,
        plant=dataclasses.replace(scenario.plant, thruster_time_constant=[0.15],
                                  reverse_thrust_ratio=[0.8]),
        actuator=dataclasses.replace(scenario.actuator, time_constant=[0.18]),
        current=dataclasses.replace(scenario.current, velocity=[0.2, 0.0]))


def _summary(rows):
    return [(r.name, r.told, r.scenario.plant.thruster_time_constant,
             r.scenario.plant.reverse_thrust_ratio, r.scenario.actuator.time_constant,
             r.scenario.current.velocity) for r in rows]


# --------------------------------------------------------------------------- rows


def test_rows_of_a_plant_that_is_its_model_skip_the_values_the_base_has():
    base = load_scenario(NOISY)
    rows = sweep.sweep_rows(base, sweep.check_axes(base))
    # lag 0, ratio 1, current 0 and noise 1 are the base row; 3 lags x 2 told variants,
    # 3 ratios, 3 currents, 2 noise levels
    assert [r.name for r in rows] == [
        "base",
        "plant lag 0.1 s, told the lag", "plant lag 0.1 s, not told the lag",
        "plant lag 0.2 s, told the lag", "plant lag 0.2 s, not told the lag",
        "plant lag 0.3 s, told the lag", "plant lag 0.3 s, not told the lag",
        "reverse ratio 0.9", "reverse ratio 0.8", "reverse ratio 0.7",
        "current 0.1 m/s", "current 0.2 m/s", "current 0.5 m/s",
        "noise 0.5 x", "noise 2 x"]
    by_name = {r.name: r for r in rows}
    assert by_name["base"].scenario == base and by_name["base"].told == "-"
    told = by_name["plant lag 0.2 s, told the lag"].scenario
    assert told.plant.thruster_time_constant == [0.2]
    assert told.actuator.time_constant == [0.2]  # the base tells nothing: exactly
    assert by_name["plant lag 0.2 s, not told the lag"].scenario.actuator.time_constant == []
    ratio = by_name["reverse ratio 0.7"].scenario
    assert ratio.plant.reverse_thrust_ratio == [0.7] and ratio.plant.thruster_time_constant == []
    assert by_name["current 0.5 m/s"].scenario.current.velocity == [0.5, 0.0]
    noise = by_name["noise 2 x"].scenario.sensors.noise_std
    assert noise.q == [0.1, 0.1, 0.004] and noise.v == [0.01, 0.01, 0.004]
    # everything else is the base's
    for r in rows[1:]:
        assert r.scenario.faults == base.faults and r.scenario.detection == base.detection
        assert r.scenario.sensors.seed == base.sensors.seed
        assert r.scenario.current.seed == base.current.seed


def test_rows_of_a_real_vehicle_keep_the_told_lags_relative_error():
    base = _real_like(load_scenario(NOISY))
    assert sweep.base_values(base) == {"lag": 0.15, "reverse_ratio": 0.8,
                                       "current_speed": 0.2, "noise_level": 1.0}
    rows = sweep.sweep_rows(base, sweep.check_axes(base, lags=[0, 0.1, 0.3],
                                                   reverse_ratios=[0.8, 1.0],
                                                   current_speeds=[0.2, 0.5],
                                                   noise_levels=[]), "both")
    assert _summary(rows) == [
        ("base, told the lag", "yes", [0.15], [0.8], [0.18], [0.2, 0.0]),
        ("base, not told the lag", "no", [0.15], [0.8], [], [0.2, 0.0]),
        ("plant lag 0 s", "-", [], [0.8], [], [0.2, 0.0]),  # nothing to tell
        ("plant lag 0.1 s, told the lag", "yes", [0.1], [0.8], [0.12], [0.2, 0.0]),
        ("plant lag 0.1 s, not told the lag", "no", [0.1], [0.8], [], [0.2, 0.0]),
        ("plant lag 0.3 s, told the lag", "yes", [0.3], [0.8], [0.36], [0.2, 0.0]),
        ("plant lag 0.3 s, not told the lag", "no", [0.3], [0.8], [], [0.2, 0.0]),
        ("reverse ratio 1, told the lag", "yes", [0.15], [], [0.18], [0.2, 0.0]),
        ("reverse ratio 1, not told the lag", "no", [0.15], [], [], [0.2, 0.0]),
        ("current 0.5 m/s, told the lag", "yes", [0.15], [0.8], [0.18], [0.5, 0.0]),
        ("current 0.5 m/s, not told the lag", "no", [0.15], [0.8], [], [0.5, 0.0])]
    yes = sweep.sweep_rows(base, {"lag": (0.2,)}, "yes")
    assert _summary(yes) == [("base", "yes", [0.15], [0.8], [0.18], [0.2, 0.0]),
                             ("plant lag 0.2 s", "yes", [0.2], [0.8], [0.24], [0.2, 0.0])]
    no = sweep.sweep_rows(base, {"lag": (0.2,)}, "no")
    assert [r.scenario.actuator.time_constant for r in no] == [[], []]


def test_rows_told_and_not_told_the_lag_share_their_plant_s_trial_logs():
    base = _real_like(load_scenario(NOISY))
    rows = sweep.sweep_rows(base, sweep.check_axes(base, [0.0, 0.3], [0.8], [], []), "both")
    names = [r.name for r in rows]
    first = sweep.plant_rows(rows)
    shared = {names[i]: names[j] for i, j in enumerate(first)}
    assert shared == {
        "base, told the lag": "base, told the lag",
        "base, not told the lag": "base, told the lag",
        "plant lag 0 s": "plant lag 0 s",
        "plant lag 0.3 s, told the lag": "plant lag 0.3 s, told the lag",
        "plant lag 0.3 s, not told the lag": "plant lag 0.3 s, told the lag"}
    # the rows a pair shares differ in what the FDI is told, nothing the plant does
    for i, j in enumerate(first):
        a, b = rows[i].scenario, rows[j].scenario
        assert a.plant == b.plant and a.current == b.current and a.sensors == b.sensors


def test_per_input_lags_keep_each_inputs_error():
    base = load_scenario(NOISY)
    base = dataclasses.replace(
        base, plant=dataclasses.replace(base.plant, thruster_time_constant=[0.1, 0.2, 0.1]),
        actuator=dataclasses.replace(base.actuator, time_constant=[0.1, 0.3, 0.05]))
    assert sweep.told_lag_ratio(base).tolist() == pytest.approx([1.0, 1.5, 0.5])
    assert sweep.base_values(base)["lag"] is None  # no one lag: 0.1 is a row of its own
    rows = sweep.sweep_rows(base, {"lag": (0.1,)}, "yes")
    assert [r.scenario.actuator.time_constant for r in rows] == [[0.1, 0.3, 0.05],
                                                                 [0.1, 0.15, 0.05]]


@pytest.mark.parametrize("axes, message", [
    (dict(lags=[-0.1]), "lags: a thruster lag is >= 0 s, got -0.1"),
    (dict(reverse_ratios=[0]), "reverse_ratios: a reverse thrust ratio is > 0, got 0"),
    (dict(reverse_ratios=["fast"]), "reverse_ratios: expected a number, got 'fast'"),
    (dict(current_speeds=["inf"]), "current_speeds: must be finite"),
    (dict(noise_levels=[-1]), "noise_levels: a noise level is >= 0, got -1"),
])
def test_bad_axis_values(axes, message):
    with pytest.raises(sweep.SweepError, match="^" + message):
        sweep.check_axes(load_scenario(NOISY), **axes)


def test_noise_levels_need_noise_and_calibration_needs_blocks():
    quiet = load_scenario("scenarios/paper_3dof.yaml")
    with pytest.raises(sweep.SweepError, match="noise_std is all zero"):
        sweep.check_axes(quiet)
    assert sweep.check_axes(quiet, noise_levels=[1])["noise_level"] == (1.0,)
    tiny = load_scenario_text(TINY)  # 900 s armed: 3 blocks per run
    assert sweep.check_calibration_seeds(tiny, "2") == 2
    with pytest.raises(sweep.SweepError, match="1 run.* give 3 block.*fewer than 5"):
        sweep.check_calibration_seeds(tiny, 1)


# --------------------------------------------------------------------------- merge


def test_merge_fragment_sets_the_fragments_keys_and_keeps_the_rest():
    base = load_scenario(NOISY)
    fragment = {"nominal": {"m11": 1.5, "a21": 0.0},
                "detection": {"statistic": "cusum", "velocity_error_threshold": 12.5,
                              "velocity_error_scale": [0.1, 0.2, 0.3]},
                "isolation": {"rel_tols": {"m11": 0.3}, "gate_rate_tol": 0.002}}
    merged = merge_fragment(base, fragment)
    assert merged.nominal == {"m11": 1.5, "a21": 0.0}
    d = merged.detection
    assert (d.velocity_error_threshold, d.velocity_error_scale) == (12.5, [0.1, 0.2, 0.3])
    assert d.nominal_error_threshold == base.detection.nominal_error_threshold == 268.1
    assert d.arm_time == base.detection.arm_time
    i = merged.isolation
    assert i.rel_tols == {"m11": 0.3}  # the fragment's tolerances replace the scenario's
    assert i.gate_rate_tol == 0.002 and i.zero_floors == base.isolation.zero_floors
    assert i.persistence == 4
    index = merged.vehicle().parameter_names.index("m11")
    assert merged.theta_nominal()[index] == 1.5
    assert merged.faults == base.faults and merged.sensors == base.sensors
    # round trip: the merged scenario as YAML reads back the same
    assert load_scenario_text(scenario_to_yaml(merged)) == merged
    assert merge_fragment(base, {}) == base


@pytest.mark.parametrize("fragment, message", [
    ({"detection": {"velocity_error_treshold": 1.0}}, "velocity_error_treshold"),
    ({"nominal": {"m99": 1.0}}, "m99"),
    ({"detection": {"velocity_error_threshold": -1.0}}, "velocity_error_threshold"),
    ([1, 2], "a calibration fragment is a mapping"),
])
def test_merge_fragment_refuses_what_the_scenario_cannot_take(fragment, message):
    with pytest.raises(ScenarioError, match=message) as e:
        merge_fragment(load_scenario(NOISY), fragment)
    assert "\n" not in str(e.value)


# --------------------------------------------------------------------------- logs


def _store(rng, n=50, sensors=True, water_track=False):
    widths = {"q": 3, "v": 3, "xi": 3, "theta_hat": 4}
    if sensors:
        widths.update(q_measured=3, v_measured=3)
    if water_track:
        widths.update(v_water=3, v_water_measured=3)
    store = LogStore(widths)
    t = np.arange(n) * 0.1
    for name, width in widths.items():
        store.append(name, t, rng.normal(size=(n, width)))
    return store


@pytest.mark.parametrize("sensors, water_track", [(True, False), (False, False),
                                                  (True, True)])
def test_run_log_is_the_exported_log(tmp_path, sensors, water_track):
    """What `fdi-drake export` reads from a run's logs.npz (the measured signals when it
    had sensors, the measured water track when it had one), without writing it."""
    model = get_model("uuv3dof")
    with _store(np.random.default_rng(3), sensors=sensors, water_track=water_track) as store:
        write_npz(tmp_path / "logs.npz", store)
        mine = run_log(store, model, "seed 1001")
        exported = read_log(tmp_path / "logs.npz", model)
        measured = "q_measured" if sensors else "q"
        np.testing.assert_array_equal(mine.q, store[measured][1])
        if water_track:
            np.testing.assert_array_equal(mine.v_water, store["v_water_measured"][1])
        else:
            assert mine.v_water is None
    for name in ("t", "q", "v", "xi", "v_water"):
        np.testing.assert_array_equal(getattr(mine, name), getattr(exported, name))
    assert mine.source == "seed 1001" and not isinstance(mine.q, np.memmap)


def test_run_log_refuses_signals_on_other_times():
    with LogStore({"q": 3, "v": 3, "xi": 3}) as store:
        store.append("q", [0.0, 0.1], np.zeros((2, 3)))
        store.append("v", [0.0, 0.1], np.zeros((2, 3)))
        store.append("xi", [0.0, 0.2], np.zeros((2, 3)))
        with pytest.raises(LogError, match="q and xi are not sampled at the same times"):
            run_log(store, get_model("uuv3dof"))


# --------------------------------------------------------------------------- CLI


BAD = [
    (["--lags", "-0.1"], "--lags: a thruster lag is >= 0 s, got -0.1"),
    (["--lags", "slow"], "--lags: expected a number, got 'slow'"),
    (["--reverse-ratios", "0"], "--reverse-ratios: a reverse thrust ratio is > 0, got 0"),
    (["--noise-levels", "-2"], "--noise-levels: a noise level is >= 0"),
    (["--current-speeds", "nan"], "--current-speeds: must be finite"),
    (["--told-lag", "maybe"], "--told-lag: must be one of both, yes, no, got 'maybe'"),
    (["--calibration-seeds", "1"], "--calibration-seeds: 1 run(s) of 900 s armed give 3"),
    (["--calibration-seeds", "x"], "--calibration-seeds: expected an integer"),
    (["--seeds", "0"], "--seeds: must be between 1 and 1000"),
    (["--false-alarms-per-hour", "2"], "--false-alarms-per-hour: must be in (0, 1)"),
    (["--workers", "0"], "--workers: must be >= 1"),
]


@pytest.mark.parametrize("extra, message", BAD)
def test_cli_bad_input_is_one_line_exit_2_nothing_written(tmp_path, capsys, extra, message):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    out = tmp_path / "sweep"
    assert main(["sweep", str(path), "--out", str(out), *extra]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], lines
    assert lines[0].startswith("fdi-drake: error: ")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tiny.yaml"]


@pytest.mark.slow
def test_tiny_sweep_calibrates_each_row_on_its_own_logs(tmp_path):
    """Two rows (the base, a 0.1 s plant lag the FDI is not told), two healthy trial runs
    each, one evaluation seed: ~16 runs of 1000 s (about 3-5 min on a shared core)."""
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    out = tmp_path / "sweep"
    assert main(["sweep", str(path), "--out", str(out), "--lags", "0.1", "--told-lag", "no",
                 "--reverse-ratios", "--current-speeds", "--noise-levels",
                 "--calibration-seeds", "2", "--seeds", "1", "--workers", "1",
                 "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(sweep.OUTPUT_FILES)
    document = json.loads((out / "rows.json").read_text())
    base, lag = document["rows"]
    assert [base["settings"]["name"], lag["settings"]["name"]] == ["base", "plant lag 0.1 s"]
    assert lag["settings"]["plant"]["thruster_time_constant"] == [0.1]
    assert lag["settings"]["fdi_time_constant"] == []
    for row in (base, lag):
        c = row["calibration"]
        assert c["error"] is None and c["logs"] == ["seed 1001", "seed 1002"]
        assert [t["seed"] for t in row["trial_runs"]] == [1001, 1002]
        # the calibrated row is the one evaluated: its thresholds and nominal
        evaluated = load_scenario_text(row["scenario_yaml"])
        assert evaluated.detection.velocity_error_threshold == c["velocity_error_threshold"]
        assert evaluated.nominal == c["identified_nominal"]
        counts = row["metrics"]["counts"]["nsaid"]
        assert counts["runs"] == 2 and counts["faults"] == 1
        assert row["divergences"]["evaluation_total"] == 2
    # each row's calibration is its own logs': the lag distorts the healthy estimate
    a, b = base["calibration"], lag["calibration"]
    assert a["velocity_error_threshold"] != b["velocity_error_threshold"]
    assert a["identified_nominal"]["m33"] != pytest.approx(b["identified_nominal"]["m33"],
                                                           rel=0.05)
    table = (out / "sweep.md").read_text()
    assert "| 1 | as the scenario | - | " in table
    assert f"| 2 | plant lag 0.1 s | no | {b['velocity_error_threshold']:g} / " in table


def _result(name, axis, value, told, calibration, evaluation_errors, false_alarms):
    """A row of run_sweep's results, by hand: one evaluation aggregate."""
    entry = {"false_alarms_per_hour": false_alarms,
             "detection_delay_s": {"median": 2.5, "mean": 3.0, "max": 4.0},
             "missed_detection_rate": 0.0, "component_correct_at_end_rate": 0.5,
             "component_wrong_report_rate": 0.125}
    return {"settings": {"name": name, "axis": axis, "value": value, "told_lag": told,
                         "fdi_time_constant": [0.12] if told == "yes" else []},
            "trial_runs": [{"seed": 1001}, {"seed": 1002}], "calibration": calibration,
            "metrics": {"results": {"nsaid": {"relative+gate": entry}}},
            "divergences": {"trial_runs": [],
                            "evaluation_runs": [{"seed": 1, "fault_case": "scenario",
                                                 "error": e} for e in evaluation_errors],
                            "evaluation_total": 2}}


def test_table_and_figure_show_failed_calibrations_and_divergences():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    calibrated = {"error": None, "velocity_error_threshold": 93.5,
                  "nominal_error_threshold": 268.0, "supported_false_alarms_per_hour": 0.83}
    results = [
        _result("base", None, None, "-", calibrated, [], 0.0),
        _result("plant lag 0.1 s, told the lag", "lag", 0.1, "yes",
                {**calibrated, "stopped_early": {"seed 1002": "stopped at t = 900 s"}}, [],
                0.25),
        _result("plant lag 0.3 s, not told the lag", "lag", 0.3, "no",
                {"error": "logs: no log gives a converged estimate"},
                ["simulation stopped at t = 260 s: diverged"], 4.0)]
    settings = {"scenario_file": "s.yaml", "false_alarms_per_hour": 0.01,
                "calibration_seeds": 2, "seeds": 1, "estimator": "nsaid",
                "methods": ["relative+gate"], "told_lag": "both"}
    table = mismatch_sweep_report.markdown(results, settings)
    assert ("| 1 | as the scenario | - | 93.5 / 268 | 0.83 | 0 | 2.5 s / 4 s | 0 % | 50 % | "
            "12 % | 0 / 2 trial, 0 / 2 evaluation |") in table
    assert "| 2 | plant lag 0.1 s | yes (0.12 s) | 93.5 / 268 | 0.83 | 0.25 |" in table
    assert ("| 3 | plant lag 0.3 s | no | not calibrated | - | 4 | 2.5 s / 4 s | 0 % | 50 % | "
            "12 % | 0 / 2 trial, 1 / 2 evaluation |") in table
    assert ("- row 3 (plant lag 0.3 s, not told the lag): calibration failed, evaluated with "
            "the scenario's settings: logs: no log gives a converged estimate") in table
    assert "- row 3: evaluation seed 1 (scenario): simulation stopped at t = 260 s" in table
    assert ("- row 2: the calibration's replay of seed 1002 stopped early: stopped at t = "
            "900 s") in table
    assert "row 1:" not in table
    fig = mismatch_sweep_report.figure(results, {"lag": 0.0, "reverse_ratio": 1.0, "current_speed": 0.0,
                                 "noise_level": 1.0})
    told, not_told = fig.axes[0].get_lines()  # false alarms: the base at lag 0 in both
    assert list(told.get_xdata()) == [0.0, 0.1] and list(told.get_ydata()) == [0.0, 0.25]
    assert list(not_told.get_xdata()) == [0.0, 0.3] and list(not_told.get_ydata()) == [0, 4]
    plt.close(fig)
