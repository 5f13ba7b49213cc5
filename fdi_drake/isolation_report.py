"""One isolator evaluation: the settling gate, then QS-FI (or another method).

Shared by the QsFiIsolator system and by `replay`, which re-runs the isolator on a run's
logs with other settings, so a campaign compares methods on one simulation. `settings` is
a scenario's ``isolation`` section (``fdi_drake.scenario.Isolation``) or any object with
its fields (method, eps, k_max, period, rel_tol, zero_floor, gate, gate_window,
gate_rate_tol).
"""

import math

import numpy as np

from . import isolation
from .detection import LAST_VELOCITY_EXCEED as _LAST_EXCEED
from .settling import is_settled


def history_length(settings):
    """How many past evaluations the gate keeps to look one window back."""
    return max(1, math.ceil(settings.gate_window / settings.period - 1e-9))


def evaluate(settings, t, theta_hat, theta_nominal, theta_window_ago, last_velocity_exceed_time):
    """The isolator's report at time t: undecided while the gate (if on) says the estimator
    is not settled or the nominal is not known yet (NaN), else `isolation.isolate`."""
    n = len(theta_hat)
    if settings.gate and not is_settled(t, last_velocity_exceed_time, theta_hat,
                                        theta_window_ago, settings.gate_window,
                                        settings.gate_rate_tol):
        return isolation.undecided(n)
    if np.isnan(theta_nominal[0]):
        return isolation.undecided(n)
    return isolation.isolate(theta_nominal, theta_hat, method=settings.method, eps=settings.eps,
                             k_max=settings.k_max, rel_tol=settings.rel_tol,
                             zero_floor=settings.zero_floor)


def replay(settings, logs):
    """Re-run the isolator on logged signals: [(t, IsolationResult)] at the evaluation
    times of the logged ``isolation`` report. The estimate, the nominal and the detection
    state are read at each evaluation time, as the isolator system read them."""
    t_theta, theta_hat = logs["theta_hat"]
    t_nominal, nominal = logs["theta_nominal"]
    t_det, detection = logs["detection"]
    _, report = logs["isolation"]
    times = np.unique(report[np.isfinite(report[:, 0]), 0])
    history = history_length(settings)

    def at(ts, values, t):
        # The log sample at an evaluation time precedes that time's discrete updates.
        return values[min(np.searchsorted(ts, t - 1e-9), len(ts) - 1)]

    results = []
    for j, t in enumerate(times):
        before = times[j - history] if j >= history else None
        results.append((float(t), evaluate(
            settings, t, at(t_theta, theta_hat, t), at(t_nominal, nominal, t),
            None if before is None else at(t_theta, theta_hat, before),
            at(t_det, detection, t)[_LAST_EXCEED])))
    return results
