"""Thresholds for a false-alarm rate from block maxima (``fdi-drake calibrate``; the why
is in ``fdi_drake.app.calibration``'s docstring): a Gumbel law fitted to the maxima and
extrapolated to the rate, at least MARGIN x the largest value seen; and for a CUSUM too
seldom above 0 for that fit, the same at a lowered drift, which bounds it."""

import math

import numpy as np

from .detection import cusum_signal

MARGIN = 1.2  # the threshold is at least this x the largest calibration value
SPARSE_STEPS = 12  # bisection steps on a sparse CUSUM's drift factor (to 2.4e-4)
SPARSE_POSITIVE = 0.75  # the share of block maxima above 0 at the lowered drift
_EULER_GAMMA = 0.5772156649015329


def gumbel_fit(maxima):
    """(location mu, scale beta) of a Gumbel law by the method of moments."""
    maxima = np.asarray(maxima, dtype=float)
    beta = math.sqrt(6.0) * float(np.std(maxima, ddof=1)) / math.pi
    return float(np.mean(maxima)) - _EULER_GAMMA * beta, beta


def rate_threshold(block_maxima, block_s, false_alarms_per_hour):
    """The level whose hourly maximum exceeds it with probability false_alarms_per_hour,
    from a Gumbel fit to maxima over blocks of `block_s` s."""
    mu, beta = gumbel_fit(block_maxima)
    mu_hour = mu + beta * math.log(3600.0 / block_s)
    return mu_hour - beta * math.log(-math.log1p(-false_alarms_per_hour))


def sparse_cusum(block_maxima) -> bool:
    """A CUSUM too rarely above 0 for a Gumbel fit of its own maxima: some, but fewer than
    half, of its block maxima are above 0 (a law with most of its mass at 0 is not
    Gumbel). Its level then comes from a lower drift (`sparse_threshold`)."""
    maxima = np.asarray(block_maxima, dtype=float)
    return 0 < int(np.sum(maxima > 0.0)) < 0.5 * maxima.size


def lower_drift_block_maxima(streams, drifts, factor):
    """Block maxima of the CUSUM signal with every drift times `factor`, over runs given
    as [(armed z: samples x streams, block index per sample, blocks)] (`cusum_signal`)."""
    maxima = []
    for z, block_index, blocks in streams:
        values = cusum_signal(z, drifts * factor)
        maxima += [float(values[block_index == b].max()) for b in range(blocks)
                   if np.any(block_index == b)]
    return maxima


def sparse_threshold(streams, drifts, largest, block_s, false_alarms_per_hour):
    """(threshold, its source, the drift factor, the block maxima there) of a sparse CUSUM (`sparse_cusum`): the
    level the Gumbel fit gives at the rate for the same CUSUM with its drifts lowered
    by the largest factor (bisection, SPARSE_STEPS) at which at least SPARSE_POSITIVE of
    the block maxima are above 0, at least MARGIN x the largest value seen. On the same z a CUSUM
    with a lower drift is never below (by induction on g = max(0, g + z - d)), so that
    level bounds this one's from above: conservative, and it prices excursions that
    build over several samples, which a fit to the few excursions seen cannot (the real
    BlueROV2's logs: 5 in 5 h, up to 2.7; evaluation seeds then had excursions of 5.2
    to 17)."""
    low, high = 0.0, 1.0   # at 0 (z > 0) every block maximum is above 0; at 1 too few are
    for _ in range(SPARSE_STEPS):
        middle = 0.5 * (low + high)
        maxima = np.asarray(lower_drift_block_maxima(streams, drifts, middle))
        enough = np.mean(maxima > 0.0) >= SPARSE_POSITIVE
        low, high = (middle, high) if enough else (low, middle)
    lowered = lower_drift_block_maxima(streams, drifts, low)
    fitted = rate_threshold(lowered, block_s, false_alarms_per_hour)
    threshold, source = signal_threshold(fitted, largest)
    source = f"gumbel fit at drift x {low:.3g}" if source == "gumbel fit" else source
    return threshold, source, low, lowered


def signal_threshold(fitted, largest):
    """(threshold, its source): the Gumbel fit's level for the rate (`fitted`,
    `rate_threshold`), at least MARGIN x the largest value seen (`largest`)."""
    if fitted >= MARGIN * largest:
        return fitted, "gumbel fit"
    return MARGIN * largest, f"{MARGIN:g} x largest"
