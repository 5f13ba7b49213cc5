"""``detection.arm_time: auto`` (``app.arm_pilot``): the default of a model without an arm
time of its own, chosen on a fault-free pilot run; the scenario's checks, the choice
against a replay of the pilot, and the commands that run it or refuse it."""

import dataclasses
import json
import math

import numpy as np
import pytest

from fdi_drake import models
from fdi_drake.app import arm_pilot
from fdi_drake.app.arm_pilot import ArmTimeError, is_auto, resolve_arm_time, with_arm_time
from fdi_drake.app.calibration import MARGIN, calibration_logs, calibration_scenario
from fdi_drake.app.cli import main
from fdi_drake.app.run import simulate
from fdi_drake.config.scenario import (Fault, Scenario, ScenarioError, load_scenario,
                                       load_scenario_text, scenario_to_yaml)
from fdi_drake.fdi.detection import Statistic, replay_statistic


@pytest.fixture
def natural(monkeypatch):
    """The mass-damper without gains or arm time, as ``model: natural_mass_damper``."""
    monkeypatch.setitem(models.MODELS, "natural_mass_damper", "_fake_models:NATURAL_DAMPER")
    return "model: natural_mass_damper\n"


def test_a_model_without_an_arm_time_arms_auto_and_the_built_in_ones_at_600_s(natural):
    assert load_scenario_text(natural).detection.arm_time == "auto"
    assert load_scenario_text("{}").detection.arm_time == 600.0
    assert load_scenario_text("model: bluerov2_heavy\nisolation: {method: fast}\n"
                              ).detection.arm_time == 600.0
    assert Scenario().detection.arm_time == 600.0
    # written out either way, a number or the word
    given = load_scenario_text(natural + "detection: {arm_time: 700}\n")
    assert given.detection.arm_time == 700.0 and not is_auto(given.detection.arm_time)
    auto = load_scenario_text("detection: {arm_time: auto}\n")
    assert is_auto(auto.detection.arm_time)
    # written back as the word (a merged scenario, a worker's copy), and read back
    text = scenario_to_yaml(auto)
    assert "  arm_time: auto\n" in text and "!!" not in text
    assert is_auto(load_scenario_text(text).detection.arm_time)


@pytest.mark.parametrize("value, expected", [
    ("soon", "must be a number of seconds or 'auto', got 'soon'"),
    ("-5", "must be >= 0"),
    (".nan", "must be a finite number"),
    ("nan", "must be a finite number"),
    ("[1, 2]", "expected a number or a string, got a list"),
])
def test_a_bad_arm_time_is_one_line_naming_the_field(value, expected):
    with pytest.raises(ScenarioError) as e:
        load_scenario_text(f"detection: {{arm_time: {value}}}\n", "bad.yaml")
    message = str(e.value)
    assert "\n" not in message and message.startswith("bad.yaml: detection.arm_time: ")
    assert expected in message


def test_the_pilot_arms_at_the_first_step_below_the_thresholds_over_the_margin(natural):
    scenario = load_scenario_text(natural + "duration: 1500\n")
    resolved, basis = resolve_arm_time(scenario)
    arm = resolved.detection.arm_time
    assert basis["rule"] == "below the thresholds" and basis["arm_time"] == arm
    assert basis["pilot_seed"] == 1001 and arm % 100.0 == 0.0 and 0.0 < arm < 1500.0
    # the pilot replayed by hand: the statistic from `arm` stays within threshold / 1.2,
    # from the step before it does not
    pilot = simulate(calibration_scenario(with_arm_time(scenario, 0.0), 1001))
    try:
        logs = calibration_logs(pilot)
    finally:
        pilot.logs.close()
    d = scenario.detection
    statistic = dataclasses.replace(Statistic.from_settings(d, scenario.log_period),
                                    thresholds=(math.inf, math.inf))
    values = replay_statistic(statistic, logs["times"], logs["dv"], logs["dv_nominal"], 0.0)
    limit = d.velocity_error_threshold / MARGIN
    assert values[logs["times"] >= arm, 0].max() <= limit
    assert values[logs["times"] >= arm - 100.0, 0].max() > limit
    assert basis["candidates"][arm - 100.0][0] == pytest.approx(
        values[logs["times"] >= arm - 100.0, 0].max())
    # the run armed there raises no alarm before its fault and detects it
    run = simulate(dataclasses.replace(resolved, faults=[Fault(time=1200.0,
                                                               scale={"a": 0.5})]))
    try:
        onsets = [x["time"] for x in run.summary["detections"]]
    finally:
        run.logs.close()
    assert onsets and all(t >= 1200.0 for t in onsets) and min(onsets) < 1210.0


def test_simulate_resolves_auto_itself_and_says_how_in_the_summary(natural):
    run = simulate(load_scenario_text(natural + "duration: 1500\n"))
    try:
        assert run.scenario.detection.arm_time == run.summary["arm_time_auto"]["arm_time"]
        assert run.summary["arm_time_auto"]["rule"] == "below the thresholds"
    finally:
        run.logs.close()
    numbered = simulate(load_scenario_text(natural + "duration: 50\n"
                                           "detection: {arm_time: 10}\n"))
    try:
        assert "arm_time_auto" not in numbered.summary
    finally:
        numbered.logs.close()


def test_thresholds_below_the_settled_statistic_fall_back_to_its_settled_level(natural):
    # thresholds no arm time can meet: the choice is calibrate --logs --arm-time auto's
    scenario = load_scenario_text(natural + "duration: 1500\ndetection: {arm_time: auto, "
                                  "velocity_error_threshold: 1.0e-9}\n")
    resolved, basis = resolve_arm_time(scenario)
    assert basis["rule"].startswith("settled level") and "settled_from" in basis
    assert resolved.detection.arm_time == basis["arm_time"] < 1500.0
    assert "calibrate the thresholds" in arm_pilot.arm_time_note(basis, scenario)


def test_no_arm_time_before_the_end_is_an_error(natural, monkeypatch):
    scenario = load_scenario_text(natural + "duration: 300\n")
    monkeypatch.setattr(arm_pilot, "quiet_from", lambda *a: (300.0, {}))
    with pytest.raises(ArmTimeError, match=r"arms at 300 s, not before the run's end"):
        resolve_arm_time(scenario)


def test_the_note_warns_of_a_fault_before_the_arm_time():
    scenario = Scenario(faults=[Fault(time=500.0, scale={"a11": 0.5})])
    note = arm_pilot.arm_time_note({"arm_time": 800.0, "pilot_seed": 1001, "margin": 1.2},
                                   scenario)
    assert "800 s" in note and "the fault at 500 s comes before it" in note


def test_run_says_the_choice_and_writes_the_number(natural, tmp_path, capsys):
    path = tmp_path / "auto.yaml"
    path.write_text(natural + "duration: 1500\n")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 0
    err = capsys.readouterr().err
    assert "detection.arm_time auto: a fault-free pilot run of 1500 s first" in err
    assert "from a fault-free pilot run (seed 1001)" in err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    written = load_scenario(tmp_path / "out" / "scenario.yaml")
    assert written.detection.arm_time == summary["arm_time_auto"]["arm_time"] > 0.0


def test_commands_on_recorded_logs_refuse_auto_in_one_line(natural, tmp_path, capsys):
    path = tmp_path / "auto.yaml"
    path.write_text(natural + "duration: 100\n")
    log = tmp_path / "log.csv"
    log.write_text("t,q_x,v_u,xi_t1\n0,0,0,0\n0.1,0,0,0\n")
    assert main(["analyze", str(log), "--scenario", str(path), "--out", str(tmp_path / "a")]) == 2
    assert main(["identify-lag", str(path), "--logs", str(log), "--lags", "0", "0.1", "0.2"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2 and all("detection.arm_time: auto needs a simulated pilot run"
                                   in line and "--arm-time auto" in line for line in lines)
    assert not (tmp_path / "a").exists()


def test_the_diagram_of_an_auto_scenario_needs_no_pilot(natural, tmp_path):
    path = tmp_path / "auto.yaml"
    path.write_text(natural)
    assert main(["diagram", str(path), "--out", str(tmp_path / "d")]) == 0
    assert (tmp_path / "d" / "auto.dot").is_file()


def test_the_systems_refuse_an_unresolved_auto():
    from fdi_drake.systems.diagram import build_fdi_diagram

    with pytest.raises(ValueError, match="detection.arm_time is 'auto': choose it first"):
        build_fdi_diagram(with_arm_time(Scenario(duration=10.0), "auto"))
    np.testing.assert_equal(with_arm_time(Scenario(), 5.0).detection.arm_time, 5.0)


@pytest.mark.slow
def test_the_simulated_calibration_arms_where_the_pilot_says_and_writes_it(natural, tmp_path,
                                                                          capsys):
    path = tmp_path / "noisy.yaml"
    path.write_text(natural + "duration: 1500\nsensors: {seed: 1, noise_std: {q: [0.01], "
                              "v: [0.002]}}\n")
    out = tmp_path / "cal"
    assert main(["calibrate", str(path), "--hours", "0.5", "--workers", "1", "--quiet",
                 "--out", str(out)]) == 0
    numbers = json.loads((out / "calibration.json").read_text())
    arm = numbers["arm_time_auto"]["arm_time"]
    assert 0.0 < arm < 1500.0 and numbers["arm_time_auto"]["pilot_seed"] == 1001
    import yaml
    fragment = yaml.safe_load((out / "calibration.yaml").read_text().split(
        "# paste into the scenario:\n")[-1])
    assert fragment["detection"]["arm_time"] == arm
    # armed there, the runs' armed hours are counted from it
    assert numbers["armed_hours"] == pytest.approx(
        numbers["runs"] * (1500.0 - arm) / 3600.0)
