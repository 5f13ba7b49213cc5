"""The thrusters' lag from healthy logs: ``fdi-drake identify-lag SCENARIO --logs LOG...
--lags S S S ...``.

Each log is replayed (``analyze.analyze``) with every thruster told each candidate lag
(``actuator.time_constant: [LAG]``; the scenario's other settings as they are: its
detection and isolation do not enter NS-AID's velocity error), and the lag under which
the velocity error over the armed part (from ``detection.arm_time``) is least is found
by ``fdi.actuator_lag`` (unit-free scores per channel, the parabola's vertex). A told lag
0.03 s off the plant's biases the re-converged estimate after a fault
(docs/plant-mismatch.md): put the identified lag into the scenario's ``actuator:``, then
calibrate on the same logs. One replay at a time, in this process.
"""

import dataclasses

import numpy as np

from ..config.scenario import Scenario
from ..fdi.actuator_lag import velocity_error_power


class LagScanError(Exception):
    """A replay that stopped (its estimator diverged) during the scan: one line."""


def with_lag(scenario: Scenario, lag) -> Scenario:
    """`scenario` with every thruster's told lag `lag` s."""
    return dataclasses.replace(scenario, actuator=dataclasses.replace(
        scenario.actuator, time_constant=[float(lag)]))


def armed_powers(scenario: Scenario, logs, lags, progress=None):
    """(candidates, channels): dv's mean square over the armed samples of all `logs`
    (RecordedLogs) replayed with each lag; progress(lag, log) before each replay."""
    from .analyze import analyze  # Drake's systems: loaded here

    arm = scenario.detection.arm_time
    rows = []
    for lag in lags:
        sums, count = 0.0, 0
        for log in logs:
            if progress:
                progress(lag, log)
            result = analyze(with_lag(scenario, lag), log)
            try:
                if result.error:
                    raise LagScanError(f"{log.source} with lag {lag:g} s: {result.error}")
                times, dv = result.logs["dv"]
                kept = int(np.count_nonzero(np.asarray(times) >= arm))
                sums = sums + velocity_error_power(times, dv, arm) * kept
                count += kept
            finally:
                result.logs.close()
        rows.append(sums / count)
    return np.array(rows)
