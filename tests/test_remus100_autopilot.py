"""The REMUS 100's autopilot and mission (``models.remus100.autopilot``), its Drake system
(``systems.autopilot``) and the logs tools/remus100_twin_logs.py writes with them."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from fdi_drake.models import get_model
from fdi_drake.models.remus100.autopilot import FIN_LIMIT, Gains, Mission, commands, wrap

ROOT = Path(__file__).resolve().parents[1]
CRUISE = np.array([1.5, 0.0, 0.0, 0.0, 0.0, 0.0])
LEVEL = np.array([0.0, 0.0, 10.0, 0.0, 0.0, 0.0])


def test_the_fins_turn_and_pitch_the_model_as_the_laws_assume():
    """A positive rudder angle yaws to starboard (r_dot > 0), a positive stern-plane angle
    pitches the nose down (q_dot < 0), with the sizes the gains were set for."""
    model = get_model("remus100")
    theta = np.asarray(model.theta_true, dtype=float)
    rest = model.acceleration(theta, LEVEL, CRUISE, np.array([0.0, 0.0, 1200.0]))
    rudder = model.acceleration(theta, LEVEL, CRUISE, np.array([0.1, 0.0, 1200.0])) - rest
    stern = model.acceleration(theta, LEVEL, CRUISE, np.array([0.0, 0.1, 1200.0])) - rest
    assert rudder[5] / 0.1 == pytest.approx(0.82, abs=0.01)
    assert stern[4] / 0.1 == pytest.approx(-1.15, abs=0.01)


def test_the_laws_by_hand():
    g = Gains()
    # heading 0.2 rad to port of the reference, no yaw rate: rudder k_psi * 0.2 to starboard
    xi = commands(LEVEL, CRUISE, psi_ref=0.2, z_ref=10.0, rpm=1000.0)
    assert xi == pytest.approx([g.k_psi * 0.2, 0.0, 1000.0])
    # the yaw rate damps: r = 0.05 alone gives -k_r * 0.05
    v = CRUISE.copy()
    v[5] = 0.05
    assert commands(LEVEL, v, 0.0, 10.0, 1000.0)[0] == pytest.approx(-g.k_r * 0.05)
    # 2 m too shallow: pitch reference nose down k_z * -2, so stern planes k_theta * k_z * 2
    assert commands(LEVEL, CRUISE, 0.0, 12.0, 1000.0)[1] == pytest.approx(g.k_theta * g.k_z * 2)
    # far too shallow: the pitch reference stops at theta_max, so diving at it asks nothing
    diving = LEVEL.copy()
    diving[4] = -g.theta_max
    assert commands(diving, CRUISE, 0.0, 40.0, 1000.0)[1] == pytest.approx(0.0, abs=1e-15)
    # across +-pi the short way round, and both fins saturate at 15 deg
    q = LEVEL.copy()
    q[5] = 3.1
    assert commands(q, CRUISE, -3.1, 10.0, 1000.0)[0] == pytest.approx(
        g.k_psi * (2 * math.pi - 6.2))
    big = commands(LEVEL, CRUISE, 2.0, -50.0, 1000.0)
    assert big[0] == FIN_LIMIT and big[1] == -FIN_LIMIT  # 60 m too deep: nose up, full
    assert abs(commands(q, CRUISE, 1.0, 10.0, 1000.0)[0]) == FIN_LIMIT
    assert wrap(3 * math.pi) == pytest.approx(-math.pi)


def test_the_mission_holds_each_reference_for_its_period_and_repeats_from_its_seed():
    mission = Mission(duration=1200.0, seed=3)
    headings = [mission.references(t)[0] for t in (0.0, 119.9, 120.0, 239.9)]
    assert headings[0] == headings[1] != headings[2] == headings[3]
    depths = {mission.references(t)[1] for t in np.arange(0.0, 300.0, 10.0)}
    assert len(depths) == 1 and 5.0 <= depths.pop() <= 40.0
    rpms = [mission.references(t)[2] for t in (0.0, 399.0, 400.0)]
    assert rpms[0] == rpms[1] != rpms[2] and all(700 <= r <= 1500 and r == round(r)
                                                   for r in rpms)
    again = Mission(duration=1200.0, seed=3)
    assert [again.references(t) for t in (5.0, 500.0)] == [mission.references(t)
                                                           for t in (5.0, 500.0)]
    assert Mission(duration=1200.0, seed=4).references(5.0) != mission.references(5.0)


def test_the_autopilot_system_samples_its_law_and_holds_it():
    from fdi_drake.systems.autopilot import Autopilot

    calls = []

    def law(t, q, v):
        calls.append(t)
        return np.array([q[5], v[4], t])

    system = Autopilot(law, 6, 6, xi0=[0.0, 0.0, 900.0], period=0.1)
    assert (system.get_input_port(0).size(), system.get_input_port(1).size(),
            system.get_output_port(0).size()) == (6, 6, 3)
    assert system.num_discrete_state_groups() == 1 and system.num_continuous_states() == 0
    assert not system.HasAnyDirectFeedthrough()
    from pydrake.systems.analysis import Simulator

    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    assert system.get_output_port(0).Eval(context) == pytest.approx([0.0, 0.0, 900.0])
    system.get_input_port(0).FixValue(context, np.arange(6.0))
    system.get_input_port(1).FixValue(context, np.arange(6.0) / 10)
    simulator.AdvanceTo(0.25)  # samples at 0, 0.1 and 0.2 s; the last one held
    assert calls == pytest.approx([0.0, 0.1, 0.2])
    assert system.get_output_port(0).Eval(context) == pytest.approx([5.0, 0.4, 0.2])


def twin_scenario(duration, fault=None):
    sys.path.insert(0, str(ROOT / "tools"))
    import remus100_twin_logs

    calibrated = yaml.safe_load((ROOT / "scenarios/remus100.yaml").read_text())
    case = {"name": "test", "current": {"speed": 0.3, "direction": 45.0}, "mission_seed": 2}
    if fault:
        case["fault"] = fault
    return remus100_twin_logs.vehicle_scenario(calibrated, case, duration, duration / 2)


def test_under_the_autopilot_the_vehicle_holds_its_heading_and_depth():
    """Noise-free, in a 0.3 m/s current: at the end of the first heading leg (120 s) the
    heading and at the end of the first depth leg (300 s) the depth are the mission's."""
    import dataclasses

    from fdi_drake.systems.autopilot import build_autopilot_vehicle

    scenario = twin_scenario(300.0)
    scenario = dataclasses.replace(scenario, sensors=dataclasses.replace(
        scenario.sensors, noise_std=type(scenario.sensors.noise_std)()))
    mission = Mission(duration=300.0, seed=2)
    vehicle = build_autopilot_vehicle(scenario, lambda t, q, v: commands(
        q, v, *mission.references(t)), [0.0, 0.0, mission.references(0.0)[2]], 0.1,
        [0.27, 0.27, 1525.0])
    logs = vehicle.simulate(300.0)
    t, q = logs["q"]
    at_119 = np.searchsorted(t, 119.0)
    assert abs(wrap(q[at_119, 5] - mission.references(100.0)[0])) < 0.02
    assert abs(q[-1, 2] - mission.references(299.0)[1]) < 0.5
    _, xi = logs["xi"]
    assert np.abs(xi[:, :2]).max() <= FIN_LIMIT + 1e-12
    assert np.all(xi[:, 2] == np.round(xi[:, 2]))


def test_the_tool_writes_a_log_analyze_reads(tmp_path):
    """A 200 s case with a fault, in the shared logs' columns; read through the REMUS 100
    scenario's log section; a bad case name is one line and exit 1."""
    from fdi_drake.app.recorded_log import read_log
    from fdi_drake.config.scenario_yaml import load_scenario

    cases = tmp_path / "cases.yaml"
    cases.write_text(yaml.safe_dump({"duration": 200.0, "fault_time": 100.0, "cases": [
        {"name": "flood", "current": {"speed": 0.5, "direction": -30.0}, "mission_seed": 5,
         "fault": {"offset": {"net_weight": 5.0}}}]}))
    tool = [sys.executable, str(ROOT / "tools/remus100_twin_logs.py"), str(cases), "--out",
            str(tmp_path / "logs")]
    done = subprocess.run(tool, capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in (tmp_path / "logs").iterdir()) == ["flood.csv.gz"]
    scenario = load_scenario(ROOT / "scenarios/remus100.yaml")
    log = read_log(tmp_path / "logs" / "flood.csv.gz", scenario.vehicle(), scenario.log)
    assert log.t[-1] == pytest.approx(200.0) and len(log.t) == 2001
    assert np.all(np.abs(log.q[:, 5]) <= math.pi)
    # the current through the water track: v - v_water is it, turned by the heading
    c, s = np.cos(log.q[:, 5]), np.sin(log.q[:, 5])
    current = 0.5 * np.array([math.cos(math.radians(-30.0)), math.sin(math.radians(-30.0))])
    along = (log.v[:, 0] - log.v_water[:, 0]) * c - (log.v[:, 1] - log.v_water[:, 1]) * s
    assert np.mean(along[500:]) == pytest.approx(current[0], abs=0.01)
    # heavier after 100 s: the autopilot pitches the nose up to hold depth
    assert np.mean(log.q[1500:, 4]) > np.mean(log.q[500:1000, 4]) + 0.005
    bad = subprocess.run(tool + ["--only", "nonesuch"], capture_output=True, text=True,
                         cwd=ROOT)
    assert bad.returncode == 1 and "no case named ['nonesuch']" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_a_twin_flooding_in_a_crossing_current_is_detected_and_named_alone(tmp_path):
    """The committed scenario on a twin log it was not calibrated or tuned on (a mission
    and current of its own: 0.45 m/s towards 200 deg, 5 N of water at 2400 s of 4200 s):
    detected within 60 s, and every decided report after it names the restoring alone
    (the heave coefficients that take up part of the weight name nothing:
    isolation.naming_max_tolerance), the last one too."""
    import json

    cases = tmp_path / "cases.yaml"
    cases.write_text(yaml.safe_dump({"duration": 4200.0, "fault_time": 2400.0, "cases": [
        {"name": "flood", "current": {"speed": 0.45, "direction": 200.0}, "mission_seed": 21,
         "fault": {"offset": {"net_weight": 5.0}}}]}))
    done = subprocess.run([sys.executable, str(ROOT / "tools/remus100_twin_logs.py"),
                           str(cases), "--out", str(tmp_path)], capture_output=True,
                          text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    done = subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", "analyze",
                           str(tmp_path / "flood.csv.gz"), "--scenario",
                           "scenarios/remus100.yaml", "--out", str(tmp_path / "analysis"),
                           "--quiet"], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "analysis" / "summary.json").read_text())
    onsets = [d["time"] for d in summary["detections"] if d["time"] >= 1200.0]
    assert onsets and 2400.0 < onsets[0] < 2460.0
    after = [r for r in summary["isolations"] if r["time"] > 2400.0]
    decided = [r for r in after if r["component_status"] == "fault"]
    assert len(decided) > len(after) / 2
    assert all(r["components"] == ["restoring"] for r in decided)
    assert after[-1]["components"] == ["restoring"]
