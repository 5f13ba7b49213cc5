"""The `_real` scenarios (a vehicle that is not its model, issue 16): what they simulate,
what the FDI is told, and that the calibration pasted into them is the committed one made
from their own healthy logs, then the isolation one from their identified twin."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from fdi_drake.app.calibration import merge_fragment
from fdi_drake.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
REAL = {"paper_3dof_real": "paper_3dof", "bluerov2_heavy_real": "bluerov2"}


@pytest.mark.parametrize("name", sorted(REAL))
def test_a_real_vehicle_and_what_its_fdi_is_told(name):
    s = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    nu = s.plant_model().nu
    np.testing.assert_array_equal(s.plant.time_constants(nu), np.full(nu, 0.15))
    np.testing.assert_array_equal(s.plant.reverse_ratios(nu), np.full(nu, 0.8))
    assert s.current.velocity[0] == 0.2 and s.current.std > 0  # gusty
    assert any(x > 0 for x in s.sensors.noise_std.v)  # DVL grade
    # the FDI: forward and reverse thrust, the water track, the scale held, the study's
    # faults, and the lag identified from its healthy logs (make calibrate-real-X:
    # docs/real/X/lag.yaml, pasted), not the datasheet's 0.18 s
    lag_file = ROOT / "docs" / "real" / REAL[name] / "lag.yaml"
    told = yaml.safe_load(lag_file.read_text())["actuator"]["time_constant"]
    assert s.actuator.time_constant == told
    assert abs(told[0] - 0.15) < 0.01
    assert s.actuator.asymmetric and s.vehicle().num_parameters > s.plant_model().num_parameters
    assert s.sensors.water_track and s.gains.hold_scale
    assert len(s.faults) == 2


@pytest.mark.parametrize("name", sorted(REAL))
def test_the_pasted_calibration_is_the_committed_one_from_its_logs(name):
    fragment_file = ROOT / "docs" / "real" / REAL[name] / "calibration" / "calibration.yaml"
    if not fragment_file.exists():
        pytest.skip(f"{REAL[name]} not calibrated yet")
    s = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    text = fragment_file.read_text()
    assert "from recorded healthy logs" in text.splitlines()[0]
    fragment = yaml.safe_load(text)
    assert set(fragment) == {"nominal", "detection", "isolation"}
    merged = merge_fragment(s, fragment)
    twin_file = ROOT / "docs" / "real" / REAL[name] / "twin_isolation" / "calibration.yaml"
    if twin_file.exists():  # pasted after it: settle time, tolerances at least the logs'
        twin = yaml.safe_load(twin_file.read_text())
        assert set(twin) == {"isolation"} and "identified twin" in twin_file.read_text()
        for key in ("rel_tols", "zero_floors"):
            logs, final = fragment["isolation"][key], twin["isolation"][key]
            assert set(final) == set(logs)
            assert all(final[p] >= logs[p] for p in logs)
        merged = merge_fragment(merged, twin)
    assert merged.detection == s.detection
    assert merged.isolation == s.isolation
    np.testing.assert_array_equal(merged.theta_nominal(), s.theta_nominal())
