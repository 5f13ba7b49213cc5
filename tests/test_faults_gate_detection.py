"""Fault schedules, the alarm logic and the settling gate, in numpy alone."""

import dataclasses
import math

import numpy as np
import pytest

from fdi_drake.fdi.detection import DETECTION_FIELDS, INITIAL_DETECTION, alarm_on, update_detection
from fdi_drake.fdi.faults import FaultSchedule, ParameterFault
from fdi_drake.fdi.isolation import unexplained
from fdi_drake.fdi.isolation_report import averaged_estimates, evaluate_with_history, history_length
from fdi_drake.config.scenario import Isolation
from fdi_drake.models.uuv3dof.parameters import INDEX, PAPER_TRUE
from fdi_drake.fdi.settling import direction_rate, is_settled


def test_schedule_abrupt_ramp_and_order():
    schedule = FaultSchedule(INDEX, PAPER_TRUE, [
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


def test_gate_waits_the_settle_time_after_the_detector_was_last_unsettled():
    theta = PAPER_TRUE
    # quiet for 60 s: past the 50 s window, not past a 100 s settle time
    assert is_settled(100.0, 40.0, theta, theta, window=50.0, rate_tol=1e-3, settle_time=0.0)
    assert not is_settled(100.0, 40.0, theta, theta, window=50.0, rate_tol=1e-3,
                          settle_time=100.0)
    assert is_settled(150.0, 40.0, theta, theta, window=50.0, rate_tol=1e-3, settle_time=100.0)
    # shorter than the window: the window still rules
    assert not is_settled(80.0, 40.0, theta, theta, window=50.0, rate_tol=1e-3,
                          settle_time=10.0)
    # and through the isolator's evaluation
    from fdi_drake.config.scenario import Isolation
    from fdi_drake.fdi.isolation_report import evaluate
    settings = Isolation(method="relative", gate=True, gate_window=50.0, settle_time=100.0)
    assert evaluate(settings, 100.0, theta, theta, theta, 40.0).status == "undecided"
    assert evaluate(settings, 150.0, theta, theta, theta, 40.0).status == "healthy"


# ------------------------------------------------- one evaluation: unexplained, averaging

def detection_state(velocity_alarm=0.0, nominal_alarm=0.0, last_velocity_exceed=-math.inf,
                    velocity_onset_time=math.nan, nominal_onset_time=math.nan):
    d = list(INITIAL_DETECTION)
    d[DETECTION_FIELDS.index("armed")] = 1.0
    d[DETECTION_FIELDS.index("velocity_alarm")] = velocity_alarm
    d[DETECTION_FIELDS.index("nominal_alarm")] = nominal_alarm
    d[DETECTION_FIELDS.index("last_velocity_exceed_time")] = last_velocity_exceed
    d[DETECTION_FIELDS.index("velocity_onset_time")] = velocity_onset_time
    d[DETECTION_FIELDS.index("nominal_onset_time")] = nominal_onset_time
    return np.array(d)


def test_alarm_on_reads_either_alarm():
    assert not alarm_on(detection_state())
    assert alarm_on(detection_state(velocity_alarm=1.0))
    assert alarm_on(detection_state(nominal_alarm=1.0))


def test_no_fault_under_an_alarm_is_unexplained_not_healthy():
    settings = Isolation(method="relative")
    history = np.full((history_length(settings), len(PAPER_TRUE)), math.nan)
    healthy = evaluate_with_history(settings, 700.0, PAPER_TRUE, PAPER_TRUE, history,
                                    detection_state())
    assert healthy.status == "healthy"
    for alarm in (dict(nominal_alarm=1.0), dict(velocity_alarm=1.0)):
        report = evaluate_with_history(settings, 700.0, PAPER_TRUE, PAPER_TRUE, history,
                                       detection_state(**alarm))
        assert report == unexplained(len(PAPER_TRUE)), alarm
    # A fault set found under the alarm is reported as such.
    faulty = PAPER_TRUE.copy()
    faulty[INDEX["a11"]] *= 0.5
    report = evaluate_with_history(settings, 700.0, faulty, PAPER_TRUE, history,
                                   detection_state(nominal_alarm=1.0))
    assert report.status == "fault" and list(report.faulty) == [INDEX["a11"]]
    # Behind a closed gate it stays undecided.
    gated = dataclasses.replace(settings, gate=True)
    report = evaluate_with_history(gated, 700.0, PAPER_TRUE, PAPER_TRUE, history,
                                   detection_state(nominal_alarm=1.0))
    assert report.status == "undecided"


def test_average_window_isolates_the_mean_estimate():
    # Estimates alternate +-30 % in m22 about the truth: each one alone is a fault; their
    # mean over the window is not.
    settings = Isolation(method="relative", average_window=20.0, period=10.0)
    assert history_length(settings) == history_length(Isolation()) + 1
    high, low = PAPER_TRUE.copy(), PAPER_TRUE.copy()
    high[INDEX["m22"]] *= 1.3
    low[INDEX["m22"]] *= 0.7
    history = np.array([high] * (history_length(settings) - 1) + [low])
    now, _ = averaged_estimates(settings, high, history)
    np.testing.assert_allclose(now, PAPER_TRUE)
    det = detection_state()
    assert evaluate_with_history(settings, 700.0, high, PAPER_TRUE, history, det).k == 0
    plain = Isolation(method="relative")
    assert evaluate_with_history(plain, 700.0, high, PAPER_TRUE,
                                 history[-history_length(plain):], det).k == 1
    # Without history yet, the mean is of what there is.
    empty = np.full_like(history, math.nan)
    np.testing.assert_array_equal(averaged_estimates(settings, high, empty)[0], high)
    assert averaged_estimates(settings, high, empty)[1] is None


def test_gate_with_averaging_compares_averaged_estimates():
    settings = Isolation(method="relative", gate=True, gate_window=20.0, period=10.0,
                         average_window=20.0, gate_rate_tol=1e-4)
    moved = PAPER_TRUE.copy()
    moved[INDEX["a11"]] *= 1.05
    # history rows are t-30, t-20, t-10; now = t. Averages: now (t-10, t), before (t-30, t-20).
    history = np.array([PAPER_TRUE, PAPER_TRUE, moved])
    now, before = averaged_estimates(settings, moved, history)
    np.testing.assert_allclose(now, moved)
    np.testing.assert_allclose(before, PAPER_TRUE)
    det = detection_state()
    assert evaluate_with_history(settings, 700.0, moved, PAPER_TRUE, history, det).status \
        == "undecided"                                          # the direction moved
    steady = np.array([moved, moved, moved])
    assert evaluate_with_history(settings, 700.0, moved, PAPER_TRUE, steady, det).status \
        == "healthy"                                            # settled: decided (5 % < 20 %)


def test_persistence_reports_a_result_once_enough_evaluations_agree():
    from fdi_drake.fdi.isolation import IsolationResult
    from fdi_drake.fdi.isolation_report import persistent
    from fdi_drake.config.scenario import Isolation

    settings = Isolation(persistence=3)
    fault = IsolationResult(np.array([0, 1, 0]), 1)
    other = IsolationResult(np.array([1, 0, 0]), 1)
    assert persistent(settings, fault, []).k is None                 # nothing before it
    assert persistent(settings, fault, [fault]).k is None            # 2 of 3
    assert persistent(settings, fault, [other, fault, fault]) == fault   # the last 3 agree
    assert persistent(settings, fault, [fault, other, fault]).k is None
    undecided_now = IsolationResult(np.full(3, -1), None)
    assert persistent(settings, undecided_now, []) == undecided_now
    assert persistent(Isolation(), fault, []) == fault               # default: off


def test_after_detection_a_fault_set_waits_for_an_onset():
    """With after_detection, QS-FI's fault set before any detection onset is reported as
    healthy; once either signal has had an onset (the alarm may have cleared since), it
    is reported as found. Off (the default), it is reported either way."""
    faulty = PAPER_TRUE.copy()
    faulty[INDEX["a11"]] *= 0.5
    settings = Isolation(method="relative", after_detection=True)
    history = np.full((history_length(settings), len(PAPER_TRUE)), math.nan)

    def report(settings, **detection):
        return evaluate_with_history(settings, 700.0, faulty, PAPER_TRUE, history,
                                     detection_state(**detection))

    assert report(settings).status == "healthy"
    assert report(settings).k == 0 and not report(settings).flags.any()
    for onset in (dict(nominal_onset_time=650.0), dict(velocity_onset_time=650.0)):
        found = report(settings, **onset)                      # alarm since cleared
        assert found.status == "fault" and list(found.faulty) == [INDEX["a11"]], onset
    assert report(dataclasses.replace(settings, after_detection=False)).status == "fault"
