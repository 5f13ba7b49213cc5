"""The settling gate: is the estimator settled enough for its estimate to be isolated?

An estimate is only worth isolating once NS-AID has re-converged: ||dv|| has stayed
under its detection threshold, and no new detection onset was raised, for a whole window and the direction of theta_hat (the
estimate is defined up to scale) has stopped moving. Until then isolation says
"undecided". (Paper Sec. V-C suggests this: its false isolations all fall in the
convergence transients.)
"""

import numpy as np


def unit(theta):
    norm = float(np.linalg.norm(theta))
    return theta / norm if norm > 0.0 else np.zeros_like(theta)


def direction_rate(theta_now, theta_before, elapsed):
    """Mean rate of change of theta_hat's direction, ||u_now - u_before|| / elapsed (1/s)."""
    return float(np.linalg.norm(unit(theta_now) - unit(theta_before))) / elapsed


def quiet_long_enough(quiet, window, settle_time=0.0):
    """The gate's detector test: quiet (s since the detector was last unsettled; a number
    or an array) for the window, and for `settle_time` if that is longer."""
    return quiet >= max(window, settle_time)


def is_settled(t, last_unsettled_time, theta_now, theta_window_ago, window, rate_tol,
               settle_time=0.0):
    """True when the detector has seen nothing unsettled (``detection.last_unsettled_time``:
    ||dv|| over its threshold, or a new onset) for `window` s, and for `settle_time` s if
    that is longer, and theta_hat's direction moved at less than `rate_tol` per second over
    the window. (`settle_time`: after a fault, parameters that did not change drift with
    the re-converging ones for a long time at rates the direction test cannot tell from
    convergence; see fdi_drake.fdi.other_fault_calibration.)"""
    if not quiet_long_enough(t - last_unsettled_time, window, settle_time) \
            or theta_window_ago is None:
        return False
    return direction_rate(theta_now, theta_window_ago, window) < rate_tol
