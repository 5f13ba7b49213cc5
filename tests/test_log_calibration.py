"""fdi-drake calibrate --logs: the calibration from a vehicle's own healthy logs."""

import json
import math

import numpy as np
import pytest
import yaml

from fdi_drake.app import calibration, log_calibration
from fdi_drake.app.analyze import export_csv
from fdi_drake.app.cli import main
from fdi_drake.app.logstore import write_npz
from fdi_drake.app.recorded_log import RecordedLog, read_log, write_csv
from fdi_drake.config.scenario import load_scenario, load_scenario_text
from fdi_drake.models import get_model

# The DVL-grade 3-DOF as a digital vehicle (sensors.sampled: its log replays bit for bit)
# on a fixed step (error control would step differently without the plant; 0.1 s is
# unstable for the paper's gains, 0.05 s is not), armed early and short so that two
# runs give 6 blocks of 300 s: the cheapest calibration the fit accepts.
SAMPLED = """\
name: short_sampled
duration: 1000.0
detection: {arm_time: 100.0, statistic: cusum}
sensors: {seed: 1, sampled: true, noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}}
isolation: {method: relative, gate: true, average_window: 30.0}
integrator: {use_error_control: false, max_step_size: 0.05}
faults: [{time: 600.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}]
"""


def _log(model, duration, period=0.1):
    n = int(round(duration / period)) + 1
    return RecordedLog(np.arange(n) * period, np.zeros((n, model.nq)), np.zeros((n, model.nv)),
                       np.zeros((n, model.nu)))


@pytest.fixture
def files(tmp_path):
    """The scenario, a 3-DOF log long enough for it, and the output folder's path."""
    source = tmp_path / "sampled.yaml"
    source.write_text(SAMPLED)
    good = tmp_path / "good.csv"
    write_csv(good, get_model("uuv3dof"), _log(get_model("uuv3dof"), 2000.0))
    return source, good, tmp_path / "cal"


def _bad(tmp_path, kind):
    """(log arguments, expected message) for each kind of bad calibration log."""
    if kind == "other model":
        rov = get_model("bluerov2_heavy")
        write_csv(tmp_path / "rov.csv", rov, _log(rov, 2000.0))
        return ["rov.csv"], "rov.csv: missing column(s) q_pitch, v_surge"
    if kind == "too short":
        write_csv(tmp_path / "short.csv", get_model("uuv3dof"), _log(get_model("uuv3dof"), 80.0))
        return ["short.csv"], ("short.csv: 80 s long, it does not reach detection.arm_time = "
                               "100 s")
    if kind == "garbage":
        (tmp_path / "junk.csv").write_bytes(b"\x00\xff garbage, not a log\n1,2\n")
        return ["junk.csv"], "junk.csv: "
    if kind == "missing":
        return ["nowhere.csv"], "nowhere.csv: no such file"
    if kind == "not sampled":
        log = _log(get_model("uuv3dof"), 2000.0)
        log.t[5] += 0.03
        write_csv(tmp_path / "jitter.csv", get_model("uuv3dof"), log)
        return ["jitter.csv"], "jitter.csv: sample 5 is"
    if kind == "too few blocks":
        write_csv(tmp_path / "brief.csv", get_model("uuv3dof"), _log(get_model("uuv3dof"), 700.0))
        return ["brief.csv"], ("--logs: 1 log(s) with 600 s armed in all give 2 block(s) of "
                               "300 s, fewer than 5")
    raise ValueError(kind)


@pytest.mark.parametrize("kind", ["other model", "too short", "garbage", "missing",
                                  "not sampled", "too few blocks"])
def test_a_bad_log_is_one_line_exit_2_and_nothing_written(files, capsys, monkeypatch,
                                                          kind):
    source, good, out = files
    monkeypatch.chdir(source.parent)
    logs, message = _bad(source.parent, kind)
    if kind != "too few blocks":  # a good log first: the bad one is still refused
        logs = [str(good), *logs]
    before = sorted(source.parent.iterdir())
    assert main(["calibrate", str(source), "--logs", *logs, "--out", str(out),
                 "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fdi-drake: error: ") and err.count("\n") == 1, err
    assert message in err and "Traceback" not in err
    if kind == "other model":
        assert "looks like a log of model bluerov2_heavy" in err
    assert not out.exists() and sorted(source.parent.iterdir()) == before


@pytest.mark.parametrize("args, message", [
    (["--logs", "good.csv", "--hours", "1"], "--logs, --hours: give one, not both"),
    (["--logs"], "--logs: no log files given"),
    (["--logs", "good.csv", "--nominal", "latched"],
     "--nominal: must be one of identified, given, got 'latched'"),
    (["--nominal", "given"], "--nominal: only with --logs"),
    (["--logs", "good.csv", "--arm-time", "later"],
     "--arm-time: must be one of given, auto, got 'later'"),
    (["--arm-time", "auto"], "--arm-time: only with --logs"),
    (["--logs", "good.csv", "--false-alarms-per-hour", "2"],
     "--false-alarms-per-hour: must be in (0, 1)"),
])
def test_bad_arguments_with_logs_are_one_line_and_write_nothing(files, capsys, monkeypatch,
                                                                args, message):
    source, _, out = files
    monkeypatch.chdir(source.parent)
    assert main(["calibrate", str(source), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fdi-drake: error: ") and message in err and err.count("\n") == 1
    assert not out.exists()


def _numbers(hours, target):
    return {"watched_hours": hours, "false_alarms_per_hour": target,
            "supported_false_alarms_per_hour": math.log(20.0) / hours,
            "supported_confidence": 0.95, "target_supported": target >= math.log(20.0) / hours}


def test_the_statement_says_what_the_hours_show_and_what_is_extrapolated():
    # 3 h: ln(20) / 3 = 0.999 per hour shown; 0.01 needs ln(20) / 0.01 = 300 h.
    low = log_calibration.support_statement(_numbers(3.0, 0.01))
    assert "no false alarm in 3 h armed shows a rate below 0.999 per hour" in low
    assert "the target 0.01 per hour is below it, an extrapolation of the Gumbel fit" in low
    assert "that needs 300 h of healthy logs" in low
    high = log_calibration.support_statement(_numbers(10.0, 0.5))   # 0.3 shown < 0.5
    assert "below 0.3 per hour" in high and "the target 0.5 per hour is shown by the data" in high
    assert "extrapolation" not in high


def test_the_held_out_statement_names_the_logs_that_crossed():
    numbers = {"velocity_error": {"held_out_ratio": {"a.csv": 0.5, "b.csv": 0.81}},
               "nominal_error": {"held_out_ratio": {"a.csv": 1.7, "b.csv": 0.4}}}
    line = log_calibration.held_out_statement(numbers)
    assert line.startswith("held out, each log's largest value over the threshold from "
                           "the others: velocity_error up to 0.81 x; nominal_error up to "
                           "1.7 x (crossed by 1 of 2: a.csv)")
    assert "do not pin the statistic's tail" in line
    quiet = {"velocity_error": {"held_out_ratio": {"a.csv": 0.5}},
             "nominal_error": {"held_out_ratio": {"a.csv": None}}}
    line = log_calibration.held_out_statement(quiet)
    assert line.endswith("velocity_error up to 0.5 x; nominal_error: no log can be held out")


def _fault_free_runs(scenario, seeds, folder):
    """Fault-free runs as ``calibration.run_calibration``'s workers make them (the same
    `calibration_scenario` and `calibration_logs`), each also written as a run's logs.npz."""
    from fdi_drake.app.run import simulate

    runs, paths = [], []
    for seed in seeds:
        result = simulate(calibration.calibration_scenario(scenario, seed))
        assert result.error is None
        runs.append({"seed": seed, **calibration.calibration_logs(result)})
        paths.append(folder / f"run{seed}" / "logs.npz")
        paths[-1].parent.mkdir()
        write_npz(paths[-1], result.logs)
    return runs, paths


@pytest.mark.slow
def test_a_log_whose_velocity_error_is_far_above_the_others_is_named():
    rng = np.random.default_rng(0)
    times = np.arange(0.0, 100.0, 0.1)

    def replay(name, std, error=None):
        dv = rng.normal(scale=std, size=(times.size, 3))
        dv[times < 50.0] *= 100.0  # before arming: not counted
        return {"source": name, "times": times, "dv": dv, "error": error}

    replays = [replay("a.csv", 0.01), replay("b.csv", 0.012), replay("c.csv", 0.3),
               replay("d.csv", 0.011), replay("e.csv", 5.0, error="diverged")]
    out = log_calibration.outlier_logs(replays, arm_time=50.0)
    assert list(out) == ["c.csv"] and 20.0 < out["c.csv"] < 35.0  # ~0.3 / 0.011
    line = log_calibration.outlier_statement(out)
    assert line.startswith("NS-AID's velocity error on c.csv is ") and "\n" not in line
    assert log_calibration.outlier_logs(replays[:2], arm_time=50.0) == {}  # too few
    assert log_calibration.outlier_logs(replays[:2] + replays[3:4], arm_time=50.0) == {}


def test_calibration_from_the_runs_logs_equals_the_simulated_calibration(tmp_path, capsys):
    """Two fault-free runs (seeds 1001, 1002) of a sampled scenario: the simulated
    calibration on them, and ``calibrate --logs`` on their exported logs (one CSV, one
    logs.npz) with the scenario's nominal, give the same fragment; with the identified
    nominal (the default) the fragment also has the logs' healthy model, and the
    residuals that use the nominal are re-measured with it."""
    source = tmp_path / "sampled.yaml"
    source.write_text(SAMPLED)
    scenario = load_scenario(source)
    runs, (npz, other_npz) = _fault_free_runs(scenario, [1001, 1002], tmp_path)
    simulated, sim_numbers = calibration.calibration_fragment(scenario, runs, 0.01)
    csv = tmp_path / "run1001.csv"
    export_csv(npz, scenario, csv)

    given = tmp_path / "given"
    assert main(["calibrate", str(source), "--logs", str(csv), str(other_npz), "--nominal",
                 "given", "--workers", "1", "--quiet", "--out", str(given)]) == 0
    # Armed at 100 s for speed, before the estimates settle (370 s on the CSV's run): the
    # one line --quiet still prints.
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(
        f"fdi-drake: warning: detection.arm_time 100 s is before the estimate settled on "
        f"{csv} (370 s: ")
    assert err[0].endswith("arm later (e.g. arm_time: 400) and calibrate again")
    assert json.loads((given / "calibration.json").read_text())["estimate_settled_s"] == {
        str(csv): 370.0, str(other_npz): sim_numbers["estimate_settled_s"]["1002"]}
    assert sim_numbers["estimate_settled_s"]["1001"] == 370.0  # the same run, simulated
    fragment = yaml.safe_load((given / "calibration.yaml").read_text())
    assert set(fragment) == {"detection", "isolation"}
    assert fragment == simulated
    numbers = json.loads((given / "calibration.json").read_text())
    for signal in calibration.SIGNALS:
        assert numbers[signal]["run_maxima"] == sim_numbers[signal]["run_maxima"]
    assert numbers["blocks"] == sim_numbers["blocks"] == 6
    assert numbers["armed_hours"] == sim_numbers["armed_hours"] == 0.5

    identified = tmp_path / "identified"
    assert main(["calibrate", str(source), "--logs", str(csv), str(other_npz), "--workers",
                 "1", "--out", str(identified)]) == 0
    err = capsys.readouterr().err
    # 0.5 h without an alarm shows ln(20) / 0.5 = 5.99 false alarms per hour, not 0.01.
    statement = ("no false alarm in 0.5 h armed shows a rate below 5.99 per hour (3 / T, "
                 "95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel "
                 "fit that the data do not show (that needs 300 h of healthy logs)")
    assert f"fdi-drake: {statement}" in err
    text = (identified / "calibration.yaml").read_text()
    assert f"# what the data support: {statement}\n" in text
    numbers = json.loads((identified / "calibration.json").read_text())
    assert numbers["supported_false_alarms_per_hour"] == pytest.approx(math.log(20.0) / 0.5)
    assert numbers["target_supported"] is False and numbers["nominal"] == "identified"

    fragment = yaml.safe_load(text)
    model, truth = scenario.vehicle(), scenario.theta_true()
    nominal = np.array([fragment["nominal"][name] for name in model.parameter_names])
    assert nominal[model.index["m11"]] == truth[model.index["m11"]]   # the scale fixed
    np.testing.assert_array_equal(nominal == 0.0, truth == 0.0)       # zeros kept, only them
    # The plant is the published model: its healthy model is the truth, to the estimator's
    # bias on 900 s armed from 100 s (0.80-1.09 of each parameter on these two runs).
    np.testing.assert_allclose(nominal[truth != 0], truth[truth != 0], rtol=0.25)
    # The velocity residuals (the estimator's) are as before; the nominal-model
    # observer's were re-measured with the identified nominal: other scales.
    d, before = fragment["detection"], simulated["detection"]
    assert d["velocity_error_scale"] == before["velocity_error_scale"]
    assert d["nominal_error_scale"] != before["nominal_error_scale"]
    # The fragment is a valid part of the scenario.
    spec = yaml.safe_load(SAMPLED)
    spec["nominal"] = fragment["nominal"]
    spec["detection"].update(d)
    spec["isolation"].update(fragment["isolation"])
    np.testing.assert_array_equal(load_scenario_text(yaml.safe_dump(spec)).theta_nominal(),
                                  nominal)


def test_identified_nominal_from_replays_names_every_parameter_and_the_bad_log():
    scenario = load_scenario_text(SAMPLED)
    model, truth = scenario.vehicle(), scenario.theta_true()
    noise = np.where(truth == 0.0, 0.01, 0.0)          # estimates of the zeros are not 0
    off = np.full(len(truth), 1.02)                    # 2 % off but for m11
    off[model.index["m11"]] = 1.0
    replays = [{"source": "a.csv", "estimate": 3.0 * truth + noise},
               {"source": "b.csv", "estimate": 0.5 * truth * off + noise},
               {"source": "c.csv", "estimate_error": "the estimate is not finite after 100 s"}]
    mapping, numbers = log_calibration.identify_nominal(scenario, replays)
    assert list(mapping) == list(model.parameter_names)
    # At m11's scale, a.csv is the truth and b.csv the truth but for 2 % on every other
    # entry; their median is 1 % off there; c.csv is left out; zeros stay 0.
    expected = np.where(truth == 0.0, 0.0, truth * 1.01)
    expected[model.index["m11"]] = truth[model.index["m11"]]
    np.testing.assert_allclose([mapping[n] for n in model.parameter_names], expected,
                               rtol=1e-6)
    assert numbers["logs"] == ["a.csv", "b.csv"] and numbers["scale_parameter"] == "m11"
    zero_m11 = dict(replays[1], estimate=np.where(np.arange(len(truth)) == 0, 0.0, truth))
    with pytest.raises(calibration.CalibrationError,
                       match="b.csv: the estimate of m11 is 0: it cannot fix the scale"):
        log_calibration.identify_nominal(scenario, [replays[0], zero_m11])
    with pytest.raises(calibration.CalibrationError,
                       match=r"no log gives a converged estimate \(c.csv: the estimate is "
                             r"not finite"):
        log_calibration.identify_nominal(scenario, replays[2:])


def test_the_arm_time_chosen_from_replays_skips_the_convergence_transient():
    """Replays of 2000 s whose velocity residuals are 4 x larger until 700 s (NS-AID
    converging) and whose estimates settle at 850 s: the settled part starts at 900 s;
    every candidate from the scenario's 100 s to 600 s takes in the transient, and from
    700 s every log stays within 1.2 x the settled values."""
    scenario = load_scenario_text(SAMPLED)
    truth = scenario.theta_true()
    rng = np.random.default_rng(7)
    times = np.arange(20001) * 0.1
    replays = []
    for j in range(2):
        gain = np.where(times < 700.0, 4.0, 1.0)[:, None]
        dv = 0.005 * gain * rng.standard_normal((len(times), 3))
        dv_nominal = 0.005 * rng.standard_normal((len(times), 3))
        every = times[::100]
        drift = np.where(every < 850.0, 0.3, 0.0)[:, None] * np.roll(truth, 1)
        theta_hat = truth + drift + 1e-5 * rng.standard_normal((len(every), len(truth)))
        replays.append({"source": f"log{j}.csv", "times": times, "dv": dv,
                        "dv_nominal": dv_nominal,
                        "isolation_logs": {"theta_hat": (every, theta_hat)}})
    settled = log_calibration.settled_from(replays)
    assert settled == 900.0
    choice = log_calibration.choose_arm_time(scenario, replays, settled)
    assert choice.arm_time == 700.0 and choice.margin == calibration.MARGIN
    assert list(choice.candidates) == [100.0 * k for k in range(1, 8)]
    velocity = [row[0] for row in choice.candidates.values()]
    assert min(velocity[:-1]) > 1.2 * choice.settled_largest[0] >= velocity[-1]
    line = log_calibration.arm_time_statement(choice._asdict())
    assert line.startswith("arm time 700 s, chosen from the logs (replayed with the "
                           "scenario's nominal): the largest values once every estimate had "
                           "settled (from 900 s) are velocity_error ")
    with pytest.raises(calibration.CalibrationError, match="no log's estimate settled"):
        log_calibration.settled_from([dict(replays[0], error="diverged")])


def test_the_nominal_is_identified_from_the_chosen_arm_time():
    """`armed_estimates` replaces each replay's estimate by its thinned estimate's mean
    from the chosen arm time; a replay that stopped early keeps none, one whose estimate
    is not finite then says why."""
    every = np.arange(0.0, 3000.0, 10.0)
    theta = np.where(every[:, None] < 900.0, 5.0, 1.0) * np.ones((len(every), 2))
    broken = theta.copy()
    broken[-1] = np.nan
    replays = [{"source": "a", "estimate": "from 600 s",
                "isolation_logs": {"theta_hat": (every, theta)}},
               {"source": "b", "error": "diverged", "estimate": "kept"},
               {"source": "c", "isolation_logs": {"theta_hat": (every, broken)}}]
    log_calibration.armed_estimates(replays, 900.0)
    np.testing.assert_array_equal(replays[0]["estimate"], [1.0, 1.0])
    assert replays[1]["estimate"] == "kept"
    assert "estimate" not in replays[2]
    assert replays[2]["estimate_error"] == "the estimate is not finite after 900 s"


@pytest.mark.slow
def test_the_identified_nominal_replaces_a_latched_one_in_the_fragment(tmp_path, monkeypatch):
    """A model whose values are guesses latches both nominals by default; calibrated from
    healthy logs, the logs' identified healthy model is the nominal of both instead, in
    the second replay and the fragment (with the scenario's nominal, both stay latched)."""
    from fdi_drake import models

    monkeypatch.setitem(models.MODELS, "guessed_damper", "_fake_models:GUESSED_DAMPER")
    source = tmp_path / "guessed.yaml"
    source.write_text("model: guessed_damper\nduration: 1100.0\n"
                      "detection: {arm_time: 200.0, statistic: cusum}\n"
                      "sensors: {seed: 1, sampled: true, noise_std: {q: [0.01], v: [0.002]}}\n"
                      "isolation: {method: relative, gate: true, latch_time: 200.0}\n")
    scenario = load_scenario(source)
    assert scenario.detection.nominal == scenario.isolation.nominal == "latched"
    _, paths = _fault_free_runs(scenario, [1001, 1002], tmp_path)
    logs = [read_log(p, scenario.vehicle()) for p in paths]
    fragment, numbers = log_calibration.calibrate_from_logs(scenario, logs, 0.01)
    assert fragment["detection"]["nominal"] == fragment["isolation"]["nominal"] == "given"
    assert set(fragment["nominal"]) == set(scenario.vehicle().parameter_names)
    assert numbers["identified_nominal"] is not None
    kept, _ = log_calibration.calibrate_from_logs(scenario, logs, 0.01, nominal="given")
    assert "nominal" not in kept["detection"] and "nominal" not in kept["isolation"]
