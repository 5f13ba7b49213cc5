"""The thrusters' lag from healthy logs: `fdi-drake analyze` of each log with each candidate
lag, and the lag under which NS-AID's velocity error is least (fdi_drake.fdi.actuator_lag).

    python tools/identify_actuator_lag.py SCENARIO.yaml --logs LOG... --lags 0.10 0.14 0.18 0.22

Every thruster gets the same candidate lag (``actuator.time_constant: [LAG]``); the
scenario's other settings are used as they are (its detection and isolation do not enter
NS-AID's velocity error). Prints, per candidate, each channel's velocity-error rms over the
armed part of all logs (from ``detection.arm_time``) and the unit-free score, then the
identified lag (s, to the millisecond). Put it into the scenario's ``actuator:`` and
calibrate on the same logs (docs/plant-mismatch.md). Runs one replay at a time.
"""

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.analyze import analyze  # noqa: E402
from fdi_drake.app.recorded_log import LogError, read_log  # noqa: E402
from fdi_drake.config.scenario import ScenarioError, load_scenario  # noqa: E402
from fdi_drake.fdi.actuator_lag import (identified_lag, lag_scores,  # noqa: E402
                                        velocity_error_power)


def with_lag(scenario, lag):
    """`scenario` with every thruster's told lag `lag` s."""
    return dataclasses.replace(scenario, actuator=dataclasses.replace(
        scenario.actuator, time_constant=[float(lag)]))


def armed_powers(scenario, logs, lags):
    """(candidates, channels): dv's mean square over the armed samples of all `logs`
    (RecordedLog) replayed with each lag."""
    rows = []
    for lag in lags:
        sums, count = 0.0, 0
        for log in logs:
            result = analyze(with_lag(scenario, lag), log)
            if result.error:
                raise SystemExit(f"identify_actuator_lag: {log.source} with lag {lag:g} s: "
                                 f"{result.error}")
            times, dv = result.logs["dv"]
            kept = int(np.count_nonzero(times >= scenario.detection.arm_time))
            sums = sums + velocity_error_power(times, dv, scenario.detection.arm_time) * kept
            count += kept
        rows.append(sums / count)
    return np.array(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", help="the vehicle's scenario (its model and actuator:)")
    parser.add_argument("--logs", nargs="+", required=True, help="healthy logs (CSV or npz)")
    parser.add_argument("--lags", nargs="+", type=float, required=True, metavar="S",
                        help="candidate lags, s, increasing (at least 3)")
    args = parser.parse_args(argv)
    if len(args.lags) < 3 or any(not math.isfinite(v) or v < 0 for v in args.lags) \
            or any(b <= a for a, b in zip(args.lags, args.lags[1:])):
        parser.error("--lags: at least 3 finite lags >= 0 s in increasing order")
    try:
        scenario = load_scenario(args.scenario)
        logs = [read_log(path, scenario.vehicle()) for path in args.logs]
    except (ScenarioError, LogError) as e:
        parser.error(str(e))
    powers = armed_powers(scenario, logs, args.lags)
    scores = lag_scores(powers)
    print("lag (s) | velocity error rms per channel | score")
    for lag, power, score in zip(args.lags, powers, scores):
        print(f"{lag:7.3f} | " + " ".join(f"{v:.5f}" for v in np.sqrt(power))
              + f" | {score:.3f}")
    try:
        lag = identified_lag(args.lags, powers)
    except ValueError as e:
        raise SystemExit(f"identify_actuator_lag: {e}") from None
    print(f"identified lag: {lag:.3f} s")


if __name__ == "__main__":
    main()
