"""One isolator evaluation: the settling gate, then QS-FI (or another method).

Shared by the QsFiIsolator system and by `replay`, which re-runs the isolator on a run's
logs with another method, so a campaign compares methods on one simulation.
"""

import math
from dataclasses import dataclass

import numpy as np

from . import isolation
from .detection import LAST_VELOCITY_EXCEED as _LAST_EXCEED
from .settling import is_settled


@dataclass(frozen=True)
class IsolatorSettings:
    method: str = "exhaustive"
    eps: float = 0.05
    k_max: int = 5
    period: float = 10.0
    rel_tol: float = 0.2
    zero_floor: float = 0.1
    gate: bool = False
    gate_window: float = 50.0
    gate_rate_tol: float = 1e-3

    @classmethod
    def from_scenario(cls, iso, **overrides):
        """Settings from a scenario's `isolation` section."""
        values = dict(method=iso.method, eps=iso.eps, k_max=iso.k_max, period=iso.period,
                      rel_tol=iso.rel_tol, zero_floor=iso.zero_floor, gate=iso.gate,
                      gate_window=iso.gate_window, gate_rate_tol=iso.gate_rate_tol)
        values.update(overrides)
        return cls(**values)

    @property
    def history_length(self):
        """How many past evaluations the gate keeps to look one window back."""
        return max(1, math.ceil(self.gate_window / self.period - 1e-9))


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
    history = settings.history_length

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
