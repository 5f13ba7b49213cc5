"""MB-FD alarm logic: fault signals against thresholds, with arming and a hold time.

After `arm_time` (the estimator's initial convergence) a signal above its threshold
raises its alarm: an onset. The alarm ends once the signal has stayed under the threshold
for `hold_time` s, so a signal that oscillates about its threshold (||dv|| while NS-AID
re-converges) makes one onset, not one per oscillation.
"""

import math
from dataclasses import dataclass

import numpy as np

#: Entries of the detection state (the detector's ``detection`` output).
DETECTION_FIELDS = ("armed", "velocity_alarm", "nominal_alarm", "velocity_onset_time",
                    "nominal_onset_time", "last_velocity_exceed_time",
                    "last_nominal_exceed_time")
_ARMED, _V_ALARM, _N_ALARM, _V_ONSET, _N_ONSET, _V_LAST, _N_LAST = range(len(DETECTION_FIELDS))
INITIAL_DETECTION = (0.0, 0.0, 0.0, math.nan, math.nan, -math.inf, -math.inf)
LAST_VELOCITY_EXCEED = _V_LAST


def update_detection(d, t, signals, thresholds, arm_time, hold_time):
    """Advance the detection state `d` (a mutable sequence, DETECTION_FIELDS) by one
    sample at time t of signals = (||dv||, ||dv_nominal||)."""
    armed = t >= arm_time
    d[_ARMED] = float(armed)
    channels = ((_V_ALARM, _V_ONSET, _V_LAST), (_N_ALARM, _N_ONSET, _N_LAST))
    for (alarm, onset, last), signal, threshold in zip(channels, signals, thresholds):
        if signal > threshold:
            d[last] = t
            if armed and not d[alarm]:
                d[alarm], d[onset] = 1.0, t
        elif d[alarm] and t - d[last] >= hold_time:
            d[alarm] = 0.0
    return d


# --------------------------------------------------------------------------- statistics
#
# What is thresholded. `instantaneous` is the paper's: ||dv|| and ||dv_nominal|| at each
# sample. Under sensor noise those exceed any useful threshold now and then, so `rms` and
# `cusum` accumulate evidence over time, on a per-channel normalised residual
# z = sum_i (r_i / s_i)^2 (s_i: the channel's noise level, from `fdi-drake calibrate`;
# with s_i = the channel's noise RMS, z has mean 3 on noise alone). Normalising matters:
# the pitch-rate channel's noise is a third of the others', so a fault showing in it
# would drown in a plain norm.

#: Choices of ``detection.statistic`` (mirrored in ``fdi_drake.scenario``).
STATISTICS = ("instantaneous", "rms", "cusum")
NUM_SIGNALS = 2  # velocity error (dv), nominal-model error (dv_nominal)


@dataclass(frozen=True)
class Statistic:
    """How the two residuals become the two thresholded signals.

    kind: one of STATISTICS. window_samples: the rms window, in detector samples.
    scales: per signal, the per-channel noise levels s_i (rms, cusum).
    cusum_drift: subtracted from z at every sample (above z's mean on noise, so the
    CUSUM drains back to 0). cusum_cap: the CUSUM is held at most cusum_cap x its
    threshold, so after a long alarm (a re-converging estimator) it falls back under
    the threshold within a bounded time and a later fault raises a new onset.
    """

    kind: str = "instantaneous"
    window_samples: int = 50
    scales: tuple = ((1.0, 1.0, 1.0), (1.0, 1.0, 1.0))
    thresholds: tuple = (math.inf, math.inf)
    cusum_drift: float = 18.0
    cusum_cap: float = 2.0

    @classmethod
    def from_settings(cls, detection, sample_period):
        """From a scenario's detection section (``fdi_drake.scenario.Detection``)."""
        return cls(
            kind=detection.statistic,
            window_samples=max(1, round(detection.window / sample_period)),
            scales=(tuple(float(x) for x in detection.velocity_error_scale),
                    tuple(float(x) for x in detection.nominal_error_scale)),
            thresholds=(float(detection.velocity_error_threshold),
                        float(detection.nominal_error_threshold)),
            cusum_drift=float(detection.cusum_drift),
            cusum_cap=float(detection.cusum_cap))


def normalised_square(residual, scale):
    """z = sum_i (r_i / s_i)^2."""
    return sum((r / s) * (r / s) for r, s in zip(residual, scale))


def initial_statistic_state(statistic):
    """The statistic's memory: rms [next slot, samples seen, ring buffer of z per signal];
    cusum [g per signal]; instantaneous none."""
    if statistic.kind == "rms":
        return [0.0, 0.0] + [0.0] * (NUM_SIGNALS * statistic.window_samples)
    if statistic.kind == "cusum":
        return [0.0] * NUM_SIGNALS
    return []


def statistic_values(statistic, state, residuals):
    """The two signals at a sample whose residuals are (dv, dv_nominal), given the
    memory `state` of the samples before; `state` is not changed."""
    if statistic.kind == "instantaneous":
        return tuple(math.sqrt(normalised_square(r, (1.0, 1.0, 1.0))) for r in residuals)
    z = [normalised_square(r, s) for r, s in zip(residuals, statistic.scales)]
    if statistic.kind == "cusum":
        return tuple(min(max(0.0, g + zj - statistic.cusum_drift), statistic.cusum_cap * h)
                     for g, zj, h in zip(state, z, statistic.thresholds))
    n = statistic.window_samples
    slot, seen = int(state[0]), int(state[1])
    values = []
    for j, zj in enumerate(z):
        buffer = state[2 + j * n: 2 + (j + 1) * n]
        total = sum(buffer) + zj - (buffer[slot] if seen >= n else 0.0)
        values.append(math.sqrt(max(total, 0.0) / min(seen + 1, n)))
    return tuple(values)


def advance_statistic(statistic, state, residuals):
    """statistic_values, and `state` (a mutable sequence) moved on by that sample."""
    values = statistic_values(statistic, state, residuals)
    if statistic.kind == "cusum":
        state[:] = values
    elif statistic.kind == "rms":
        n = statistic.window_samples
        slot = int(state[0])
        for j, r in enumerate(residuals):
            state[2 + j * n + slot] = normalised_square(r, statistic.scales[j])
        state[0] = float((slot + 1) % n)
        state[1] = float(min(int(state[1]) + 1, n))
    return values


def restarts_at_arming(statistic):
    """The CUSUM forgets at arming what it summed during the initial convergence (not
    evidence of a fault, and it would take long to drain); a window needs no restart."""
    return statistic.kind == "cusum"


def replay_statistic(statistic, times, dv, dv_nominal, arm_time):
    """The signals over a log, as the detector computes them: `times` (one per detector
    sample, from the start), dv and dv_nominal (samples x 3) -> (samples x 2)."""
    state = initial_statistic_state(statistic)
    restart = restarts_at_arming(statistic)
    armed = False
    out = np.empty((len(dv), NUM_SIGNALS))
    for i, (t, *residuals) in enumerate(zip(np.asarray(times).tolist(),
                                            np.asarray(dv).tolist(),
                                            np.asarray(dv_nominal).tolist())):
        if restart and not armed and t >= arm_time:
            state = initial_statistic_state(statistic)
        armed = t >= arm_time
        out[i] = advance_statistic(statistic, state, residuals)
    return out


def detector_samples(sampled_residuals_log):
    """(sample times, dv, dv_nominal) of the detector's samples, from its logged
    ``sampled_residuals`` (times, rows): the row logged at t holds the sample taken one
    log period before (the first row, before any sample, is dropped)."""
    times, rows = sampled_residuals_log
    rows = np.asarray(rows)
    return np.asarray(times)[:-1], rows[1:, :3], rows[1:, 3:]
