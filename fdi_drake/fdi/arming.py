"""When to arm the detector, chosen from healthy logs: once NS-AID's convergence no
longer shows in the detection statistics.

Until the estimator has converged its velocity error is larger than it will be for the
rest of a log, and a threshold taken over that stretch is set by the transient, whose
size varies from log to log far more than the settled statistic does. On the real 3-DOF
(``scenarios/paper_3dof_real.yaml``, armed at 600 s) the velocity-error CUSUM reached
44.6 between 600 and 700 s on the 12 calibration logs and 72 on an evaluation seed,
against at most 17.1 on any of the 12 once every estimate had settled: three of the five
false alarms in 20 fault-free hours came 24-87 s after arming.

The *settled part* of every log starts at the latest time any log's estimate settled
(``fdi.healthy_model.settled_time``), rounded up to the candidates' step. The arm time is
the earliest candidate (from the scenario's arm time on, every `step` s) from which, on
every log, each statistic restarted there (as the detector restarts it at arming) stays
at or below the largest value any log shows in its settled part; the settled part's start
when none does. The thresholds are then calibrated from that arm time on, so they are set
by the settled statistic (and by any residue of the transient no larger than it).

Plain numpy: the statistic is computed by a function the caller gives
(``detection.replay_statistic`` on a log's residuals).
"""

import math
from typing import NamedTuple

import numpy as np

__all__ = ["ArmTimeChoice", "arm_time_from_logs", "settled_start"]


def settled_start(settled_times, step):
    """The latest of `settled_times` (s, one per log) rounded up to a multiple of `step`."""
    if not settled_times:
        raise ValueError("no log's estimate settled: the arm time cannot be chosen")
    return step * math.ceil(max(settled_times) / step)


class ArmTimeChoice(NamedTuple):
    """The choice and what it rests on: per signal the largest value in the logs' settled
    part, and per candidate tried the largest value from it to `settled_from` over the
    logs ({time: [per signal]})."""

    arm_time: float
    settled_from: float
    settled_largest: list
    candidates: dict


def arm_time_from_logs(statistic_of, logs, earliest, settled_from, step):
    """The :class:`ArmTimeChoice` for `logs` (opaque items), where
    ``statistic_of(log, arm_time)`` returns (times (samples,), values (samples, signals)) of
    the statistics restarted at `arm_time`. Candidates run from `earliest` to before
    `settled_from` every `step` s. ValueError when no log has a sample at or after
    `settled_from` (nothing is settled to compare with)."""
    if step <= 0.0:
        raise ValueError(f"step must be > 0, got {step!r}")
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
        if np.all(largest <= settled_largest):
            chosen = float(candidate)
            break
    return ArmTimeChoice(arm_time=float(settled_from) if chosen is None else chosen,
                         settled_from=float(settled_from),
                         settled_largest=[float(x) for x in settled_largest],
                         candidates=candidates)
