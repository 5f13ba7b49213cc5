"""The identified healthy nominal and the false-alarm rate healthy data support (numpy)."""

import math

import numpy as np
import pytest

from fdi_drake.fdi.healthy_model import (armed_mean, identified_nominal, settled_time,
                                         supported_false_alarm_rate, to_common_scale)

# A nominal with a structural zero (entry 2), scale fixed by entry 0 (= 2.0).
NOMINAL = np.array([2.0, -1.0, 0.0, 4.0])


def test_armed_mean_averages_only_from_the_start_time():
    times = np.array([0.0, 50.0, 100.0, 150.0, 200.0])
    theta = np.array([[9.0, 9.0], [9.0, 9.0], [1.0, 2.0], [3.0, 4.0], [5.0, 9.0]])
    np.testing.assert_array_equal(armed_mean(times, theta, 100.0), [3.0, 5.0])
    with pytest.raises(ValueError, match="no estimate at or after 300 s"):
        armed_mean(times, theta, 300.0)
    theta[3, 1] = np.nan
    with pytest.raises(ValueError, match="not finite after 100 s"):
        armed_mean(times, theta, 100.0)


def test_common_scale_fixes_the_first_scale_parameter_and_keeps_zeros():
    # An estimate at half the nominal's scale, with noise on the structural zero.
    estimate = np.array([1.0, -0.6, 0.03, 2.2])
    scaled = to_common_scale(estimate, NOMINAL, 0)
    np.testing.assert_allclose(scaled, [2.0, -1.2, 0.0, 4.4])
    assert scaled[2] == 0.0
    # W theta = 0 fixes theta only up to a factor of either sign: -theta is as good.
    np.testing.assert_allclose(to_common_scale(-estimate, NOMINAL, 0), scaled)
    with pytest.raises(ValueError, match="estimate's parameter 0 is 0"):
        to_common_scale(np.array([0.0, 1.0, 0.0, 1.0]), NOMINAL, 0)
    with pytest.raises(ValueError, match="nominal's parameter 2 is 0"):
        to_common_scale(estimate, NOMINAL, 2)


def test_identified_nominal_is_the_median_of_the_logs_at_a_common_scale():
    # Three logs, each at its own scale (x1, x0.5, x3 of the values below them).
    rows = np.array([[2.0, -1.0, 0.1, 5.0],      # at scale: [2, -1.0, 0, 5.0]
                     [1.0, -0.7, 0.0, 1.5],      # at scale: [2, -1.4, 0, 3.0]
                     [6.0, -2.4, -0.2, 12.0]])   # at scale: [2, -0.8, 0, 4.0]
    nominal, scaled = identified_nominal(rows, NOMINAL, 0)
    np.testing.assert_allclose(scaled, [[2.0, -1.0, 0.0, 5.0], [2.0, -1.4, 0.0, 3.0],
                                        [2.0, -0.8, 0.0, 4.0]])
    np.testing.assert_allclose(nominal, [2.0, -1.0, 0.0, 4.0])  # median, not the mean
    # One wild log moves the median of three by at most its neighbour.
    wild = rows.copy()
    wild[2, 3] = 60.0                            # at scale: 20
    assert identified_nominal(wild, NOMINAL, 0)[0][3] == 5.0
    # Two logs: the median is their mean.
    np.testing.assert_allclose(identified_nominal(rows[:2], NOMINAL, 0)[0],
                               [2.0, -1.2, 0.0, 4.0])


def test_supported_rate_is_the_rule_of_three():
    # P(no alarm in T h | rate r) = exp(-r T) = 5 %: r = ln(20) / T = 2.9957 / T.
    assert supported_false_alarm_rate(10.0) == pytest.approx(0.29957, rel=1e-4)
    assert supported_false_alarm_rate(3.0) == pytest.approx(math.log(20.0) / 3.0)
    assert supported_false_alarm_rate(1.0, confidence=0.99) == pytest.approx(math.log(100.0))
    for hours in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="armed hours"):
            supported_false_alarm_rate(hours)


def test_settled_time_is_when_the_direction_stays_near_the_converged_one():
    # Late half (t >= 4.5): direction [1, 0] wandering by 0.01 in the second entry, two
    # rows at twice the scale (directions only). Early: 0.05 off at t = 2 (outside twice the
    # wander), 0.015 at t = 3 (inside): settled at t = 3.
    times = np.arange(10.0)
    theta = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 0.05], [1.0, 0.015], [1.0, 0.0],
                      [1.0, 0.0], [2.0, 0.02], [1.0, -0.01], [1.0, 0.01], [2.0, -0.02]])
    t, wander = settled_time(times, theta, floor=0.0)
    assert t == 3.0
    # between unit vectors at angle atan(0.01): sqrt(2 - 2 cos)
    assert wander == pytest.approx(math.sqrt(2.0 - 2.0 / math.sqrt(1.0001)), rel=1e-9)
    # With 4 x the wander allowed the t = 2 row is inside too.
    assert settled_time(times, theta, factor=6.0, floor=0.0)[0] == 2.0
    # The default floor (5 %) takes in the t = 2 row (0.05 off the direction [1, 0]: a
    # distance of sqrt(2 - 2 / sqrt(1.0025)) = 0.04998), not the t = 1 one.
    assert settled_time(times, theta)[0] == 2.0
    # Settled from the start: the first time.
    assert settled_time(times[4:], theta[4:], floor=0.0)[0] == 4.0


def test_settled_time_refuses_a_log_without_a_late_estimate():
    times = np.arange(4.0)
    theta = np.array([[1.0, 0.0], [1.0, 0.0], [np.nan, 0.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match="not finite and non-zero"):
        settled_time(times, theta)
    with pytest.raises(ValueError, match="late_fraction"):
        settled_time(times, np.ones((4, 2)), late_fraction=1.0)
