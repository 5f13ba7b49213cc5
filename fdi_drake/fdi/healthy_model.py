"""A vehicle's identified healthy model, and the false-alarm rate its healthy logs show.

**The identified nominal.** On healthy data NS-AID converges to the vehicle's own
parameters, but only up to scale: W theta = 0 is unchanged by theta -> c theta, so each
log's estimate has a scale of its own (the estimator's start and its adaptation fix it,
not the data). Each log gives the mean of its estimate over the armed part (from
``detection.arm_time``, when the estimator is deemed converged; the mean smooths the
noise's wander), brought to the scale where the model's first ``scale_indices``
parameter (a mass, always non-zero and well excited) equals the scenario's nominal value
of it; the logs' estimates are then combined entry by entry with the median (one
wandering log moves it less than a mean). A model with a second free scale (the 3-DOF's
pitch block, ``Uuv3Dof.pitch_only``) keeps the ratio the estimator found between its
blocks: the relative method fits one scale between the estimate and the nominal, so the
nominal must have the estimate's ratios, as a latched nominal has. The scenario
nominal's exact zeros stay zero (structural: a thruster's missing force components; the
latched nominal of ``systems.isolator`` does the same), so the isolator judges them by
their zero floors as before.

**What healthy data can show about false alarms.** Alarms on healthy operation are
rare events, Poisson with some rate lambda per hour; in T armed hours with k alarms the
one-sided upper confidence bound on lambda at confidence c is the rate whose chance of
at most k alarms is 1 - c. With k = 0 (a calibrated threshold is above every value the
calibration data reached, so it raises no alarm on them) that is exp(-lambda T) = 1 - c,
lambda = -ln(1 - c) / T: at 95 % 3.0 / T, the "rule of three". Any target below that is
not shown by the data, only extrapolated from them (the Gumbel fit of
``fdi_drake.app.calibration``): 3 h of logs support 1 false alarm per hour, not 0.01.
"""

import math

import numpy as np

__all__ = ["CONFIDENCE", "SETTLED_FACTOR", "SETTLED_FLOOR", "armed_mean", "identified_nominal",
           "settled_time", "supported_false_alarm_rate", "to_common_scale"]

#: Confidence of the supported false-alarm rate (the rule of three's 95 %).
CONFIDENCE = 0.95

#: `settled_time`: the estimate has settled once its direction stays within this many
#: times its late wander of the converged direction,
SETTLED_FACTOR = 2.0
#: or within this distance, whichever is larger: a noise-free estimate converges on for
#: ever (the paper's study: 3 % off the converged direction at its 600 s arm time, 0.2 %
#: at 1200 s), and 5 % is below the tightest calibrated isolation tolerance.
SETTLED_FLOOR = 0.05


def armed_mean(times, theta_hat, start):
    """The mean estimate over the samples at or after `start` (s); ValueError when there
    is none, or when one of them is not finite (an estimator that diverged)."""
    times = np.asarray(times, dtype=float)
    theta_hat = np.asarray(theta_hat, dtype=float).reshape(len(times), -1)
    armed = theta_hat[times >= start]
    if not len(armed):
        raise ValueError(f"no estimate at or after {start:g} s")
    if not np.isfinite(armed).all():
        raise ValueError(f"the estimate is not finite after {start:g} s")
    return armed.mean(axis=0)


def settled_time(times, theta_hat, late_fraction=0.5, factor=SETTLED_FACTOR,
                 floor=SETTLED_FLOOR):
    """When a healthy log's estimate has settled, a check on ``detection.arm_time``: an
    alarm-free arming needs the estimator converged, and convergence shows on the
    estimate alone. Its direction u = theta_hat / |theta_hat| is compared with the
    converged one (the direction of the mean over the last `late_fraction` of the log;
    directions, since W theta = 0 leaves the scale free); the late part's largest
    distance is the wander that stays; the estimate has settled at the first sample from
    which the distance stays within `factor` times that wander, or within `floor`.
    Returns (that time, the wander). ValueError for a log without a finite late estimate."""
    times = np.asarray(times, dtype=float)
    theta_hat = np.asarray(theta_hat, dtype=float).reshape(len(times), -1)
    if not 0.0 < late_fraction < 1.0:
        raise ValueError(f"late_fraction must be in (0, 1), got {late_fraction!r}")
    late = times >= times[0] + (1.0 - late_fraction) * (times[-1] - times[0])
    norms = np.linalg.norm(theta_hat, axis=1)
    if not (np.isfinite(theta_hat[late]).all() and (norms[late] > 0.0).all()):
        raise ValueError("the estimate is not finite and non-zero in the log's late part")
    converged = theta_hat[late].mean(axis=0)
    converged = converged / np.linalg.norm(converged)
    with np.errstate(invalid="ignore", divide="ignore"):
        distance = np.linalg.norm(theta_hat / norms[:, None] - converged, axis=1)
    wander = float(distance[late].max())
    outside = ~(distance <= max(factor * wander, floor))  # NaN (a zero estimate) counts as outside
    if not outside.any():
        return float(times[0]), wander
    return float(times[min(np.flatnonzero(outside)[-1] + 1, len(times) - 1)]), wander


def to_common_scale(theta, reference, scale_index):
    """`theta` times the factor that makes its entry `scale_index` equal `reference`'s,
    with `reference`'s exact zeros set to zero. ValueError when either entry is 0 or not
    finite (no scale can be fixed by it)."""
    theta = np.asarray(theta, dtype=float)
    reference = np.asarray(reference, dtype=float)
    if theta.shape != reference.shape:
        raise ValueError(f"estimate of {theta.shape[0]} parameters, nominal of "
                         f"{reference.shape[0]}")
    fixed, own = reference[scale_index], theta[scale_index]
    if fixed == 0.0 or not math.isfinite(fixed):
        raise ValueError(f"the nominal's parameter {scale_index} is {fixed:g}: it cannot fix "
                         "the scale")
    if own == 0.0 or not math.isfinite(own):
        raise ValueError(f"the estimate's parameter {scale_index} is {own:g}: it cannot be "
                         "brought to the nominal's scale")
    return np.where(reference != 0.0, theta * (fixed / own), 0.0)


def identified_nominal(estimates, reference, scale_index):
    """The healthy model from the logs' estimates (one row per log, e.g. their
    `armed_mean`): each brought to the reference's scale (`to_common_scale`), then the
    median per parameter. Returns (nominal, the scaled estimates)."""
    estimates = np.atleast_2d(np.asarray(estimates, dtype=float))
    if not len(estimates):
        raise ValueError("no estimate to identify the nominal from")
    scaled = np.array([to_common_scale(e, reference, scale_index) for e in estimates])
    return np.median(scaled, axis=0), scaled


def supported_false_alarm_rate(armed_hours, confidence=CONFIDENCE):
    """The lowest false-alarm rate (per hour) that `armed_hours` of healthy data without
    an alarm show at `confidence`: -ln(1 - confidence) / T (3.0 / T at 95 %)."""
    if not armed_hours > 0.0:
        raise ValueError(f"armed hours must be > 0, got {armed_hours!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    return -math.log1p(-confidence) / armed_hours
