"""The thrusters' lag from healthy logs: the told lag under which NS-AID tracks best.

Why (issue 16): a lag the FDI is told wrong (``actuator.time_constant``; in
scenarios/paper_3dof_real.yaml 0.18 s, the plant's 0.15 s) is a model error the adaptive
law absorbs into other parameters, by an amount that depends on the motion. A fault
changes the motion, so it moves the estimates of parameters it did not touch: after
thruster 1 loses half its thrust, a32 and d1_33 leave their tolerances on every seed and
stay out (docs/plant-mismatch.md). Told the right lag, they do not move.

The lag shows in the healthy logs: a told lag e s off leaves a thrust error of about
e x d(thrust)/dt that no parameter follows, so NS-AID's velocity error dv grows with e.
Near the plant's lag tau_0 each channel's mean square is sigma_c^2 + k_c^2 (tau - tau_0)^2
(sensor noise plus the lag error): quadratic in the told lag tau. Replay the logs with a
few candidate lags (`fdi-drake identify-lag`, ``fdi_drake.app.lag_identification``), make each channel unit-free by
dividing by its smallest mean square over the candidates, sum the channels, and take the
vertex of the parabola through the least sum and its two neighbours.
"""

import numpy as np

__all__ = ["identified_lag", "lag_scores", "velocity_error_power"]


def velocity_error_power(times, dv, start_time) -> np.ndarray:
    """Mean square of each channel of the velocity error `dv` (samples, channels) over the
    samples at `times` >= `start_time` (the armed part of a log)."""
    times = np.asarray(times, dtype=float)
    dv = np.asarray(dv, dtype=float)
    if dv.ndim != 2 or dv.shape[0] != times.shape[0]:
        raise ValueError(f"dv must be (samples, channels) with one row per time, got "
                         f"{dv.shape} for {times.shape[0]} times")
    kept = times >= start_time
    if not kept.any():
        raise ValueError(f"no sample at or after start_time {start_time:g} s")
    return np.mean(dv[kept] ** 2, axis=0)


def lag_scores(powers) -> np.ndarray:
    """Per candidate lag, the sum over channels of its mean square divided by the channel's
    smallest over the candidates (`powers`: (candidates, channels), positive): unit-free,
    each channel's best candidate scores 1 on it."""
    powers = np.asarray(powers, dtype=float)
    if powers.ndim != 2 or not np.all(np.isfinite(powers)) or np.any(powers <= 0.0):
        raise ValueError("powers must be a (candidates, channels) array of finite "
                         "positive mean squares")
    return np.sum(powers / powers.min(axis=0), axis=1)


def identified_lag(lags, powers) -> float:
    """The lag (s) at the vertex of the parabola through the candidate with the least
    `lag_scores` and its two neighbours. `lags`: increasing candidates (at least 3);
    `powers`: (candidates, channels) mean squares of dv replayed with each. ValueError
    when the least score is at the smallest or largest candidate (the minimum may lie
    beyond: scan further). The least score is then below its left neighbour's and not
    above its right one's, so the parabola has a minimum between them."""
    lags = np.asarray(lags, dtype=float)
    if lags.ndim != 1 or lags.size < 3 or not np.all(np.isfinite(lags)) \
            or np.any(np.diff(lags) <= 0.0):
        raise ValueError("lags must be at least 3 finite candidates in increasing order")
    scores = lag_scores(powers)
    if scores.size != lags.size:
        raise ValueError(f"powers has {scores.size} rows for {lags.size} lags")
    i = int(np.argmin(scores))
    if i in (0, lags.size - 1):
        edge = "smallest" if i == 0 else "largest"
        raise ValueError(f"the least velocity error is at the {edge} lag scanned "
                         f"({lags[i]:g} s): scan beyond it")
    x, y = lags[i - 1:i + 2], scores[i - 1:i + 2]
    # Divided differences: y = y0 + d01 (t - x0) + d012 (t - x0)(t - x1).
    d01, d12 = (y[1] - y[0]) / (x[1] - x[0]), (y[2] - y[1]) / (x[2] - x[1])
    curvature = (d12 - d01) / (x[2] - x[0])                 # > 0: d01 < 0 <= d12
    return float(0.5 * (x[0] + x[1]) - d01 / (2.0 * curvature))
