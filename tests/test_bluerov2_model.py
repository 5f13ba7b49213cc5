"""The BlueROV2 Heavy model and its NS-AID laws, in numpy and numba alone (no Drake)."""

import numpy as np
import pytest

from fdi_drake.models import get_model, reference_nsaid_rates
from fdi_drake.models.bluerov2_heavy import MODEL, SingularMassMatrix, kernels, structure

P = MODEL.num_parameters


def random_theta(rng):
    """Random parameters with a well-conditioned, positive-definite, full mass matrix."""
    theta = rng.normal(size=P)
    b = rng.normal(size=(6, 6))
    m = b @ b.T / 6 + np.diag(rng.uniform(0.5, 2.0, 6))
    theta[MODEL.block("M").slice] = [m[i, j] for i in range(6) for j in range(i, 6)]
    return theta


def random_state(rng):
    """q (with a non-unit quaternion: the kernels must normalise it), v, xi in [-1, 1]."""
    q = np.concatenate([rng.normal(size=3), rng.normal(size=4)])
    return q, rng.normal(size=6), rng.uniform(-1.0, 1.0, size=8)


def test_registered_and_sizes_consistent():
    assert get_model("bluerov2_heavy") is MODEL
    assert (MODEL.nq, MODEL.nv, MODEL.nu) == (7, 6, 8)
    assert P == 85 == len(set(MODEL.parameter_names))
    assert [len(MODEL.q_labels), len(MODEL.v_labels), len(MODEL.xi_labels),
            len(MODEL.current_labels)] == [7, 6, 8, 3]
    assert [(b.name, b.stop - b.start) for b in MODEL.blocks] == [
        ("M", 21), ("Dl", 6), ("Dq", 6), ("G", 4), ("a", 48)]
    assert [b.start for b in MODEL.blocks[1:]] == [b.stop for b in MODEL.blocks[:-1]]
    assert MODEL.blocks[-1].stop == P
    # the kernels' hard-coded offsets
    assert (kernels._DL, kernels._DQ, kernels._G, kernels._A) == tuple(
        MODEL.block(n).start for n in ("Dl", "Dq", "G", "a"))
    assert set(MODEL.default_gains) == set(MODEL.gain_names)
    for theta in (MODEL.theta_true, MODEL.theta_initial_estimate):
        assert theta.shape == (P,) and np.all(np.isfinite(theta))
    names = MODEL.parameter_names
    assert names[:7] == ("m11", "m12", "m13", "m14", "m15", "m16", "m22")
    assert names[20] == "m66" and names[21] == "dl1" and names[33:37] == (
        "net_weight", "moment_x", "moment_y", "moment_z")
    assert names[37] == "a11" and names[44] == "a18" and names[45] == "a21" and names[-1] == "a68"
    assert sorted(names[i] for i in MODEL.non_negative) == sorted(
        [f"m{i}{i}" for i in range(1, 7)] + [f"dl{i}" for i in range(1, 7)]
        + [f"dq{i}" for i in range(1, 7)])
    weights = dict(zip(MODEL.parameter_names,
                       MODEL.gamma_per_parameter({n: 1.0 for n in MODEL.gain_names})))
    L2 = 0.15 ** 2
    expected = {"m11": 1, "m12": 1, "m14": L2, "m44": L2 ** 2, "m66": L2 ** 2, "dl1": 1,
                "dl4": L2 ** 2, "dq3": 1, "dq6": L2 ** 3, "net_weight": 1, "moment_x": L2,
                "a11": 1, "a38": 1, "a41": L2, "a68": L2}
    np.testing.assert_allclose([weights[n] for n in expected], list(expected.values()))
    assert len(MODEL.q0) == 7 and np.isclose(np.linalg.norm(MODEL.q0[3:]), 1.0)
    w = MODEL.w_other(np.ones(6), np.array(MODEL.q0), np.zeros(8))
    assert MODEL.w_mass(np.ones(6)).shape == (6, 21) and w.shape == (6, P - 21)


def test_published_values():
    theta, idx = MODEL.theta_true, MODEL.index
    np.testing.assert_allclose(MODEL.mass_matrix(theta),
                               np.diag([19.86, 20.62, 32.18, 0.449, 0.365, 0.592]))
    np.testing.assert_allclose(theta[idx["net_weight"]], 0.98, atol=0.01)
    np.testing.assert_allclose(theta[[idx["moment_x"], idx["moment_y"], idx["moment_z"]]],
                               [0.0, 0.0, 1.316], atol=1e-3)
    a = structure.actuator_matrix(theta)
    assert np.linalg.matrix_rank(a) == 6
    assert np.count_nonzero(a) == 32
    # T3 sits at (-0.156, 0.111, 0.085) pushing along (-0.7071, -0.7071, 0): r x d.
    np.testing.assert_allclose(a[:, 2], [-0.7071, -0.7071, 0.0, 0.085 * 0.7071,
                                         -0.085 * 0.7071, -0.156 * -0.7071 + 0.111 * 0.7071])
    np.testing.assert_allclose(structure.thrust([1.0, -1.0, 0.0]), [30.4, -30.4, 0.0])


@pytest.mark.parametrize("trial", range(10))
def test_regressor_equals_direct_form(trial):
    rng = np.random.default_rng(trial)
    theta, vdot = rng.normal(size=P), rng.normal(size=6)
    q, v, xi = random_state(rng)
    np.testing.assert_allclose(MODEL.regressor(vdot, v, q, xi) @ theta,
                               structure.direct_form_residual(theta, vdot, v, q, xi), atol=1e-11)


@pytest.mark.parametrize("trial", range(10))
def test_acceleration_is_in_the_nullspace_of_the_regressor(trial):
    rng = np.random.default_rng(100 + trial)
    theta = random_theta(rng)
    q, v, xi = random_state(rng)
    vdot = MODEL.acceleration(theta, q, v, xi)
    np.testing.assert_allclose(MODEL.regressor(vdot, v, q, xi) @ theta, 0.0, atol=1e-10)
    # in a current, the drag acts on the relative velocity
    v_r = MODEL.relative_velocity(q, v, rng.normal(size=3))
    vdot_r = MODEL.acceleration(theta, q, v, xi, v_relative=v_r)
    np.testing.assert_allclose(structure.direct_form_residual(theta, vdot_r, v, q, xi, v_r),
                               0.0, atol=1e-10)
    assert np.abs(vdot_r - vdot).max() > 1e-3


def test_relative_velocity_is_the_water_relative_velocity_in_the_body_frame():
    rng = np.random.default_rng(5)
    q, v, _ = random_state(rng)
    current = rng.normal(size=3)
    v_r = MODEL.relative_velocity(q, v, current)
    r = structure.quaternion_rotation(q[3:])
    np.testing.assert_allclose(r @ v_r[:3] + current, r @ v[:3], atol=1e-12)
    np.testing.assert_array_equal(v_r[3:], v[3:])


@pytest.mark.parametrize("trial", range(10))
def test_compiled_nsaid_rates_equal_the_reference(trial):
    rng = np.random.default_rng(200 + trial)
    theta_hat = random_theta(rng)
    q, v, xi = random_state(rng)
    vhat = v + 0.1 * rng.normal(size=6)
    gains = rng.uniform(0.1, 10.0, size=len(MODEL.gain_names))
    fast = MODEL.nsaid_rates(gains, q, v, xi, vhat, theta_hat)
    reference = reference_nsaid_rates(MODEL, gains, q, v, xi, vhat, theta_hat)
    np.testing.assert_allclose(fast, reference, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(
        MODEL.observer_acceleration(theta_hat, gains[0], q, v, xi, vhat),
        MODEL.acceleration(theta_hat, q, v, xi) - gains[0] * (vhat - v), atol=1e-12)


def test_kinematics():
    rng = np.random.default_rng(7)
    q, v, _ = random_state(rng)
    q = MODEL.normalize_q(q)
    qdot = MODEL.kinematics(q, v)
    np.testing.assert_allclose(qdot[:3], structure.quaternion_rotation(q[3:]) @ v[:3])
    assert abs(q[3:] @ qdot[3:]) < 1e-14          # the quaternion's norm is preserved
    # R_dot = R S(omega): the body-frame angular velocity
    eps = 1e-6
    r_dot = (structure.quaternion_rotation(q[3:] + eps * qdot[3:])
             - structure.quaternion_rotation(q[3:] - eps * qdot[3:])) / (2 * eps)
    np.testing.assert_allclose(r_dot, structure.quaternion_rotation(q[3:])
                               @ structure.skew(v[3:]), atol=1e-8)


def test_a_non_unit_quaternion_is_normalised():
    rng = np.random.default_rng(8)
    theta = random_theta(rng)
    q, v, xi = random_state(rng)
    q2 = q.copy()
    q2[3:] *= 1.7
    np.testing.assert_allclose(MODEL.acceleration(theta, q2, v, xi),
                               MODEL.acceleration(theta, q, v, xi), rtol=1e-12)
    np.testing.assert_allclose(MODEL.kinematics(q2, v)[:3], MODEL.kinematics(q, v)[:3])
    np.testing.assert_allclose(np.linalg.norm(MODEL.normalize_q(q2)[3:]), 1.0)
    np.testing.assert_array_equal(MODEL.normalize_q(q2)[:3], q2[:3])


def test_singular_mass_matrix_raises():
    theta = MODEL.theta_true.copy()
    theta[MODEL.block("M").slice] = 0.0
    q, v, xi = random_state(np.random.default_rng(9))
    with pytest.raises(SingularMassMatrix):
        MODEL.acceleration(theta, q, v, xi)


def test_thrust_kernel_equals_the_curve():
    xi = np.linspace(-1.2, 1.2, 25)
    np.testing.assert_allclose(kernels.thrust(xi), structure.thrust(xi), rtol=1e-13, atol=1e-13)


# ------------------------------------------------------------------ along a trajectory

AMPLITUDE = np.array([0.3, 0.3, 0.3, 0.3, 0.15, 0.15, 0.15, 0.15])
FREQUENCY = np.array([0.31, 0.47, 0.73, 1.13, 2.9, 3.7, 4.3, 5.3])
PHASE = np.linspace(0.0, 2.5, 8)


def inputs(t):
    return AMPLITUDE * np.sin(FREQUENCY * t + PHASE)


def rk4(f, x, t, h):
    k1 = f(t, x)
    k2 = f(t + h / 2, x + h / 2 * k1)
    k3 = f(t + h / 2, x + h / 2 * k2)
    k4 = f(t + h, x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def plant_and_estimator(theta, gains):
    """d/dt (q, v, vhat, theta_hat) of the plant with `theta` and the NS-AID estimator."""
    def f(t, x):
        q, v, vhat, theta_hat = x[:7], x[7:13], x[13:19], x[19:]
        xi = inputs(t)
        return np.concatenate([MODEL.kinematics(q, v), MODEL.acceleration(theta, q, v, xi),
                               MODEL.nsaid_rates(gains, q, v, xi, vhat, theta_hat)])
    return f


def test_lyapunov_function_decreases_as_minus_alpha_dv_m_dv():
    """V = 1/2 dv'M dv + 1/2 dtheta' Gamma^-1 dtheta has Vdot = -alpha dv'M dv (eq. (33))."""
    rng = np.random.default_rng(11)
    theta = MODEL.theta_true
    # gamma_M small enough that M^ stays positive definite: the rotational inertias are
    # only 0.4-0.6, and the estimator's M^ nu_dot = ... has no solution where M^ is singular.
    gains_dict = {"alpha": 0.7, "gamma_M": 0.1, "gamma_Dl": 20.0, "gamma_Dq": 50.0,
                  "gamma_G": 2.0, "gamma_a": 0.01}
    gains = MODEL.gain_vector(gains_dict)
    gamma = MODEL.gamma_per_parameter(gains_dict)
    m = MODEL.mass_matrix(theta)
    theta_hat0 = theta * (1 + 0.1 * rng.uniform(-1, 1, P))
    theta_hat0[MODEL.block("a").slice] += 0.02 * rng.normal(size=48)
    x = np.concatenate([MODEL.q0, 0.1 * rng.normal(size=6), np.zeros(6), theta_hat0])
    x[13:19] = x[7:13] + 0.05 * rng.normal(size=6)
    f = plant_and_estimator(theta, gains)
    h, n = 0.01, 2000
    values, v_dots, dissipation = [], [], []
    for k in range(n + 1):
        dv, dtheta = x[13:19] - x[7:13], x[19:] - theta
        xdot = f(k * h, x)
        values.append(0.5 * dv @ m @ dv + 0.5 * dtheta @ (dtheta / gamma))
        v_dots.append(dv @ m @ (xdot[13:19] - xdot[7:13]) + dtheta @ (xdot[19:] / gamma))
        dissipation.append(-gains_dict["alpha"] * dv @ m @ dv)
        assert np.linalg.eigvalsh(MODEL.mass_matrix(x[19:])).min() > 0.1
        x = rk4(f, x, k * h, h)
        x[:7] = MODEL.normalize_q(x[:7])
    values, v_dots, dissipation = np.array(values), np.array(v_dots), np.array(dissipation)
    scale = np.abs(dissipation).max()
    assert scale > 1e-4                                   # the test has something to check
    # at every state, exactly (the laws' algebra) ...
    np.testing.assert_allclose(v_dots, dissipation, rtol=0, atol=1e-9 * scale)
    # ... and along the integrated trajectory: V(t) - V(0) = the integral of -alpha dv'M dv
    integral = np.concatenate([[0.0], np.cumsum(h / 2 * (dissipation[1:] + dissipation[:-1]))])
    np.testing.assert_allclose(values - values[0], integral, rtol=0, atol=1e-4 * scale)
    assert np.all(np.diff(values) <= 1e-12 * values[0])
    assert values[-1] < 0.99 * values[0]


def test_quaternion_stays_unit_and_the_nullspace_is_only_the_scale():
    """Integrated without renormalising, the quaternion stays unit; the regressor stacked
    along the trajectory has W theta = 0 for theta's direction only (scale_indices)."""
    theta = MODEL.theta_true
    x = np.concatenate([MODEL.q0, np.zeros(6)])

    def f(t, x):
        return np.concatenate([MODEL.kinematics(x[:7], x[7:]),
                               MODEL.acceleration(theta, x[:7], x[7:], inputs(t))])

    h, rows = 0.02, []
    for k in range(10000):
        t = k * h
        if k % 10 == 0:
            rows.append(MODEL.regressor(f(t, x)[7:], x[7:], x[:7], inputs(t)))
        x = rk4(f, x, t, h)
    assert abs(np.linalg.norm(x[3:7]) - 1.0) < 1e-6
    w = np.vstack(rows)
    columns = np.linalg.norm(w, axis=0)
    _, s, vt = np.linalg.svd(w / columns)
    assert s[-1] < 1e-12 * s[0] and s[-2] > 1e-4 * s[0]
    null = vt[-1] / columns
    np.testing.assert_allclose(np.abs(null / np.linalg.norm(null) @ theta)
                               / np.linalg.norm(theta), 1.0, rtol=1e-9)
