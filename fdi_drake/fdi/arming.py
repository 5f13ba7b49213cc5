"""When to arm the detector, chosen from healthy logs: once NS-AID's convergence no
longer shows in the detection statistics.

Until the estimator has converged its velocity error is larger than it will be for the
rest of a log, and a threshold taken over that stretch is set by the transient, whose
size varies from log to log far more than the settled statistic does. On the real 3-DOF
(``scenarios/paper_3dof_real.yaml``, armed at 600 s) the velocity-error CUSUM's largest
value on the 12 calibration logs came in the first 100 s after arming (44.6), an
evaluation seed reached 72 at 687 s, and no log exceeded 17.1 once every estimate had
settled: three of the five false alarms in 20 fault-free hours came 24-87 s after arming.

The *settled part* of every log starts at the latest time any log's estimate settled
(``fdi.healthy_model.settled_time``), rounded up to the candidates' step. The arm time is
the earliest candidate (from the scenario's arm time on, every `step` s) from which, on
every log, each statistic restarted there (as the detector restarts it at arming) stays
within `margin` times the largest value any log shows in its settled part: the level the
settled part alone gives a threshold (``app.calibration.MARGIN``, 1.2), so the stretch
before it sets no threshold of its own. Without the margin a stretch of settled noise
would fail by chance, its largest value as likely as any to be the logs' largest (a
700 s stretch before 2100 s settled ones: one time in four). The settled part's start
when no candidate passes. The thresholds are then calibrated from that arm time on.

*Below the thresholds in use* (`quiet_from`, the fault-free pilot run of
``detection.arm_time: auto``, ``app.arm_pilot``): the earliest candidate from which each
statistic, restarted there, stays within its threshold over `margin` to the log's end.
A first run has no calibrated level to compare with, and a statistic on exact data has
no settled level at all: on the 4-DOF example it decays from 0.40 to 0.001 over 3000 s
without levelling off, while the estimate's direction is within ``settled_time``'s
floor from 200 s; the alarms of an arming at 100 s (at 100 s and 497 s) are the
convergence against the scenario's thresholds, and that is what the arm time must wait
out.

Plain numpy: the statistic is computed by a function the caller gives
(``detection.replay_statistic`` on a log's residuals).
"""

import math
from typing import NamedTuple

import numpy as np

__all__ = ["ArmTimeChoice", "arm_time_from_logs", "quiet_from", "settled_start"]


def settled_start(settled_times, step):
    """The latest of `settled_times` (s, one per log) rounded up to a multiple of `step`."""
    if not settled_times:
        raise ValueError("no log's estimate settled: the arm time cannot be chosen")
    return step * math.ceil(max(settled_times) / step)


class ArmTimeChoice(NamedTuple):
    """The choice and what it rests on: per signal the largest value in the logs' settled
    part, the margin on it, and per candidate tried the largest value from it to
    `settled_from` over the logs ({time: [per signal]})."""

    arm_time: float
    settled_from: float
    settled_largest: list
    margin: float
    candidates: dict


def arm_time_from_logs(statistic_of, logs, earliest, settled_from, step, margin):
    """The :class:`ArmTimeChoice` for `logs` (opaque items), where
    ``statistic_of(log, arm_time)`` returns (times (samples,), values (samples, signals)) of
    the statistics restarted at `arm_time`. Candidates run from `earliest` to before
    `settled_from` every `step` s; a candidate passes when every value from it stays
    within `margin` x the settled part's largest; none passing, `settled_from`. An
    `earliest` at or after `settled_from` is itself the choice (the estimates settled
    before it: nothing earlier is allowed). ValueError when no log has a sample at or
    after `settled_from` (nothing is settled to compare with)."""
    if step <= 0.0:
        raise ValueError(f"step must be > 0, got {step!r}")
    if margin < 1.0:
        raise ValueError(f"margin must be >= 1, got {margin!r}")
    settled_largest = None
    for log in logs:
        times, values = statistic_of(log, settled_from)
        late = np.asarray(times) >= settled_from
        if late.any():
            largest = np.asarray(values)[late].max(axis=0)
            settled_largest = largest if settled_largest is None \
                else np.maximum(settled_largest, largest)
    if settled_largest is None:
        raise ValueError(f"no log reaches {settled_from:g} s, where every estimate has "
                         "settled: give longer logs")
    candidates, chosen = {}, None
    for candidate in np.arange(earliest, settled_from, step):
        largest = np.full(len(settled_largest), -np.inf)
        for log in logs:
            times, values = statistic_of(log, float(candidate))
            times = np.asarray(times)
            stretch = (times >= candidate) & (times < settled_from)
            if stretch.any():
                largest = np.maximum(largest, np.asarray(values)[stretch].max(axis=0))
        candidates[float(candidate)] = [float(x) for x in largest]
        if np.all(largest <= margin * settled_largest):
            chosen = float(candidate)
            break
    if chosen is None:
        chosen = float(max(settled_from, earliest))
    return ArmTimeChoice(arm_time=chosen,
                         settled_from=float(settled_from),
                         settled_largest=[float(x) for x in settled_largest],
                         margin=float(margin), candidates=candidates)


def quiet_from(statistic_of, logs, thresholds, earliest, latest, step, margin):
    """(the earliest candidate from which, on every one of `logs`, each statistic
    restarted there stays at or below its threshold / `margin` to the log's end, or None;
    per candidate tried the largest value from it over the logs {time: [per signal]}).
    Candidates run from `earliest` to before `latest` every `step` s; ``statistic_of(log,
    arm_time)`` is as for `arm_time_from_logs`; `thresholds` one per signal."""
    if step <= 0.0:
        raise ValueError(f"step must be > 0, got {step!r}")
    if margin < 1.0:
        raise ValueError(f"margin must be >= 1, got {margin!r}")
    limits = np.asarray(thresholds, dtype=float) / margin
    tried = {}
    for candidate in np.arange(earliest, latest, step):
        largest = np.full(len(limits), -np.inf)
        for log in logs:
            times, values = statistic_of(log, float(candidate))
            after = np.asarray(times) >= candidate
            if after.any():
                largest = np.maximum(largest, np.asarray(values)[after].max(axis=0))
        tried[float(candidate)] = [float(x) for x in largest]
        if np.all(largest <= limits):
            return float(candidate), tried
    return None, tried
