"""Monte Carlo runs on the campaign engine: the same metrics serially, on a local Dask
cluster and on an existing scheduler; run settings; fault cases; ``fdi-drake
montecarlo`` end to end and its one-line errors."""

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app.cli import main
from fdi_drake.fdi.detection import DETECTION_FIELDS
from fdi_drake.app.engine import EngineError, run_tasks
from fdi_drake.fdi.metrics import METRIC_KEYS, alarm_onsets, run_metrics
from fdi_drake.app.montecarlo import (
    CALIBRATION_SEED_START,
    FAULT_FREE_CASE,
    MonteCarloError,
    check_estimators,
    check_noise_levels,
    check_seeds,
    default_fault_cases,
    load_fault_cases,
    montecarlo_tasks,
    run_montecarlo,
    run_scenario,
)
from fdi_drake.models.uuv3dof.parameters import PAPER_TRUE, PARAMETER_NAMES
from fdi_drake.config.scenario import (
    Detection,
    Fault,
    Scenario,
    ScenarioError,
    SensorChannels,
    Sensors,
    load_scenario_text,
    scenario_to_yaml,
)

ROOT = Path(__file__).resolve().parents[1]
CONVERGED = {name: float(value) for name, value in zip(PARAMETER_NAMES, PAPER_TRUE)}
DVL = Sensors(seed=1, period=0.1, noise_std=SensorChannels(q=[0.05, 0.05, 0.002],
                                                           v=[0.005, 0.005, 0.002]))
#: 240 s from converged estimates, DVL-grade noise, the actuator fault at 120 s.
SHORT = Scenario(duration=240.0, initial_estimate=dict(CONVERGED),
                 detection=Detection(arm_time=20.0), sensors=DVL,
                 faults=[Fault(time=120.0, scale={"a11": 0.5, "a31": 0.5})], name="short")
METHODS = ("relative+gate", "exhaustive")
UNREACHABLE = "tcp://127.0.0.1:9"  # the discard port: nothing listens there


def without_wall_time(runs):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in runs]


def test_run_tasks_keeps_task_order_serially_and_on_a_cluster():
    tasks = [(3.0, 4.0), (5.0, 12.0), (8.0, 15.0), (7.0, 24.0)]
    seen = []
    on_cluster = run_tasks(math.hypot, tasks, workers=2, progress=False,
                           on_result=lambda i, r: seen.append((i, r)))
    assert on_cluster == run_tasks(math.hypot, tasks, workers=1, progress=False) \
        == [5.0, 13.0, 17.0, 25.0]
    assert sorted(seen) == list(enumerate([5.0, 13.0, 17.0, 25.0]))
    assert run_tasks(math.hypot, [], workers=2) == []


def test_large_task_arguments_reach_the_workers_whole_and_unwarned(recwarn):
    # a list stays one argument; 16 MB of array is scattered, not put in the task graph
    big = np.ones(2_000_000)
    tasks = [([1.0, 2.0, 3.0],), (big,)]
    assert run_tasks(sum, tasks[:1], workers=2, progress=False) == [6.0]
    assert run_tasks(np.sum, tasks[1:], workers=2, progress=False) == [2_000_000.0]
    assert not [w for w in recwarn if "large graph" in str(w.message)]


@pytest.mark.parametrize("workers", [0, -1, 1.5, "2", True])
def test_run_tasks_refuses_bad_worker_counts(workers):
    with pytest.raises(EngineError, match="workers: must be an integer >= 1"):
        run_tasks(math.hypot, [(3.0, 4.0)], workers=workers, progress=False)


def test_unreachable_scheduler_is_one_line():
    with pytest.raises(EngineError) as e:
        run_tasks(math.hypot, [(3.0, 4.0)], scheduler=UNREACHABLE, progress=False)
    assert e.value.setting == "scheduler" and UNREACHABLE in str(e.value)
    assert "\n" not in str(e.value)


def test_local_cluster_and_scheduler_give_the_serial_metrics():
    from dask.distributed import LocalCluster

    serial = run_montecarlo(SHORT, seeds=2, methods=METHODS, workers=1, progress=False)
    cluster = run_montecarlo(SHORT, seeds=2, methods=METHODS, workers=2, progress=False)
    assert without_wall_time(cluster) == without_wall_time(serial)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as existing:
        remote = run_montecarlo(SHORT, seeds=1, methods=METHODS, progress=False,
                                scheduler=existing.scheduler_address)
    assert without_wall_time(remote) == without_wall_time(serial[:1])
    assert [r["seed"] for r in serial] == [1, 2]
    assert all(r["error"] is None and r["wall_time_s"] > 0 for r in serial)
    # The seed is the noise: the two runs differ, and both see the fault at once.
    assert serial[0]["parameter_error_at_end"] != serial[1]["parameter_error_at_end"]
    for run in serial:
        (fault,) = run["detection"]
        assert fault["detected"] and 0 < fault["delay_s"] <= 0.5
        assert set(run["isolation"]) == set(METHODS)


def test_noise_free_roc_at_the_scenario_threshold_is_the_detectors_own():
    from fdi_drake.app.run import simulate

    scenario = run_scenario(SHORT, 1, "nsaid", 0.0, None, SHORT.faults)
    assert scenario.sensors.noise_std.q == [0.0] * 3
    result = simulate(scenario)
    t, signals = result.logs["fault_signals"]
    _, detection = result.logs["detection"]
    for column, field, threshold in ((0, "velocity_onset_time", 0.02),
                                     (1, "nominal_onset_time", 0.05)):
        logged = detection[:, DETECTION_FIELDS.index(field)]
        (onsets,) = alarm_onsets(t, signals[:, column], [threshold], 20.0, 30.0)
        assert len(onsets) >= 1
        assert onsets.tolist() == np.unique(logged[np.isfinite(logged)]).tolist()
    run = run_metrics(scenario, result.logs, ())
    for signal, roc in run["roc"].items():
        one = roc["multipliers"].index(1.0)
        assert roc["false_alarms"][one] == 0 and roc["detected"][0][one]
        # No exceedance before the fault: a threshold detects the fault iff the signal
        # exceeds it within the window.
        column = ("velocity_error", "nominal_error").index(signal)
        window = (t >= 120.0) & (t <= 180.0)
        peak = signals[window, column].max()
        assert roc["detected"][0] == [bool(peak > x) for x in roc["thresholds"]]


def test_run_scenario_sets_seeds_noise_current_estimator_and_faults():
    run = run_scenario(SHORT, 7, "nsaid", 2.0, 0.1, [])
    assert run.sensors.seed == run.current.seed == 7
    assert run.sensors.noise_std.q == [0.1, 0.1, 0.004]
    assert run.sensors.noise_std.v == [0.01, 0.01, 0.004]
    assert run.current.velocity == [0.1, 0.0]
    assert run.faults == [] and run.estimator.method == "nsaid"
    assert SHORT.sensors.seed == 1 and SHORT.faults  # the base is left alone
    same = run_scenario(SHORT, 3, "nsaid", None, None, SHORT.faults)
    assert same.sensors.noise_std == SHORT.sensors.noise_std
    assert same.current.velocity == SHORT.current.velocity


def test_tasks_cover_every_combination_with_evaluation_seeds():
    cases = default_fault_cases(SHORT, fault_free=True)
    assert [c.name for c in cases] == ["scenario", FAULT_FREE_CASE]
    assert [c.name for c in default_fault_cases(dataclasses.replace(SHORT, faults=[]))] \
        == [FAULT_FREE_CASE]
    tasks = montecarlo_tasks(SHORT, seeds=3, estimators=("nsaid",), methods=METHODS,
                             noise_levels=(0.0, 1.0), current_speeds=(0.0, 0.2),
                             fault_cases=cases)
    assert len(tasks) == 3 * 2 * 2 * 2
    assert {t[1] for t in tasks} == {1, 2, 3}
    assert len(set(tasks)) == len(tasks)
    assert load_scenario_text(tasks[0][0]).faults == SHORT.faults


def test_fault_cases_file(tmp_path):
    path = tmp_path / "cases.yaml"
    path.write_text("- name: thruster\n  faults: [{time: 100, scale: {a11: 0.5}}]\n"
                    "- name: healthy\n  faults: []\n")
    cases = load_fault_cases(path, SHORT)
    assert [c.name for c in cases] == ["thruster", "healthy"]
    assert cases[0].faults == (Fault(time=100.0, scale={"a11": 0.5}),)
    assert cases[1].faults == ()
    for text, detail in [("- name: x\n  faults: [{time: 5, scale: {a44: 0.5}}]\n",
                          "cases[0]: faults[0].scale: unknown parameter 'a44'"),
                         ("- name: x\n  faults: [{time: 400, scale: {a11: 0.5}}]\n",
                          "cases[0].faults[0].time: 400 s is not before the end"),
                         ("- {name: x, faults: []}\n- {name: x, faults: []}\n",
                          "duplicate case name"),
                         ("{}\n", "expected a non-empty list")]:
        path.write_text(text)
        with pytest.raises(ScenarioError) as e:
            load_fault_cases(path, SHORT)
        assert detail in str(e.value) and "\n" not in str(e.value)
        assert str(path) in str(e.value)


def test_settings_checks():
    assert check_seeds("20") == 20
    for bad in ("0", "-1", "x", str(CALIBRATION_SEED_START)):
        with pytest.raises(MonteCarloError):
            check_seeds(bad)
    assert check_noise_levels(SHORT, ["0", "1", "1", "2"]) == (0.0, 1.0, 2.0)
    with pytest.raises(MonteCarloError, match="all zero"):
        check_noise_levels(Scenario(), ["1"])
    with pytest.raises(MonteCarloError, match="unknown estimator 'foo'"):
        check_estimators(["foo"])
    assert check_estimators(None) == ("nsaid", "rls", "ekf")
    assert check_estimators(["ekf", "nsaid", "ekf"]) == ("ekf", "nsaid")


# --------------------------------------------------------------------------- CLI


TINY = ("duration: 60\ndetection: {arm_time: 10}\n"
        "initial_estimate: {" + ", ".join(f"{k}: {v!r}" for k, v in CONVERGED.items()) + "}\n"
        "faults: [{time: 30, scale: {a11: 0.5}}]\n"
        "sensors: {noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}}\n")


def cli(*args):
    return subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, check=False)


def test_cli_writes_metrics_and_figures(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    out = tmp_path / "mc"
    result = cli("montecarlo", path, "--out", out, "--seeds", "2", "--estimators", "nsaid",
                 "--noise-levels", "0", "1", "--fault-free", "--workers", "1")
    assert result.returncode == 0, result.stderr
    assert "8 runs" in result.stderr and "montecarlo" in result.stderr  # the bar
    names = {p.name for p in out.iterdir()}
    assert names == {"metrics.json", "metrics.md", "runs.json", "roc.png",
                     "detection_delays.png", "metrics_vs_noise.png"}
    document = json.loads((out / "metrics.json").read_text())
    for method in ("relative+gate", "exhaustive"):
        entry = document["results"]["nsaid"][method]
        assert tuple(entry) == METRIC_KEYS
        assert set(entry["detection_delay_s"]) == {"median", "mean", "max"}
        assert entry["missed_detection_rate"] == 0.0
    assert document["counts"]["nsaid"]["runs"] == 8
    assert document["counts"]["nsaid"]["faults"] == 4  # the fault-free runs have none
    assert {(c["noise_level"], c["method"]) for c in document["conditions"]} == {
        (n, m) for n in (0.0, 1.0) for m in ("relative+gate", "exhaustive")}
    runs = json.loads((out / "runs.json").read_text())
    assert [(r["noise_level"], r["fault_case"], r["seed"]) for r in runs] == [
        (n, c, s) for n in (0.0, 1.0) for c in ("scenario", "fault-free") for s in (1, 2)]
    md = (out / "metrics.md").read_text()
    assert "| nsaid | relative+gate |" in md and "## Versus noise level" in md
    assert (out / "roc.png").stat().st_size > 20_000


def test_cli_quiet_prints_nothing(tmp_path, capsys):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY.replace("duration: 60", "duration: 35"))
    assert main(["montecarlo", str(path), "--out", str(tmp_path / "o"), "--seeds", "1",
                 "--estimators", "nsaid", "--methods", "fast", "--workers", "1",
                 "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    assert (tmp_path / "o" / "metrics.json").exists()


def test_cli_fault_cases_file_and_fault_free(tmp_path, capsys):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY.replace("duration: 60", "duration: 40"))
    cases = tmp_path / "cases.yaml"
    cases.write_text("- name: drag\n  faults: [{time: 20, scale: {d2_22: 1.5}}]\n")
    out = tmp_path / "o"
    assert main(["montecarlo", str(path), "--out", str(out), "--seeds", "1",
                 "--estimators", "nsaid", "--methods", "fast", "--workers", "1",
                 "--fault-cases", str(cases), "--fault-free", "--quiet"]) == 0
    document = json.loads((out / "metrics.json").read_text())
    assert document["settings"]["fault_cases"] == ["drag", FAULT_FREE_CASE]
    assert list(document["fault_cases"]) == ["drag", FAULT_FREE_CASE]
    runs = json.loads((out / "runs.json").read_text())
    assert [(r["fault_case"], [d["time"] for d in r["detection"]]) for r in runs] == [
        ("drag", [20.0]), (FAULT_FREE_CASE, [])]
    assert runs[1]["armed_fault_free_hours"] == pytest.approx(30.0 / 3600.0)
    assert "## Per fault case" in (out / "metrics.md").read_text()


def test_cli_fault_free_duration_and_case_durations(tmp_path):
    """Longer fault-free runs (more armed fault-free hours) and a case's own duration;
    the other cases keep the scenario's."""
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY.replace("duration: 60", "duration: 40"))
    cases = tmp_path / "cases.yaml"
    cases.write_text("- name: drag\n  faults: [{time: 20, scale: {d2_22: 1.5}}]\n"
                     "- name: late drag\n  faults: [{time: 45, scale: {d2_22: 1.5}}]\n"
                     "  duration: 55\n")
    out = tmp_path / "o"
    assert main(["montecarlo", str(path), "--out", str(out), "--seeds", "1",
                 "--estimators", "nsaid", "--methods", "fast", "--workers", "1",
                 "--fault-cases", str(cases), "--fault-free", "--fault-free-duration", "70",
                 "--quiet"]) == 0
    runs = {r["fault_case"]: r for r in json.loads((out / "runs.json").read_text())}
    assert {k: r["end_time_s"] for k, r in runs.items()} == pytest.approx(
        {"drag": 40.0, "late drag": 55.0, FAULT_FREE_CASE: 70.0})
    assert runs[FAULT_FREE_CASE]["armed_fault_free_hours"] == pytest.approx(60.0 / 3600.0)
    assert runs["late drag"]["armed_fault_free_hours"] == pytest.approx(35.0 / 3600.0)
    document = json.loads((out / "metrics.json").read_text())
    assert document["settings"]["case_durations_s"] == {"late drag": 55.0,
                                                        FAULT_FREE_CASE: 70.0}
    assert "case durations s: late drag 55, fault-free 70" in (out / "metrics.md").read_text()


def test_fault_case_duration_errors_name_the_case(tmp_path):
    scenario = load_scenario_text(TINY.replace("duration: 60", "duration: 40"))
    cases = tmp_path / "cases.yaml"
    cases.write_text("- name: late\n  faults: [{time: 45, scale: {d2_22: 1.5}}]\n")
    with pytest.raises(ScenarioError, match=r"cases\[0\]\.faults\[0\]\.time.*45 s is not "
                                            r"before the end of the run \(40 s\)"):
        load_fault_cases(cases, scenario)
    cases.write_text("- name: short\n  faults: []\n  duration: 5\n")
    with pytest.raises(ScenarioError, match=r"cases\[0\]\.duration.*after the arm time"):
        load_fault_cases(cases, scenario)


BAD = [
    (["--seeds", "0"], "--seeds: must be between 1 and 1000"),
    (["--seeds", "many"], "--seeds: expected an integer"),
    (["--estimators", "foo"], "--estimators: unknown estimator 'foo'"),
    (["--methods", "exhaustiv"], "--methods: unknown method 'exhaustiv'"),
    (["--noise-levels", "-1"], "--noise-levels: must be >= 0"),
    (["--current-speeds", "nan"], "--current-speeds: must be finite"),
    (["--detection-window", "0"], "--detection-window: must be > 0"),
    (["--workers", "0"], "--workers: must be >= 1"),
    (["--scheduler", UNREACHABLE], f"--scheduler: cannot reach the Dask scheduler at "
                                   f"'{UNREACHABLE}'"),
    (["--scheduler", UNREACHABLE, "--workers", "2"], "--scheduler: give --workers or"),
    (["--fault-cases", "missing.yaml"], "missing.yaml: no such fault-case file"),
    (["--fault-free-duration", "100"], "--fault-free-duration: needs --fault-free"),
    (["--fault-free", "--fault-free-duration", "5"],
     "--fault-free-duration: must be a finite number of s after the arm time (10 s)"),
    (["--fault-free", "--fault-free-duration", "long"],
     "--fault-free-duration: expected a number of s"),
]


@pytest.mark.parametrize("extra, message", BAD)
def test_cli_bad_input_is_one_line_exit_2_nothing_written(tmp_path, capsys, extra, message):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    out = tmp_path / "mc"
    assert main(["montecarlo", str(path), "--out", str(out), *extra]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], lines
    assert lines[0].startswith("fdi-drake: error: ")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tiny.yaml"]


def test_cli_unreachable_scheduler_in_a_fresh_process(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    for command in (["montecarlo", path, "--seeds", "2"],
                    ["isolability", path, "--parameters", "a11", "--fault-time", "30"]):
        result = cli(*command, "--out", tmp_path / "out", "--scheduler", UNREACHABLE)
        assert result.returncode == 2
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and "--scheduler: cannot reach" in lines[0], result.stderr
        assert not (tmp_path / "out").exists()


def test_scenario_round_trip_keeps_the_sections_a_task_needs():
    text = scenario_to_yaml(run_scenario(SHORT, 5, "nsaid", 1.0, 0.05, SHORT.faults))
    back = load_scenario_text(text)
    assert back.sensors.seed == 5 and back.current.velocity == [0.05, 0.0]


def test_isolability_campaign_is_the_same_serially_and_on_a_cluster():
    from fdi_drake.app.campaign import campaign_cases, run_campaign

    scenario = dataclasses.replace(SHORT, duration=150.0, sensors=Sensors(), faults=[])
    cases = campaign_cases(scenario, ["a11", "d2_22"], [0.5], 60.0)
    serial = run_campaign(scenario, cases, ("exhaustive",), workers=1)
    cluster = run_campaign(scenario, cases, ("exhaustive",), workers=2)

    def decisive(rows):
        return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]

    assert decisive(cluster) == decisive(serial)
    assert [r["parameter"] for r in serial] == ["a11", "d2_22"]
    assert all(r["detected_delay_s"] is not None for r in serial)
