"""MB-FD alarm logic: fault signals against thresholds, with arming and a hold time.

After `arm_time` (the estimator's initial convergence) a signal above its threshold
raises its alarm: an onset. The alarm ends once the signal has stayed under the threshold
for `hold_time` s, so a signal that oscillates about its threshold (||dv|| while NS-AID
re-converges) makes one onset, not one per oscillation.

What is thresholded is a statistic of the residuals (``detection.statistic``, below):
the instantaneous norms (the paper's), or under sensor noise their windowed RMS or a
CUSUM, on per-channel normalised residuals.
"""

import math
from dataclasses import dataclass

import numba
import numpy as np

#: Entries of the detection state (the detector's ``detection`` output).
DETECTION_FIELDS = ("armed", "velocity_alarm", "nominal_alarm", "velocity_onset_time",
                    "nominal_onset_time", "last_velocity_exceed_time",
                    "last_nominal_exceed_time", "nominal_channels_alarmed")
(_ARMED, _V_ALARM, _N_ALARM, _V_ONSET, _N_ONSET, _V_LAST, _N_LAST,
 _N_CHANNELS) = range(len(DETECTION_FIELDS))
INITIAL_DETECTION = (0.0, 0.0, 0.0, math.nan, math.nan, -math.inf, -math.inf, 0.0)
LAST_VELOCITY_EXCEED = _V_LAST


def ever_detected(d) -> bool:
    """Whether the detector has raised an onset (either signal) since it armed."""
    return not (math.isnan(d[_V_ONSET]) and math.isnan(d[_N_ONSET]))


def last_unsettled_time(d) -> float:
    """The last time the detector saw the estimator unsettled: its velocity statistic
    above threshold, or any onset (a new nominal-error channel included). A fault seen by
    the nominal model alone leaves ||dv|| quiet for a while, yet NS-AID starts to move."""
    times = [d[_V_LAST], d[_V_ONSET], d[_N_ONSET]]
    return max(t for t in times if not math.isnan(t)) if any(
        not math.isnan(t) for t in times) else -math.inf


def is_armed(d) -> bool:
    """Whether the detector has armed (``detection.arm_time`` reached)."""
    return bool(d[_ARMED])


def alarm_on(d) -> bool:
    """Is either alarm (velocity or nominal error) on in the detection state `d`?"""
    return bool(d[_V_ALARM] or d[_N_ALARM])


def update_detection(d, t, signals, thresholds, arm_time, hold_time, nominal_channels=None):
    """Advance the detection state `d` (a mutable sequence, DETECTION_FIELDS) by one
    sample at time t of signals = (||dv||, ||dv_nominal||) or their statistics.

    nominal_channels: the nominal signal's per-channel values (their max is signals[1]),
    from a statistic with memory. A channel that exceeds the threshold while the alarm is
    already on for others is a new onset: a later fault shows where an earlier one did
    not (the drag fault in heave, after the thrust fault in surge and pitch), instead of
    hiding behind the alarm that stays on. ``nominal_channels_alarmed`` is the bitmask of
    the channels seen above the threshold since the alarm's onset.
    """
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
    if nominal_channels is not None:
        if d[_N_ALARM]:
            above = sum(1 << i for i, x in enumerate(nominal_channels) if x > thresholds[1])
            known = int(d[_N_CHANNELS])
            if known and above & ~known:
                d[_N_ONSET] = t
            d[_N_CHANNELS] = float(known | above)
        else:
            d[_N_CHANNELS] = 0.0
    return d


# --------------------------------------------------------------------------- statistics
#
# What is thresholded. `instantaneous` is the paper's: ||dv|| and ||dv_nominal|| at each
# sample. Under sensor noise those exceed any useful threshold now and then, so `rms` and
# `cusum` accumulate evidence over time, on a per-channel normalised residual
# z = sum_i (r_i / s_i)^2 (s_i: the channel's noise level, from `fdi-drake calibrate`;
# with s_i = the channel's noise RMS, z has mean nv on noise alone, 3 for the 3-DOF),
# and for the nominal error on each channel's (r_i / s_i)^2 apart (`num_streams`).
# Normalising matters: the 3-DOF's pitch-rate channel's noise is a third of the others',
# so a fault showing in it would drown in a plain norm.

#: Choices of ``detection.statistic`` (mirrored in ``fdi_drake.config.scenario``).
STATISTICS = ("instantaneous", "rms", "cusum")
NUM_SIGNALS = 2  # velocity error (dv), nominal-model error (dv_nominal)


@dataclass(frozen=True)
class Statistic:
    """How the two residuals become the two thresholded signals.

    kind: one of STATISTICS. window_samples: the rms window, in detector samples.
    scales: per signal, the per-channel noise levels s_i (rms, cusum): one per entry of
    the model's v (the default: three, the 3-DOF's).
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
        """From a scenario's detection section (``fdi_drake.config.scenario.Detection``)."""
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


def num_streams(statistic):
    """The statistic runs on 1 + nv streams (4 for the 3-DOF): the velocity error's z over
    its channels, and the nominal error's channels one by one (their max is the nominal
    signal), so that a fault in a channel the nominal alarm is not yet on for makes a new
    onset."""
    return 1 + len(statistic.scales[1])


def _streams(statistic, residuals):
    dv, dn = residuals
    sv, sn = statistic.scales
    return [normalised_square(dv, sv), *((r / s) * (r / s) for r, s in zip(dn, sn))]


def _drifts_and_caps(statistic):
    """Per stream: the drift (a single channel's z has 1 / nv of the mean of a sum of nv)
    and the cap."""
    d, c = statistic.cusum_drift, statistic.cusum_cap
    h_v, h_n = statistic.thresholds
    nv = len(statistic.scales[0])
    return ((d, c * h_v), *((d / nv, c * h_n),) * len(statistic.scales[1]))


def initial_statistic_state(statistic):
    """The statistic's memory: rms [next slot, samples seen, ring buffer per stream];
    cusum [g per stream]; instantaneous none."""
    if statistic.kind == "rms":
        return [0.0, 0.0] + [0.0] * (num_streams(statistic) * statistic.window_samples)
    if statistic.kind == "cusum":
        return [0.0] * num_streams(statistic)
    return []


def stream_values(statistic, state, residuals):
    """rms, cusum: the stream values (`num_streams`) at a sample whose residuals are (dv,
    dv_nominal), given the memory `state` of the samples before (not changed)."""
    z = _streams(statistic, residuals)
    if statistic.kind == "cusum":
        return [min(max(0.0, g + zj - drift), cap)
                for g, zj, (drift, cap) in zip(state, z, _drifts_and_caps(statistic))]
    n = statistic.window_samples
    slot, seen = int(state[0]), int(state[1])
    values = []
    for j, zj in enumerate(z):
        buffer = state[2 + j * n: 2 + (j + 1) * n]
        total = sum(buffer) + zj - (buffer[slot] if seen >= n else 0.0)
        values.append(math.sqrt(max(total, 0.0) / min(seen + 1, n)))
    return values


def signals_of_streams(streams):
    """(velocity signal, nominal signal = the max of its channels)."""
    return streams[0], max(streams[1:])


def statistic_values(statistic, state, residuals):
    """The two signals at a sample whose residuals are (dv, dv_nominal), given the
    memory `state` of the samples before; `state` is not changed."""
    if statistic.kind == "instantaneous":
        return tuple(math.sqrt(sum(x * x for x in r)) for r in residuals)
    return signals_of_streams(stream_values(statistic, state, residuals))


def advance_streams(statistic, state, residuals):
    """rms, cusum: stream_values, and `state` (a mutable sequence) moved on by that
    sample."""
    values = stream_values(statistic, state, residuals)
    if statistic.kind == "cusum":
        state[:] = values
    else:
        n = statistic.window_samples
        slot = int(state[0])
        for j, zj in enumerate(_streams(statistic, residuals)):
            state[2 + j * n + slot] = zj
        state[0] = float((slot + 1) % n)
        state[1] = float(min(int(state[1]) + 1, n))
    return values


def advance_statistic(statistic, state, residuals):
    """statistic_values, and `state` (a mutable sequence) moved on by that sample."""
    if statistic.kind == "instantaneous":
        return statistic_values(statistic, state, residuals)
    return signals_of_streams(advance_streams(statistic, state, residuals))


def restarts_at_arming(statistic):
    """The CUSUM forgets at arming what it summed during the initial convergence (not
    evidence of a fault, and it would take long to drain); a window needs no restart."""
    return statistic.kind == "cusum"


def replay_statistic(statistic, times, dv, dv_nominal, arm_time):
    """The signals over a log, as the detector computes them: `times` (one per detector
    sample, from the start), dv and dv_nominal (samples x nv) -> (samples x 2)."""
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


def stream_z(statistic, dv, dv_nominal):
    """Per signal, its CUSUM streams' z over a log (samples x streams) and their drifts:
    the velocity error's one z over its channels, drift d; the nominal error's z_j per
    channel, drift d / nv (`_drifts_and_caps`)."""
    sv, sn = statistic.scales
    drifts = np.array([drift for drift, _ in _drifts_and_caps(statistic)])
    z_v = np.sum((np.asarray(dv, float) / np.asarray(sv, float)) ** 2, axis=1)[:, None]
    z_n = (np.asarray(dv_nominal, float) / np.asarray(sn, float)) ** 2
    return ((z_v, drifts[:1]), (z_n, drifts[1:]))


@numba.njit(cache=True)
def cusum_signal(z, drifts):
    """The largest of the uncapped CUSUMs g_j = max(0, g_j + z_j - drift_j) over a log
    from g = 0 (samples x streams -> samples): a signal of `stream_values`, without its
    cap, for drifts of one's choosing."""
    n, k = z.shape
    g, out = np.zeros(k), np.empty(n)
    for i in range(n):
        top = 0.0
        for j in range(k):
            g[j] = max(0.0, g[j] + z[i, j] - drifts[j])
            top = max(top, g[j])
        out[i] = top
    return out


def detector_samples(sampled_residuals_log):
    """(sample times, dv, dv_nominal) of the detector's samples, from its logged
    ``sampled_residuals`` (times, rows): the row logged at t holds the sample taken one
    log period before (the first row, before any sample, is dropped)."""
    times, rows = sampled_residuals_log
    rows = np.asarray(rows)
    nv = rows.shape[1] // 2  # [dv, dv_nominal]
    return np.asarray(times)[:-1], rows[1:, :nv], rows[1:, nv:]


_ONSET_SIGNALS = (("velocity_onset_time", "velocity_error"),
                  ("nominal_onset_time", "nominal_error"))


def detections(detection_log):
    """Onsets [{"time", "signal"}] in time order from the logged ``detection`` output."""
    _, values = detection_log
    onsets = []
    for field, signal in _ONSET_SIGNALS:
        column = values[:, DETECTION_FIELDS.index(field)]
        for t in np.unique(column[np.isfinite(column)]):
            onsets.append({"time": float(t), "signal": signal})
    return sorted(onsets, key=lambda d: (d["time"], d["signal"]))
