"""Fault schedules, the alarm logic and the settling gate, in numpy alone."""

import math

import numpy as np
import pytest

from fdi_drake.detection import DETECTION_FIELDS, INITIAL_DETECTION, update_detection
from fdi_drake.faults import FaultSchedule, ParameterFault
from fdi_drake.parameters import INDEX, PAPER_TRUE
from fdi_drake.settling import direction_rate, is_settled


def test_schedule_abrupt_ramp_and_order():
    schedule = FaultSchedule(PAPER_TRUE, [
        ParameterFault(time=20.0, offset={"a11": 1.0}),
        ParameterFault(time=10.0, scale={"a11": 0.5}, ramp=4.0),
    ])
    assert schedule.event_times() == [10.0, 14.0, 20.0]
    a11 = INDEX["a11"]
    values = [schedule.theta(t)[a11] for t in (9.99, 10.0, 12.0, 14.0, 19.0, 20.0)]
    np.testing.assert_allclose(values, [5.0, 5.0, 3.75, 2.5, 2.5, 3.5])
    # Only the faults counted as started apply (the injector counts them at its events).
    assert schedule.theta(20.0, num_started=1)[a11] == 2.5
    assert np.array_equal(schedule.theta(0.0), PAPER_TRUE)


def run_alarm(signal, times, threshold=1.0, arm_time=10.0, hold_time=5.0):
    d = list(INITIAL_DETECTION)
    onsets = []
    onset = DETECTION_FIELDS.index("velocity_onset_time")
    for t, x in zip(times, signal):
        update_detection(d, t, (x, 0.0), (threshold, 1.0), arm_time, hold_time)
        if d[onset] == t:
            onsets.append(t)
    return onsets, d


def test_alarm_arms_holds_and_reopens():
    times = np.arange(0.0, 60.0, 1.0)
    signal = np.zeros_like(times)
    signal[3] = 2.0                        # before arming: no onset
    signal[[20, 22, 24]] = 2.0             # oscillating about the threshold: one onset
    signal[40] = 2.0                       # after 16 s below it: a new onset
    onsets, d = run_alarm(signal, times)
    assert onsets == [20.0, 40.0]
    assert d[DETECTION_FIELDS.index("last_velocity_exceed_time")] == 40.0
    assert d[DETECTION_FIELDS.index("velocity_alarm")] == 0.0  # released 5 s after 40 s
    assert math.isnan(d[DETECTION_FIELDS.index("nominal_onset_time")])


def test_gate_needs_quiet_dv_and_a_still_direction():
    theta = PAPER_TRUE
    assert direction_rate(3.0 * theta, theta, 10.0) == pytest.approx(0.0)
    assert is_settled(100.0, 40.0, theta, 2.0 * theta, window=50.0, rate_tol=1e-3)
    assert not is_settled(100.0, 60.0, theta, theta, window=50.0, rate_tol=1e-3)  # dv recent
    assert not is_settled(100.0, 40.0, theta, None, window=50.0, rate_tol=1e-3)   # no history
    moved = theta.copy()
    moved[INDEX["a11"]] *= 0.9
    rate = direction_rate(moved, theta, 50.0)
    assert rate > 1e-4
    assert not is_settled(100.0, 40.0, moved, theta, window=50.0, rate_tol=rate / 2)
    assert is_settled(100.0, 40.0, moved, theta, window=50.0, rate_tol=rate * 2)
