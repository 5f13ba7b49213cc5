"""The detection statistics (instantaneous, rms, cusum) on synthetic residuals, and in the
detector system."""

import math

import numpy as np
import pytest

from fdi_drake.fdi.detection import (
    DETECTION_FIELDS,
    INITIAL_DETECTION,
    Statistic,
    advance_statistic,
    advance_streams,
    detector_samples,
    initial_statistic_state,
    normalised_square,
    replay_statistic,
    signals_of_streams,
    statistic_values,
    update_detection,
)
from fdi_drake.config.scenario import Scenario, ScenarioError, load_scenario_text
from fdi_drake.app.summary import detections

ZERO = (0.0, 0.0, 0.0)


def run(statistic, residuals_v, residuals_n=None):
    """The velocity-error signal over a sequence of dv residuals."""
    state = initial_statistic_state(statistic)
    residuals_n = residuals_n if residuals_n is not None else [ZERO] * len(residuals_v)
    return np.array([advance_statistic(statistic, state, (rv, rn))
                     for rv, rn in zip(residuals_v, residuals_n)])


def test_instantaneous_is_the_norm_and_has_no_memory():
    statistic = Statistic()
    assert initial_statistic_state(statistic) == []
    rng = np.random.default_rng(0)
    for _ in range(20):
        dv, dn = rng.normal(size=3).tolist(), rng.normal(size=3).tolist()
        values = statistic_values(statistic, [], (dv, dn))
        assert values == pytest.approx((np.linalg.norm(dv), np.linalg.norm(dn)), rel=1e-15)


def test_rms_is_the_windowed_rms_of_a_known_sequence():
    n = 4
    statistic = Statistic(kind="rms", window_samples=n)
    x = np.array([3.0, 0.0, 4.0, 1.0, 2.0, 0.0, 0.0, 5.0, 1.0])
    got = run(statistic, [(xi, 0.0, 0.0) for xi in x])[:, 0]
    # Before the window fills: the RMS of the samples seen so far.
    expected = [math.sqrt(np.mean(x[max(0, i - n + 1): i + 1] ** 2)) for i in range(len(x))]
    np.testing.assert_allclose(got, expected, rtol=1e-12)
    assert got[3] == pytest.approx(math.sqrt((9 + 0 + 16 + 1) / 4))


def test_normalisation_weighs_each_channel_by_its_noise_level():
    scale = (0.005, 0.005, 0.002)
    assert normalised_square((0.005, 0.0, 0.0), scale) == pytest.approx(1.0)
    assert normalised_square((0.0, 0.0, 0.002), scale) == pytest.approx(1.0)
    assert normalised_square((0.01, 0.005, 0.004), scale) == pytest.approx(4 + 1 + 4)
    # A pitch-rate residual of 2.5 noise levels counts as much as a surge one, though
    # its size is 0.4 of it: a plain norm would see it 2.5x smaller.
    statistic = Statistic(kind="rms", window_samples=10, scales=(scale, scale))
    surge = run(statistic, [(0.0125, 0.0, 0.0)] * 10)[-1, 0]
    pitch = run(statistic, [(0.0, 0.0, 0.005)] * 10)[-1, 0]
    assert surge == pytest.approx(2.5) and pitch == pytest.approx(2.5)


def test_cusum_grows_by_the_excess_drains_by_the_drift_and_is_capped():
    statistic = Statistic(kind="cusum", cusum_drift=2.0, cusum_cap=2.0, thresholds=(10.0, 1.0))
    high = [(math.sqrt(5.0), 0.0, 0.0)] * 4          # z = 5: +3 per sample
    quiet = [ZERO] * 3                                # z = 0: -2 per sample, floored at 0
    values = run(statistic, high + quiet)[:, 0]
    np.testing.assert_allclose(values, [3, 6, 9, 12, 10, 8, 6])
    long_high = run(statistic, [(math.sqrt(5.0), 0.0, 0.0)] * 30 + [ZERO] * 12)[:, 0]
    assert long_high.max() == 20.0                    # held at cap x threshold
    # ... so it is back under the threshold (cap - 1) x threshold / drift = 5 samples on (the 5th quiet one).
    assert long_high[30 + 3] > 10.0 and long_high[30 + 4] <= 10.0
    assert long_high[-1] == 0.0
    noise = run(statistic, [(1.0, 0.0, 0.0)] * 50)[:, 0]  # z = 1 below the drift
    assert np.all(noise == 0.0)


def test_cusum_signals_are_independent_and_restart_at_arming():
    statistic = Statistic(kind="cusum", cusum_drift=1.0, thresholds=(100.0, 100.0))
    times = np.arange(10) * 0.1
    dv = np.tile([2.0, 0.0, 0.0], (10, 1))          # z = 4: +3 per sample
    dn = np.zeros((10, 3))
    values = replay_statistic(statistic, times, dv, dn, arm_time=0.5)
    np.testing.assert_allclose(values[:, 0], [3, 6, 9, 12, 15, 3, 6, 9, 12, 15])
    assert np.all(values[:, 1] == 0.0)


def test_statistic_values_do_not_change_the_state():
    statistic = Statistic(kind="rms", window_samples=3)
    state = initial_statistic_state(statistic)
    advance_statistic(statistic, state, ((1.0, 0, 0), ZERO))
    before = list(state)
    peek = statistic_values(statistic, state, ((2.0, 0, 0), ZERO))
    assert state == before
    assert advance_statistic(statistic, state, ((2.0, 0, 0), ZERO)) == peek


def test_scenario_fields_are_validated():
    base = "detection: {statistic: cusum, %s}\n"
    for field, value, message in (
            ("velocity_error_scale", "[1, 1]", "detection.velocity_error_scale: expected "
                                               "exactly 3"),
            ("nominal_error_scale", "[1, 0, 1]", "detection.nominal_error_scale[1]: must be > 0"),
            ("cusum_drift", "-1", "detection.cusum_drift: must be >= 0"),
            ("cusum_cap", "1.0", "detection.cusum_cap: must be > 1")):
        with pytest.raises(ScenarioError, match=message.replace("[", r"\[").replace("]", r"\]")):
            load_scenario_text(base % f"{field}: {value}", "s.yaml")
    with pytest.raises(ScenarioError, match="detection.window: must be >= log_period"):
        load_scenario_text("log_period: 1.0\ndetection: {statistic: rms, window: 0.5}\n")
    d = load_scenario_text("detection: {statistic: rms, window: 2.0}\n").detection
    statistic = Statistic.from_settings(d, 0.1)
    assert statistic.window_samples == 20 and statistic.kind == "rms"


# ------------------------------------------------------------------ in the detector


def noisy_scenario(statistic, **detection):
    scenario = load_scenario_text(
        "duration: 40.0\n"
        "sensors: {seed: 3, noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}}\n"
        "faults: [{time: 25.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}]\n")
    scenario.detection.statistic = statistic
    scenario.detection.arm_time = 10.0
    for name, value in detection.items():
        setattr(scenario.detection, name, value)
    return scenario


def test_detector_adds_state_only_for_a_statistic_with_memory():
    from fdi_drake.systems.diagram import build_fdi_diagram

    paper = build_fdi_diagram(Scenario())
    assert paper.detector.num_discrete_state_groups() == 1  # the alarms only
    assert not paper.detector.HasOutputPort("sampled_residuals")
    assert "sampled_residuals" not in paper.loggers
    cusum = build_fdi_diagram(noisy_scenario("cusum"))
    assert cusum.detector.num_discrete_state_groups() == 3  # alarms, memory, last sample
    assert "sampled_residuals" in cusum.loggers


@pytest.mark.parametrize("statistic", ["rms", "cusum"])
def test_logged_fault_signals_are_the_replayed_statistic(statistic):
    """The detector's fault_signals log is what replay_statistic computes from the logged
    residuals (so calibration and ROC curves can work on logs), and its alarms follow."""
    from fdi_drake.app.run import simulate

    scenario = noisy_scenario(statistic, window=1.0, velocity_error_scale=[0.01, 0.01, 0.007],
                              nominal_error_scale=[0.01, 0.01, 0.007],
                              velocity_error_threshold=1e6, nominal_error_threshold=50.0)
    logs = simulate(scenario).logs
    times, dv, dn = detector_samples(logs["sampled_residuals"])
    replayed = replay_statistic(Statistic.from_settings(scenario.detection, 0.1), times,
                                dv, dn, scenario.detection.arm_time)
    # fault_signals logged at t: the sample one period before, as for the detection log.
    np.testing.assert_allclose(logs["fault_signals"][1][1:], replayed, rtol=1e-12, atol=1e-12)
    assert np.all(logs["fault_signals"][1][0] == 0.0)
    # The thrust fault at 25 s raises the nominal-error statistic past its threshold.
    nominal = [d["time"] for d in detections(logs["detection"])
               if d["signal"] == "nominal_error"]
    assert nominal and 25.0 <= nominal[0] < 27.0


def test_nominal_channels_a_later_fault_in_a_new_channel_is_a_new_onset():
    """The nominal signal is the max of its channels' statistics; while its alarm is on
    (surge, from a first fault), heave exceeding is a new onset; surge alone is not."""
    statistic = Statistic(kind="cusum", cusum_drift=3.0, thresholds=(1e9, 5.0))
    state = initial_statistic_state(statistic)
    d = list(INITIAL_DETECTION)
    onset = DETECTION_FIELDS.index("nominal_onset_time")
    channels = DETECTION_FIELDS.index("nominal_channels_alarmed")
    onsets = []
    for i in range(60):
        t = float(i)
        surge = 3.0 if t >= 10 else 0.0          # z = 9 from t = 10 on: alarm, stays on
        heave = 3.0 if 30 <= t < 33 else 0.0     # a burst in heave at t = 30
        streams = advance_streams(statistic, state, (ZERO, (surge, heave, 0.0)))
        assert signals_of_streams(streams)[1] == max(streams[1:])
        update_detection(d, t, signals_of_streams(streams), statistic.thresholds,
                         arm_time=5.0, hold_time=10.0, nominal_channels=streams[1:])
        if d[onset] == t:
            onsets.append(t)
    # Channel drift 1 (a third of 3): surge's CUSUM +8 per sample, heave's as well.
    assert onsets == [10.0, 30.0]
    assert d[channels] == 0b011                  # surge and heave seen since the onset
    # Without the channels (instantaneous), the same alarm makes one onset only.
    d = list(INITIAL_DETECTION)
    update_detection(d, 10.0, (0.0, 9.0), (1.0, 5.0), 5.0, 10.0)
    update_detection(d, 30.0, (0.0, 9.0), (1.0, 5.0), 5.0, 10.0)
    assert d[onset] == 10.0 and d[channels] == 0.0
