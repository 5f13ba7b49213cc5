"""The REMUS 100 model and its NS-AID laws, in numpy alone (no Drake)."""

import math

import numpy as np
import pytest

from fdi_drake.models import get_model, reference_nsaid_rates
from fdi_drake.models.remus100 import MODEL, parameters, structure

P = MODEL.num_parameters


def random_state(rng):
    """q, v (through the water, at speed), xi (fins past their limits at times, rpm in
    and out of 0-1525)."""
    q = np.concatenate([rng.normal(size=3), rng.normal(0.0, 0.3, 3)])
    v = np.concatenate([[rng.uniform(0.5, 2.5)], rng.normal(0.0, 0.3, 5)])
    xi = np.array([rng.normal(0.0, 0.3), rng.normal(0.0, 0.3), rng.uniform(-200, 1800)])
    return q, v, xi


def random_theta(rng):
    """Around the published values, M positive definite."""
    theta = MODEL.theta_true * rng.uniform(0.5, 1.5, P) + 0.05 * rng.normal(size=P)
    theta[:8] = MODEL.theta_true[:8] * rng.uniform(0.7, 1.3, 8)
    return theta


@pytest.mark.parametrize("trial", range(10))
def test_compiled_laws_equal_the_reference(trial):
    """kernels.laws against base.reference_nsaid_rates from the numpy structure, with and
    without a water track, and the compiled noise compensation against the base class's
    composition of the laws."""
    from fdi_drake.models import VehicleModel
    rng = np.random.default_rng(300 + trial)
    theta_hat = random_theta(rng)
    q, v, xi = random_state(rng)
    v_r = MODEL.relative_velocity(q, v, rng.normal(0.0, 0.4, 3))
    vhat = v + 0.1 * rng.normal(size=6)
    gains = rng.uniform(0.1, 2.0, size=len(MODEL.gain_names))
    for water in (None, v_r):
        reference = reference_nsaid_rates(MODEL, gains, q, v, xi, vhat, theta_hat, v_r=water)
        fast = (MODEL.nsaid_rates(gains, q, v, xi, vhat, theta_hat) if water is None else
                MODEL.nsaid_rates_water(gains, q, v, v_r, xi, vhat, theta_hat))
        np.testing.assert_allclose(fast, reference, rtol=1e-10,
                                   atol=1e-10 * np.abs(reference).max())
    state, sigma = np.concatenate([vhat, theta_hat]), np.array([0.01] * 3 + [0.002] * 3)
    for fast, composed in (
            (MODEL.nsaid_compensated_state_rates(gains, q, v, xi, state, sigma),
             VehicleModel.nsaid_compensated_state_rates(MODEL, gains, q, v, xi, state, sigma)),
            (MODEL.nsaid_compensated_state_rates_water(gains, q, v, v_r, xi, state, sigma),
             VehicleModel.nsaid_compensated_state_rates_water(MODEL, gains, q, v, v_r, xi,
                                                              state, sigma))):
        np.testing.assert_allclose(fast, composed, rtol=1e-9, atol=1e-9 * np.abs(composed).max())
    assert np.isnan(MODEL.acceleration(-theta_hat, q, v, xi)).all()  # M not definite


def test_registered_and_sizes_consistent():
    assert get_model("remus100") is MODEL
    assert (MODEL.nq, MODEL.nv, MODEL.nu) == (6, 6, 3)
    assert P == 27 == len(set(MODEL.parameter_names))
    assert [(b.name, b.stop - b.start) for b in MODEL.blocks] == [
        ("M", 8), ("D", 7), ("G", 4), ("a", 8)]
    assert MODEL.component_names == ("mass", "drag", "restoring", "rudder", "stern_planes",
                                     "propeller")
    covered = sorted(p for _, names in MODEL.component_list for p in names)
    assert covered == sorted(MODEL.parameter_names)
    assert MODEL.gain_weights.shape == (P,) and np.all(MODEL.gain_weights > 0)


def test_published_values():
    """MODELS-REMUS100.md's numbers, by hand."""
    theta, idx = MODEL.theta_true, MODEL.index
    m = MODEL.mass_matrix(theta)
    np.testing.assert_allclose(np.diag(m), [31.87, 60.47, 60.47, 0.158, 7.466, 7.454])
    np.testing.assert_allclose([m[0, 4], m[1, 3]], [0.6206, -0.6206])
    # fins: 1/2 rho A C_L = 0.5 * 1026 * 0.0133 * 0.5 (rudder), * 0.7 (stern planes)
    np.testing.assert_allclose(theta[idx["rudder_y"]], -3.41145, rtol=1e-5)
    np.testing.assert_allclose(theta[idx["rudder_n"]], 0.8 * 3.41145, rtol=1e-5)
    np.testing.assert_allclose(theta[idx["stern_m"]], -0.8 * 4.77603, rtol=1e-5)
    np.testing.assert_allclose(theta[idx["moment_z"]], 0.02 * 304.4)
    # thrust at 1500 rpm, 2 m/s over ground: 0.9 rho D^4 (K_T0 n^2 + (K_Tmax - K_T0)/J_max
    # (0.944 * 2 / D) n), n = 25 rev/s
    n, d = 25.0, 0.14
    thrust = 0.9 * 1026 * d ** 4 * (0.4566 * n * n + (0.1798 - 0.4566) / 0.6632
                                     * (0.944 * 2.0 / d) * n)
    g = structure.g_actuator(np.array([2.0, 0, 0, 0, 0, 0]), [0.0, 0.0, 1500.0])
    np.testing.assert_allclose(g[0] @ theta[parameters.SLICE_ACT], thrust, rtol=1e-12)


def test_commands_saturate_as_the_actuators_do():
    rudder, stern, n = structure.fins_and_rpm([0.5, -0.5, 2000.0])
    assert (rudder, stern, n) == (math.radians(15), -math.radians(15), 1525.0 / 60)
    assert structure.fins_and_rpm([0.1, 0.0, -50.0])[2] == 0.0


@pytest.mark.parametrize("trial", range(10))
def test_regressor_equals_direct_form(trial):
    rng = np.random.default_rng(trial)
    theta, vdot = rng.normal(size=P), rng.normal(size=6)
    q, v, xi = random_state(rng)
    np.testing.assert_allclose(MODEL.regressor(vdot, v, q, xi) @ theta,
                               structure.direct_form_residual(theta, vdot, v, q, xi),
                               atol=1e-10)


@pytest.mark.parametrize("trial", range(10))
def test_with_the_water_track_the_equation_is_the_published_one_in_nu_r(trial):
    """regressor_water(v_dot, v, v_r) theta = the direct form in nu_r, with nu_r's rate
    v_dot + (omega x nu_c, 0) and the propeller's advance on the speed over ground."""
    rng = np.random.default_rng(50 + trial)
    theta, vdot = random_theta(rng), rng.normal(size=6)
    q, v, xi = random_state(rng)
    current = rng.normal(0.0, 0.4, 3)
    v_r = MODEL.relative_velocity(q, v, current)
    nu_c = v[:3] - v_r[:3]
    vdot_r = vdot + np.concatenate([np.cross(v[3:], nu_c), np.zeros(3)])
    np.testing.assert_allclose(
        MODEL.regressor_water(vdot, v, v_r, q, xi) @ theta,
        structure.direct_form_residual(theta, vdot_r, v_r, q, xi,
                                       ground_speed=np.linalg.norm(v[:3])), atol=1e-10)


@pytest.mark.parametrize("trial", range(10))
def test_acceleration_is_in_the_nullspace_of_the_regressor(trial):
    rng = np.random.default_rng(100 + trial)
    theta = random_theta(rng)
    q, v, xi = random_state(rng)
    vdot = MODEL.acceleration(theta, q, v, xi)
    np.testing.assert_allclose(MODEL.regressor(vdot, v, q, xi) @ theta, 0.0, atol=1e-9)
    v_r = MODEL.relative_velocity(q, v, rng.normal(0.0, 0.4, 3))
    vdot_water = MODEL.acceleration(theta, q, v, xi, v_relative=v_r)
    np.testing.assert_allclose(MODEL.regressor_water(vdot_water, v, v_r, q, xi) @ theta, 0.0,
                               atol=1e-9)
    assert np.abs(vdot_water - vdot).max() > 1e-3


def test_no_munk_moment_but_the_roll_row_keeps_v_cross_mv():
    """Pure surge with heave: the Kirchhoff form would put (m11 - m33) u w in pitch; the
    published model has none. Sway with heave keeps (m33 - m22) v w in roll."""
    theta = MODEL.theta_true
    w = MODEL.regressor(np.zeros(6), np.array([1.5, 0, 0.2, 0, 0, 0]), np.zeros(6),
                        np.zeros(3))
    mass_part = w[:, parameters.SLICE_M] @ theta[parameters.SLICE_M]
    np.testing.assert_allclose(mass_part, 0.0, atol=1e-12)
    # roll keeps v x (M v): (m33 - m22) v w, here with m22 != m33
    v = np.array([0.0, 0.3, 0.2, 0, 0, 0])
    theta = theta.copy()
    theta[MODEL.index["m22"]] = 50.0
    force = structure.coriolis_operator(v) @ MODEL.mass_matrix(theta) @ v
    np.testing.assert_allclose(force, [0, 0, 0, 0.3 * 0.2 * (60.47 - 50.0), 0, 0], atol=1e-12)


def test_kinematics_by_hand():
    """Heading east (yaw 90 deg), pitched nose down 0.1 rad: surge goes east and down."""
    q = np.array([0, 0, 5.0, 0.0, -0.1, math.pi / 2])
    qdot = MODEL.kinematics(q, np.array([2.0, 0, 0, 0, 0, 0.1]))
    np.testing.assert_allclose(qdot[:3], [0.0, 2 * math.cos(0.1), 2 * math.sin(0.1)],
                               atol=1e-12)
    # a yaw rate at a pitch turns the Euler angles' roll too: tan(theta) r
    np.testing.assert_allclose(qdot[3:], [0.1 * math.tan(-0.1), 0.0, 0.1 / math.cos(0.1)],
                               atol=1e-12)
    # the current seen in the body frame: 0.3 m/s towards north is -0.3 m/s of sway
    v_r = MODEL.relative_velocity(np.array([0, 0, 0, 0, 0, math.pi / 2]), np.zeros(6),
                                  np.array([0.3, 0, 0]))
    np.testing.assert_allclose(v_r[:3], [0.0, 0.3, 0.0], atol=1e-12)


def test_lyapunov_rate_is_minus_alpha_dv_m_dv_in_still_water_and_with_the_water_track():
    """Vdot = dv'M dv_dot + dtheta' Gamma^-1 dtheta_dot = -alpha dv'M dv at random states
    (eq. (33)), dtheta = theta_hat - theta, the plant's motion at theta."""
    gains_dict = {"alpha": 0.8, "gamma_M": 0.5, "gamma_D": 0.2, "gamma_G": 0.3, "gamma_a": 0.1}
    gains = MODEL.gain_vector(gains_dict)
    gamma = MODEL.gamma_per_parameter(gains_dict)
    for trial in range(10):
        rng = np.random.default_rng(200 + trial)
        theta, theta_hat = random_theta(rng), random_theta(rng)
        q, v, xi = random_state(rng)
        vhat = v + 0.1 * rng.normal(size=6)
        m = MODEL.mass_matrix(theta)
        for v_r in (None, MODEL.relative_velocity(q, v, rng.normal(0.0, 0.4, 3))):
            rates = reference_nsaid_rates(MODEL, gains, q, v, xi, vhat, theta_hat, v_r=v_r)
            if v_r is not None:
                np.testing.assert_allclose(
                    MODEL.nsaid_rates_water(gains, q, v, v_r, xi, vhat, theta_hat), rates)
            vdot = MODEL.acceleration(theta, q, v, xi, v_relative=v_r)
            dv, dtheta = vhat - v, theta_hat - theta
            v_dot = dv @ m @ (rates[:6] - vdot) + dtheta @ (rates[6:] / gamma)
            dissipation = -gains_dict["alpha"] * dv @ m @ dv
            np.testing.assert_allclose(v_dot, dissipation, rtol=1e-8,
                                       atol=1e-8 * abs(dissipation))


def test_the_current_is_turned_by_the_heading_alone():
    """MODELS-REMUS100.md's nu_c = [V_c cos(beta_c - psi), V_c sin(beta_c - psi), 0, ...]:
    pitched and rolled, the vehicle still sees no heave of the current, and its vertical
    component is not used."""
    q = np.array([0.0, 0.0, 10.0, 0.1, 0.3, math.radians(30.0)])
    v = np.array([1.5, 0.1, 0.05, 0.01, 0.02, 0.03])
    current = np.array([0.3 * math.cos(math.radians(75.0)), 0.3 * math.sin(math.radians(75.0)),
                        0.7])
    v_r = MODEL.relative_velocity(q, v, current)
    np.testing.assert_allclose(v_r, v - [0.3 * math.cos(math.radians(45.0)),
                                         0.3 * math.sin(math.radians(45.0)), 0, 0, 0, 0],
                               atol=1e-12)
