"""A numba simulation of the BlueROV2 Heavy's plant + NS-AID (fixed-step RK4, no Drake),
with the input designs its studies were chosen from: the simulator of the experiments in
this folder that need its speed (compensated_excitation.py: 21 runs of 6000 s in about
14 min). It is the BlueROV2-only part of what was tools/explore_bluerov2_study.py; that
script's reports and gain search are now commands for any model, on Drake runs:
``fdi-drake convergence RUN_DIR`` (the error up to scale over time and per block, the
fault response, the motion's range, `--latch`) and ``fdi-drake explore-gains``.
"""

import sys
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from fdi_drake.fdi.convergence import scaled_error  # noqa: E402,F401  (the experiments')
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


def roll_pitch(quaternions):
    w, x, y, z = quaternions.T
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1, 1))
    return np.degrees(roll), np.degrees(pitch)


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
