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
from ..fdi.actuator_lag import lag_scores, velocity_error_power
from .output import write_file_whole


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


def fragment_text(lag, lags, powers, sources) -> str:
    """The scenario fragment that tells the FDI the identified lag, with the scan behind
    it as comments (what ``calibrate``'s fragments carry)."""
    lines = [f"# fdi-drake identify-lag: the thrusters' lag from {len(sources)} healthy "
             f"log(s): {', '.join(str(s) for s in sources)}",
             "# candidate lag (s): velocity error rms per channel | score (each channel "
             "over its least, summed)"]
    for candidate, power, score in zip(lags, powers, lag_scores(powers)):
        lines.append(f"#   {candidate:.3f}: " + " ".join(f"{v:.5f}" for v in np.sqrt(power))
                     + f" | {score:.3f}")
    lines += ["# paste into the scenario (or merge: calibration.merge_fragment):",
              "actuator:", f"  time_constant: [{lag:.3f}]", ""]
    return "\n".join(lines)


def write_fragment(path, lag, lags, powers, sources):
    """`fragment_text` into `path`, whole or not at all."""
    write_file_whole(path, fragment_text(lag, lags, powers, sources))
