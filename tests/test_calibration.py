"""fdi-drake calibrate: thresholds from fault-free runs that hold on held-out seeds."""

import json
import math

import numpy as np
import pytest
import yaml

from fdi_drake.app import calibration
from fdi_drake.app.cli import main
from fdi_drake.config.scenario import load_scenario_text
from fdi_drake.app.summary import detections

# 300 s runs armed from 100 s: 200 s of armed time each, so the test stays short.
SHORT = """\
name: short_noisy
duration: 300.0
detection: {arm_time: 100.0, statistic: cusum}
sensors: {seed: 1, noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}}
faults: [{time: 150.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}]
"""


def test_gumbel_fit_and_rate_threshold_recover_a_known_law():
    rng = np.random.default_rng(1)
    mu, beta = 10.0, 2.0
    maxima = rng.gumbel(mu, beta, size=20000)
    fit_mu, fit_beta = calibration.gumbel_fit(maxima)
    assert fit_mu == pytest.approx(mu, abs=0.05) and fit_beta == pytest.approx(beta, abs=0.05)
    # Blocks of 300 s: the hourly maximum is the max of 12, Gumbel(mu + beta ln 12, beta);
    # the level it exceeds with probability 0.01 is its 0.99 quantile.
    level = calibration.rate_threshold(maxima, 300.0, 0.01)
    hourly = rng.gumbel(mu, beta, size=(20000, 12)).max(axis=1)
    assert np.mean(hourly > level) == pytest.approx(0.01, abs=0.003)


def test_runs_and_seeds():
    scenario = load_scenario_text(SHORT)
    assert calibration.number_of_runs(scenario, 0.3) == 6          # 1080 s / 200 s armed
    assert calibration.number_of_runs(scenario, 1.0) == 18
    paper = load_scenario_text("")
    assert calibration.number_of_runs(paper, 10) == 12            # 36000 s / 3000 s armed
    assert calibration.calibration_seeds(3) == [1001, 1002, 1003]
    run = calibration.calibration_scenario(scenario, 1002)
    assert run.faults == [] and run.sensors.seed == 1002 and run.current.seed == 1002
    assert scenario.faults and scenario.sensors.seed == 1                 # not changed
    for hours, problem in ((0.0, "must be a number > 0"), (math.nan, "must be a number > 0"),
                           (0.1, "fewer than 5 blocks")):
        with pytest.raises(calibration.CalibrationError, match=problem):
            calibration.number_of_runs(scenario, hours)


def synthetic_runs(scale_v, scale_n, runs=8, samples=3000, arm_time=100.0, seed=0):
    rng = np.random.default_rng(seed)
    times = np.arange(samples) * 0.1
    return [{"seed": 1001 + j, "times": times,
             "dv": rng.normal(size=(samples, 3)) * scale_v,
             "dv_nominal": rng.normal(size=(samples, 3)) * scale_n} for j in range(runs)]


def test_fragment_normalises_each_channel_and_keeps_a_margin():
    scenario = load_scenario_text(SHORT)
    scale_v, scale_n = np.array([0.005, 0.005, 0.002]), np.array([0.01, 0.02, 0.001])
    runs = synthetic_runs(scale_v, scale_n)
    fragment, numbers = calibration.calibration_fragment(scenario, runs, 0.05)
    d = fragment["detection"]
    assert set(fragment) == {"detection"}
    np.testing.assert_allclose(d["velocity_error_scale"], scale_v, rtol=0.03)
    np.testing.assert_allclose(d["nominal_error_scale"], scale_n, rtol=0.03)
    for signal in calibration.SIGNALS:
        s = numbers[signal]
        assert list(s["held_out_ratio"]) == [str(r["seed"]) for r in runs]
        assert list(s["block_maxima"]) == list(s["held_out_ratio"])
        assert max(max(b) for b in s["block_maxima"].values()) <= s["largest"]
        assert s["threshold"] >= calibration.MARGIN * s["largest"]
        assert s["largest"] == max(s["run_maxima"])
        assert d[f"{signal}_threshold"] == pytest.approx(s["threshold"], rel=1e-3)
    pasted = load_scenario_text(yaml.safe_dump(fragment)).detection  # a valid fragment
    assert pasted.statistic == "cusum" and pasted.velocity_error_scale == d["velocity_error_scale"]
    with pytest.raises(calibration.CalibrationError, match="false_alarms_per_hour"):
        calibration.calibration_fragment(scenario, runs, 1.5)


def test_held_out_ratio_is_each_runs_largest_over_the_threshold_of_the_others():
    # three runs of block maxima; run 2 holds an excursion the other two never show
    blocks = [[1.0, 2.0, 1.5], [1.2, 1.8, 1.1], [1.0, 9.0, 1.4]]
    largest = [2.0, 1.8, 9.0]
    ratios = calibration.held_out_ratios(blocks, largest, 300.0, 0.05)
    for i, ratio in enumerate(ratios):
        others = [m for j, run in enumerate(blocks) if j != i for m in run]
        fitted = calibration.rate_threshold(others, 300.0, 0.05)
        margin = calibration.MARGIN * max(x for j, x in enumerate(largest) if j != i)
        assert ratio == pytest.approx(largest[i] / max(fitted, margin))
    assert ratios[2] > 1.0 > max(ratios[:2])   # only the run with the excursion crosses
    # a run whose others give fewer than 2 block maxima cannot be held out
    assert calibration.held_out_ratios([[1.0], [2.0]], [1.0, 2.0], 300.0, 0.05) == [None, None]


def test_calibrate_reaches_its_target_on_held_out_seeds(tmp_path, capsys):
    from fdi_drake.app.run import simulate

    source = tmp_path / "short.yaml"
    source.write_text(SHORT)
    out = tmp_path / "cal"
    rate = 0.05  # per hour: the held-out hour below expects 0.05 false alarms
    assert main(["calibrate", str(source), "--hours", "0.3", "--false-alarms-per-hour",
                 str(rate), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    text = (out / "calibration.yaml").read_text()
    assert text.startswith("# fdi-drake calibrate") and "1001..1006" in text
    numbers = json.loads((out / "calibration.json").read_text())
    assert numbers["seeds"] == [1001, 1002, 1003, 1004, 1005, 1006]
    fragment = yaml.safe_load(text)
    calibrated = load_scenario_text(SHORT.replace(
        "detection: {arm_time: 100.0, statistic: cusum}",
        yaml.safe_dump({"detection": {**fragment["detection"], "arm_time": 100.0}})))

    # Held out: evaluation seeds 1..6 (1 h armed), never seen by the calibration.
    false_alarms = 0
    for seed in range(1, 7):
        calibrated.sensors.seed = calibrated.current.seed = seed
        fault_free = calibration.calibration_scenario(calibrated, seed)
        false_alarms += len(detections(simulate(fault_free).logs["detection"]))
    assert false_alarms == 0
    # ... and the thresholds still see the thrust fault at once.
    calibrated.sensors.seed = 1
    onsets = detections(simulate(calibrated).logs["detection"])
    assert onsets and 150.0 <= onsets[0]["time"] < 152.0


@pytest.mark.parametrize("args, message", [
    (["--hours", "-1"], "--hours: must be a number > 0"),
    (["--hours", "x"], "--hours: expected a number"),
    (["--hours", "0.05"], "--hours: 0.05 h gives 1 run(s)"),
    (["--false-alarms-per-hour", "0"], "--false-alarms-per-hour: must be in (0, 1)"),
    (["--workers", "0"], "--workers: must be >= 1"),
])
def test_bad_arguments_are_one_line_and_write_nothing(tmp_path, capsys, args, message):
    source = tmp_path / "short.yaml"
    source.write_text(SHORT)
    out = tmp_path / "cal"
    assert main(["calibrate", str(source), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fdi-drake: error: ") and message in err and err.count("\n") == 1
    assert not out.exists() and list(tmp_path.iterdir()) == [source]


def test_a_cusum_never_above_zero_gets_its_drift_as_threshold():
    """z of small noise never reaches the drift: the CUSUM stays 0 on every calibration
    sample, and the threshold is the drift (positive: a valid scenario), not 0."""
    scenario = load_scenario_text(SHORT.replace("statistic: cusum",
                                                "statistic: cusum, cusum_drift: 60.0"))
    runs = synthetic_runs(np.array([0.005, 0.005, 0.002]), np.array([0.01, 0.02, 0.001]))
    fragment, numbers = calibration.calibration_fragment(scenario, runs, 0.05)
    assert numbers["velocity_error"]["largest"] == 0.0
    assert fragment["detection"]["velocity_error_threshold"] == 60.0
    assert numbers["velocity_error"]["from"].startswith("cusum_drift")
    load_scenario_text(yaml.safe_dump(fragment))               # a valid fragment
    exact = [dict(r, dv=np.zeros_like(r["dv"])) for r in runs]
    rms = load_scenario_text(SHORT.replace("statistic: cusum", "statistic: rms"))
    with pytest.raises(calibration.CalibrationError, match="velocity_error_threshold: the "
                                                           "statistic was 0"):
        calibration.calibration_fragment(rms, exact, 0.05)


def test_a_sparse_cusum_is_fitted_at_a_lower_drift_and_holds_on_fresh_noise():
    """A drift the noise seldom reaches (z of 3 unit channels over 20: P ~ 2e-4 per
    sample): the CUSUM is 0 in most 200 s blocks, its few excursions cannot show how far
    others go, and 1.2 x the largest alarms on fresh noise several times as often as the
    target. Fitted at the highest drift where 3 in 4 blocks are above 0 (a CUSUM never
    below this one), the threshold holds the target on fresh noise (6 of 2000 blocks
    against 5.6 expected; seeds 1-3 of the runs: 4-5)."""
    drift, rate = 20.0, 0.05
    scenario = load_scenario_text(SHORT.replace("statistic: cusum",
                                                f"statistic: cusum, cusum_drift: {drift}"))
    runs = synthetic_runs(np.ones(3), np.ones(3), runs=40)
    fragment, numbers = calibration.calibration_fragment(scenario, runs, rate)
    v = numbers["velocity_error"]
    threshold = fragment["detection"]["velocity_error_threshold"]
    assert v["from"].startswith("sparse cusum, ") and "of 40 block maxima above 0" in v["from"]
    # By hand: each run's CUSUM at the lowered drift over its armed part (one block each).
    armed = runs[0]["times"] >= 100.0
    scale = np.asarray(numbers["velocity_error_scale"])

    def block_maxima(factor):
        maxima = []
        for r in runs:
            g, top = 0.0, 0.0
            for z in ((r["dv"][armed] / scale) ** 2).sum(axis=1).tolist():
                g = max(0.0, g + z - drift * factor)
                top = max(top, g)
            maxima.append(top)
        return np.array(maxima)

    lowered = block_maxima(v["drift_factor"])
    assert v["lowered_block_maxima"] == pytest.approx(lowered.tolist())
    share = calibration.SPARSE_POSITIVE
    assert np.mean(lowered > 0) >= share > np.mean(block_maxima(v["drift_factor"] + 1e-3) > 0)
    assert 0.5 < v["drift_factor"] < 1.0
    assert threshold == pytest.approx(max(calibration.rate_threshold(lowered, 200.0, rate),
                                          1.2 * v["largest"]), abs=1e-3)
    # Fresh noise, 2000 blocks of 2000 samples: the CUSUM's largest value per block.
    rng = np.random.default_rng(7)
    blocks, per_block = 2000, 2000
    z = (rng.normal(size=(blocks * per_block, 3)) ** 2).sum(axis=1)
    peaks, g, last = np.zeros(blocks), 0.0, -2
    for k in np.flatnonzero(z > drift).tolist():   # the CUSUM is 0 between exceedances
        g = max(0.0, (g if k == last + 1 else 0.0) + z[k] - drift)
        peaks[k // per_block] = max(peaks[k // per_block], g)
        last = k
    target = rate * 200.0 / 3600.0                  # per block
    fitted, margin_only = np.mean(peaks > threshold), np.mean(peaks > 1.2 * v["largest"])
    assert margin_only > 5.0 * target and fitted < 2.0 * target


def test_runs_that_stop_before_arming_are_left_out_and_none_left_is_an_error():
    scenario = load_scenario_text(SHORT)
    runs = synthetic_runs(np.full(3, 0.005), np.full(3, 0.01))
    early = dict(runs[0], times=runs[0]["times"][:500], dv=runs[0]["dv"][:500],
                 dv_nominal=runs[0]["dv_nominal"][:500], error="estimate is not finite")
    fragment, numbers = calibration.calibration_fragment(scenario, [early] + runs[1:], 0.05)
    assert len(numbers["velocity_error"]["run_maxima"]) == len(runs) - 1
    assert numbers["stopped_early"] == {"1001": "estimate is not finite"}
    with pytest.raises(calibration.CalibrationError,
                       match=r"^detection\.arm_time: every calibration run stopped before it "
                             r"\(seed 1001: estimate is not finite\)$"):
        calibration.calibration_fragment(scenario, [early], 0.05)


def _settling_run(key, settle_at, error=None):
    """A run whose estimate direction is 0.5 off until `settle_at`, then [1, 0]."""
    times = np.arange(0.0, 2000.0, 10.0)
    theta = np.where((times < settle_at)[:, None], [1.0, 0.6], [1.0, 0.0])
    return {key[0]: key[1], "isolation_logs": {"theta_hat": (times, theta)}, "error": error}


def test_arm_time_warning_names_the_latest_settling_run():
    runs = [_settling_run(("seed", 1001), 400.0), _settling_run(("seed", 1002), 730.0),
            _settling_run(("source", "a.csv"), 900.0, error="diverged")]
    settled = calibration.estimate_settled_times(runs)
    assert settled == {"1001": 400.0, "1002": 730.0}  # the stopped run left out
    numbers = {"estimate_settled_s": settled}
    assert calibration.arm_time_warning(numbers, 730.0) is None
    warning = calibration.arm_time_warning(numbers, 600.0)
    assert warning.startswith("detection.arm_time 600 s is before the estimate settled on "
                              "1002 (730 s")
    assert "arm_time: 800" in warning and "\n" not in warning
    assert calibration.arm_time_warning({}, 0.0) is None


def test_the_compiled_cusum_is_the_detectors_statistic_uncapped():
    """`cusum_signal` over `stream_z` (what a sparse CUSUM's lowered-drift fit replays)
    equals the detector's own replay (`replay_statistic`) with no cap, both signals."""
    from fdi_drake.fdi.detection import cusum_signal, replay_statistic, stream_z

    scenario = load_scenario_text(SHORT.replace("statistic: cusum",
                                                "statistic: cusum, cusum_drift: 6.0"))
    run = synthetic_runs(np.array([0.005, 0.005, 0.002]), np.array([0.01, 0.02, 0.001]),
                         runs=1, samples=2000)[0]
    statistic, _, _ = calibration.uncapped_statistic(scenario, [run])
    armed = run["times"] >= 100.0
    expected = replay_statistic(statistic, run["times"], run["dv"], run["dv_nominal"],
                                100.0)[armed]
    for j, (z, drifts) in enumerate(stream_z(statistic, run["dv"][armed],
                                             run["dv_nominal"][armed])):
        np.testing.assert_allclose(cusum_signal(z, drifts), expected[:, j], rtol=1e-12,
                                   atol=1e-12)
    assert expected[:, 0].max() > 0.0 and expected[:, 1].max() > 0.0
