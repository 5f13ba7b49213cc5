"""Choose the inputs and gains of the BlueROV2 Heavy study (scenarios/bluerov2_heavy.yaml)
with a plain numba simulation of plant + NS-AID (fixed-step RK4, no Drake).

    python tools/explore_bluerov2_study.py [--duration 6000] [--noise 0.0] [--h 0.01]

Prints, for the inputs and gains below: the normalised parameter error (best scale) over
time, the time it first stays below 5 % / 1 %, per-block errors before each fault, the
roll/pitch range, and how the estimate moves after each fault (the error to the faulted
truth). `--noise` and `--noise-angular` add white noise of that std (m/s, rad/s) to the v the
estimator sees, redrawn every 0.1 s (DVL grade: about 0.01 m/s; a MEMS gyro about
0.002 rad/s); `--compensate` compensates NS-AID's laws for that noise's bias
(`gains.velocity_noise_std`, fdi_drake.fdi.nsaid); `--latch T` then reports the estimate's deviations from theta_hat(T), the
nominal of `isolation.nominal: latched`, and `--gain-scale` scales every gamma. `--search` first tunes the gains (greedy, log steps) on the noise-free,
faulted study.
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fdi_drake.models.bluerov2_heavy import MODEL, kernels  # noqa: E402

# Thruster commands xi_j(t) = sum_k amplitude[k, j] sin(frequency[k, j] t + phase[k, j]).
_YAW = np.array([-1.0, 1.0, 1.0, -1.0])     # T1-T4 pattern giving a pure yaw moment
_SURGE = np.array([1.0, 1.0, -1.0, -1.0])   # pure surge force (and 0.085 m x X in pitch)
_SWAY = np.array([-1.0, 1.0, -1.0, 1.0])    # pure sway force (and roll)
# T5-T8 pattern in the null space of A's vertical columns (Z, K, M rows): the healthy
# vehicle barely moves under it, but it drives each vertical thruster's column apart from
# the others (the heave pattern drives all four alike), and any fault in one of them turns
# it into a roll/pitch moment.
_VERTICAL_NULL = np.array([1.0, -1.0, -1.0, 1.0])


def _mode(horizontal=(0.0,) * 4, vertical=(0.0,) * 4):
    return np.concatenate([horizontal, vertical])


DESIGNS = {
    # one sinusoid per thruster (Drake's Sine as it is): horizontals slow, verticals fast
    # (above the roll/pitch natural frequencies, ~1.7-1.9 rad/s) so roll/pitch stay moderate
    "single": (
        np.array([[0.15, 0.15, 0.15, 0.15, 0.12, 0.12, 0.12, 0.12]]),
        np.array([[0.31, 0.47, 0.73, 1.13, 2.9, 3.7, 4.3, 5.3]]),
        np.array([[0.0, 1.1, 2.3, 0.6, 1.9, 0.3, 2.8, 1.5]])),
    # sums of sines: modes that excite heave and yaw hard without roll/pitch moments
    # (all verticals together; the yaw pattern of T1-T4), surge and sway moderately, plus a
    # small fast sinusoid per thruster so that A's 48 entries are told apart
    "modes": (
        np.array([_mode(0.1 * _YAW, 0.22 * np.ones(4)),
                  _mode(0.05 * _SURGE), _mode(0.05 * _SWAY),
                  0.05 * np.ones(8)]),
        np.array([_mode(0.23 * np.ones(4), 0.37 * np.ones(4)),
                  0.61 * np.ones(8), 0.83 * np.ones(8),
                  [2.9, 3.3, 3.7, 4.1, 4.3, 4.7, 5.3, 5.9]]),
        np.array([np.zeros(8), np.zeros(8), 0.5 * np.ones(8),
                  [0.0, 1.1, 2.3, 0.6, 1.9, 0.3, 2.8, 1.5]])),
}
# "modes" plus a slow vertical null-pattern row (tried for the noisy study: under noise the
# estimate of A's vertical columns smears a T5 fault over a45-a48 without it)
DESIGNS["modes+null"] = tuple(np.vstack([a, row]) for a, row in zip(
    DESIGNS["modes"], (_mode(vertical=0.1 * _VERTICAL_NULL),
                       _mode(0.29 * np.ones(4), 0.43 * np.ones(4)), np.zeros(8))))
# "modes+null" plus the vertical thrusters' roll and pitch patterns, small and fast (well
# above the roll/pitch resonance): scenarios/bluerov2_heavy_noisy.yaml's inputs
_ROLL = np.array([1.0, -1.0, 1.0, -1.0])
_PITCH = np.array([1.0, 1.0, -1.0, -1.0])
DESIGNS["noisy"] = tuple(np.vstack([a, rows]) for a, rows in zip(
    DESIGNS["modes+null"], (np.array([_mode(vertical=0.08 * _ROLL),
                                      _mode(vertical=0.08 * _PITCH)]),
                            np.array([3.9 * np.ones(8), 4.5 * np.ones(8)]), np.zeros((2, 8)))))
GAINS = {"alpha": 0.27, "gamma_M": 486.0, "gamma_Dl": 5400.0, "gamma_Dq": 405000.0,
         "gamma_G": 13.5, "gamma_a": 0.4}
FAULT_TIMES = (2000.0, 4000.0)


def faulted_truths():
    """The plant's theta before and after each fault: t5 at half thrust; a payload."""
    idx = MODEL.index
    before = MODEL.theta_true.copy()
    half_t5 = before.copy()
    for i in range(1, 7):
        half_t5[idx[f"a{i}5"]] *= 0.5
    payload = half_t5.copy()
    for i in range(1, 7):
        payload[idx[f"m{i}{i}"]] *= 1.2     # mass and inertia (rigid + added) +20 %
        payload[idx[f"dl{i}"]] *= 1.3       # drag +30 % (a larger frontal area)
        payload[idx[f"dq{i}"]] *= 1.3
    return np.array([before, half_t5, payload])


@njit(cache=True)
def _derivatives(theta, gains, weights, amp, freq, phase, t, x, v_meas, compensate):
    q, v = x[0:7], x[7:13]
    vhat, theta_hat = x[13:19], x[19:104]
    xi = np.zeros(8)
    for k in range(amp.shape[0]):
        xi += amp[k] * np.sin(freq[k] * t + phase[k])
    out = np.empty(104)
    out[0:7] = kernels.kinematics(q, v)
    out[7:13] = kernels.acceleration(theta, q, v, xi, v)
    rates = kernels.nsaid_rates(gains, weights, q, v_meas, xi, vhat, theta_hat)
    out[13:104] = rates
    for i in range(6):  # fdi_drake.fdi.nsaid.noise_compensated_rates
        if compensate[i] > 0.0:
            up, down = v_meas.copy(), v_meas.copy()
            up[i] += compensate[i]
            down[i] -= compensate[i]
            out[13:104] -= 0.5 * (kernels.nsaid_rates(gains, weights, q, up, xi, vhat, theta_hat)
                                  + kernels.nsaid_rates(gains, weights, q, down, xi, vhat,
                                                        theta_hat) - 2.0 * rates)
    return out


@njit(cache=True)
def simulate(truths, fault_times, gains, weights, amp, freq, phase, x0, h, duration,
             log_period, noise_std, seed, compensate):
    """RK4 of plant + NS-AID; the estimator sees v + noise (held for 0.1 s), its laws
    compensated for noise of std `compensate` (zeros: not)."""
    np.random.seed(seed)
    n = int(round(duration / h))
    every = int(round(log_period / h))
    logs = np.empty((n // every + 1, 105))
    x = x0.copy()
    noise = np.zeros(6)
    k_log = 0
    segment = 0
    hold = int(round(0.1 / h))
    for k in range(n + 1):
        t = k * h
        while segment < fault_times.shape[0] and t >= fault_times[segment]:
            segment += 1
        theta = truths[segment]
        if k % every == 0:
            logs[k_log, 0] = t
            logs[k_log, 1:] = x
            k_log += 1
        if k == n:
            break
        if k % hold == 0:
            noise = noise_std * np.random.standard_normal(6)
        # the measured v of each stage: the stage's plant v plus the held noise
        args = (theta, gains, weights, amp, freq, phase)
        k1 = _derivatives(*args, t, x, x[7:13] + noise, compensate)
        x2 = x + 0.5 * h * k1
        k2 = _derivatives(*args, t + 0.5 * h, x2, x2[7:13] + noise, compensate)
        x3 = x + 0.5 * h * k2
        k3 = _derivatives(*args, t + 0.5 * h, x3, x3[7:13] + noise, compensate)
        x4 = x + h * k3
        k4 = _derivatives(*args, t + h, x4, x4[7:13] + noise, compensate)
        x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        qn = math.sqrt(x[3] ** 2 + x[4] ** 2 + x[5] ** 2 + x[6] ** 2)
        x[3:7] /= qn
    return logs[:k_log]


def scaled_error(theta_hat, theta):
    """||theta_hat / s - theta|| / ||theta|| with the best scale s (least squares)."""
    s = theta_hat @ theta / (theta @ theta)
    return np.linalg.norm(theta_hat / s - theta) / np.linalg.norm(theta), s


def block_errors(theta_hat, theta):
    """Per block: max_i |theta_hat_i / s - theta_i| / ||theta_block|| (best overall s)."""
    _, s = scaled_error(theta_hat, theta)
    return {b.name: np.max(np.abs(theta_hat[b.slice] / s - theta[b.slice]))
            / np.linalg.norm(theta[b.slice]) for b in MODEL.blocks}


def worst_parameters(theta_hat, theta, count=6):
    """The `count` parameters with the largest error relative to their block's norm."""
    _, s = scaled_error(theta_hat, theta)
    norms = np.empty(len(theta))
    for b in MODEL.blocks:
        norms[b.slice] = np.linalg.norm(theta[b.slice])
    order = np.argsort(-np.abs(theta_hat / s - theta) / norms)[:count]
    return ", ".join(f"{MODEL.parameter_names[i]} {theta_hat[i] / s:.3g} ({theta[i]:.3g})"
                     for i in order)


def roll_pitch(quaternions):
    w, x, y, z = quaternions.T
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1, 1))
    return np.degrees(roll), np.degrees(pitch)


def first_time_below(t, err, level):
    """The first time from which err stays below level (nan if never)."""
    above = np.nonzero(err >= level)[0]
    if len(above) == 0:
        return t[0]
    return t[above[-1] + 1] if above[-1] + 1 < len(t) else math.nan


def report(logs, truths, fault_times):
    t = logs[:, 0]
    theta_hat = logs[:, 20:105]
    edges = (0.0,) + tuple(fault_times) + (t[-1] + 1e-9,)
    for seg in range(len(edges) - 1):
        sel = (t >= edges[seg]) & (t < edges[seg + 1])
        ts, ths = t[sel], theta_hat[sel]
        err = np.array([scaled_error(th, truths[seg])[0] for th in ths])
        print(f"segment {seg} [{edges[seg]:.0f}, {min(edges[seg + 1], t[-1]):.0f}) s:")
        for i in range(0, len(ts), max(1, len(ts) // 8)):
            blocks = block_errors(ths[i], truths[seg])
            print(f"  t = {ts[i]:6.0f} s: error {err[i]:.4f}, blocks "
                  + " ".join(f"{k} {v:.3f}" for k, v in blocks.items()))
        for level in (0.2, 0.05, 0.01):
            print(f"  error < {level:g} from t = {first_time_below(ts, err, level):.0f} s")
        roll, pitch = roll_pitch(logs[sel, 4:8])
        print(f"  roll [{roll.min():.1f}, {roll.max():.1f}] deg, pitch [{pitch.min():.1f}, "
              f"{pitch.max():.1f}] deg")
        print(f"  error at end {err[-1]:.4f} (scale {scaled_error(ths[-1], truths[seg])[1]:.3f})")
        print("  block max errors at end:",
              {k: round(float(v), 4) for k, v in block_errors(ths[-1], truths[seg]).items()})
        print("  worst parameters at end (estimate / scale, truth):", worst_parameters(
            ths[-1], truths[seg]))
        if seg > 0:
            changed = np.nonzero(truths[seg] != truths[seg - 1])[0]
            s = scaled_error(ths[0], truths[seg - 1])[1]   # the scale at the fault, held
            for dt in (0, 100, 200, 400, 800, 1600):
                i = min(np.searchsorted(ts, ts[0] + dt), len(ts) - 1)
                print(f"  +{dt} s: faulted parameters (estimate / scale, old, new): " + ", ".join(
                    f"{MODEL.parameter_names[j]} {ths[i, j] / s:.3g} ({truths[seg - 1][j]:.3g}"
                    f", {truths[seg][j]:.3g})" for j in changed[:8]))
            # the fault's response: the error to the new truth against the old one
            err_old = np.array([scaled_error(th, truths[seg - 1])[0] for th in ths])
            for dt in (50, 100, 200, 400, 800):
                i = np.searchsorted(ts, ts[0] + dt)
                if i < len(ts):
                    print(f"  +{dt} s: error to new truth {err[i]:.4f}, to old {err_old[i]:.4f}")
    roll, pitch = roll_pitch(logs[:, 4:8])
    v = logs[:, 8:14]
    print(f"roll [{roll.min():.1f}, {roll.max():.1f}] deg, pitch [{pitch.min():.1f}, "
          f"{pitch.max():.1f}] deg; |v| max {np.abs(v).max(axis=0).round(3)}")
    print(f"||dv|| at end {np.linalg.norm(logs[-1, 14:20] - logs[-1, 8:14]):.2e}")


def latched_deviations(logs, latch_time, names):
    """Per parameter in `names`: theta_hat(t) / (s theta_hat(latch_time)) - 1 at each logged
    t after latch_time, s the median ratio (the relative method's first fit, against the
    nominal `isolation.nominal: latched`). Under noise the estimate is biased, so a latched
    nominal is compared with rather than the truth."""
    t, theta_hat = logs[:, 0], logs[:, 20:105]
    i0 = np.searchsorted(t, latch_time)
    ref = theta_hat[i0]
    clear = np.abs(ref) > 1e-3 * np.abs(ref).max()
    cols = [MODEL.index[n] for n in names]
    out = []
    for h in theta_hat[i0:]:
        s = np.median(h[clear] / ref[clear])
        out.append(h[cols] / (s * ref[cols]) - 1.0)
    return t[i0:], np.array(out)


def report_latched(logs, latch_time, fault_times, names=("a35", "a45", "a55", "a38", "a48",
                                                           "a58", "a46", "a47", "m11", "dq2",
                                                           "dq4")):
    t, dev = latched_deviations(logs, latch_time, names)
    end = fault_times[0] if len(fault_times) else math.inf
    before = dev[t < end]
    print(f"max |deviation| from theta_hat({latch_time:.0f} s) before the first fault: "
          + ", ".join(f"{n} {v:.3f}" for n, v in zip(names, np.abs(before).max(axis=0))))
    if len(fault_times):
        for dt in (200, 500, 1000, 1900):
            i = min(np.searchsorted(t, fault_times[0] + dt), len(t) - 1)
            print(f"  first fault +{dt} s: " + ", ".join(
                f"{n} {v:+.3f}" for n, v in zip(names, dev[i])))


def search_gains(gains, inputs, duration, rounds=3, factors=(0.3, 3.0)):
    """Greedy coordinate search on the gains (log steps) minimising the worst per-block
    error at the end of each fault segment (the faulted study, noise-free); returns the
    best gains."""
    truths = faulted_truths()
    fault_times = np.array(FAULT_TIMES)
    ends = np.searchsorted(np.arange(0.0, duration + 5.0, 10.0),
                           list(FAULT_TIMES) + [duration]) - 1

    def cost(g):
        try:
            logs = simulate(truths, fault_times, MODEL.gain_vector(g), MODEL.gain_weights,
                            *inputs, duration, 10.0, np.zeros(6), 1, np.zeros(6))
        except ArithmeticError:              # M^ went singular
            return math.inf
        return max(max(block_errors(logs[i, 20:105], truths[seg]).values())
                   for seg, i in enumerate(ends))

    best, best_cost = dict(gains), cost(gains)
    print(f"start: worst block error {best_cost:.4f}")
    for r in range(rounds):
        improved = False
        for name in MODEL.gain_names:
            for f in factors:
                trial = dict(best)
                trial[name] *= f
                c = cost(trial)
                if c < best_cost:
                    best, best_cost, improved = trial, c, True
                    print(f"round {r}: {name} x{f:g} -> {c:.4f}")
        if not improved:
            break
    print("best gains:", {k: float(f"{v:.3g}") for k, v in best.items()})
    return best


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=6000.0)
    parser.add_argument("--h", type=float, default=0.01)
    parser.add_argument("--noise", type=float, default=0.0,
                        help="std of the measured linear velocity's noise (m/s)")
    parser.add_argument("--noise-angular", type=float, default=0.0,
                        help="std of the measured angular velocity's noise (rad/s)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--compensate", action="store_true",
                        help="compensate NS-AID's laws for the noise's bias")
    parser.add_argument("--no-faults", action="store_true")
    parser.add_argument("--design", choices=DESIGNS, default="modes")
    parser.add_argument("--search", action="store_true",
                        help="first search the gains (from GAINS and --gain) on a fault-free run")
    parser.add_argument("--gain-scale", type=float, default=1.0,
                        help="multiply every gamma (not alpha) by this")
    parser.add_argument("--latch", type=float, default=None, metavar="T",
                        help="also report deviations from theta_hat(T) (a latched nominal)")
    parser.add_argument("--gain", nargs="*", default=[], metavar="NAME=VALUE",
                        help="override GAINS, e.g. gamma_M=5")
    args = parser.parse_args(argv)
    amplitude, frequency, phase = DESIGNS[args.design]
    gain_dict = dict(GAINS)
    for item in args.gain:
        name, value = item.split("=")
        gain_dict[name] = float(value)
    for name in gain_dict:
        if name != "alpha":
            gain_dict[name] *= args.gain_scale
    truths = faulted_truths()
    fault_times = np.array([] if args.no_faults else FAULT_TIMES, dtype=float)
    x0 = np.concatenate([MODEL.q0, MODEL.v0, MODEL.v0, MODEL.theta_initial_estimate])
    gains = MODEL.gain_vector(gain_dict)
    if args.search:
        gain_dict = search_gains(gain_dict, (amplitude, frequency, phase, x0, args.h),
                                 args.duration)
        gains = MODEL.gain_vector(gain_dict)
    inputs = (gains, MODEL.gain_weights, amplitude, frequency, phase, x0, args.h)
    noise = np.repeat([args.noise, args.noise_angular], 3)
    compensate = noise if args.compensate else np.zeros(6)
    simulate(truths, fault_times, *inputs, 1.0, 0.1, noise, args.seed, compensate)  # compile
    start = time.perf_counter()
    logs = simulate(truths, fault_times, *inputs, args.duration, 1.0, noise, args.seed,
                    compensate)
    wall = time.perf_counter() - start
    print(f"{args.duration:.0f} s simulated in {wall:.1f} s wall "
          f"({args.duration / wall:.0f} sim s / wall s)")
    report(logs, truths, fault_times)
    if args.latch is not None:
        report_latched(logs, args.latch, fault_times)


if __name__ == "__main__":
    main()
