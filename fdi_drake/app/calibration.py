"""Calibrating detection to a false-alarm rate: ``fdi-drake calibrate SCENARIO.yaml``.

The scenario is run without its faults, at its own sensor noise and current, for enough
runs that their armed time (after ``detection.arm_time``) adds up to `hours`. The runs use
**calibration seeds** 1001, 1002, ... for ``sensors.seed`` and ``current.seed``, kept apart
from the evaluation seeds 1, 2, ... of a Monte Carlo study, so a threshold is never judged
on the noise it was fitted to.

From the residuals (dv, dv_nominal) the detector sampled in those runs (its
``sampled_residuals`` log: a sensor draws new noise at the sample instants, just before
the detector reads it, so the logged ``dv`` is not what was thresholded):

1. the per-channel noise levels (``velocity_error_scale``, ``nominal_error_scale``): the
   RMS of each channel over every armed sample. With them the normalised residual
   z = sum_i (r_i / s_i)^2 has mean 3 on noise alone, whatever the channel's units;
2. the statistic (``detection.statistic``) replayed over each run exactly as the detector
   computes it (``fdi_drake.fdi.detection.replay_statistic``);
3. a threshold per signal from the maxima of the armed statistic.

Why an extreme-value fit: 10 h at a target of 0.01 false alarms per hour would show 0.1
alarms, so the rate cannot be observed, only extrapolated. The armed time is cut into
blocks of ``BLOCK_S`` (300 s: much longer than the statistics' memory, a 5 s window or a
CUSUM excursion of a few s, so block maxima are close to independent; 120 blocks in
10 h) and a Gumbel law fitted to the block maxima (method of moments). The maximum over
an hour then is Gumbel with the location moved by beta ln(3600 / BLOCK_S), and the
threshold is its quantile exceeded with probability `false_alarms_per_hour` (an alarm
needs an exceedance, and an hour with two is much rarer than one with one). The
statistics are maxima of sums of squared near-Gaussian noise, light tailed, which is
the Gumbel domain. As a guard against a poor fit the threshold is never below
``MARGIN`` (1.2) x the largest value seen in all the calibration hours.

A CUSUM whose drift the noise seldom reaches is 0 in most blocks: a law with its mass at
0 is not Gumbel, and its few excursions cannot show how far others reach (the real
BlueROV2's logs: 5 excursions in 5 h, up to 2.7; evaluation seeds then had excursions
of 5.2 to 17). When fewer than half of the block maxima are above 0 (`sparse_cusum`), the fit is
to the same CUSUM with a lower drift, the highest at which 3 in 4 blocks are above 0,
which bounds it from above (`sparse_threshold`). The share was chosen on synthetic
chi-square noise (tests/test_calibration.py: 40 blocks at a target of 0.05 per hour
give 0.7-1.1 x the target on 2000 fresh blocks; half gave up to 2.5 x) and checked on
the real BlueROV2's evaluation seeds (docs/plant-mismatch.md). A CUSUM never above 0 takes the drift
(`never_above_zero_threshold`).

The settling gate needs no level of its own: it reads the last sample where the velocity
statistic was above this threshold (or an onset was raised), and with a calibrated
threshold that is quiet on noise and fires on a fault or a re-converging estimator.

:func:`calibration_fragment` (the run logs in, the scenario fragment and its numbers
out) is the hook for other calibrations (the isolation tolerances): add an
``isolation`` key to the fragment it returns. Replays of a vehicle's recorded logs can
take the place of the simulated runs (``fdi_drake.app.log_calibration``: ``calibrate
--logs``).
"""

import dataclasses
import math
import time

import numpy as np
import yaml

from ..fdi.detection import Statistic, detector_samples, replay_statistic, stream_z
from ..fdi.extreme_values import (MARGIN, SPARSE_POSITIVE, gumbel_fit,  # noqa: F401
                                  rate_threshold, signal_threshold, sparse_cusum,
                                  sparse_threshold)
from .engine import run_tasks
from ..fdi.isolation_calibration import DEFAULT_MARGIN, calibrate_isolation
from ..fdi.healthy_model import SETTLED_FACTOR, SETTLED_FLOOR, settled_time
from ..fdi.isolation_report import thin_for_replay
from .output import json_text, staged_folder
from ..config.scenario import (Scenario, ScenarioError, load_scenario_text, scenario_to_yaml,
                       with_seed)

CALIBRATION_SEED_BASE = 1000  # run j (1-based) uses seed 1000 + j; evaluation uses 1..N
BLOCK_S = 300.0  # s of armed time per block maximum
MIN_BLOCKS = 5  # fewer block maxima cannot fit a Gumbel law (two parameters)
SIGNALS = ("velocity_error", "nominal_error")
OUTPUT_FILES = ("calibration.yaml", "calibration.json")


class CalibrationError(ValueError):
    """A bad calibration setting: ``"<setting>: <problem>"`` (setting also kept)."""

    def __init__(self, setting, problem):
        self.setting, self.problem = setting, problem
        super().__init__(" ".join(f"{setting}: {problem}".split()))


# --------------------------------------------------------------------------- runs


def armed_duration(scenario: Scenario) -> float:
    return scenario.duration - scenario.detection.arm_time


def number_of_runs(scenario: Scenario, hours) -> int:
    """ceil(hours x 3600 / armed duration); enough armed time for MIN_BLOCKS blocks."""
    if not (isinstance(hours, (int, float)) and math.isfinite(hours) and hours > 0):
        raise CalibrationError("hours", f"must be a number > 0, got {hours!r}")
    armed = armed_duration(scenario)
    if armed <= 0:
        raise CalibrationError("scenario", f"detection.arm_time ({scenario.detection.arm_time:g}"
                                           f" s) is not before the end ({scenario.duration:g}"
                                           " s): nothing is armed")
    runs = math.ceil(hours * 3600.0 / armed - 1e-9)
    if runs * blocks_per_run(scenario) < MIN_BLOCKS:
        raise CalibrationError("hours", f"{hours:g} h gives {runs} run(s) of {armed:g} s armed"
                                        f", fewer than {MIN_BLOCKS} blocks of "
                                        f"{min(BLOCK_S, armed):g} s for the fit")
    return runs


def blocks_per_run(scenario: Scenario) -> int:
    armed = armed_duration(scenario)
    return max(1, int(armed // BLOCK_S)) if armed > 0 else 0


def calibration_seeds(runs) -> list[int]:
    return [CALIBRATION_SEED_BASE + j for j in range(1, runs + 1)]


def calibration_scenario(scenario: Scenario, seed=None) -> Scenario:
    """The scenario without faults, with `seed` for its sensor noise and its current
    (None: its own seeds). The detector is given a statistic with memory (for
    `instantaneous`, a one-sample rms), only so that it logs the residuals it samples
    (``sampled_residuals``)."""
    detection = scenario.detection
    if detection.statistic == "instantaneous":
        detection = dataclasses.replace(detection, statistic="rms", window=scenario.log_period)
    scenario = dataclasses.replace(scenario, faults=[], detection=detection)
    return scenario if seed is None else with_seed(scenario, seed)


def calibration_logs(result) -> dict:
    """What a calibration takes from a fault-free run or replay (a RunResult): the
    residuals the detector sampled and the isolator's inputs, as plain arrays."""
    times, dv, dv_nominal = (np.array(a) for a in
                             detector_samples(result.logs["sampled_residuals"]))
    return {"times": times, "dv": dv, "dv_nominal": dv_nominal,
            "isolation_logs": thin_for_replay(result.logs), "error": result.error}


def _calibration_run(scenario_yaml, seed):
    """Worker: one fault-free run; returns its residual logs as plain arrays."""
    from .run import simulate  # Drake's systems: built here, in the worker

    scenario = calibration_scenario(load_scenario_text(scenario_yaml, "<calibration>"), seed)
    start = time.perf_counter()
    result = simulate(scenario)
    return {"seed": int(seed), **calibration_logs(result),
            "wall_time_s": round(time.perf_counter() - start, 2)}


def run_calibration(scenario: Scenario, hours, *, workers=None, scheduler=None,
                    progress=True):
    """The fault-free calibration runs of `scenario` for `hours` of armed time, on the
    campaign engine (``fdi_drake.app.engine.run_tasks``: a local Dask cluster by default)."""
    seeds = calibration_seeds(number_of_runs(scenario, hours))
    text = scenario_to_yaml(scenario)
    return run_tasks(_calibration_run, [(text, s) for s in seeds], workers=workers,
                     scheduler=scheduler, description="calibration runs", progress=progress)


# --------------------------------------------------------------------------- thresholds


def held_out_ratios(block_maxima_per_run, largest_per_run, block_s, false_alarms_per_hour,
                    sparse_streams=None):
    """Per run: its largest value over the threshold the other runs give
    (`signal_threshold`, or `sparse_threshold` where the others' CUSUM is sparse and
    `sparse_streams` = (per run, its `lower_drift_block_maxima` entry; the drifts) is
    given), or None where the others give fewer than 2 block
    maxima or a threshold <= 0. A ratio at or above 1 is a false alarm the calibration
    did not see coming: its runs do not yet pin the statistic's tail."""
    ratios = []
    for i, largest in enumerate(largest_per_run):
        others = [m for j, run in enumerate(block_maxima_per_run) if j != i for m in run]
        other_largest = [x for j, x in enumerate(largest_per_run) if j != i]
        if len(others) < 2 or not other_largest:
            ratios.append(None)
            continue
        if sparse_streams is not None and sparse_cusum(others):
            per_run, drifts = sparse_streams
            threshold, _, _, _ = sparse_threshold(
                [run for j, run in enumerate(per_run) if j != i], drifts,
                max(other_largest), block_s, false_alarms_per_hour)
        else:
            threshold, _ = signal_threshold(
                rate_threshold(others, block_s, false_alarms_per_hour), max(other_largest))
        ratios.append(float(largest / threshold) if threshold > 0.0 else None)
    return ratios


def _armed(run, arm_time):
    return np.asarray(run["times"]) >= arm_time


def noise_scales(scenario, runs):
    """Per-channel RMS of dv and dv_nominal over every armed sample of every run."""
    arm = scenario.detection.arm_time
    scales = []
    for name in ("dv", "dv_nominal"):
        pooled = np.concatenate([np.asarray(r[name])[_armed(r, arm)] for r in runs])
        rms = np.sqrt(np.mean(pooled ** 2, axis=0))
        scales.append([float(x) if x > 0 else 1.0 for x in rms])  # exact: keep unit scale
    return scales


def never_above_zero_threshold(detection, signal):
    """(threshold, its source) for a statistic that was 0 at every armed sample of the
    calibration runs, where neither a fit nor a margin gives a level. A CUSUM whose drift
    the noise never reaches (the 6-DOF's z of 6 channels has mean 6: P(z > 36) ~ 3e-6 per
    sample) is 0 on noise: its threshold is then the drift, so an alarm needs a sample at
    twice the drift or a run of smaller excesses. Any other statistic is 0 only on exact
    data, which cannot set a level."""
    if detection.statistic == "cusum":
        return float(detection.cusum_drift), "cusum_drift (never above 0)"
    raise CalibrationError(f"detection.{signal}_threshold",
                           "the statistic was 0 at every armed sample of the calibration "
                           "runs (no noise?): set it by hand")


def _run_name(run):
    """A run's calibration seed, or a replayed log's file name."""
    return f"seed {run['seed']}" if run.get("seed") is not None else str(run["source"])


def _run_key(run):
    return str(run["seed"]) if run.get("seed") is not None else str(run["source"])


def uncapped_statistic(scenario: Scenario, runs):
    """(the detector's statistic with the channel scales the runs' armed samples give,
    without thresholds; those scales): what the calibration replays the runs with. An
    ``instantaneous`` statistic keeps the scenario's scales."""
    d = scenario.detection
    v_scale, n_scale = noise_scales(scenario, runs) if d.statistic != "instantaneous" else (
        list(d.velocity_error_scale), list(d.nominal_error_scale))
    calibrated = dataclasses.replace(d, velocity_error_scale=v_scale,
                                     nominal_error_scale=n_scale)
    # Replayed without a cap (infinite thresholds): on noise the armed CUSUM stays below
    # the threshold chosen here, hence below any cap, so the values are the detector's.
    statistic = dataclasses.replace(Statistic.from_settings(calibrated, scenario.log_period),
                                    thresholds=(math.inf, math.inf))
    return statistic, v_scale, n_scale


def calibration_fragment(scenario: Scenario, runs, false_alarms_per_hour):
    """From fault-free runs (dicts with times, dv, dv_nominal, seed: `_calibration_run`),
    the scenario fragment ``{"detection": {...}}`` and the numbers behind it.

    A replayed log has `source` (its file) instead of `seed`, and `duration` (its own,
    instead of the scenario's). Blocks are BLOCK_S long, or the longest armed run when
    that is shorter; a run shorter than a block gives no block maximum (a maximum over
    less time would bias the fit low), but its largest value counts for the margin."""
    if not 0.0 < false_alarms_per_hour < 1.0:
        raise CalibrationError("false_alarms_per_hour",
                               f"must be in (0, 1), got {false_alarms_per_hour!r}")
    d = scenario.detection
    normalised = d.statistic != "instantaneous"
    statistic, v_scale, n_scale = uncapped_statistic(scenario, runs)
    armed_s = [run.get("duration", scenario.duration) - d.arm_time for run in runs]
    block = min(BLOCK_S, max(armed_s))
    run_maxima = {s: [] for s in SIGNALS}
    run_block_maxima = {s: [] for s in SIGNALS}   # per run, for the held-out check
    run_streams = {s: [] for s in SIGNALS}  # cusum: per run, for `sparse_threshold`
    drifts = {}
    used = []   # the runs that reach arming, in order
    for run, run_armed_s in zip(runs, armed_s):
        times = np.asarray(run["times"])
        values = replay_statistic(statistic, times, run["dv"], run["dv_nominal"], d.arm_time)
        armed = _armed(run, d.arm_time)
        if not armed.any():  # stopped (diverged) before arming: nothing to take from it
            continue
        used.append(_run_key(run))
        per_block = int(run_armed_s // block)
        block_index = np.floor((times[armed] - d.arm_time) / block).astype(int)
        streams = (stream_z(statistic, np.asarray(run["dv"])[armed],
                            np.asarray(run["dv_nominal"])[armed])
                   if d.statistic == "cusum" else None)
        for j, signal in enumerate(SIGNALS):
            armed_values = values[armed, j]
            run_maxima[signal].append(float(armed_values.max()))
            run_block_maxima[signal].append(
                [float(armed_values[block_index == b].max()) for b in range(per_block)
                 if np.any(block_index == b)])
            if streams is not None:
                z, drifts[signal] = streams[j]
                run_streams[signal].append((z, block_index, per_block))
    maxima = {s: [m for run in run_block_maxima[s] for m in run] for s in SIGNALS}
    if not run_maxima[SIGNALS[0]]:
        stopped = "; ".join(f"{_run_name(r)}: {r['error']}" for r in runs if r.get("error"))
        raise CalibrationError("detection.arm_time", "every calibration run stopped before "
                               f"it ({stopped or 'no samples'})")
    if len(maxima[SIGNALS[0]]) < 2:
        raise CalibrationError("detection.arm_time", f"{len(maxima[SIGNALS[0]])} block "
                               f"maximum of {block:g} s armed: a Gumbel fit needs more")
    numbers = {"statistic": d.statistic, "false_alarms_per_hour": false_alarms_per_hour}
    if all(r.get("seed") is not None for r in runs):
        numbers["seeds"] = [int(r["seed"]) for r in runs]
    else:
        numbers["logs"] = [str(r["source"]) for r in runs]
    numbers.update({
        "runs": len(runs), "armed_hours": round(sum(armed_s) / 3600.0, 6),
        "block_s": block, "blocks": len(maxima[SIGNALS[0]]), "margin": MARGIN,
        "velocity_error_scale": v_scale, "nominal_error_scale": n_scale,
        "stopped_early": {_run_key(r): r["error"] for r in runs if r.get("error")}})
    thresholds = {}
    for signal in SIGNALS:
        largest = max(run_maxima[signal])
        mu, beta = gumbel_fit(maxima[signal])
        fitted = rate_threshold(maxima[signal], block, false_alarms_per_hour)
        thresholds[signal], source = signal_threshold(fitted, largest)
        sparse = {}
        if d.statistic == "cusum" and sparse_cusum(maxima[signal]):
            thresholds[signal], source, factor, lowered = sparse_threshold(
                run_streams[signal], drifts[signal], largest, block, false_alarms_per_hour)
            positive = int(np.sum(np.asarray(maxima[signal]) > 0.0))
            source = (f"sparse cusum, {positive} of {len(maxima[signal])} block maxima "
                      f"above 0: {source}")
            mu_l, beta_l = gumbel_fit(lowered)
            sparse = {"drift_factor": factor, "lowered_gumbel_mu": mu_l,
                      "lowered_gumbel_beta": beta_l, "lowered_block_maxima": lowered}
        if thresholds[signal] <= 0.0:
            thresholds[signal], source = never_above_zero_threshold(d, signal)
        held_out = held_out_ratios(
            run_block_maxima[signal], run_maxima[signal], block, false_alarms_per_hour,
            (run_streams[signal], drifts[signal]) if d.statistic == "cusum" else None)
        numbers[signal] = {"largest": largest, "run_maxima": run_maxima[signal],
                           "gumbel_mu": mu, "gumbel_beta": beta,
                           "fitted_threshold": fitted, "threshold": thresholds[signal],
                           "from": source,
                           "held_out_ratio": dict(zip(used, held_out)),
                           # per run, so another tail fit needs no replay
                           "block_maxima": dict(zip(used, run_block_maxima[signal])),
                           **sparse}
    detection = {"statistic": d.statistic,
                 "velocity_error_threshold": rounded(thresholds["velocity_error"]),
                 "nominal_error_threshold": rounded(thresholds["nominal_error"])}
    if normalised:
        detection["velocity_error_scale"] = [rounded(x) for x in v_scale]
        detection["nominal_error_scale"] = [rounded(x) for x in n_scale]
        if d.statistic == "rms":
            detection["window"] = d.window
        else:
            detection["cusum_drift"] = d.cusum_drift
            detection["cusum_cap"] = d.cusum_cap
    fragment = {"detection": detection}
    # The isolation tolerances and the gate's rate from the same runs' estimates
    # (fdi_drake.fdi.isolation_calibration), when the runs carry them.
    isolation_logs = [r["isolation_logs"] for r in runs if "isolation_logs" in r]
    if isolation_logs:
        fragment["isolation"] = calibrate_isolation(scenario, isolation_logs)
    numbers["estimate_settled_s"] = estimate_settled_times(runs)
    return fragment, numbers


def estimate_settled_times(runs):
    """{run: when its estimate settled (``fdi.healthy_model.settled_time``, s)} over the
    runs that carry the isolator's estimate and did not stop early: the check on
    ``detection.arm_time`` (`arm_time_warning`)."""
    settled = {}
    for run in runs:
        if "isolation_logs" not in run or run.get("error"):
            continue
        times, theta_hat = run["isolation_logs"]["theta_hat"]
        try:
            settled[_run_key(run)] = settled_time(times, theta_hat)[0]
        except ValueError:
            continue
    return settled


def arm_time_warning(numbers, arm_time):
    """A line when ``detection.arm_time`` comes before the estimate settled on one of the
    runs or logs (``numbers["estimate_settled_s"]``), else None: the calibration then
    counts the convergence itself as healthy residuals, and the thresholds rise with it
    (or alarms fire between arming and convergence)."""
    settled = numbers.get("estimate_settled_s") or {}
    if not settled:
        return None
    latest = max(settled, key=settled.get)
    if settled[latest] <= arm_time:
        return None
    suggested = 100.0 * math.ceil(settled[latest] / 100.0)
    return (f"detection.arm_time {arm_time:g} s is before the estimate settled on "
            f"{latest} ({settled[latest]:g} s: its direction then stays within "
            f"{SETTLED_FACTOR:g} x its late wander, or {SETTLED_FLOOR:g}): the convergence counts as healthy "
            f"residuals; arm later (e.g. arm_time: {suggested:g}) and calibrate again")


def rounded(x, digits=4):
    """`digits` significant digits, as a plain float for YAML."""
    return float(f"{x:.{digits}g}")


def merge_fragment(scenario: Scenario, fragment, source="<calibration fragment>") -> Scenario:
    """`scenario` with a calibration fragment in it, as if pasted under its sections: each
    key of a fragment section (``detection``, ``isolation``, ``nominal``: a mapping)
    replaces the scenario's key of that section, the section's other keys stay; any other
    top-level key replaces the scenario's. The result is loaded and validated anew
    (ScenarioError naming `source` for a fragment the scenario cannot take)."""
    if not isinstance(fragment, dict):
        raise ScenarioError(f"a calibration fragment is a mapping, got "
                            f"{type(fragment).__name__}", source=source)
    document = yaml.safe_load(scenario_to_yaml(scenario))
    for key, value in fragment.items():
        mine = document.get(key)
        if isinstance(mine, dict) and isinstance(value, dict):
            document[key] = {**mine, **value}
        else:
            document[key] = value
    return load_scenario_text(yaml.safe_dump(document, sort_keys=False), source)


# --------------------------------------------------------------------------- outputs


def yaml_header(numbers, scenario_source, scenario: Scenario) -> str:
    n = numbers
    seeds = n["seeds"]
    lines = [
        f"fdi-drake calibrate: detection thresholds for {scenario_source}"
        + (f" ({scenario.name})" if scenario.name else ""),
        f"statistic {n['statistic']}; {n['runs']} fault-free runs of {scenario.duration:g} s "
        f"(faults removed), armed from {scenario.detection.arm_time:g} s: "
        f"{n['armed_hours']:.4g} h armed in all",
        f"calibration seeds (sensors.seed = current.seed) {seeds[0]}..{seeds[-1]}; "
        "evaluation seeds are 1, 2, ...",
        *fit_lines(n),
        "paste into the scenario:",
    ]
    return "".join(f"# {line}\n" for line in lines)


def fit_lines(numbers) -> list[str]:
    """The header lines on how the thresholds and tolerances were chosen."""
    n = numbers
    lines = [f"target {n['false_alarms_per_hour']:g} false alarms per hour: threshold = the "
             f"Gumbel fit to {n['blocks']} maxima over {n['block_s']:g} s blocks, "
             f"extrapolated to that rate, and at least {n['margin']:g} x the largest value "
             "seen"]
    for signal in SIGNALS:
        s = n[signal]
        lines.append(f"{signal}: largest armed statistic {s['largest']:.4g}, Gumbel mu "
                     f"{s['gumbel_mu']:.4g} beta {s['gumbel_beta']:.4g}, fitted "
                     f"{s['fitted_threshold']:.4g}"
                     + (f"; at drift x {s['drift_factor']:.3g}: Gumbel mu "
                        f"{s['lowered_gumbel_mu']:.4g} beta {s['lowered_gumbel_beta']:.4g}"
                        if "drift_factor" in s else "")
                     + f" -> threshold {s['threshold']:.4g} ({s['from']})")
    lines.append("isolation (when present): each parameter's tolerance is "
                 f"{DEFAULT_MARGIN:g} x its largest fault-free deviation from the scaled "
                 "nominal after arming; gate_rate_tol the largest fault-free direction rate")
    return lines


def write_calibration(fragment, numbers, out_dir, *, scenario_source, scenario,
                      header=None):
    """DIR/calibration.yaml (the fragment with a header: `header(numbers, scenario_source,
    scenario)`, default `yaml_header`) and DIR/calibration.json."""
    header = yaml_header if header is None else header
    with staged_folder(out_dir) as folder:
        (folder / "calibration.yaml").write_text(
            header(numbers, scenario_source, scenario)
            + yaml.safe_dump(fragment, sort_keys=False, default_flow_style=None))
        (folder / "calibration.json").write_text(
            json_text({"scenario_file": str(scenario_source), "fragment": fragment,
                       **numbers}))
