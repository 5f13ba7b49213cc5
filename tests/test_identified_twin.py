"""The identified twin (``app.identified_twin``): the simulated vehicle made of the FDI's
identified nominal and actuator model; its plant moves as the FDI's model says at that
nominal; ``calibrate-isolation --twin``'s one-line errors."""

import dataclasses

import numpy as np
import pytest

from fdi_drake.app.cli import main
from fdi_drake.app.identified_twin import (TwinError, identified_twin,
                                           input_of_actuator_parameters, no_tighter_than,
                                           reverse_ratios)
from fdi_drake.config.scenario import Actuator, Isolation, Plant, Scenario
from fdi_drake.fdi.actuators import ReverseThrust
from fdi_drake.models import get_model

RATIOS = (0.8, 0.7, 0.9)


def identified_scenario(ratios=RATIOS, scale=1.1):
    """The 3-DOF with asymmetric actuators, a lag the FDI knows, a plant the twin must
    not keep, and a nominal whose reverse coefficients are exactly `ratios` x forward."""
    scenario = Scenario(actuator=Actuator(time_constant=[0.12], asymmetric=True),
                        plant=Plant(thruster_time_constant=[0.3], reverse_thrust_ratio=[0.5],
                                    input_limit=[0.9], unmodelled_drag=[1.0, 2.0, 3.0]),
                        isolation=Isolation(nominal="given"), name="test")
    model = scenario.vehicle()
    theta = scenario.theta_true() * scale
    owner = input_of_actuator_parameters(model.base)
    for name, j in owner.items():
        theta[model.index[model.reverse_names[name]]] = ratios[j] * theta[model.index[name]]
    return dataclasses.replace(scenario, nominal=dict(zip(model.parameter_names,
                                                          map(float, theta))))


def test_each_actuator_parameter_belongs_to_its_column_of_a():
    owner = input_of_actuator_parameters(get_model("uuv3dof"))
    assert owner == {f"a{i}{j}": j - 1 for i in (1, 2, 3) for j in (1, 2, 3)}
    rov = input_of_actuator_parameters(get_model("bluerov2_heavy"))
    assert rov["a35"] == 4 and rov["a68"] == 7 and len(rov) == 48


def test_reverse_ratios_recover_the_per_input_ratio():
    scenario = identified_scenario()
    np.testing.assert_allclose(reverse_ratios(scenario.vehicle(), scenario.theta_nominal()),
                               RATIOS)


def test_twin_is_the_nominal_with_the_fdis_actuators_and_nothing_else():
    scenario = identified_scenario()
    twin = identified_twin(scenario)
    assert twin.plant.thruster_time_constant == [0.12]
    np.testing.assert_allclose(twin.plant.reverse_thrust_ratio, RATIOS)
    assert twin.plant.input_limit == [] and twin.plant.unmodelled_drag == []
    base = scenario.plant_model()
    np.testing.assert_allclose(twin.plant_theta(),
                               scenario.theta_nominal()[:base.num_parameters])
    # reverse coefficients exactly ratio x forward: the twin's nominal is the scenario's
    np.testing.assert_allclose(twin.theta_nominal(), scenario.theta_nominal())
    assert twin.sensors == scenario.sensors and twin.current == scenario.current
    assert twin.name == "test (identified twin)"


def test_twin_plant_moves_as_the_fdi_model_at_the_twins_nominal():
    """The plant (forward coefficients, negative commands through the reverse-thrust
    map) and the FDI's asymmetric model at the twin's nominal give one acceleration,
    even where the nominal's reverse coefficients are not one ratio per input."""
    scenario = identified_scenario()
    model = scenario.vehicle()
    theta = scenario.theta_nominal()
    theta[model.index["a31_rev"]] *= 1.2  # no longer one ratio for t1
    scenario = dataclasses.replace(scenario, nominal=dict(zip(model.parameter_names,
                                                              map(float, theta))))
    twin = identified_twin(scenario)
    base = twin.plant_model()
    stage = ReverseThrust(base.thrust_curve, twin.plant.reverse_thrust_ratio, [2.0] * 3)
    rng = np.random.default_rng(0)
    for _ in range(5):
        q, v, xi = rng.normal(size=3), rng.normal(size=3), rng.uniform(-1.5, 1.5, size=3)
        np.testing.assert_allclose(
            base.acceleration(twin.plant_theta(), q, v, stage(xi)),
            model.acceleration(twin.theta_nominal(), q, v, xi), rtol=1e-6, atol=1e-9)


def test_twin_without_an_identified_nominal_is_refused():
    with pytest.raises(TwinError, match="needs its nominal"):
        identified_twin(Scenario())
    scenario = dataclasses.replace(identified_scenario(),
                                   isolation=Isolation(nominal="latched"))
    with pytest.raises(TwinError, match="isolation.nominal: given"):
        identified_twin(scenario)


def test_cli_twin_of_a_scenario_without_nominal_is_one_line(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("isolation: {method: relative, gate: true}\n")
    assert main(["calibrate-isolation", str(path), "--twin", "--out",
                 str(tmp_path / "out")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fdi-drake: error: --twin: ")
    assert "needs its nominal" in lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


def test_no_tighter_than_keeps_the_wider_tolerance_of_each_parameter():
    fragment = {"settle_time": 600.0, "rel_tols": {"a11": 0.1, "a31": 0.2},
                "zero_floors": {"a21": 0.05}}
    logs = Isolation(rel_tols={"a11": 0.3, "a31": 0.1, "m22": 0.07},
                     zero_floors={"a21": 0.04, "a13": 0.2})
    merged, kept = no_tighter_than(fragment, logs)
    assert merged == {"settle_time": 600.0,
                      "rel_tols": {"a11": 0.3, "a31": 0.2, "m22": 0.07},
                      "zero_floors": {"a21": 0.05, "a13": 0.2}}
    assert kept == ["a11", "m22", "a13"]
    assert fragment["rel_tols"]["a11"] == 0.1  # not modified in place


SHORT_IDENTIFIED = """\
duration: 1200.0
nominal: {m22: 0.98, d2_33: 3.1}
actuator: {time_constant: [0.1]}
plant: {thruster_time_constant: [0.25], reverse_thrust_ratio: [0.7]}
faults:
  - {time: 900.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}
detection: {arm_time: 600.0}
isolation: {method: relative, gate: true, rel_tols: {d2_33: 5.0}}
"""


def test_cli_calibrate_isolation_on_the_twin(tmp_path, capsys):
    """The runs are the twin's; a tolerance the scenario (its logs) had wider stays."""
    import json

    import yaml

    source, cases = tmp_path / "short.yaml", tmp_path / "cases.yaml"
    source.write_text(SHORT_IDENTIFIED)
    cases.write_text("- name: t2 half\n"
                     "  faults: [{time: 300.0, scale: {a12: 0.5, a22: 0.5, a32: 0.5}}]\n"
                     "- name: t2 x0.6\n"
                     "  faults: [{time: 300.0, scale: {a12: 0.6, a22: 0.6, a32: 0.6}}]\n")
    out = tmp_path / "iso"
    assert main(["calibrate-isolation", str(source), "--twin", "--cases", str(cases),
                 "--out", str(out), "--settle-times", "0", "200", "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert "(its identified twin, seed 1001)" in err and "1 kept from the scenario's" in err
    fragment = yaml.safe_load((out / "calibration.yaml").read_text())["isolation"]
    assert fragment["rel_tols"]["d2_33"] == 5.0
    assert 0.0 < fragment["rel_tols"]["a11"] < 1.0   # the twin's own
    numbers = json.loads((out / "isolation_tolerances.json").read_text())
    assert numbers["kept_from_scenario"] == ["d2_33"]
    assert "identified twin" in numbers["scenario_file"]
