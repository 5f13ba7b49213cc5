"""MB-FD alarm logic: fault signals against thresholds, with arming and a hold time.

After `arm_time` (the estimator's initial convergence) a signal above its threshold
raises its alarm: an onset. The alarm ends once the signal has stayed under the threshold
for `hold_time` s, so a signal that oscillates about its threshold (||dv|| while NS-AID
re-converges) makes one onset, not one per oscillation.
"""

import math

#: Entries of the detection state (the detector's ``detection`` output).
DETECTION_FIELDS = ("armed", "velocity_alarm", "nominal_alarm", "velocity_onset_time",
                    "nominal_onset_time", "last_velocity_exceed_time",
                    "last_nominal_exceed_time")
_ARMED, _V_ALARM, _N_ALARM, _V_ONSET, _N_ONSET, _V_LAST, _N_LAST = range(len(DETECTION_FIELDS))
INITIAL_DETECTION = (0.0, 0.0, 0.0, math.nan, math.nan, -math.inf, -math.inf)
LAST_VELOCITY_EXCEED = _V_LAST


def alarm_on(d) -> bool:
    """Is either alarm (velocity or nominal error) on in the detection state `d`?"""
    return bool(d[_V_ALARM] or d[_N_ALARM])


def update_detection(d, t, signals, thresholds, arm_time, hold_time):
    """Advance the detection state `d` (a mutable sequence, DETECTION_FIELDS) by one
    sample at time t of signals = (||dv||, ||dv_nominal||)."""
    armed = t >= arm_time
    d[_ARMED] = float(armed)
    channels = ((_V_ALARM, _V_ONSET, _V_LAST), (_N_ALARM, _N_ONSET, _N_LAST))
    for (alarm, onset, last), signal, threshold in zip(channels, signals, thresholds):
        if signal > threshold:
            d[last] = t
            if armed and not d[alarm]:
                d[alarm], d[onset] = 1.0, t
        elif d[alarm] and t - d[last] >= hold_time:
            d[alarm] = 0.0
    return d
