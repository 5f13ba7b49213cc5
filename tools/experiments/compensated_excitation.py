"""Experiment: "compensated" surge and sway modes for the noisy 6-DOF study's input design.

    python tools/experiments/compensated_excitation.py [--scales 1 2 3 4] [--duration 6000]

The surge row of DESIGNS["noisy"] (T1-T4 (1,1,-1,-1) x0.05 at 0.61 rad/s) also pitches the
vehicle (thrust line 0.085 m above the CG: A's row M); the sway row (T1-T4 (-1,1,-1,1) x0.05
at 0.83 rad/s) also rolls it (row K). Here each row gets, on T5-T8, the vertical pitch
(resp. roll) pattern at the same frequency and phase, with the amplitude whose FIRST-harmonic
thrust cancels the horizontal pattern's pitch (roll) moment (F(xi) is an odd polynomial, so
the first harmonic of F(a sin wt) is computed by quadrature and the vertical amplitude solved
for). Both compensated rows are then scaled (x1 .. x4) and, with the noisy study's gains
(every gamma x0.3), noise (0.01 m/s, 0.002 rad/s, compensated) and h = 0.01, measured on:

* fault-free runs of seeds 1001 and 1002 (never the evaluation seeds 1-10): roll and pitch
  ranges; the 30 s average of theta_hat against its own value at 1900 s at the median scale
  (as `latched_deviations`), max |relative deviation| after 1900 s, x1.5 (a calibrated
  tolerance's margin), the max over both seeds;
* the study's faults (`faulted_truths()`: T5 half at 2000 s, payload at 4000 s), seed 1001:
  the normalised error at 2000 s, at 4000 s and the end, and whether the estimate stays finite.

Logs are cached in results/exp/compensated_excitation/ (ignored); a JSON summary is written
next to them and the table printed (markdown).
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools" / "experiments"))

import bluerov2_numba as ex  # noqa: E402
from fdi_drake.models.bluerov2_heavy import MODEL  # noqa: E402
from fdi_drake.models.bluerov2_heavy.structure import actuator_matrix, thrust  # noqa: E402

CACHE = ROOT / "results" / "exp" / "compensated_excitation"
FREE_SEEDS = (1001, 1002)
FAULTED_SEED = 1001
LATCH = 1900.0
WINDOW = 30.0          # s, the isolation's averaging window
MARGIN = 1.5
PAYLOAD = {**{f"m{i}{i}": 0.2 for i in range(1, 7)},
           **{n: 0.3 for n in ("dl1", "dl3", "dl5")},
           **{f"dq{i}": 0.3 for i in range(1, 7)}}
NAMES = tuple(PAYLOAD) + ("a35", "a45", "a55")
NOISE = np.repeat([0.01, 0.002], 3)
SURGE_ROW, SWAY_ROW = 1, 2   # rows of DESIGNS["noisy"]


def first_harmonic(a, n=2048):
    """b1 of F(a sin t): (1/pi) int_0^{2 pi} F(a sin t) sin t dt."""
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return 2.0 * np.mean(thrust(a * np.sin(t)) * np.sin(t))


def amplitude_for(target):
    """The amplitude a >= 0 whose first-harmonic thrust is `target` (>= 0), by bisection."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if first_harmonic(mid) < target else (lo, mid)
    return 0.5 * (lo + hi)


def compensation(row_force, row_moment, horizontal, vertical, a_h, A):
    """Vertical amplitude vector (T5-T8) cancelling the first-harmonic `row_moment` of the
    horizontal pattern `horizontal` x a_h, using the vertical pattern `vertical`."""
    m_h = A[row_moment, :4] @ horizontal * first_harmonic(a_h)
    per_unit = A[row_moment, 4:] @ vertical          # moment per unit vertical thrust
    f_v = -m_h / per_unit                            # signed first-harmonic thrust needed
    return math.copysign(amplitude_for(abs(f_v)), f_v) * vertical, m_h, per_unit


# The first-harmonic compensation cancels the moment around xi = 0, but in the full design
# the verticals also carry the heave row (0.22), where F' is up to ~3x larger: it
# over-compensates. The factor on the vertical compensation that minimises the full design's
# max |roll|, |pitch| (plant only, 1200 s; `--scan`), per scale:
TUNED = {2.0: 0.45, 3.0: 0.6}
SCAN_FACTORS = (0.0, 0.15, 0.3, 0.45, 0.6, 0.8, 1.0)


def plant_roll_pitch(inputs, duration=1200.0):
    """max |roll|, |pitch| (deg) of the plant under `inputs` (the estimator's gains zero:
    the plant does not depend on it)."""
    x0 = np.concatenate([MODEL.q0, MODEL.v0, MODEL.v0, MODEL.theta_initial_estimate])
    logs = ex.simulate(ex.faulted_truths(), np.array([]), 0.0 * MODEL.gain_vector(ex.GAINS),
                       MODEL.gain_weights, *inputs, x0, 0.01, duration, 0.2, np.zeros(6), 1,
                       np.zeros(6))
    roll, pitch = ex.roll_pitch(logs[:, 4:8])
    return float(np.abs(roll).max()), float(np.abs(pitch).max())


def design(scale, compensate=True, factor=1.0):
    amp, freq, phase = (x.copy() for x in ex.DESIGNS["noisy"])
    A = actuator_matrix(MODEL.theta_true)
    info = {}
    for row, pattern, vpattern, moment, label in (
            (SURGE_ROW, ex._SURGE, ex._PITCH, 4, "surge"),
            (SWAY_ROW, ex._SWAY, ex._ROLL, 3, "sway")):
        a_h = scale * 0.05
        assert np.allclose(amp[row, :4], 0.05 * pattern) and np.allclose(amp[row, 4:], 0)
        amp[row, :4] = a_h * pattern
        if compensate:
            v, m_h, per_unit = compensation(None, moment, pattern, vpattern, a_h, A)
            amp[row, 4:] = factor * v
            info[label] = {"horizontal_amplitude": a_h, "factor": factor,
                           "vertical_amplitudes": (factor * v).tolist(),
                           "first_harmonic_moment_Nm": m_h}
    return (amp, freq, phase), info


def run(label, inputs, seed, faulted, duration):
    path = CACHE / f"{label}_{'faulted' if faulted else 'free'}_{seed}_{duration:.0f}.npy"
    if path.exists():
        return np.load(path)
    g = dict(ex.GAINS)
    for k in g:
        if k != "alpha":
            g[k] *= 0.3
    x0 = np.concatenate([MODEL.q0, MODEL.v0, MODEL.v0, MODEL.theta_initial_estimate])
    fault_times = np.array(ex.FAULT_TIMES if faulted else [], dtype=float)
    start = time.perf_counter()
    try:
        logs = ex.simulate(ex.faulted_truths(), fault_times, MODEL.gain_vector(g),
                           MODEL.gain_weights, *inputs, x0, 0.01, duration, 1.0, NOISE, seed,
                           NOISE)
    except ArithmeticError as err:       # M^ singular: record as a non-finite run
        print(f"{label} seed {seed}: {err!r}", file=sys.stderr)
        logs = np.full((1, 105), np.nan)
    print(f"simulated {path.name} in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    CACHE.mkdir(parents=True, exist_ok=True)
    np.save(path, logs)
    return logs


def averaged(logs, window=WINDOW):
    """Trailing `window`-s mean of the logged state (1 s logs)."""
    n = int(round(window / (logs[1, 0] - logs[0, 0])))
    c = np.cumsum(np.vstack([np.zeros((1, logs.shape[1])), logs]), axis=0)
    out = logs.copy()
    for i in range(len(logs)):
        j = max(0, i + 1 - n)
        out[i, 1:] = (c[i + 1, 1:] - c[j, 1:]) / (i + 1 - j)
    return out


def free_metrics(logs):
    finite = bool(np.all(np.isfinite(logs))) and len(logs) > 1
    if not finite:
        return {"finite": False}
    roll, pitch = ex.roll_pitch(logs[:, 4:8])
    _, dev = ex.latched_deviations(averaged(logs), LATCH, NAMES)
    return {"finite": True, "roll": [float(roll.min()), float(roll.max())],
            "pitch": [float(pitch.min()), float(pitch.max())],
            "v_absmax": np.abs(logs[:, 8:14]).max(axis=0).tolist(),
            "max_dev": dict(zip(NAMES, np.abs(dev).max(axis=0).tolist()))}


def faulted_metrics(logs):
    truths = ex.faulted_truths()
    t = logs[:, 0]
    out = {"finite": bool(np.all(np.isfinite(logs))) and len(logs) > 1}
    if len(logs) > 1:
        for label, time_, seg in (("err_2000", 2000.0, 0), ("err_4000", 4000.0, 1),
                                  ("err_end", t[-1], 2)):
            i = min(np.searchsorted(t, time_), len(t) - 1)
            th = logs[i, 20:105]
            out[label] = float(ex.scaled_error(th, truths[seg])[0]) if np.all(
                np.isfinite(th)) else math.nan
        roll, pitch = ex.roll_pitch(logs[:, 4:8])
        out["roll"] = [float(np.nanmin(roll)), float(np.nanmax(roll))]
        out["pitch"] = [float(np.nanmin(pitch)), float(np.nanmax(pitch))]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scales", type=float, nargs="+", default=[1.0, 2.0, 3.0, 4.0])
    parser.add_argument("--duration", type=float, default=6000.0)
    parser.add_argument("--no-faulted", action="store_true")
    parser.add_argument("--scan", action="store_true",
                        help="print the plant's max |roll|, |pitch| per compensation factor")
    args = parser.parse_args()
    if args.scan:
        for s in args.scales:
            print(f"x{s:g}: " + ", ".join(
                "c=%g: roll %.1f pitch %.1f" % ((c,) + plant_roll_pitch(design(s, factor=c)[0]))
                for c in SCAN_FACTORS))
        return
    designs = {"noisy (as committed)": (ex.DESIGNS["noisy"], {})}
    for s in args.scales:
        designs[f"compensated x{s:g}"] = design(s)
    for s, c in TUNED.items():
        designs[f"tuned{c:g} x{s:g}"] = design(s, factor=c)
    results = {}
    for label, (inputs, info) in designs.items():
        key = label.split(" ")[0] + ("" if "x" not in label else label.split("x")[-1])
        free = {s: free_metrics(run(key, inputs, s, False, args.duration)) for s in FREE_SEEDS}
        res = {"info": info, "free": free}
        if not args.no_faulted:
            res["faulted"] = faulted_metrics(run(key, inputs, FAULTED_SEED, True,
                                                 args.duration))
        results[label] = res
        print(label, json.dumps(res, default=float)[:400], file=sys.stderr)
    CACHE.mkdir(parents=True, exist_ok=True)
    (CACHE / "summary.json").write_text(json.dumps(results, indent=1, default=float))

    head = ("| design | roll (deg) | pitch (deg) | " + " | ".join(NAMES)
            + " | payload > tol | err@2000 | finite (faulted) |")
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for label, res in results.items():
        free = res["free"]
        if not all(f["finite"] for f in free.values()):
            print(f"| {label} | diverged | | " + " | " * len(NAMES) + " | |")
            continue
        roll = [min(f["roll"][0] for f in free.values()), max(f["roll"][1] for f in free.values())]
        pitch = [min(f["pitch"][0] for f in free.values()),
                 max(f["pitch"][1] for f in free.values())]
        tol = {n: MARGIN * max(f["max_dev"][n] for f in free.values()) for n in NAMES}
        exceed = [n for n, c in PAYLOAD.items() if c > tol[n]]
        res["tol"], res["exceed"] = tol, exceed
        fa = res.get("faulted", {})
        print(f"| {label} | {roll[0]:+.0f}..{roll[1]:+.0f} | {pitch[0]:+.0f}..{pitch[1]:+.0f} | "
              + " | ".join(f"{tol[n]:.3g}" for n in NAMES)
              + f" | {len(exceed)}/15 ({' '.join(exceed)}) | {fa.get('err_2000', math.nan):.3f}"
              f" | {fa.get('finite', '-')} |")
    (CACHE / "summary.json").write_text(json.dumps(results, indent=1, default=float))


if __name__ == "__main__":
    main()
