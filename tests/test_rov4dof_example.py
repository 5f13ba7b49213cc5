"""The worked out-of-tree model, examples/rov4dof (a 4-DOF ROV in a package of its own):
the tests every model has (the regressor against the dynamics written out, W theta = 0
along the plant's motion, the scalar laws against the reference, V-dot = -alpha dv'M dv),
its published-looking values and gains, and the scenario layer sizing everything by it
through ``model: rov4dof.model:MODEL`` (the example's folder on sys.path, nothing
installed)."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "rov4dof"
sys.path.insert(0, str(EXAMPLE))

from rov4dof import model as rov  # noqa: E402  (the example's folder is on sys.path now)

from fdi_drake.config.scenario import ScenarioError, load_scenario, load_scenario_text  # noqa: E402
from fdi_drake.fdi.detection import DETECTION_FIELDS  # noqa: E402
from fdi_drake.models import (get_model, natural_gain_weights, natural_gains,  # noqa: E402
                              reference_nsaid_rates)
from fdi_drake.systems import NominalModelDetector, NsAidEstimator, QsFiIsolator, VehiclePlant  # noqa: E402

from _helpers import ports  # noqa: E402

MODEL = rov.MODEL
P = MODEL.num_parameters
PATH = "rov4dof.model:MODEL"


def direct_form_residual(theta, vdot, v, xi, v_r=None):
    """M vdot + C(v) v + Dl v_r + Dq |v_r| v_r + g - A xi, written out term by term."""
    m11, m22, m33, m44 = theta[0:4]
    dl, dq, net_weight = theta[4:8], theta[8:12], theta[12]
    a = theta[13:29].reshape(4, 4)
    u, sway, w, r = v
    v_r = v if v_r is None else v_r
    coriolis = np.array([-m22 * sway * r, m11 * u * r, 0.0, (m22 - m11) * u * sway])
    restoring = np.array([0.0, 0.0, -net_weight, 0.0])
    return (np.array([m11, m22, m33, m44]) * vdot + coriolis + dl * v_r
            + dq * np.abs(v_r) * v_r + restoring - a @ xi)


def random_theta(rng):
    theta = rng.normal(size=P)
    theta[0:4] = rng.uniform(0.5, 2.0, 4)   # a positive mass diagonal
    return theta


def random_state(rng):
    return rng.normal(size=4), rng.normal(size=4), rng.uniform(-1.0, 1.0, 4)


def test_sizes_names_and_components():
    assert (MODEL.nq, MODEL.nv, MODEL.nu, P) == (4, 4, 4, 29)
    assert [(b.name, b.stop - b.start) for b in MODEL.blocks] == [
        ("M", 4), ("Dl", 4), ("Dq", 4), ("G", 1), ("a", 16)]
    assert MODEL.parameter_names[12:15] == ("net_weight", "a11", "a12")
    assert MODEL.parameter_names[-1] == "a44" and len(set(MODEL.parameter_names)) == 29
    components = dict(MODEL.component_list)
    assert list(components) == ["mass", "drag", "restoring", "t1", "t2", "t3", "t4"]
    assert components["t3"] == ("a13", "a23", "a33", "a43")
    assert len(components["drag"]) == 8
    assert set(MODEL.default_gains) == set(MODEL.gain_names)
    assert [MODEL.parameter_names[i] for i in MODEL.scale_indices] == ["m11", "m33"]


def test_the_heave_row_is_a_scale_block_of_its_own():
    # Heave shares no parameter with the other rows (no roll or pitch: C(v) v has no heave
    # term): two blocks, one per scale_indices entry.
    heave = ["m33", "dl3", "dq3", "net_weight", "a31", "a32", "a33", "a34"]
    blocks = MODEL.scale_blocks
    assert [MODEL.parameter_names[i] for i in np.flatnonzero(blocks == 1)] == heave
    assert set(blocks) == {0, 1}
    assert [blocks[i] for i in MODEL.scale_indices] == [0, 1]


def test_the_actuator_matrix_is_the_thruster_layout():
    a = MODEL.theta_true[13:29].reshape(4, 4)
    c, s = math.cos(math.radians(20.0)), math.sin(math.radians(20.0))
    # t1 at (-0.20, -0.12) m pushing along (cos 20, -sin 20) with 30 N: yaw moment
    # x F_y - y F_x = 30 (0.20 s + 0.12 c); t3 sideways 0.10 m ahead (20 N); t4 down (25 N).
    np.testing.assert_allclose(a[:, 0], [30 * c, -30 * s, 0.0, 30 * (0.20 * s + 0.12 * c)])
    np.testing.assert_allclose(a[:, 1], [30 * c, 30 * s, 0.0, -30 * (0.20 * s + 0.12 * c)])
    np.testing.assert_allclose(a[:, 2], [0.0, 20.0, 0.0, 2.0], atol=1e-15)
    np.testing.assert_array_equal(a[:, 3], [0.0, 0.0, 25.0, 0.0])
    assert np.linalg.matrix_rank(a) == 4 and np.count_nonzero(a) == 9
    # the initial estimate keeps A's structural zeros and is 7-42 % off elsewhere (net
    # weight: assumed neutral)
    start, true = MODEL.theta_initial_estimate, MODEL.theta_true
    np.testing.assert_array_equal(start == 0.0, (true == 0.0) | (np.arange(P) == 12))
    off = np.abs(start / np.where(true == 0.0, np.nan, true) - 1.0)
    off = off[np.isfinite(off) & (np.arange(P) != 12)]
    assert 0.06 < off.min() and off.max() < 0.45


@pytest.mark.parametrize("trial", range(5))
def test_regressor_equals_direct_form(trial):
    rng = np.random.default_rng(trial)
    theta, vdot = rng.normal(size=P), rng.normal(size=4)
    q, v, xi = random_state(rng)
    np.testing.assert_allclose(MODEL.regressor(vdot, v, q, xi) @ theta,
                               direct_form_residual(theta, vdot, v, xi), atol=1e-12)


@pytest.mark.parametrize("trial", range(5))
def test_acceleration_is_in_the_nullspace_of_the_regressor(trial):
    rng = np.random.default_rng(100 + trial)
    theta = random_theta(rng)
    q, v, xi = random_state(rng)
    vdot = MODEL.acceleration(theta, q, v, xi)
    np.testing.assert_allclose(MODEL.regressor(vdot, v, q, xi) @ theta, 0.0, atol=1e-12)
    # in a current, the drag acts on the velocity relative to the water
    v_r = MODEL.relative_velocity(q, v, rng.normal(size=3))
    vdot_r = MODEL.acceleration(theta, q, v, xi, v_relative=v_r)
    np.testing.assert_allclose(direct_form_residual(theta, vdot_r, v, xi, v_r), 0.0,
                               atol=1e-12)
    np.testing.assert_allclose(MODEL.regressor_water(vdot_r, v, v_r, q, xi) @ theta, 0.0,
                               atol=1e-12)
    assert np.abs(vdot_r - vdot).max() > 1e-3


def test_kinematics_and_relative_velocity_turn_by_the_heading():
    q, v = np.array([1.0, 2.0, 3.0, math.radians(30.0)]), np.array([0.4, -0.2, 0.1, 0.3])
    c, s = math.cos(q[3]), math.sin(q[3])
    np.testing.assert_allclose(MODEL.kinematics(q, v),
                               [c * 0.4 + s * 0.2, s * 0.4 - c * 0.2, 0.1, 0.3])
    current = np.array([0.3, -0.1, 0.05])
    v_r = MODEL.relative_velocity(q, v, current)
    world = np.array([[c, -s], [s, c]])
    np.testing.assert_allclose(world @ v_r[:2] + current[:2], world @ v[:2], atol=1e-15)
    np.testing.assert_allclose(v_r[2:], [0.05, 0.3])


@pytest.mark.parametrize("trial", range(5))
def test_scalar_nsaid_rates_equal_the_reference(trial):
    rng = np.random.default_rng(200 + trial)
    theta_hat = random_theta(rng)
    q, v, xi = random_state(rng)
    vhat = v + 0.1 * rng.normal(size=4)
    gains = rng.uniform(0.1, 10.0, size=len(MODEL.gain_names))
    np.testing.assert_allclose(MODEL.nsaid_rates(gains, q, v, xi, vhat, theta_hat),
                               reference_nsaid_rates(MODEL, gains, q, v, xi, vhat, theta_hat),
                               rtol=1e-12, atol=1e-12)


def test_natural_scales_use_the_sizes_not_the_rate_weights():
    scales = MODEL.natural_scales(MODEL.theta_true)
    # A's non-zero entries brought to a force (the yaw row / 0.15 m): their RMS
    translational = [28.191, 28.191, 10.261, 10.261, 20.0, 25.0]
    yaw = [5.435 / 0.15, 5.435 / 0.15, 2.0 / 0.15]
    rms = math.sqrt(np.mean(np.square(translational + yaw)))
    index = MODEL.index
    np.testing.assert_allclose(scales[index["a13"]], rms, rtol=1e-3)
    np.testing.assert_allclose(scales[index["a44"]], 0.15 * rms, rtol=1e-3)
    assert scales[index["net_weight"]] == 2.0


@pytest.mark.slow
def test_the_gain_weights_are_the_natural_rule():
    """GAIN_WEIGHTS, rounded in the module, are what the library's `natural_gain_weights`
    measures (300 s of the plant: a few seconds), and its gains the natural ones."""
    np.testing.assert_allclose(natural_gain_weights(MODEL), rov.GAIN_WEIGHTS, rtol=0.1)
    assert MODEL.default_gains == natural_gains(MODEL)


# ------------------------------------------------------------------ along a trajectory

def rk4(f, x, t, h):
    k1 = f(t, x)
    k2 = f(t + h / 2, x + h / 2 * k1)
    k3 = f(t + h / 2, x + h / 2 * k2)
    k4 = f(t + h, x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def inputs(t):
    amplitude, frequency, phase = (np.array(MODEL.default_inputs[k])
                                   for k in ("amplitude", "frequency", "phase"))
    return amplitude * np.sin(frequency * t + phase)


def test_lyapunov_function_decreases_as_minus_alpha_dv_m_dv():
    """V = 1/2 dv'M dv + 1/2 dtheta' Gamma^-1 dtheta has Vdot = -alpha dv'M dv (eq. (33))
    with the model's default gains and weights, from its initial estimate."""
    theta = MODEL.theta_true
    gains = MODEL.gain_vector(MODEL.default_gains)
    gamma = MODEL.gamma_per_parameter(MODEL.default_gains)
    m = MODEL.mass_matrix(theta)
    alpha = MODEL.default_gains["alpha"]

    def f(t, x):
        q, v, vhat, theta_hat = x[:4], x[4:8], x[8:12], x[12:]
        xi = inputs(t)
        return np.concatenate([MODEL.kinematics(q, v), MODEL.acceleration(theta, q, v, xi),
                               MODEL.nsaid_rates(gains, q, v, xi, vhat, theta_hat)])

    x = np.concatenate([np.zeros(4), [0.1, -0.05, 0.05, 0.2], np.zeros(4),
                        MODEL.theta_initial_estimate])
    h, n = 0.02, 1500
    values, v_dots, dissipation = [], [], []
    for k in range(n + 1):
        dv, dtheta = x[8:12] - x[4:8], x[12:] - theta
        xdot = f(k * h, x)
        values.append(0.5 * dv @ m @ dv + 0.5 * dtheta @ (dtheta / gamma))
        v_dots.append(dv @ m @ (xdot[8:12] - xdot[4:8]) + dtheta @ (xdot[12:] / gamma))
        dissipation.append(-alpha * dv @ m @ dv)
        x = rk4(f, x, k * h, h)
    values, v_dots, dissipation = np.array(values), np.array(v_dots), np.array(dissipation)
    scale = np.abs(dissipation).max()
    assert scale > 1e-3                                   # the test has something to check
    np.testing.assert_allclose(v_dots, dissipation, rtol=0, atol=1e-9 * scale)
    integral = np.concatenate([[0.0], np.cumsum(h / 2 * (dissipation[1:] + dissipation[:-1]))])
    np.testing.assert_allclose(values - values[0], integral, rtol=0, atol=1e-4 * scale)
    assert np.all(np.diff(values) <= 1e-12 * values[0])
    assert values[-1] < 0.99 * values[0]


def test_the_nullspace_is_the_scale_and_the_heave_rows_own_scale():
    """Stacked along 200 s of the plant under its default inputs, W theta = 0 leaves
    exactly two directions free: theta's, and the heave row's parameters alone."""
    theta = MODEL.theta_true
    x = np.zeros(8)

    def f(t, x):
        return np.concatenate([MODEL.kinematics(x[:4], x[4:]),
                               MODEL.acceleration(theta, x[:4], x[4:], inputs(t))])

    h, rows = 0.05, []
    for k in range(4000):
        if k % 10 == 0:
            rows.append(MODEL.regressor(f(k * h, x)[4:], x[4:], x[:4], inputs(k * h)))
        x = rk4(f, x, k * h, h)
    w = np.vstack(rows)
    columns = np.linalg.norm(w, axis=0)
    s = np.linalg.svd(w / columns, compute_uv=False)
    assert s[-1] < 1e-12 * s[0] and s[-2] < 1e-12 * s[0] and s[-3] > 1e-3 * s[0]
    heave = np.zeros(P)
    for name in ("m33", "dl3", "dq3", "net_weight", "a34"):
        heave[MODEL.index[name]] = theta[MODEL.index[name]]
    np.testing.assert_allclose(w @ heave, 0.0, atol=1e-9 * np.abs(w).max())


# ------------------------------------------------------------------ through the scenario layer

def test_a_scenario_names_it_by_its_module_path_and_sizes_everything_by_it():
    assert get_model(PATH) is MODEL
    scenario = load_scenario_text(f"model: {PATH}\n"
                                  "faults: [{time: 100.0, scale: {a11: 0.5, a21: 0.5}}]")
    assert scenario.vehicle() is MODEL
    assert scenario.inputs.amplitude == MODEL.default_inputs["amplitude"]
    assert scenario.sensors.noise_std.v == [0.0] * 4
    assert scenario.estimator.fixed_parameter == "m11"
    np.testing.assert_array_equal(scenario.theta_true(), MODEL.theta_true)
    plant = VehiclePlant(MODEL)
    assert ports(plant) == ({"xi": 4, "theta_pa": 29}, {"q": 4, "v": 4, "x": 8})
    estimator = NsAidEstimator(MODEL)
    assert ports(estimator) == ({"q": 4, "v": 4, "xi": 4},
                                {"vhat": 4, "theta_hat": 29, "dv": 4})
    assert estimator.CreateDefaultContext().num_continuous_states() == 4 + 29
    detector = NominalModelDetector(MODEL, MODEL.theta_true, 1.0, 0.02, 0.05, arm_time=10.0)
    assert ports(detector)[1] == {"dv_nominal": 4, "fault_signals": 2,
                                  "detection": len(DETECTION_FIELDS)}
    isolator = QsFiIsolator(MODEL, MODEL.theta_true, scenario.isolation)
    assert ports(isolator)[1] == {"flags": 29, "k": 1, "report": 2 + 29,
                                  "component_report": 2 + 7, "theta_nominal": 29}


@pytest.mark.parametrize("text, message", [
    ("inputs: {amplitude: [0.3, 0.3, 0.3]}",
     r"inputs\.amplitude: expected exactly 4 entries \(one per command: t1, t2, t3, t4\)"),
    ("faults: [{time: 1.0, scale: {a15: 0.5}}]", r"faults\[0\]\.scale: unknown parameter 'a15'"),
    ("gains: {gamma_D: 2.0}", r"gains\.gamma_D: unknown gain"),
])
def test_scenario_errors_name_the_models_sizes(text, message):
    with pytest.raises(ScenarioError, match=message) as info:
        load_scenario_text(f"model: {PATH}\n{text}")
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("name", ["rov4dof.yaml", "rov4dof_calibrated.yaml",
                                  "rov4dof_per_block.yaml"])
def test_the_example_scenarios_load(name):
    scenario = load_scenario(EXAMPLE / name)
    assert scenario.model == PATH and scenario.isolation.method == "relative"
    assert [f.scale for f in scenario.faults] == [{"a11": 0.5, "a21": 0.5, "a41": 0.5}]


@pytest.mark.parametrize("scales, k", [("one", 5), ("per_block", 0)])
def test_the_isolator_fits_the_heave_row_s_own_scale_per_block(scales, k):
    # The heave row 6 % off the others, no fault: one scale flags its 5 non-zero
    # parameters (2 % tolerances); one scale per block (the isolator system) none.
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from fdi_drake.config.scenario import Isolation

    theta_hat = MODEL.theta_true * np.where(MODEL.scale_blocks == 1, 1.06, 1.0)
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(theta_hat))
    detection = builder.AddSystem(ConstantVectorSource(np.zeros(len(DETECTION_FIELDS))))
    isolator = builder.AddSystem(QsFiIsolator(MODEL, MODEL.theta_true, Isolation(
        method="relative", rel_tol=0.02, scales=scales)))
    builder.Connect(source.get_output_port(), isolator.GetInputPort("theta_hat"))
    builder.Connect(detection.get_output_port(), isolator.GetInputPort("detection"))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(10.5)
    context = isolator.GetMyContextFromRoot(simulator.get_context())
    assert isolator.GetOutputPort("k").Eval(context)[0] == k
    flagged = np.flatnonzero(isolator.GetOutputPort("flags").Eval(context) > 0)
    assert [MODEL.parameter_names[i] for i in flagged] == (
        ["m33", "dl3", "dq3", "net_weight", "a34"] if k else [])


def _component_reports(run_dir):
    import json

    summary = json.loads((run_dir / "summary.json").read_text())
    return summary, [(x["time"], x.get("component_status"), x.get("components") or [])
                     for x in summary["isolations"]]


@pytest.mark.slow
def test_the_first_run_with_the_defaults_detects_and_names_the_fault(tmp_path):
    """rov4dof.yaml names only the model, the duration, the isolation method and the
    fault: everything else is a new model's default (gains from its scales, the arm time
    from a pilot run, the nominals latched, reports from arming)."""
    from fdi_drake.app.cli import main

    scenario = load_scenario(EXAMPLE / "rov4dof.yaml")
    assert scenario.detection.arm_time == "auto" and scenario.isolation.from_arming
    assert scenario.detection.nominal == scenario.isolation.nominal == "latched"
    assert main(["run", str(EXAMPLE / "rov4dof.yaml"), "--quiet", "--out",
                 str(tmp_path / "first")]) == 0
    summary, reports = _component_reports(tmp_path / "first")
    assert 0.0 < summary["arm_time_auto"]["arm_time"] < 1500.0
    onsets = [d["time"] for d in summary["detections"]]
    assert onsets and min(onsets) >= 1500.0 and min(onsets) < 1501.0  # no false alarm
    decided = [(t, names) for t, status, names in reports if status == "fault"]
    assert decided and all(names == ["t1"] and t > 1500.0 for t, names in decided)
    assert reports[-1][1:] == ("fault", ["t1"])


@pytest.mark.slow
def test_its_own_calibration_per_block_ends_naming_the_fault(tmp_path):
    from fdi_drake.app.cli import main

    assert main(["run", str(EXAMPLE / "rov4dof_per_block.yaml"), "--quiet", "--out",
                 str(tmp_path / "pb")]) == 0
    summary, reports = _component_reports(tmp_path / "pb")
    assert min(d["time"] for d in summary["detections"]) >= 1500.0
    assert all(status != "fault" for t, status, _ in reports if t < 1500.0)
    assert reports[-1][1:] == ("fault", ["t1"])
