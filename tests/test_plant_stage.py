"""A plant that is not its model (``plant:``: thruster lag, saturation, reverse thrust,
unmodelled drag) and the actuator lag the FDI is told of (``actuator:``): each against
hand values, their one-line scenario errors, and nothing built when they are off."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from fdi_drake.app.analyze import analysis_scenario
from fdi_drake.app.recorded_log import RecordedLog
from fdi_drake.config.scenario import (
    ScenarioError,
    Scenario,
    load_scenario_text,
    new_scenario,
    scenario_to_yaml,
    with_seed,
)
from fdi_drake.fdi.actuators import ReverseThrust, command_bounds
from fdi_drake.fdi.unmodelled_drag import UnmodelledDrag, unmodelled_drag_acceleration
from fdi_drake.models import get_model
from fdi_drake.models.uuv3dof import MODEL
from fdi_drake.models.uuv3dof import dynamics as uuv3dof
from fdi_drake.models.uuv3dof.parameters import INDEX, PAPER_TRUE
from fdi_drake.systems import VehiclePlant
from fdi_drake.systems.actuators import add_actuator_stage, first_order_lag
from fdi_drake.systems.diagram import build_fdi_diagram, build_replay_diagram

ROV = get_model("bluerov2_heavy")
Q = np.array([1.0, -2.0, 0.4])
V = np.array([0.3, -0.2, 0.5])
XI = np.array([0.8, -0.5, 0.3])
STAGE_SYSTEMS = {"thruster_lag", "thruster_saturation", "reverse_thrust", "actuator_lag"}


def system_names(diagram):
    return {system.get_name() for system in diagram.GetSystems()}


# --------------------------------------------------------------------------- reverse thrust


def test_reverse_thrust_of_the_signed_square_curve_is_sqrt_ratio_times_the_command():
    # 3-DOF: thrust xi |xi| (eq. 21), so r x|x| = x'|x'| at x' = sqrt(r) x: a linear map,
    # which the table interpolates exactly.
    ratios = np.array([0.8, 0.5, 1.2])
    table = ReverseThrust(MODEL.thrust_curve, ratios, bounds=[2.0, 2.0, 2.0])
    rng = np.random.default_rng(1)
    for xi in rng.uniform(-2.0, 2.0, size=(200, 3)):
        expected = np.where(xi < 0, np.sqrt(ratios) * xi, xi)
        np.testing.assert_allclose(table(xi), expected, rtol=0, atol=1e-12)
    # positive commands pass unchanged, bit for bit
    np.testing.assert_array_equal(table(np.array([0.0, 0.3, 1.7])), [0.0, 0.3, 1.7])


def test_reverse_thrust_of_the_linear_default_curve(mass_damper):
    # the VehicleModel default: thrust proportional to the command, so x' = r x
    assert mass_damper.thrust_curve(np.array([-0.4])) == pytest.approx([-0.4])
    table = ReverseThrust(mass_damper.thrust_curve, [0.7], bounds=[1.5])
    for x in (-1.5, -1.0, -0.37, -1e-3):
        assert table(np.array([x]))[0] == pytest.approx(0.7 * x, abs=1e-12)


def test_reverse_thrust_on_the_t200_curve_to_a_stated_tolerance():
    # BlueROV2: the T200's odd 9th-order polynomial. Thrust of the mapped command within
    # 1e-4 N (measured 1.7e-5 N) of ratio x the curve's, 30.6 N at full command.
    ratios = np.array([0.8, 0.7, 0.9, 0.75, 0.8, 0.5, 0.95, 1.0])
    table = ReverseThrust(ROV.thrust_curve, ratios, bounds=np.ones(8))
    xi = np.random.default_rng(2).uniform(-1.0, 1.0, size=(2000, 8))
    mapped = np.array([table(x) for x in xi])
    expected = np.where(xi < 0, ratios, 1.0) * ROV.thrust_curve(xi)
    np.testing.assert_allclose(ROV.thrust_curve(mapped), expected, rtol=0, atol=1e-4)
    assert np.all(mapped[xi >= 0] == xi[xi >= 0])
    assert np.all((mapped < 0) == (xi < 0))
    # hand value: F(-0.5) = -(8.9 / 2 + 176 / 8 - 404.1 / 32 + 389.9 / 128 - 140.3 / 512)
    f_half = 8.9 / 2 + 176 / 8 - 404.1 / 32 + 389.9 / 128 - 140.3 / 512
    x = table(np.full(8, -0.5))
    np.testing.assert_allclose(ROV.thrust_curve(x), -ratios * f_half, atol=1e-4)


def test_reverse_thrust_beyond_the_curves_reach_gives_its_peak():
    # r = 1.2 near full command asks more than the T200's peak (30.62 N at |xi| = 0.972):
    # the thruster gives its peak, no more
    table = ReverseThrust(ROV.thrust_curve, np.full(8, 1.2), bounds=np.ones(8))
    grid = np.linspace(0.0, 1.0, 100001)
    peak_command = grid[np.argmax(ROV.thrust_curve(grid))]
    x = table(np.full(8, -1.0))
    np.testing.assert_allclose(x, -peak_command, atol=1e-3)
    assert ROV.thrust_curve(x)[0] == pytest.approx(-ROV.thrust_curve(np.array([peak_command]))[0],
                                                   abs=1e-4)


def test_command_bounds():
    np.testing.assert_array_equal(command_bounds([[1.0, -0.5, 0.0], [0.5, 0.5, 0.0]]),
                                  [1.5, 1.0, 1.0])  # an idle input: any bound
    np.testing.assert_array_equal(command_bounds([1.0, 2.0, 3.0], limits=[2.0, 1.0, 2.0]),
                                  [1.0, 1.0, 2.0])


# --------------------------------------------------------------------------- lag and stage


@pytest.mark.parametrize("time_constants", [[0.3, 0.3, 0.3], [0.1, 0.2, 0.4], [0.1, 0.0, 0.4]])
def test_first_order_lag_derivatives_and_output(time_constants):
    tau = np.array(time_constants)
    lag = first_order_lag(tau)
    context = lag.CreateDefaultContext()
    state = context.get_continuous_state_vector().CopyToVector()
    lagged = tau > 0
    assert state.size == lagged.sum() and np.all(state == 0.0)  # thrusters at rest
    x = np.array([0.4, -0.2, 1.1])[lagged]
    context.SetContinuousState(x)
    u = np.array([1.0, -1.0, 0.5])
    lag.get_input_port(0).FixValue(context, u)
    rates = lag.EvalTimeDerivatives(context).CopyToVector()
    np.testing.assert_allclose(rates, (u[lagged] - x) / tau[lagged], rtol=1e-15)
    expected_output = u.copy()  # tau = 0 passes straight through
    expected_output[lagged] = x
    np.testing.assert_allclose(lag.get_output_port(0).Eval(context), expected_output,
                               rtol=1e-15)


def stage(plant_settings, source, model=MODEL, amplitudes=(1.0, 1.0, 1.0)):
    """The actuator stage behind a constant command `source`: (diagram, its output)."""
    builder = DiagramBuilder()
    command = builder.AddSystem(ConstantVectorSource(np.asarray(source, dtype=float)))
    port = add_actuator_stage(builder, command.get_output_port(0), model, plant_settings,
                              np.atleast_2d(amplitudes))
    builder.ExportOutput(port, "actuated")
    return builder.Build()


def test_stage_is_lag_then_saturation_then_reverse_thrust():
    s = Scenario()
    s.plant.thruster_time_constant = [0.25]
    s.plant.input_limit = [2.0, 2.0, 1.0]
    s.plant.reverse_thrust_ratio = [0.81]
    diagram = stage(s.plant, XI, amplitudes=[3.0, 3.0, 3.0])
    assert {"thruster_lag", "thruster_saturation", "reverse_thrust"} <= system_names(diagram)
    context = diagram.CreateDefaultContext()
    x = np.array([3.0, -3.0, -0.5])  # the lag's state: what the thrusters got so far
    context.SetContinuousState(x)
    # saturated to [2, -2, -0.5] (limits 2, 2, 1), then negative commands x sqrt(0.81)
    np.testing.assert_allclose(diagram.GetOutputPort("actuated").Eval(context),
                               [2.0, -2.0 * 0.9, -0.5 * 0.9], rtol=1e-12)
    np.testing.assert_allclose(diagram.EvalTimeDerivatives(context).CopyToVector(),
                               (XI - x) / 0.25, rtol=1e-15)


def test_reverse_thrust_is_cpp_on_homogeneous_curves_and_a_table_otherwise():
    s = Scenario()
    s.plant.reverse_thrust_ratio = [0.64, 0.81, 1.0]
    diagram = stage(s.plant, [0.0, 0.0, 0.0])
    cpp = {"reverse_thrust_negative_part", "reverse_thrust_join", "reverse_thrust"}
    assert cpp <= system_names(diagram)
    assert diagram.GetSubsystemByName("reverse_thrust").get_name() == "reverse_thrust"
    assert type(diagram.GetSubsystemByName("reverse_thrust")).__name__ == "MatrixGain"
    for xi in ([-1.0, -2.0, -3.0], [0.5, -0.5, 7.0]):  # beyond the bounds too: exact
        out = stage(s.plant, xi)
        value = out.GetOutputPort("actuated").Eval(out.CreateDefaultContext())
        xi = np.array(xi)
        np.testing.assert_allclose(value, np.where(xi < 0, [0.8, 0.9, 1.0], 1.0) * xi,
                                   rtol=1e-15)
    rov = new_scenario("bluerov2_heavy")
    rov.plant.reverse_thrust_ratio = [0.8]
    table = stage(rov.plant, np.zeros(8), model=ROV, amplitudes=np.ones(8))
    assert type(table.GetSubsystemByName("reverse_thrust")).__name__ == "ReverseThrustStage"


def test_stage_with_nothing_set_is_the_port_itself():
    builder = DiagramBuilder()
    command = builder.AddSystem(ConstantVectorSource(XI))
    port = command.get_output_port(0)
    assert add_actuator_stage(builder, port, MODEL, Scenario().plant, np.ones((1, 3))) is port
    neutral = Scenario().plant
    neutral.thruster_time_constant, neutral.reverse_thrust_ratio = [0.0], [1.0, 1.0, 1.0]
    assert add_actuator_stage(builder, port, MODEL, neutral, np.ones((1, 3))) is port


def test_bluerov2_stage_reverse_thrust_per_input():
    s = new_scenario("bluerov2_heavy")
    s.plant.reverse_thrust_ratio = [0.8, 0.8, 0.8, 0.8, 0.7, 0.7, 0.7, 0.7]
    xi = np.array([0.3, -0.3, 0.6, -0.6, 0.2, -0.2, 0.9, -0.9])
    diagram = stage(s.plant, xi, model=ROV, amplitudes=np.ones(8))
    actuated = diagram.GetOutputPort("actuated").Eval(diagram.CreateDefaultContext())
    ratios = np.where(xi < 0, s.plant.reverse_thrust_ratio, 1.0)
    np.testing.assert_allclose(ROV.thrust_curve(actuated), ratios * ROV.thrust_curve(xi),
                               atol=1e-4)


# --------------------------------------------------------------------------- unmodelled drag


def test_unmodelled_drag_acceleration_by_hand():
    m = np.diag([2.0, 4.0, 0.5])
    c = np.array([1.0, 0.5, 3.0])
    v = np.array([0.3, -0.2, 0.5])
    # -c_i |v_i| v_i / m_i
    np.testing.assert_allclose(unmodelled_drag_acceleration(m, c, v),
                               [-0.09 / 2.0, 0.5 * 0.04 / 4.0, -3.0 * 0.25 / 0.5], rtol=1e-15)
    coupled = np.array([[2.0, 0.5, 0.0], [0.5, 4.0, 0.0], [0.0, 0.0, 0.5]])
    force = -c * np.abs(v) * v
    np.testing.assert_allclose(coupled @ unmodelled_drag_acceleration(coupled, c, v), force,
                               atol=1e-15)


def test_unmodelled_drag_caches_the_inverse_per_theta():
    c, v = np.array([2.0, 1.0, 0.3]), np.array([0.3, -0.2, 0.5])
    drag = UnmodelledDrag(c, uuv3dof.mass_matrix)
    theta = np.array(PAPER_TRUE, dtype=float)
    for _ in range(2):
        np.testing.assert_allclose(drag.acceleration(theta, v), unmodelled_drag_acceleration(
            uuv3dof.mass_matrix(theta), c, v), rtol=1e-12)
    theta[INDEX["m11"]] *= 2.0  # a mass fault: a new inverse
    np.testing.assert_allclose(drag.acceleration(theta, v), unmodelled_drag_acceleration(
        uuv3dof.mass_matrix(theta), c, v), rtol=1e-12)


def plant_rates(plant, theta=PAPER_TRUE, current=None):
    context = plant.CreateDefaultContext()
    context.SetContinuousState(np.concatenate([Q, V]))
    plant.GetInputPort("xi").FixValue(context, XI)
    plant.GetInputPort("theta_pa").FixValue(context, np.asarray(theta, dtype=float))
    if current is not None:
        plant.GetInputPort("current").FixValue(context, np.asarray(current, dtype=float))
    return plant.EvalTimeDerivatives(context).CopyToVector()


def test_plant_adds_the_unmodelled_drag_on_the_relative_velocity():
    c = np.array([2.0, 1.0, 0.3])
    m = uuv3dof.mass_matrix(PAPER_TRUE)
    extra = plant_rates(VehiclePlant(MODEL, unmodelled_drag=c)) - plant_rates(VehiclePlant(MODEL))
    np.testing.assert_array_equal(extra[:3], 0.0)  # kinematics untouched
    np.testing.assert_allclose(m @ extra[3:], -c * np.abs(V) * V, atol=1e-12)
    # the same plant as the model with its diagonal quadratic drag c higher
    theta = np.array(PAPER_TRUE, dtype=float)
    for name, ci in zip(("d1_11", "d2_22", "d3_33"), c):
        theta[INDEX[name]] += ci
    np.testing.assert_allclose(plant_rates(VehiclePlant(MODEL, unmodelled_drag=c)),
                               plant_rates(VehiclePlant(MODEL), theta=theta), atol=1e-12)
    # with a current, on v_r
    current = np.array([0.3, -0.2])
    v_r = uuv3dof.relative_velocity(Q, V, current)
    with_current = (plant_rates(VehiclePlant(MODEL, with_current=True, unmodelled_drag=c),
                                current=current)
                    - plant_rates(VehiclePlant(MODEL, with_current=True), current=current))
    np.testing.assert_allclose(m @ with_current[3:], -c * np.abs(v_r) * v_r, atol=1e-12)
    assert np.max(np.abs(with_current - extra)) > 1e-3  # the current matters


# --------------------------------------------------------------------------- the diagram


def test_off_by_default_no_stage_systems():
    for scenario in (Scenario(), new_scenario("bluerov2_heavy")):
        assert not scenario.plant.enabled()
        fdi = build_fdi_diagram(scenario)
        assert not system_names(fdi.diagram) & STAGE_SYSTEMS
        # the plant's xi is the control input's: the same value in a default context
        context = fdi.diagram.CreateDefaultContext()
        plant_xi = fdi.plant.GetInputPort("xi").Eval(
            fdi.plant.GetMyContextFromRoot(context))
        np.testing.assert_array_equal(plant_xi, fdi.control_input.get_output_port(0).Eval(
            fdi.control_input.GetMyContextFromRoot(context)))


def test_plant_sees_the_stage_and_the_fdi_the_commands_as_sent():
    s = Scenario(duration=2.0)
    s.plant.thruster_time_constant = [0.3]
    s.plant.reverse_thrust_ratio = [0.64]
    fdi = build_fdi_diagram(s)
    assert {"thruster_lag", "reverse_thrust"} <= system_names(fdi.diagram)
    context = fdi.diagram.CreateDefaultContext()
    context.SetTime(1.0)
    lag = fdi.diagram.GetSubsystemByName("thruster_lag")
    lag_context = lag.GetMyMutableContextFromRoot(context)
    x = np.array([0.5, -0.4, -1.0])
    lag_context.SetContinuousState(x)
    sent = fdi.control_input.get_output_port(0).Eval(
        fdi.control_input.GetMyContextFromRoot(context))
    np.testing.assert_allclose(sent, np.sin(np.array(s.inputs.frequency) * 1.0
                                            + np.array(s.inputs.phase)), rtol=1e-12)
    np.testing.assert_allclose(lag.EvalTimeDerivatives(lag_context).CopyToVector(),
                               (sent - x) / 0.3, rtol=1e-12)
    plant_xi = fdi.plant.GetInputPort("xi").Eval(fdi.plant.GetMyContextFromRoot(context))
    np.testing.assert_allclose(plant_xi, [0.5, -0.4 * 0.8, -1.0 * 0.8], atol=1e-12)
    for system in (fdi.estimator, fdi.detector):
        seen = system.GetInputPort("xi").Eval(system.GetMyContextFromRoot(context))
        np.testing.assert_array_equal(seen, sent)


def test_fdi_sees_the_commands_through_the_known_actuator_lag():
    s = Scenario(duration=2.0)
    s.actuator.time_constant = [0.2, 0.2, 0.5]
    fdi = build_fdi_diagram(s)
    assert system_names(fdi.diagram) & STAGE_SYSTEMS == {"actuator_lag"}
    context = fdi.diagram.CreateDefaultContext()
    context.SetTime(0.7)
    lag = fdi.diagram.GetSubsystemByName("actuator_lag")
    lag_context = lag.GetMyMutableContextFromRoot(context)
    x = np.array([0.3, -0.6, 0.1])
    lag_context.SetContinuousState(x)
    sent = fdi.control_input.get_output_port(0).Eval(
        fdi.control_input.GetMyContextFromRoot(context))
    np.testing.assert_allclose(lag.EvalTimeDerivatives(lag_context).CopyToVector(),
                               (sent - x) / np.array([0.2, 0.2, 0.5]), rtol=1e-12)
    for system in (fdi.estimator, fdi.detector):
        seen = system.GetInputPort("xi").Eval(system.GetMyContextFromRoot(context))
        np.testing.assert_array_equal(seen, x)
    # the plant gets the commands as sent (the FDI's model is not the plant)
    plant_xi = fdi.plant.GetInputPort("xi").Eval(fdi.plant.GetMyContextFromRoot(context))
    np.testing.assert_array_equal(plant_xi, sent)


def test_replay_applies_the_actuator_lag_and_not_the_plant():
    n = 50
    xi = np.tile([1.0, -1.0, 0.5], (n, 1))
    log = RecordedLog(np.arange(n) * 0.1, np.zeros((n, 3)), np.zeros((n, 3)), xi)
    s = Scenario()
    s.actuator.time_constant = [0.4]
    s.plant.thruster_time_constant = [0.3]
    analysed = analysis_scenario(s, log)
    assert analysed.actuator.time_constant == [0.4] and not analysed.plant.enabled()
    replay = build_replay_diagram(analysed, log)
    assert system_names(replay.diagram) & STAGE_SYSTEMS == {"actuator_lag"}
    context = replay.diagram.CreateDefaultContext()
    context.SetTime(1.0)
    lag = replay.diagram.GetSubsystemByName("actuator_lag")
    lag_context = lag.GetMyMutableContextFromRoot(context)
    x = np.array([0.2, 0.0, -0.3])
    lag_context.SetContinuousState(x)
    np.testing.assert_allclose(lag.EvalTimeDerivatives(lag_context).CopyToVector(),
                               (xi[0] - x) / 0.4, rtol=1e-12)
    seen = replay.estimator.GetInputPort("xi").Eval(
        replay.estimator.GetMyContextFromRoot(context))
    np.testing.assert_array_equal(seen, x)


def test_sampled_vehicle_stage_takes_the_held_commands():
    s = Scenario(duration=2.0)
    s.sensors.sampled = True
    s.plant.thruster_time_constant = [0.3]
    fdi = build_fdi_diagram(s)
    lag = fdi.diagram.GetSubsystemByName("thruster_lag")
    held = fdi.diagram.GetSubsystemByName("sampled_xi")
    context = fdi.diagram.CreateDefaultContext()
    held_context = held.GetMyMutableContextFromRoot(context)
    np.testing.assert_array_equal(
        lag.get_input_port(0).Eval(lag.GetMyContextFromRoot(context)),
        held.GetOutputPort("held").Eval(held_context))
    plant_xi = fdi.plant.GetInputPort("xi").Eval(fdi.plant.GetMyContextFromRoot(context))
    np.testing.assert_array_equal(plant_xi, 0.0)  # the lag's zero initial state


# --------------------------------------------------------------------------- scenario


def test_sections_load_from_yaml_one_or_per_input():
    s = load_scenario_text("plant:\n  thruster_time_constant: [0.2]\n"
                           "  reverse_thrust_ratio: [0.8, 0.7, 0.9]\n  input_limit: [1.5]\n"
                           "  unmodelled_drag: [1.0, 2.0, 0.0]\n"
                           "actuator:\n  time_constant: [0.25]\n")
    np.testing.assert_array_equal(s.plant.time_constants(3), [0.2, 0.2, 0.2])
    np.testing.assert_array_equal(s.plant.reverse_ratios(3), [0.8, 0.7, 0.9])
    np.testing.assert_array_equal(s.plant.input_limits(3), [1.5, 1.5, 1.5])
    np.testing.assert_array_equal(s.plant.drag_coefficients(), [1.0, 2.0, 0.0])
    np.testing.assert_array_equal(s.actuator.time_constants(3), [0.25, 0.25, 0.25])
    rov = load_scenario_text("model: bluerov2_heavy\nisolation: {method: fast}\n"
                             "plant:\n  reverse_thrust_ratio: [0.8]\n"
                             "  unmodelled_drag: [1, 1, 1, 0.1, 0.1, 0.1]\n")
    np.testing.assert_array_equal(rov.plant.reverse_ratios(8), np.full(8, 0.8))
    default = Scenario()
    assert (default.plant.time_constants(3), default.plant.reverse_ratios(3),
            default.plant.input_limits(3), default.plant.drag_coefficients(),
            default.actuator.time_constants(3)) == (None,) * 5


def test_sections_survive_the_yaml_round_trip_and_a_seed_change():
    # (Monte Carlo, calibration and campaign workers get their scenario as YAML)
    s = new_scenario("bluerov2_heavy")
    s.isolation.method = "fast"
    s.plant.reverse_thrust_ratio = [0.8]
    s.plant.unmodelled_drag = [1.0, 1.0, 1.0, 0.1, 0.1, 0.1]
    s.actuator.time_constant = [0.1] * 8
    back = load_scenario_text(scenario_to_yaml(s))
    assert back == s
    seeded = with_seed(back, 7)
    assert seeded.plant == s.plant and seeded.actuator == s.actuator


@pytest.mark.parametrize("text, field, problem", [
    ("plant:\n  thruster_time_constant: [0.1, 0.2]\n", "plant.thruster_time_constant",
     "expected 1 entry (every command) or 3"),
    ("plant:\n  thruster_time_constant: [-0.1]\n", "plant.thruster_time_constant[0]",
     "must be >= 0"),
    ("plant:\n  reverse_thrust_ratio: [0.8, 0.0, 0.8]\n", "plant.reverse_thrust_ratio[1]",
     "must be > 0"),
    ("plant:\n  input_limit: [1, 1, 1, 1]\n", "plant.input_limit", "got 4"),
    ("plant:\n  input_limit: [-1]\n", "plant.input_limit[0]", "must be > 0"),
    ("plant:\n  unmodelled_drag: [1.0]\n", "plant.unmodelled_drag",
     "expected exactly 3 entries (one per v channel"),
    ("plant:\n  unmodelled_drag: [1.0, -1.0, 0.0]\n", "plant.unmodelled_drag[1]",
     "must be >= 0"),
    ("plant:\n  reverse_thrust_ratio: [.nan]\n", "plant.reverse_thrust_ratio",
     "finite"),
    ("plant:\n  lag: [0.1]\n", "plant", "lag"),
    ("actuator:\n  time_constant: [0.1, 0.1]\n", "actuator.time_constant", "got 2"),
    ("actuator:\n  time_constant: [-0.2]\n", "actuator.time_constant[0]", "must be >= 0"),
    ("actuator:\n  asymmetric: 2\n", "actuator.asymmetric", "expected true or false"),
    ("model: bluerov2_heavy\nisolation: {method: fast}\n"
     "plant:\n  thruster_time_constant: [0.1, 0.1, 0.1]\n",
     "plant.thruster_time_constant", "or 8"),
])
def test_bad_sections_are_one_line_errors_naming_the_field(text, field, problem):
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, source="bad.yaml")
    message = str(info.value)
    assert "\n" not in message and message.startswith("bad.yaml: "), message
    assert field in message and problem in message, message


def test_validate_catches_sections_built_in_python():
    from fdi_drake.config.scenario import validate

    s = Scenario()
    s.plant.input_limit = [0.0]
    with pytest.raises(ScenarioError, match=r"^<scenario>: plant\.input_limit\[0\]: must be > 0"):
        validate(s)
