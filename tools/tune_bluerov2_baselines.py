"""Tune the baselines of `make baselines-bluerov2` (RLS's forgetting factor, the EKF's
random walk q) on calibration data only: calibration seeds 1001.. and a fault that is not
the comparison's (T6 at half thrust at 2000 s, where the comparison has T5).

    python tools/tune_bluerov2_baselines.py rls [--values 0.995 0.998 ...] [--seeds 1001 1002]
    python tools/tune_bluerov2_baselines.py ekf [--values 3e-5 1e-4 3e-4 1e-3] [--seeds ...]
    python tools/tune_bluerov2_baselines.py rls|ekf --outside-tolerance [--seeds 1001]

Each run is scenarios/bluerov2_heavy_baselines.yaml (4000 s) with its fault replaced by
T6's and sensors.seed = current.seed = the seed. Printed per value and seed: the
normalised parameter error (fdi_drake.fdi.metrics.parameter_error, to the truth of the
time) at 2000 s (just before the fault: the noise's spread), 3000 s and 4000 s (1000 and
2000 s after it: noise plus how far the estimate still lags the fault), and T6's ratio:
the median over its Z, K, M entries a36, a46, a56 of the estimate (over its norm, so the
fixed parameter's scale cancels) at t over the one latched at 1900 s, as the isolator's
latched nominal sees it; the truth is 0.5. The criterion, fixed before the runs: the mean
over the seeds of the worst of the three errors (isolation needs a quiet estimate before
the fault and one that has followed it after). A run that diverges scores infinity. The
error is dominated by the large parameters (masses, drag) and hardly sees A's entries, so
values within 0.001 of the lowest criterion are told apart by T6's ratio at 4000 s (mean
over the seeds; nearest 0.5 wins): a rule added after the EKF's 1e-4 and 3e-4 tied.

--outside-tolerance: why an estimator does or does not isolate T6. The same run with the
scenario's own setting and the detection and isolation settings `make baselines-bluerov2`
calibrated for the estimator (docs/bluerov2/baselines/<method>/calibration) applied; every
250 s, how many parameters T6 did not change are outside their tolerance (the relative
method's measure, settling gate ignored) and the worst of them. More than isolation.k_max
less the 3 changed ones and no fault set explains the estimate: undecided.
"""

import argparse
import dataclasses
import math
import statistics
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's fdi_drake, whichever is installed
sys.path.insert(0, str(ROOT / "tools"))

from estimator_comparison import calibrated_scenario  # noqa: E402
from fdi_drake.app.calibrate_isolation import component_fault  # noqa: E402
from fdi_drake.app.engine import run_tasks  # noqa: E402
from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import (load_scenario, load_scenario_text,  # noqa: E402
                                    scenario_to_yaml, with_seed)
from fdi_drake.fdi.isolation_report import evaluation_inputs, tolerances  # noqa: E402
from fdi_drake.fdi.metrics import parameter_error  # noqa: E402
from fdi_drake.fdi.other_fault_calibration import unchanged_deviations  # noqa: E402

BASELINES = ROOT / "scenarios" / "bluerov2_heavy_baselines.yaml"
FAULT_TIME = 2000.0
LATCH_TIME = 1900.0      # the comparison's isolation.latch_time
ERROR_TIMES = (2000.0, 3000.0, 4000.0)
T6_ENTRIES = ("a36", "a46", "a56")   # T6's non-zero column of A: Z, K, M
TIE = 0.001  # criteria this close count as equal
# The setting each estimator is tuned on, and the values tried by default.
SETTINGS = {"rls": ("forgetting_factor", (0.995, 0.998, 0.999, 0.9995, 0.9998)),
            "ekf": ("process_noise_theta_relative", (3e-5, 1e-4, 3e-4, 1e-3))}


def tuning_scenario(base, method, value, seed):
    """`base` with T6 at half thrust at 2000 s as its only fault, estimator `method` with
    its tuned setting at `value`, and `seed` for the sensor noise and the current."""
    setting, _ = SETTINGS[method]
    return with_seed(dataclasses.replace(
        base, faults=[component_fault(base, "t6", FAULT_TIME)],
        estimator=dataclasses.replace(base.estimator, method=method, **{setting: value})),
        seed)


def _sample(times, values, t):
    """The logged row at the last time <= t."""
    return values[max(0, int(np.searchsorted(times, t + 1e-9)) - 1)]


def run_numbers(scenario_yaml):
    """Errors at ERROR_TIMES, T6's ratio at 3000 and 4000 s, the stop message (or None)
    and the wall time of one run."""
    scenario = load_scenario_text(scenario_yaml, "<tuning>")
    result = simulate(scenario)
    times, theta_hat = result.logs["theta_hat"]
    truth = result.logs["theta_pa"][1]
    end = float(times[-1]) if len(times) else 0.0
    errors = [parameter_error(_sample(times, theta_hat, t), _sample(times, truth, t))
              if t <= end + 1e-6 else math.inf for t in ERROR_TIMES]
    names = scenario.vehicle().parameter_names
    cols = [names.index(n) for n in T6_ENTRIES]

    def direction(t):
        row = _sample(times, theta_hat, t)
        return row[cols] / np.linalg.norm(row)

    ratios = [float(np.median(direction(t) / direction(LATCH_TIME))) if t <= end + 1e-6
              else math.nan for t in ERROR_TIMES[1:]]
    return {"errors": [e if math.isfinite(e) else math.inf for e in errors],
            "t6_ratio": ratios, "error": result.error,
            "wall_s": result.summary["wall_time_s"]}


def chosen(criterion, ratio_off):
    """The value of lowest `criterion` ({value: number}); among those within TIE of it,
    the one whose T6 ratio is nearest 0.5 (`ratio_off`: {value: |ratio - 0.5|})."""
    lowest = min(criterion.values())
    tied = [v for v in criterion if criterion[v] <= lowest + TIE]
    return min(tied, key=lambda v: ratio_off[v])


def outside_tolerance(scenario):
    """Lines: every 250 s from 1750 s, the unchanged parameters outside their tolerance."""
    scenario = dataclasses.replace(scenario, isolation=dataclasses.replace(
        scenario.isolation, gate_rate_tol=math.inf))  # every evaluation, gate or not
    result = simulate(scenario)
    names = scenario.vehicle().parameter_names
    rel_tol, zero_floor = tolerances(scenario.isolation, scenario.vehicle().index)
    tol = np.where(scenario.theta_nominal() != 0.0, rel_tol, zero_floor)
    deviations = unchanged_deviations(scenario, result.logs)
    times = [t for t, *_ in evaluation_inputs(scenario.isolation, result.logs)
             if t >= scenario.detection.arm_time][-len(deviations):]
    lines = []
    for t, row in zip(times, deviations / tol):
        if round(t) % 250 == 0 and t >= 1750.0:
            over = [i for i in np.argsort(-np.nan_to_num(row, nan=-1.0)) if row[i] > 1.0]
            lines.append(f"{t:6.0f} s: {len(over)} outside; worst "
                         + ", ".join(f"{names[i]} {row[i]:.1f}x" for i in over[:6]))
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("method", choices=sorted(SETTINGS))
    parser.add_argument("--values", type=float, nargs="+")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1001, 1002])
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--outside-tolerance", action="store_true")
    args = parser.parse_args(argv)
    if any(s < 1001 for s in args.seeds):
        print("tune_bluerov2_baselines: --seeds: calibration seeds only (1001 and up; 1.. "
              "are the evaluation's)", file=sys.stderr)
        return 2
    setting, defaults = SETTINGS[args.method]
    if args.outside_tolerance:
        folder = ROOT / "docs" / "bluerov2" / "baselines" / args.method / "calibration"
        calibrated = calibrated_scenario(BASELINES, args.method, folder)
        value = getattr(calibrated.estimator, setting)
        for seed in args.seeds:
            print(f"{args.method} {setting} {value:g}, seed {seed}, T6 at half thrust at "
                  f"{FAULT_TIME:g} s: parameters T6 left unchanged outside their tolerance")
            print("\n".join(outside_tolerance(
                tuning_scenario(calibrated, args.method, value, seed))))
        return 0
    values = args.values or defaults
    base = load_scenario(BASELINES)
    cases = [(v, s) for v in values for s in args.seeds]
    tasks = [(scenario_to_yaml(tuning_scenario(base, args.method, v, s)),) for v, s in cases]
    results = run_tasks(run_numbers, tasks, workers=args.workers,
                        description=f"{args.method} {setting}")
    print(f"{args.method} {setting}; T6 at half thrust at {FAULT_TIME:g} s; "
          f"normalised parameter error at {', '.join(f'{t:g}' for t in ERROR_TIMES)} s; "
          f"T6 ratio (truth 0.5) at 3000, 4000 s")
    print(f"| {setting} | seed | error 2000 s | 3000 s | 4000 s | T6 ratio 3000 s | 4000 s "
          "| wall s | stopped |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    worst, ratio_off = {}, {}
    for (value, seed), r in zip(cases, results):
        e, q = r["errors"], r["t6_ratio"]
        print(f"| {value:g} | {seed} | " + " | ".join(f"{x:.3f}" for x in e)
              + " | " + " | ".join(f"{x:.2f}" for x in q)
              + f" | {r['wall_s']:.0f} | {r['error'] or ''} |")
        worst.setdefault(value, []).append(max(e))
        off = abs(q[-1] - 0.5)
        ratio_off.setdefault(value, []).append(off if math.isfinite(off) else math.inf)
    print("\ncriterion: mean over the seeds of the worst of the three errors "
          "(ties: T6's ratio at 4000 s nearest 0.5)")
    criterion = {v: statistics.fmean(w) for v, w in worst.items()}
    for value in worst:
        print(f"  {setting} {value:g}: {criterion[value]:.4f}, T6 ratio at 4000 s off 0.5 by "
              f"{statistics.fmean(ratio_off[value]):.2f}")
    best = chosen(criterion, {v: statistics.fmean(off) for v, off in ratio_off.items()})
    print(f"best: {setting} {best:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
