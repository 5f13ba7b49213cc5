"""Sensor noise and the ocean current: reproducibility, statistics, the plant's drag on the
relative velocity, no cost when off, and one-line errors for bad settings."""

import copy
import math
from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from fdi_drake.fdi import current as current_math
from fdi_drake.models.uuv3dof import dynamics as uuv3dof
from fdi_drake.app.cli import main
from fdi_drake.systems.diagram import LOGGED_SIGNALS, build_fdi_diagram, make_simulator
from fdi_drake.models.uuv3dof.parameters import PAPER_TRUE
from fdi_drake.config.scenario import Fault, Scenario, load_scenario
from fdi_drake.models.uuv3dof import MODEL
from fdi_drake.systems import CurrentSource, Sensors, VehiclePlant, seed_random_source

Q = np.array([1.0, -2.0, 0.4])
V = np.array([0.3, -0.2, 0.5])
XI = np.array([0.8, -0.5, 0.3])
STD_Q, STD_V = [0.05, 0.05, 0.002], [0.005, 0.005, 0.002]  # DVL grade (issue 7)


def noisy_scenario(duration=30.0):
    s = Scenario(duration=duration, faults=[Fault(time=12.0, scale={"a11": 0.5})])
    s.sensors.noise_std.q, s.sensors.noise_std.v = list(STD_Q), list(STD_V)
    s.sensors.bias.v = [0.01, 0.0, -0.002]
    s.current.velocity = [0.1, 0.0]
    s.current.std = 0.02
    return s


def run_logs(scenario):
    fdi = build_fdi_diagram(scenario)
    simulator = make_simulator(fdi, scenario)
    simulator.AdvanceTo(scenario.duration)
    return fdi.logs(simulator.get_context())


def assert_same_logs(a, b):
    assert a.keys() == b.keys()
    for name in a:
        for i in range(2):  # times, values
            assert np.array_equal(a[name][i], b[name][i], equal_nan=True), name


def test_same_seeds_same_bits_other_seeds_differ():
    scenario = noisy_scenario()
    logs = run_logs(scenario)
    assert {"q_measured", "v_measured", "current"} <= logs.keys()
    assert_same_logs(logs, run_logs(copy.deepcopy(scenario)))

    other_sensors = copy.deepcopy(scenario)
    other_sensors.sensors.seed = 2
    logs_s = run_logs(other_sensors)
    assert not np.array_equal(logs_s["q_measured"][1], logs["q_measured"][1])
    assert not np.array_equal(logs_s["theta_hat"][1], logs["theta_hat"][1])
    # The sensors' seed is theirs alone: the current is unchanged. (The plant's motion is
    # not bit for bit: error control steps the whole state, estimator included.)
    assert np.array_equal(logs_s["current"][1], logs["current"][1])

    other_current = copy.deepcopy(scenario)
    other_current.current.seed = 2
    logs_c = run_logs(other_current)
    assert not np.array_equal(logs_c["current"][1], logs["current"][1])
    assert not np.array_equal(logs_c["q"][1], logs["q"][1])
    # Same noise draws: the measurement error is the same wherever the plant went.
    error = logs["v_measured"][1] - logs["v"][1]
    np.testing.assert_allclose(logs_c["v_measured"][1] - logs_c["v"][1], error, atol=1e-12)


def simulate_alone(system, port, duration, publish_period, seed, inputs=()):
    """`system` in a diagram of its own (constant `inputs` on its input ports), its output
    `port` logged every `publish_period` s; returns (times, values)."""
    builder = DiagramBuilder()
    builder.AddSystem(system)
    for i, value in enumerate(inputs):
        source = builder.AddSystem(ConstantVectorSource(np.asarray(value, dtype=float)))
        builder.Connect(source.get_output_port(0), system.get_input_port(i))
    logger = LogVectorOutput(system.GetOutputPort(port), builder, publish_period=publish_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    seed_random_source(system, diagram, simulator.get_mutable_context(), seed)
    simulator.AdvanceTo(duration)
    log = logger.FindLog(simulator.get_context())
    return np.array(log.sample_times()), np.array(log.data()).T


def test_sensor_noise_statistics_hold_and_bias():
    period, n = 0.1, 20_000
    bias_q, bias_v = [0.1, -0.2, 0.003], [0.02, 0.0, -0.001]
    std = np.array(STD_Q + STD_V)
    q, v = np.array([3.0, -7.0, 0.2]), np.array([0.4, -0.1, 0.05])
    errors = []
    for name, truth in (("q", q), ("v", v)):
        t, measured = simulate_alone(Sensors(STD_Q, STD_V, bias_q, bias_v, period=period),
                                     name, n * period, period / 4, seed=7, inputs=(q, v))
        # Held over each period: the four samples logged in (k T, (k+1) T] are equal
        # (a sample at k T is logged before that instant's update).
        held = measured[1:].reshape(-1, 4, 3)
        assert np.all(held == held[:, :1, :])
        errors.append(held[:, 0, :] - truth)
    error = np.hstack(errors)  # one row per period: x, z, pitch, surge, heave, pitch rate
    count = error.shape[0]
    assert count == n
    mean = error.mean(axis=0)
    np.testing.assert_array_less(np.abs(mean - (bias_q + bias_v)), 4 * std / math.sqrt(count))
    np.testing.assert_array_less(np.abs(error.std(axis=0) / std - 1), 4 / math.sqrt(2 * count))
    # Independent channels and independent draws from one period to the next.
    unit = (error - mean) / error.std(axis=0)
    correlation = unit.T @ unit / count
    np.testing.assert_array_less(np.abs(correlation - np.eye(6)), 4 / math.sqrt(count))
    lag1 = (unit[1:] * unit[:-1]).mean(axis=0)
    np.testing.assert_array_less(np.abs(lag1), 4 / math.sqrt(count))


def test_sensors_bias_only_is_exact_and_deterministic():
    sensors = Sensors([0.0] * 3, [0.0] * 3, [0.1, 0.0, 0.0], [0.0, 0.0, 0.02])
    assert sensors.noise is None
    _, measured = simulate_alone(sensors, "v", 1.0, 0.1, seed=1, inputs=(Q, V))
    np.testing.assert_array_equal(measured, np.tile(V + [0.0, 0.0, 0.02], (len(measured), 1)))


def system_names(fdi):
    return sorted(system.get_name() for system in fdi.diagram.GetSystems())


def test_off_by_default_no_extra_systems_or_ports():
    base = build_fdi_diagram(Scenario())
    core = ["control_input", "detector", "estimator", "fault_injector", "isolator", "plant",
            "plant_state_split"]
    assert system_names(base) == sorted(core + [f"log_{name}" for name in LOGGED_SIGNALS])
    assert base.sensors is None and base.current is None and base.random_sources == []
    assert base.plant.num_input_ports() == 2  # xi, theta_pa: no current port

    with_sensors = Scenario()
    with_sensors.sensors.noise_std.v = [0.01, 0.0, 0.0]
    fdi = build_fdi_diagram(with_sensors)
    assert system_names(fdi) == sorted(system_names(base)
                                       + ["sensors", "log_q_measured", "log_v_measured"])
    assert fdi.current is None and fdi.plant.num_input_ports() == 2

    with_current = Scenario()
    with_current.current.velocity = [0.1, 0.0]
    fdi = build_fdi_diagram(with_current)
    assert system_names(fdi) == sorted(system_names(base) + ["current", "log_current"])
    assert fdi.sensors is None
    assert fdi.plant.GetInputPort("current").size() == 2
    # A constant current needs no random source.
    assert [s.get_name() for s in fdi.current.GetSystems()] == ["velocity"]


def test_current_gauss_markov_statistics():
    velocity, std, time_constant = np.array([0.1, -0.05]), 0.02, 5.0
    source = CurrentSource(velocity, std, time_constant)
    dt = source.sample_period
    assert dt == current_math.sample_period(time_constant) == 0.25
    a = math.exp(-dt / time_constant)
    n = 80_000
    t, c = simulate_alone(source, "current", n * dt, dt, seed=3)
    x = c[1:] - velocity  # one held sample per period, both components
    count = x.shape[0]
    assert count == n
    # Effective number of independent samples of an AR(1) sequence with coefficient a.
    n_eff = count * (1 - a) / (1 + a)
    np.testing.assert_array_less(np.abs(x.mean(axis=0)), 4 * std / math.sqrt(n_eff))
    # var of the sample variance of AR(1): 2 s^4 / n (1 + a^2) / (1 - a^2)
    rel_std = math.sqrt(0.5 / count * (1 + a * a) / (1 - a * a))
    np.testing.assert_array_less(np.abs(x.std(axis=0) / std - 1), 4 * rel_std)
    unit = (x - x.mean(axis=0)) / x.std(axis=0)
    lag1 = (unit[1:] * unit[:-1]).mean(axis=0)
    np.testing.assert_array_less(np.abs(lag1 - a), 4 * math.sqrt((1 - a * a) / count))
    # One correlation time later: exp(-1).
    lag = round(time_constant / dt)
    np.testing.assert_array_less(np.abs((unit[lag:] * unit[:-lag]).mean(axis=0) - math.exp(-1)),
                                 4 * math.sqrt(2 / n_eff))
    # Stationary from the start: the initial state is drawn from N(velocity, std^2),
    # not set to the mean.
    starts = np.array([simulate_alone(CurrentSource(velocity, std, time_constant), "current",
                                      0.0, dt, seed=seed)[1][0] for seed in range(200)])
    np.testing.assert_array_less(np.abs(starts.std(axis=0) / std - 1), 4 / math.sqrt(400))


def test_current_is_held_over_each_sample_period():
    source = CurrentSource([0.1, 0.0], 0.02, 100.0)
    _, c = simulate_alone(source, "current", 100.0, source.sample_period / 4, seed=5)
    held = c[1:].reshape(-1, 4, 2)  # (k dt, (k+1) dt]: one sample
    assert np.all(held == held[:, :1, :])
    assert np.all(np.diff(held[:, 0, :], axis=0) != 0.0)


def test_constant_current_is_exact():
    _, c = simulate_alone(CurrentSource([0.1, -0.03]), "current", 5.0, 0.5, seed=1)
    np.testing.assert_array_equal(c, np.tile([0.1, -0.03], (len(c), 1)))


def plant_derivatives(plant, current=None, q=Q, v=V):
    context = plant.CreateDefaultContext()
    context.SetContinuousState(np.concatenate([q, v]))
    plant.GetInputPort("xi").FixValue(context, XI)
    plant.GetInputPort("theta_pa").FixValue(context, PAPER_TRUE)
    if current is not None:
        plant.GetInputPort("current").FixValue(context, np.asarray(current, dtype=float))
    return plant.EvalTimeDerivatives(context).CopyToVector()


def test_plant_drag_acts_on_the_velocity_relative_to_the_water():
    plant = VehiclePlant(MODEL, with_current=True)
    still = plant_derivatives(VehiclePlant(MODEL))
    # Zero current: today's derivatives, bit for bit.
    np.testing.assert_array_equal(plant_derivatives(plant, [0.0, 0.0]), still)

    current = np.array([0.3, -0.2])
    xdot = plant_derivatives(plant, current)
    # The kinematics stay over ground.
    np.testing.assert_array_equal(xdot[:3], still[:3])
    # By hand: body-frame current R(q) c with R = [[cos, -sin], [sin, cos]], the inverse
    # of the kinematics' world velocity R^T (v1, v2).
    c, s = math.cos(Q[2]), math.sin(Q[2])
    v_r = V - [c * current[0] - s * current[1], s * current[0] + c * current[1], 0.0]
    vdot = xdot[3:]
    m = uuv3dof.mass_matrix(PAPER_TRUE)
    still_residual = uuv3dof.direct_form_residual(PAPER_TRUE, vdot, V, Q, XI)  # D(v) v in it
    drag_change = (uuv3dof.drag_matrix(PAPER_TRUE, v_r) @ v_r
                   - uuv3dof.drag_matrix(PAPER_TRUE, V) @ V)
    np.testing.assert_allclose(still_residual + drag_change, 0.0, atol=1e-12)
    assert np.max(np.abs(vdot - still[3:])) > 0.01  # the current matters
    assert np.max(np.abs(m @ (vdot - still[3:]) + drag_change)) < 1e-12

    # Drifting with the water (current = the vehicle's world velocity): no translational
    # drag, only the pitch rate's.
    drifting = plant_derivatives(plant, still[:2])
    v_pitch_only = np.array([0.0, 0.0, V[2]])
    residual = (uuv3dof.direct_form_residual(PAPER_TRUE, drifting[3:], V, Q, XI)
                - uuv3dof.drag_matrix(PAPER_TRUE, V) @ V
                + uuv3dof.drag_matrix(PAPER_TRUE, v_pitch_only) @ v_pitch_only)
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)

    current_port = plant.GetInputPort("current").get_index()
    for output in range(2):
        assert not plant.HasDirectFeedthrough(input_port=current_port, output_port=output)


def test_scalar_model_with_relative_velocity():
    v_r = uuv3dof.relative_velocity(Q, V, [0.3, -0.2])
    reference = uuv3dof.direct_form_residual(
        PAPER_TRUE, uuv3dof.acceleration(PAPER_TRUE, Q, V, XI, v_r), V, Q, XI, v_relative=v_r)
    np.testing.assert_allclose(reference, 0.0, atol=1e-12)
    np.testing.assert_array_equal(uuv3dof.acceleration(PAPER_TRUE, Q, V, XI, tuple(V)),
                                  uuv3dof.acceleration(PAPER_TRUE, Q, V, XI))
    # world_to_body inverts the kinematics' rotation.
    world = uuv3dof.kinematics(Q, V)[:2]
    np.testing.assert_allclose(uuv3dof.world_to_body(Q[2], world), V[:2], atol=1e-15)


def test_gauss_markov_coefficients_keep_the_stationary_variance():
    a, b = current_math.gauss_markov_coefficients(0.02, 100.0, 1.0)
    assert a == math.exp(-0.01)
    assert math.isclose(a * a * 0.02 ** 2 + b * b, 0.02 ** 2, rel_tol=1e-12)
    assert current_math.sample_period(100.0) == 1.0
    assert current_math.sample_period(4.0) == 0.2


def test_noisy_scenario_is_the_paper_study_with_dvl_grade_sensors():
    """... and with detection and isolation calibrated for that noise (README)."""
    root = Path(__file__).resolve().parents[1] / "scenarios"
    noisy = load_scenario(root / "paper_3dof_noisy.yaml")
    paper = load_scenario(root / "paper_3dof.yaml")
    assert (noisy.sensors.seed, noisy.sensors.period) == (1, 0.1)
    assert (noisy.sensors.noise_std.q, noisy.sensors.noise_std.v) == (STD_Q, STD_V)
    assert not noisy.current.enabled()
    assert (noisy.detection.statistic, noisy.isolation.method, noisy.isolation.gate) == (
        "cusum", "relative", True)
    noisy.sensors, noisy.name = paper.sensors, paper.name
    noisy.detection, noisy.isolation = paper.detection, paper.isolation
    assert noisy == paper


BAD_SETTINGS = [
    ("sensors: {noise_std: {q: [0.05, -0.05, 0.002]}}\n", "sensors.noise_std.q[1]", ">= 0"),
    ("sensors: {noise_std: {v: [0.005, 0.005]}}\n", "sensors.noise_std.v", "3 entries"),
    ("sensors: {bias: {q: [0, 0, 0, 0]}}\n", "sensors.bias.q", "3 entries"),
    ("sensors: {period: 0}\n", "sensors.period", "> 0"),
    ("sensors: {noise: {q: [0.1, 0.1, 0.1]}}\n", "sensors.noise", "unknown field"),
    ("sensors: {seed: -1}\n", "sensors.seed", ">= 0"),
    ("current: {std: -0.02}\n", "current.std", ">= 0"),
    ("current: {velocity: [0.1, 0.0, 0.0]}\n", "current.velocity", "2 entries"),
    ("current: {time_constant: 0}\n", "current.time_constant", "> 0"),
    ("current: {speed: 0.1}\n", "current.speed", "unknown field"),
    ("current: {velocity: 0.1}\n", "current.velocity", "list"),
]


@pytest.mark.parametrize("text, field, detail", BAD_SETTINGS)
def test_bad_sensor_and_current_settings_on_the_cli(tmp_path, capsys, text, field, detail):
    path = tmp_path / "bad.yaml"
    path.write_text("duration: 1\n" + text)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("fdi-drake: error: ") and field in lines[0] and detail in lines[0]
    assert captured.out == ""
    assert not out.exists()


def test_bluerov2_unpowered_drifts_with_a_steady_current():
    """The 6-DOF in a diagram: with its thrusters off (it sinks slowly: its net weight is
    not 0), drag on the velocity relative to the water carries it along with a 0.1 m/s
    current (world x) within seconds (its surge time constant (m + added) / D_l is
    ~1.2 s), and not sideways. (Not exactly at 0.1: it also pitches by 1.5 deg, and the
    body-frame drag of its sinking then has a share along x.)"""
    scenario = load_scenario(Path(__file__).resolve().parents[1] / "scenarios"
                             / "bluerov2_heavy.yaml")
    scenario.duration, scenario.faults = 40.0, []
    scenario.inputs.amplitude = [[0.0] * 8]
    scenario.inputs.frequency = [[1.0] * 8]
    scenario.inputs.phase = [[0.0] * 8]
    still = copy.deepcopy(scenario)
    scenario.current.velocity = [0.1, 0.0, 0.0]
    times, q = (np.asarray(x) for x in run_logs(scenario)["q"])
    q_still = np.asarray(run_logs(still)["q"][1])
    later = times >= 20.0
    drift = np.diff(q[later, 0] - q_still[later, 0]) / np.diff(times[later])
    np.testing.assert_allclose(drift, 0.1, rtol=0.02)             # moves with the water
    np.testing.assert_allclose(q_still[:, :2], 0.0, atol=1e-9)    # (only sinking without)
    np.testing.assert_allclose(q[:, 1], 0.0, atol=1e-9)           # and not sideways
