"""Monte Carlo metrics on synthetic logs with hand-computed answers (no simulation)."""

import math

import numpy as np
import pytest

from fdi_drake.fdi.detection import DETECTION_FIELDS, INITIAL_DETECTION, update_detection
from fdi_drake.fdi.metrics import (
    METRIC_KEYS,
    ROC_MULTIPLIERS,
    aggregate,
    alarm_onsets,
    changed_parameters,
    confusion_matrix,
    parameter_error,
    roc_data,
    run_metrics,
)
from fdi_drake.models.uuv3dof.parameters import INDEX, NUM_PARAMETERS
from fdi_drake.config.scenario import Detection, Fault, Scenario

from _helpers import NOMINAL, scaled

LOG_PERIOD = 0.1


# What the exhaustive QS-FI (and the relative method) report for these estimates
# (tests/test_campaign.py checks the first three):
A11 = 3.0 * scaled(a11=0.5)                          # {a11}
WRONG = scaled(a12=0.5)                              # {a12}
UNDECIDED = scaled(m11=1.5, d1_22=0.5, d2_33=1.6, d3_11=0.4, a12=1.7, a23=0.3, a33=1.5)
BOTH = 2.0 * scaled(a11=0.5, d2_22=1.5)              # {a11, d2_22}

SCENARIO = Scenario(duration=400.0, detection=Detection(arm_time=20.0, hold_time=30.0),
                    faults=[Fault(time=100.0, scale={"a11": 0.5}),
                            Fault(time=250.0, scale={"d2_22": 1.5, "d2_12": 1.5})])


def piecewise(*pieces, default=NOMINAL):
    """estimate(t) = the theta of the first (start, end, theta) with start < t < end."""
    def estimate(t):
        for start, end, theta in pieces:
            if start < t < end:
                return theta
        return default
    return estimate


def fake_logs(duration, estimate, onsets, signals=None, truth=None, period=10.0):
    """Logs shaped like FdiDiagram.logs. onsets = {detection field: [t]}; signals(t) ->
    the two fault signals; truth(t) -> theta_pa; isolator evaluations every `period` s."""
    t = np.round(np.arange(0.0, duration + LOG_PERIOD / 2, LOG_PERIOD), 9)
    detection = np.tile(np.array(INITIAL_DETECTION), (len(t), 1))
    for field, times in onsets.items():
        column = DETECTION_FIELDS.index(field)
        for onset in sorted(times):
            detection[t >= onset, column] = onset
    report = np.full((len(t), 2 + NUM_PARAMETERS), -1.0)
    report[:, 0] = np.where(t >= period, np.floor(t / period + 1e-9) * period, math.nan)
    fault_signals = (np.array([signals(ti) for ti in t]) if signals
                     else np.zeros((len(t), 2)))
    theta_pa = np.array([truth(ti) for ti in t]) if truth else np.tile(NOMINAL, (len(t), 1))
    return {"theta_hat": (t, np.array([estimate(ti) for ti in t])),
            "theta_nominal": (t, np.tile(NOMINAL, (len(t), 1))),
            "theta_pa": (t, theta_pa),
            "detection": (t, detection),
            "fault_signals": (t, fault_signals),
            "isolation": (t, report)}


def truth_of_scenario(t):
    theta = NOMINAL.copy()
    if t > 100.0:
        theta[INDEX["a11"]] *= 0.5
    if t > 250.0:
        theta[INDEX["d2_22"]] *= 1.5
    return theta


ESTIMATE = piecewise(
    (5, 15, WRONG),        # t = 10: before arming, not counted
    (25, 35, WRONG),       # t = 30: wrong (a fault named before any)
    (35, 45, UNDECIDED),   # t = 40: undecided, never wrong
    (125, 135, WRONG),     # t = 130: wrong; t = 110, 120 still "no fault": misses, not wrong
    (135, 175, A11),       # t = 140..170 right
    (175, 185, UNDECIDED),  # t = 180 undecided: breaks the run of right reports
    (185, 305, A11),       # t = 190..250 right (250 reads the estimate from before fault 2),
                           # t = 260..300 wrong: {a11} after the second fault
    (305, 1e9, BOTH),      # t = 310..400 right
)
ONSETS = {"velocity_onset_time": [50.0, 60.0, 100.3, 245.0, 330.0],
          "nominal_onset_time": [60.0, 100.3]}


@pytest.fixture(scope="module")
def run():
    logs = fake_logs(400.0, ESTIMATE, ONSETS, truth=truth_of_scenario)
    return run_metrics(SCENARIO, logs, ("exhaustive", "relative"), wall_time_s=2.0)


def test_truth_is_the_parameters_that_changed_so_far():
    # d2_12 is 0 in the paper's model: scaling it changes nothing, so it is no fault.
    assert changed_parameters(SCENARIO, 100.0) == frozenset()  # reads the estimate before
    assert changed_parameters(SCENARIO, 100.1) == {"a11"}
    assert changed_parameters(SCENARIO, 250.0) == {"a11"}
    assert changed_parameters(SCENARIO, 300.0) == {"a11", "d2_22"}


def test_false_alarms_and_detection_delays(run):
    # Onsets after arming and before the first fault: 50 s, and 60 s in both signals
    # (one alarm), over the armed fault-free 80 s.
    assert run["false_alarm_times"] == [50.0, 60.0]
    assert run["armed_fault_free_hours"] == pytest.approx(80.0 / 3600.0)
    first, second = run["detection"]
    assert first == {"time": 100.0, "detected": True, "delay_s": 0.3,
                     "signals": ["nominal_error", "velocity_error"]}
    # 245 s belongs to the first fault's stretch; 330 s is 80 s after the second: missed.
    assert second == {"time": 250.0, "detected": False, "delay_s": None, "signals": []}
    wider = run_metrics(SCENARIO, fake_logs(400.0, ESTIMATE, ONSETS), (),
                        detection_window=100.0)
    assert wider["detection"][1]["delay_s"] == 80.0


def test_isolation_reports_and_delays(run):
    for method in ("exhaustive", "relative"):
        iso = run["isolation"][method]
        assert iso["reports"] == 39               # t = 20, 30, ..., 400
        assert iso["decided_reports"] == 37       # all but t = 40 and t = 180
        assert iso["wrong_reports"] == 7          # t = 30, 130, 260..300
        assert iso["first_wrong_s"] == 30.0
        assert iso["correct_at_end"] and iso["last_report"] == "d2_22, a11"
        assert iso["faults"] == [
            {"time": 100.0, "truth": "a11", "isolation_delay_s": 90.0},     # from t = 190
            {"time": 250.0, "truth": "d2_22, a11", "isolation_delay_s": 60.0}]  # t = 310
        assert iso["confusion"] == [
            {"true": "no fault", "reported": "no fault"},
            {"true": "a11", "reported": "a11"},
            {"true": "d2_22, a11", "reported": "d2_22, a11"}]


def test_isolation_by_component(run):
    """The same reports read as components: {a11} is thruster t1, {d2_22, a11} drag and
    t1, the wrong {a12} thruster t2; so here the component metrics are the parameter ones."""
    iso = run["isolation"]["relative"]
    parts = iso["components"]
    for key in ("reports", "decided_reports", "wrong_reports", "first_wrong_s",
                "correct_at_end"):
        assert parts[key] == iso[key], key
    assert parts["last_report"] == "drag, t1"
    assert parts["faults"] == [
        {"time": 100.0, "truth": "t1", "isolation_delay_s": 90.0},
        {"time": 250.0, "truth": "drag, t1", "isolation_delay_s": 60.0}]


def test_a_wrong_parameter_of_the_right_component_is_right_by_component():
    # Thruster 1 at half thrust in the estimate (a11 and a31), while only a11 changed:
    # every parameter report after the fault names a31 too (wrong), every component
    # report names t1 (right).
    both = 2.0 * scaled(a11=0.5, a31=0.5)
    estimate = piecewise((100, 255, both), (255, 1e9, scaled(a11=0.5, a31=0.5, d2_22=1.5)))
    run = run_metrics(SCENARIO, fake_logs(400.0, estimate, {}), ("relative",))
    iso = run["isolation"]["relative"]
    assert iso["wrong_reports"] == 30 and not iso["correct_at_end"]   # t = 110 .. 400
    parts = iso["components"]
    assert parts["wrong_reports"] == 0 and parts["correct_at_end"]
    assert [f["isolation_delay_s"] for f in parts["faults"]] == [10.0, 10.0]
    a = aggregate([run], "relative")
    assert a["isolation_correct_at_end_rate"] == 0.0
    assert a["component_correct_at_end_rate"] == 1.0
    assert a["component_wrong_report_rate"] == 0.0
    assert a["component_confusion"]["true"] == ["no fault", "t1", "drag, t1"]


def test_not_isolated_when_the_last_report_of_a_stretch_is_wrong():
    estimate = piecewise((100, 245, A11), (245, 1e9, WRONG))
    iso = run_metrics(SCENARIO, fake_logs(400.0, estimate, {}), ("exhaustive",))[
        "isolation"]["exhaustive"]
    assert [f["isolation_delay_s"] for f in iso["faults"]] == [None, None]
    assert not iso["correct_at_end"] and iso["last_report"] == "a12"
    # A run that stopped early is never isolated nor correct at the end.
    iso = run_metrics(SCENARIO, fake_logs(400.0, ESTIMATE, {}), ("exhaustive",),
                      error="simulation stopped")["isolation"]["exhaustive"]
    assert not iso["correct_at_end"]
    assert [f["isolation_delay_s"] for f in iso["faults"]] == [None, None]


def test_parameter_error_at_end(run):
    assert run["parameter_error_at_end"] == pytest.approx(0.0, abs=1e-12)  # 2x the truth
    assert parameter_error([2.0, 0.0], [1.0, 0.0]) == 0.0
    assert parameter_error([1.0, 0.0], [0.0, 3.0]) == pytest.approx(math.sqrt(2.0))
    assert math.isnan(parameter_error([0.0, 0.0], [1.0, 0.0]))


def test_aggregate_over_runs(run):
    fault_free = run_metrics(Scenario(duration=400.0, detection=Detection(arm_time=20.0)),
                             fake_logs(400.0, piecewise(),
                                       {"velocity_onset_time": [200.0]}),
                             ("exhaustive", "relative"), wall_time_s=1.0)
    a = aggregate([run, fault_free], "exhaustive")
    assert tuple(a) == METRIC_KEYS
    # 3 false alarms in 80 s + 380 s armed and fault-free.
    assert a["false_alarms_per_hour"] == pytest.approx(3 / (460.0 / 3600.0))
    assert a["detection_delay_s"] == {"median": 0.3, "mean": 0.3, "max": 0.3}
    assert a["missed_detection_rate"] == 0.5
    assert a["isolation_correct_at_end_rate"] == 1.0
    assert a["wrong_report_rate"] == pytest.approx(7 / 78)  # 39 counted reports per run
    assert a["isolation_delay_s"] == 75.0                  # median of 90 and 60
    assert a["wall_time_per_simulated_hour_s"] == pytest.approx(3.0 / (800.0 / 3600.0))
    c = a["confusion"]
    assert c["true"] == ["no fault", "a11", "d2_22, a11"]
    assert c["counts"][0][c["reported"].index("no fault")] == 2


def test_confusion_matrix_orders_no_fault_first_and_undecided_last():
    c = confusion_matrix([{"true": "a11", "reported": "undecided"},
                          {"true": "no fault", "reported": "a12"},
                          {"true": "a11", "reported": "a11"}])
    assert c["true"] == ["no fault", "a11"]
    assert c["reported"] == ["no fault", "a11", "a12", "undecided"]
    assert c["counts"] == [[0, 0, 1, 0], [0, 1, 0, 1]]


# --------------------------------------------------------------------------- ROC


def replayed_loop(times, signal, threshold, arm_time, hold_time):
    """Onsets of fdi_drake.fdi.detection.update_detection, one sample at a time."""
    d, onsets = list(INITIAL_DETECTION), []
    for t, x in zip(times, signal):
        was = d[DETECTION_FIELDS.index("velocity_onset_time")]
        update_detection(d, t, (x, 0.0), (threshold, math.inf), arm_time, hold_time)
        now = d[DETECTION_FIELDS.index("velocity_onset_time")]
        if not (now == was or (math.isnan(now) and math.isnan(was))):
            onsets.append(t)
    return onsets


@pytest.mark.parametrize("seed", range(6))
def test_vectorised_alarm_logic_matches_update_detection(seed):
    rng = np.random.default_rng(seed)
    n = 600
    times = np.round(np.arange(n) * LOG_PERIOD, 9)
    # Bursts and gaps around the thresholds, and a spell before arming.
    signal = rng.random(n) * (rng.random(n) < 0.1) + 0.3 * (np.sin(times / 3.0) > 0.8)
    hold = [0.0, 0.1, 0.3, 2.0, 5.0, 30.0][seed]
    thresholds = [0.05, 0.2, 0.31, 0.5, 0.9]
    got = alarm_onsets(times, signal, thresholds, 7.0, hold)
    for threshold, onsets in zip(thresholds, got):
        assert onsets.tolist() == replayed_loop(times, signal, threshold, 7.0, hold)


def spikes(t):
    """Velocity signal: isolated spikes (further apart than the hold time) of known height;
    nominal signal: a step from the first fault on."""
    heights = {10.0: 0.5, 50.0: 0.03, 140.0: 0.012, 200.0: 0.3, 300.0: 0.002,
               100.2: 0.1, 251.0: 0.04}
    return (heights.get(round(t, 1), 0.0), 0.2 if t > 100.0 else 0.0)


def test_roc_on_spikes_matches_the_hand_count_and_is_monotone():
    roc = roc_data(SCENARIO, fake_logs(400.0, piecewise(), {}, signals=spikes))
    v = roc["velocity_error"]
    assert v["thresholds"] == pytest.approx((0.02 * ROC_MULTIPLIERS).tolist())
    multipliers = np.array(v["multipliers"])
    one = int(np.flatnonzero(multipliers == 1.0)[0])
    # Armed (20 s) and before the first fault: the 0.03 spike at 50 s only (the one at
    # 10 s is before arming); the first fault's 0.1 spike at 100.2 s, the second's 0.04.
    assert v["false_alarms"][one] == 1
    assert [row[one] for row in v["detected"]] == [True, True]
    at = {m: i for i, m in enumerate(np.round(multipliers, 6))}
    assert v["false_alarms"][at[0.1]] == 1 and v["false_alarms"][at[1.584893]] == 0
    assert [row[at[2.154435]] for row in v["detected"]] == [True, False]  # 0.043 > 0.04
    assert [row[at[5.411695]] for row in v["detected"]] == [False, False]  # 0.108 > 0.1
    # Higher thresholds: never more false alarms, never more detections.
    assert np.all(np.diff(v["false_alarms"]) <= 0)
    for row in v["detected"]:
        assert np.all(np.diff(np.array(row, dtype=int)) <= 0)
    n = roc["nominal_error"]
    assert n["false_alarms"] == [0] * len(multipliers)
    # The step stays up: one onset at 100.1 s, nothing new after the second fault.
    assert [row[one] for row in n["detected"]] == [True, False]


def test_roc_aggregate_pools_runs():
    logs = fake_logs(400.0, piecewise(), {}, signals=spikes)
    runs = [run_metrics(SCENARIO, logs, ("exhaustive",)) for _ in range(2)]
    roc = aggregate(runs, "exhaustive")["roc"]["velocity_error"]
    one = roc["multipliers"].index(1.0)
    assert roc["false_alarms_per_hour"][one] == pytest.approx(2 / (160.0 / 3600.0))
    assert roc["detection_rate"][one] == 1.0
    assert roc["detection_rate"][-1] == 0.0
