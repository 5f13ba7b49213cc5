"""`fdi-drake analyze --scenario scenarios/remus100.yaml` on logs of the shared logs'
format that are not the shared logs: the model's own plant, open loop (a weaving run at
1200 rpm), in a 0.5 m/s current towards 150 deg, with its own sensor noise, and with a
fault the shared logs do not have (the propeller down to 0.7 x), written in the shared
logs' columns and units (MODELS-REMUS100.md, "The recorded logs")."""

import gzip
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CURRENT = 0.5 * np.array([math.cos(math.radians(150.0)), math.sin(math.radians(150.0)), 0.0])
HEADER = "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,ur,vr,wr,rudder,stern,rpm"


def cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd)


def shared_format_log(tmp_path, duration, fault_time=None):
    """A run of the plant as the REMUS 100 scenario's calibrated vehicle (its nominal as
    the true parameters), written as the shared logs are (the psi column wrapped)."""
    calibrated = yaml.safe_load((ROOT / "scenarios/remus100.yaml").read_text())
    spec = {
        "model": "remus100", "duration": duration, "log_period": 0.1,
        "true_parameters": calibrated["nominal"],
        "inputs": {"amplitude": [0.06, 0.0, 1200.0], "frequency": [0.05, 0.0, 0.0],
                   "phase": [0.0, 0.0, math.pi / 2]},
        "current": {"velocity": CURRENT.tolist()},
        "sensors": {"water_track": True, "noise_std": {
            "q": [0.3, 0.3, 0.02, 0.002, 0.002, 0.004],
            "v": [0.01, 0.01, 0.01, 0.002, 0.002, 0.002]}},   # the water track's too
        "gains": calibrated["gains"], "detection": {"arm_time": duration},
        "isolation": {"method": "relative"},
        "faults": [] if fault_time is None else [
            {"time": fault_time, "scale": {"prop_x1": 0.7, "prop_x2": 0.7}, "offset": {}}],
    }
    (tmp_path / "vehicle.yaml").write_text(yaml.safe_dump(spec, sort_keys=False))
    done = cli("run", tmp_path / "vehicle.yaml", "--out", tmp_path / "vehicle", "--quiet")
    assert done.returncode == 0, done.stderr
    logs = np.load(tmp_path / "vehicle" / "logs.npz")
    t = logs["q_measured_t"]
    q, v = logs["q_measured"].copy(), logs["v_measured"]
    q[:, 5] = (q[:, 5] + math.pi) % (2 * math.pi) - math.pi
    rows = np.column_stack([t, q, v, logs["v_water_measured"][:, :3], logs["xi"]])
    path = tmp_path / "vehicle.csv.gz"
    with gzip.open(path, "wt") as f:
        f.write(HEADER + "\n")
        np.savetxt(f, rows, delimiter=",", fmt="%.6f")
    return path


@pytest.mark.slow
def test_a_propeller_fault_in_another_current_is_detected_and_no_other_part_named(tmp_path):
    """The calibrated scenario, unchanged, on 1600 s of the plant with the propeller at
    0.7 x from 1300 s: the log read, its current found to 1 cm/s, the fault detected
    within 5 s, and no report after it calls the vehicle healthy or names a part other
    than the propeller. (At one propeller speed the thrust lost is drag gained in steady
    surge: the estimate splits it, hull_drag +10 %, prop_x1 -5 %, prop_x2 +8 %, within
    the tolerances the twin's fault logs give, so the reports are unexplained: a fault
    that no parameter set explains; docs/studies/remus100.md.)"""
    from fdi_drake.app.recorded_log import read_log
    from fdi_drake.config.scenario import load_scenario
    from fdi_drake.fdi.current_fit import fitted_current

    path = shared_format_log(tmp_path, 1600.0, fault_time=1300.0)
    done = cli("analyze", path, "--scenario", "scenarios/remus100.yaml", "--out",
               tmp_path / "analysis", "--quiet")
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "analysis" / "summary.json").read_text())
    assert summary["final_time"] == pytest.approx(1600.0)
    scenario = load_scenario(ROOT / "scenarios/remus100.yaml")
    model = scenario.vehicle()
    log = read_log(path, model, scenario.log)
    current = fitted_current(model, log.t, log.q, log.v, log.v_water,
                             scenario.sensors.current_fit_time)
    assert np.abs(current[log.t >= 300.0] - CURRENT).max() < 0.01
    onsets = [d["time"] for d in summary["detections"] if d["time"] >= 1200.0]
    assert onsets and 1300.0 < onsets[0] < 1305.0  # 2.0 s (the rms over 30 s)
    after = [r for r in summary["isolations"] if r["time"] > onsets[0]]
    assert after and all(r["component_status"] != "healthy" for r in after)
    assert all(set(r["components"]) <= {"propeller"} for r in after)
