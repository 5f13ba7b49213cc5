"""Isolation settings calibrated on fault-free runs (fdi_drake.fdi.isolation_calibration)."""

import dataclasses
import math

import numpy as np
import pytest

from fdi_drake.fdi.detection import INITIAL_DETECTION
from fdi_drake.fdi.isolation_calibration import calibrate_isolation, estimate_spread
from fdi_drake.fdi.isolation_report import replay
from fdi_drake.models.uuv3dof.parameters import INDEX, NUM_PARAMETERS, PAPER_TRUE, PARAMETER_NAMES
from fdi_drake.config.scenario import Detection, Scenario, load_scenario_text, scenario_to_yaml
from fdi_drake.fdi.settling import direction_rate

PERIOD = 10.0
SCENARIO = Scenario(duration=300.0, detection=Detection(arm_time=100.0))
TYPICAL = float(np.median(np.abs(PAPER_TRUE[PAPER_TRUE != 0])))
#: Fault-free spread of the synthetic runs: relative for non-zero nominals, in units of
#: the typical scaled parameter for zero ones. All above the default rel_tol (0.2), so
#: the scale fit leaves them out and recovers the run's scale exactly.
SPREAD = {"m22": 0.3, "a11": 0.25, "net_weight": 0.4}
ZERO_SPREAD = {"m12": 0.06}


def synthetic_run(scale, sign_flip=1.0, early=3.0):
    """Logs of a fault-free run: theta_hat = scale * truth, with the SPREAD parameters off
    by +-their spread, alternating at each evaluation; before arming far worse (`early`)."""
    t = np.arange(0.0, SCENARIO.duration + 0.5, 1.0)

    def estimate(ti):
        w = sign_flip * (1.0 if int(ti // PERIOD) % 2 else -1.0)
        k = early if ti < SCENARIO.detection.arm_time else 1.0
        theta = PAPER_TRUE.copy()
        for name, a in SPREAD.items():
            theta[INDEX[name]] *= 1.0 + k * a * w
        for name, a in ZERO_SPREAD.items():
            theta[INDEX[name]] = k * a * w * TYPICAL
        return scale * theta

    report = np.full((len(t), 2 + NUM_PARAMETERS), -1.0)
    report[:, 0] = np.where(t >= PERIOD, np.floor(t / PERIOD + 1e-9) * PERIOD, math.nan)
    return {"theta_hat": (t, np.array([estimate(ti) for ti in t])),
            "theta_nominal": (t, np.tile(PAPER_TRUE, (len(t), 1))),
            "detection": (t, np.tile(np.array(INITIAL_DETECTION), (len(t), 1))),
            "isolation": (t, report)}


RUNS = [synthetic_run(1.0), synthetic_run(2.5, sign_flip=-1.0)]


def test_tolerances_are_the_largest_settled_spread_times_the_margin():
    calibrated = calibrate_isolation(SCENARIO, RUNS, margin=1.5)
    rel_tols, zero_floors = calibrated["rel_tols"], calibrated["zero_floors"]
    assert set(rel_tols) | set(zero_floors) == set(PARAMETER_NAMES)
    assert set(zero_floors) == {n for n, v in zip(PARAMETER_NAMES, PAPER_TRUE) if v == 0}
    for name, a in SPREAD.items():
        assert rel_tols[name] == pytest.approx(1.5 * a, rel=1e-2)   # rounded up, 3 digits
    for name, a in ZERO_SPREAD.items():
        assert zero_floors[name] == pytest.approx(1.5 * a, rel=1e-2)
    # The rest never moved: the floors. (The early, worse estimates are left out.)
    assert {v for n, v in rel_tols.items() if n not in SPREAD} == {0.01}
    assert {v for n, v in zero_floors.items() if n not in ZERO_SPREAD} == {0.01}
    # The gate's rate: the direction flips between the two alternating estimates.
    t, theta = RUNS[0]["theta_hat"]
    rate = direction_rate(theta[t == 150.0][0], theta[t == 100.0][0], 50.0)
    assert rate > 1e-3
    # Above the largest fault-free rate, so the gate opens, and no more by default.
    assert rate < calibrated["gate_rate_tol"] < 1.01 * rate
    wider = calibrate_isolation(SCENARIO, RUNS, rate_margin=1.5)
    assert wider["gate_rate_tol"] == pytest.approx(1.5 * rate, rel=1e-3)


def test_quantile_margin_floor_and_start_time():
    deviation, rates = estimate_spread(SCENARIO, RUNS)
    assert deviation.shape == (2 * 21, NUM_PARAMETERS)         # evaluations 100..300 s
    assert np.max(deviation[:, INDEX["m22"]]) == pytest.approx(0.3)
    earlier = calibrate_isolation(SCENARIO, RUNS, start_time=50.0, margin=1.0)
    assert earlier["rel_tols"]["m22"] == pytest.approx(0.9, rel=2e-3)   # 3 x 0.3 early on
    floored = calibrate_isolation(SCENARIO, RUNS, min_rel_tol=0.5, min_zero_floor=0.2)
    assert floored["rel_tols"]["m22"] == 0.5 and floored["rel_tols"]["m11"] == 0.5
    assert floored["zero_floors"]["m12"] == 0.2
    with pytest.raises(ValueError, match="no evaluation"):
        calibrate_isolation(SCENARIO, RUNS, start_time=1000.0)
    with pytest.raises(ValueError, match="margin"):
        calibrate_isolation(SCENARIO, RUNS, margin=0.5)


def test_calibrated_settings_paste_into_a_scenario_and_keep_fault_free_runs_healthy():
    calibrated = calibrate_isolation(SCENARIO, RUNS)
    text = scenario_to_yaml(dataclasses.replace(
        SCENARIO, isolation=dataclasses.replace(SCENARIO.isolation, method="relative",
                                                gate=True, **calibrated)))
    scenario = load_scenario_text(text)
    assert scenario.isolation.rel_tols == calibrated["rel_tols"]
    # With the default settings these runs look faulty; calibrated, they do not.
    default = dataclasses.replace(scenario.isolation, rel_tols={}, zero_floors={},
                                  gate=False)
    assert all(r.status == "fault" for t, r in replay(default, RUNS[0]) if t >= 100.0)
    for run in RUNS:
        settled = [r for t, r in replay(scenario.isolation, run, INDEX) if t >= 150.0]
        assert len(settled) == 16 and all(r.status == "healthy" for r in settled)
    # ... while a change of m22 beyond its tolerance is still isolated.
    changed = {k: v for k, v in RUNS[0].items()}
    t, theta = changed["theta_hat"]
    theta = theta.copy()
    # (Beyond the tolerance at both ends of m22's spread.)
    theta[t >= 200.0, INDEX["m22"]] *= 1.2 * (1.0 + calibrated["rel_tols"]["m22"]) / (
        1.0 - SPREAD["m22"])
    changed["theta_hat"] = (t, theta)
    late = [r for t, r in replay(dataclasses.replace(scenario.isolation, gate=False),
                                 changed, INDEX) if t >= 210.0]
    assert all([PARAMETER_NAMES[i] for i in r.faulty] == ["m22"] for r in late)


def test_per_block_spread_is_measured_at_each_block_s_scale():
    # The 3-DOF's pitch-only parameters 5 % up relative to the rest in both runs (their
    # own free scale), no fault: one common scale reads that as spread, and calibrates
    # tolerances the per_block isolator never needs; per_block measures none there.
    model = SCENARIO.vehicle()
    pitch = model.scale_blocks == 1
    runs = []
    for run in RUNS:
        t, theta = run["theta_hat"]
        runs.append({**run, "theta_hat": (t, theta * np.where(pitch, 1.05, 1.0))})
    per_block = dataclasses.replace(SCENARIO, isolation=dataclasses.replace(
        SCENARIO.isolation, method="relative", scales="per_block"))
    one, _ = estimate_spread(SCENARIO, runs)
    blocks, _ = estimate_spread(per_block, runs)
    moved = pitch & (PAPER_TRUE != 0)
    assert moved.sum() >= 4
    # one scale lands between the blocks' (the mean of the inliers' ratios, 1 and 1.05):
    # both blocks read as spread, by 2-3 %
    assert np.all(one[:, moved] > 0.02)
    assert np.all(one[:, INDEX["d1_11"]] > 0.02)
    np.testing.assert_allclose(blocks[:, moved], 0.0, atol=1e-12)
    # the rest as with one scale (the SPREAD parameters are in the first block)
    assert np.max(blocks[:, INDEX["m22"]]) == pytest.approx(0.3)
    calibrated = calibrate_isolation(per_block, runs)
    assert {calibrated["rel_tols"][model.parameter_names[i]]
            for i in np.flatnonzero(moved)} == {0.01}
    # The isolator replays with the model's blocks, and asks for them.
    index = model.index
    assert replay(per_block.isolation, runs[0], index, model.scale_blocks)
    with pytest.raises(ValueError, match="scale_blocks"):
        replay(per_block.isolation, runs[0], index)
