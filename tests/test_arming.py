"""fdi.arming: the arm time chosen from healthy logs' detection statistics."""

import numpy as np
import pytest

from fdi_drake.fdi.arming import arm_time_from_logs, quiet_from, settled_start

TIMES = np.arange(0.0, 3000.0, 10.0)


def _log(transient_level, transient_end, settled_level):
    """One signal: `transient_level` until `transient_end`, then 1, and `settled_level`
    at one sample of the settled part (from 1500 s)."""
    values = np.where(TIMES < transient_end, transient_level, 1.0)
    values[TIMES == 2000.0] = settled_level
    return values[:, None]


def _statistic_of(log, arm_time):
    # A statistic restarted at arming: nothing before it.
    return TIMES, np.where(TIMES[:, None] >= arm_time, log, 0.0)


def test_the_earliest_candidate_from_which_every_log_stays_within_the_settled_values():
    # Settled largest: 4 (log b). From 600 s log a is still at 10 until 700 s; log b at 5
    # until 900 s: 600, 700 and 800 s fail, 900 s is the first that stays within 4.
    logs = [_log(10.0, 700.0, 3.0), _log(5.0, 900.0, 4.0)]
    choice = arm_time_from_logs(_statistic_of, logs, 600.0, 1500.0, 100.0, 1.0)
    assert choice.arm_time == 900.0 and choice.settled_from == 1500.0
    assert choice.settled_largest == [4.0] and choice.margin == 1.0
    assert choice.candidates == {600.0: [10.0], 700.0: [5.0], 800.0: [5.0], 900.0: [1.0]}


def test_the_margin_lets_settled_noise_a_little_above_the_settled_largest_pass():
    # Log b at 4.5 until 900 s: over the settled 4, within 1.2 x 4 = 4.8.
    logs = [_log(10.0, 700.0, 3.0), _log(4.5, 900.0, 4.0)]
    assert arm_time_from_logs(_statistic_of, logs, 600.0, 1500.0, 100.0, 1.0).arm_time == 900.0
    assert arm_time_from_logs(_statistic_of, logs, 600.0, 1500.0, 100.0, 1.2).arm_time == 700.0


def test_the_settled_start_when_no_candidate_passes():
    logs = [_log(10.0, 1490.0, 3.0)]
    choice = arm_time_from_logs(_statistic_of, logs, 1000.0, 1500.0, 200.0, 1.2)
    assert choice.arm_time == 1500.0 and list(choice.candidates) == [1000.0, 1200.0, 1400.0]


def test_estimates_settled_before_the_earliest_allowed_arm_there():
    # Settled from 500 s, the scenario allowing arming from 1500 s: 1500 s, never 500 s
    # (the BlueROV2's first real calibration armed at 500 s this way).
    logs = [_log(10.0, 400.0, 3.0)]
    choice = arm_time_from_logs(_statistic_of, logs, 1500.0, 500.0, 100.0, 1.2)
    assert choice.arm_time == 1500.0 and choice.candidates == {}
    assert choice.settled_from == 500.0


def test_a_transient_no_larger_than_the_settled_values_does_not_delay_arming():
    logs = [_log(2.5, 1200.0, 3.0)]
    assert arm_time_from_logs(_statistic_of, logs, 600.0, 1500.0, 100.0, 1.0).arm_time == 600.0


def test_logs_that_do_not_reach_the_settled_part_are_refused():
    with pytest.raises(ValueError, match="no log reaches 3000 s, where every estimate has "
                                         "settled: give longer logs"):
        arm_time_from_logs(_statistic_of, [_log(1.0, 0.0, 1.0)], 600.0, 3000.0, 100.0, 1.2)
    with pytest.raises(ValueError, match="step must be > 0"):
        arm_time_from_logs(_statistic_of, [_log(1.0, 0.0, 1.0)], 600.0, 1500.0, 0.0, 1.2)
    with pytest.raises(ValueError, match="margin must be >= 1"):
        arm_time_from_logs(_statistic_of, [_log(1.0, 0.0, 1.0)], 600.0, 1500.0, 100.0, 0.9)


def test_the_settled_start_is_the_latest_settled_time_rounded_up():
    assert settled_start([1150.0, 1410.0, 1200.0], 100.0) == 1500.0
    assert settled_start([1400.0], 100.0) == 1400.0
    with pytest.raises(ValueError, match="no log's estimate settled"):
        settled_start([], 100.0)


def _decaying(level_at_0, half_life):
    """Two signals: the velocity error decaying from `level_at_0` with `half_life` (s),
    the nominal error 0 (a pilot on the model itself)."""
    velocity = level_at_0 * 0.5 ** (TIMES / half_life)
    return np.column_stack([velocity, np.zeros_like(velocity)])


def test_quiet_from_is_the_first_candidate_below_the_thresholds_over_the_margin():
    # 0.4 halving every 200 s: below 0.02 / 1.2 = 0.01667 from 200 log2(24) = 917 s on,
    # so 1000 s is the first 100 s candidate; the tried ones are the values at each.
    log = _decaying(0.4, 200.0)
    arm, tried = quiet_from(_statistic_of, [log], (0.02, 0.05), 0.0, 3000.0, 100.0, 1.2)
    assert arm == 1000.0
    assert list(tried) == [float(t) for t in range(0, 1100, 100)]
    assert tried[900.0][0] == pytest.approx(0.4 * 0.5 ** 4.5)
    assert tried[1000.0] == [pytest.approx(0.4 * 0.5 ** 5), 0.0]
    # without the margin 0.02 itself: 200 log2(20) = 864 s, still after 800 s
    assert quiet_from(_statistic_of, [log], (0.02, 0.05), 0.0, 3000.0, 100.0, 1.0)[0] == 900.0


def test_quiet_from_takes_the_latest_of_the_logs_and_of_the_signals():
    fast, slow = _decaying(0.4, 100.0), _decaying(0.4, 200.0)
    assert quiet_from(_statistic_of, [fast, slow], (0.02, 0.05), 0.0, 3000.0, 100.0,
                      1.2)[0] == 1000.0
    nominal_late = fast.copy()
    nominal_late[TIMES < 1500.0, 1] = 0.1  # above 0.05 until 1500 s
    assert quiet_from(_statistic_of, [nominal_late], (0.02, 0.05), 0.0, 3000.0, 100.0,
                      1.2)[0] == 1500.0


def test_quiet_from_says_none_when_the_statistics_stay_above_to_the_end():
    log = _decaying(0.4, 200.0) + np.array([0.03, 0.0])  # settles at 0.03 > 0.02
    arm, tried = quiet_from(_statistic_of, [log], (0.02, 0.05), 0.0, 3000.0, 100.0, 1.2)
    assert arm is None and len(tried) == 30
    with pytest.raises(ValueError, match="margin"):
        quiet_from(_statistic_of, [log], (0.02, 0.05), 0.0, 3000.0, 100.0, 0.9)
