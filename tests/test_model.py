"""The 3-DOF model and the NS-AID laws, in numpy alone (no Drake)."""

import numpy as np
import pytest

from fdi_drake.fdi.nsaid import NsAidGains, hold, robust_rates
from fdi_drake.models.uuv3dof import MODEL
from fdi_drake.models.uuv3dof import dynamics as uuv3dof
from fdi_drake.models.uuv3dof.parameters import (
    INDEX,
    NON_NEGATIVE,
    NUM_PARAMETERS,
    PAPER_INITIAL_ESTIMATE,
    PAPER_TRUE,
    PARAMETER_NAMES,
)

from _helpers import random_theta

RNG = np.random.default_rng(20261212)


def gains_for(*values, **robust):
    """The 3-DOF's NsAidGains from the law gains (alpha, gamma_M ... gamma_a) in order."""
    return NsAidGains.for_model(MODEL, **dict(zip(MODEL.gain_names, values)), **robust)


def law_rates(gains, q, v, xi, vhat, theta_hat):
    """The laws as the estimator runs them (the model's compiled `nsaid_rates`)."""
    return MODEL.nsaid_rates(gains.vector(MODEL), q, v, xi, vhat, theta_hat).tolist()


def robust_law_rates(gains, dead_zone, leakage, theta0, q, v, xi, vhat, theta_hat,
                     non_negative=()):
    return robust_rates(law_rates(gains, q, v, xi, vhat, theta_hat), 3, dead_zone, leakage,
                        theta0, v, vhat, theta_hat, non_negative)


def random_state(rng):
    return rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)  # q, v, xi


def test_parameter_names_and_paper_values():
    assert len(PARAMETER_NAMES) == 34 == len(set(PARAMETER_NAMES))
    assert PARAMETER_NAMES[22:25] == ("net_weight", "buoy_x", "buoy_z")
    a = PAPER_TRUE[25:].reshape(3, 3)
    np.testing.assert_array_equal(a, [[5, 5, 0], [0, 0, 5], [5, -5, 5]])  # notes 4
    np.testing.assert_allclose(PAPER_TRUE[22:25], [0.2, 0.8, 0.96])
    np.testing.assert_allclose(PAPER_INITIAL_ESTIMATE[22:25], [0.3, 0.8, 0.96])
    assert np.count_nonzero(PAPER_TRUE) == 21


@pytest.mark.parametrize("trial", range(20))
def test_regressor_equals_direct_matrix_form(trial):
    rng = np.random.default_rng(trial)
    theta = rng.normal(size=NUM_PARAMETERS)
    vdot = rng.normal(size=3)
    q, v, xi = random_state(rng)
    direct = uuv3dof.direct_form_residual(theta, vdot, v, q, xi)
    np.testing.assert_allclose(uuv3dof.regressor(vdot, v, q, xi) @ theta, direct, atol=1e-12)


@pytest.mark.parametrize("trial", range(20))
def test_acceleration_is_in_the_nullspace_of_the_regressor(trial):
    rng = np.random.default_rng(100 + trial)
    theta = random_theta(rng)
    q, v, xi = random_state(rng)
    # The matrix form and the compiled one the plant runs.
    for vdot in (uuv3dof.acceleration(theta, q, v, xi), MODEL.acceleration(theta, q, v, xi)):
        np.testing.assert_allclose(uuv3dof.regressor(vdot, v, q, xi) @ theta, 0.0, atol=1e-11)


def test_gravity_hand_values():
    # pitch 0: R e2 = (0, 1): force (0, g (m - rho V)), moment g r_cb,x rho V.
    w = uuv3dof.w_gravity([0.0, 0.0, 0.0])
    np.testing.assert_allclose(w @ PAPER_TRUE[22:25], [0.0, 9.81 * 0.2, 9.81 * 0.8])
    w = uuv3dof.w_gravity([0.0, 0.0, np.pi / 2])  # R e2 = (-1, 0)
    np.testing.assert_allclose(w @ PAPER_TRUE[22:25], [-9.81 * 0.2, 0.0, 9.81 * 0.96], atol=1e-12)


def test_singular_mass_matrix_is_reported():
    theta = PAPER_TRUE.copy()
    theta[INDEX["m11"]] = theta[INDEX["m22"]] = theta[INDEX["m12"]] = 1.0
    with pytest.raises(uuv3dof.SingularMassMatrix, match="singular"):
        uuv3dof.acceleration(theta, np.zeros(3), np.ones(3), np.ones(3))


def lyapunov_rate(gains, theta, q, v, xi, vhat, theta_hat):
    """Vdot of eq. (33) for the plant `theta` (constant) and the NS-AID state."""
    rates = np.array(law_rates(gains, q, v, xi, vhat, theta_hat))
    vhat_dot, theta_hat_dot = rates[:3], rates[3:]
    vdot = np.array(uuv3dof.acceleration(theta, q, v, xi))
    dv = vhat - v
    m = uuv3dof.mass_matrix(theta)
    gamma = MODEL.gamma_per_parameter(gains.gammas)
    return dv @ m @ (vhat_dot - vdot) + (theta_hat - theta) @ (theta_hat_dot / gamma), dv @ m @ dv


@pytest.mark.parametrize("trial", range(50))
def test_lyapunov_rate_is_minus_alpha_dv_m_dv(trial):
    rng = np.random.default_rng(1000 + trial)
    gains = gains_for(*(0.2 + 5 * rng.random(7)))
    theta, theta_hat = random_theta(rng), random_theta(rng)
    q, v, xi = random_state(rng)
    vhat = v + rng.normal(size=3)
    v_dot, dv_m_dv = lyapunov_rate(gains, theta, q, v, xi, vhat, theta_hat)
    assert v_dot <= 1e-9 * (1 + abs(v_dot))
    np.testing.assert_allclose(v_dot, -gains.alpha * dv_m_dv, rtol=1e-9, atol=1e-9)


def test_estimator_at_rest_on_the_truth():
    rng = np.random.default_rng(7)
    q, v, xi = random_state(rng)
    rates = law_rates(gains_for(), q, v, xi, v, 2.5 * PAPER_TRUE)
    # dv = 0 and theta_hat in P: vhat follows the plant and theta_hat does not move.
    np.testing.assert_allclose(rates[:3], uuv3dof.acceleration(PAPER_TRUE, q, v, xi), atol=1e-12)
    np.testing.assert_allclose(rates[3:], 0.0, atol=1e-12)


def test_nominal_observer_is_exact_for_the_nominal_plant_and_corrects_errors():
    rng = np.random.default_rng(8)
    q, v, xi = random_state(rng)
    a = uuv3dof.acceleration(PAPER_TRUE, q, v, xi)
    np.testing.assert_allclose(MODEL.observer_acceleration(PAPER_TRUE, 1.0, q, v, xi, v), a)
    off = MODEL.observer_acceleration(PAPER_TRUE, 2.0, q, v, xi, v + [1.0, 0.0, 0.0])
    np.testing.assert_allclose(np.subtract(off, a), [-2.0, 0.0, 0.0], atol=1e-12)


def test_gain_vector_is_the_seven_gains_of_the_laws_in_order():
    gains = gains_for(dead_zone=0.01, leakage=0.1)
    assert tuple(gains.vector(MODEL)) == (1.0, 1.0, 20.0, 30.0, 40.0, 1.0, 50.0)
    assert gains.robust() and not gains_for().robust()


def test_robust_laws_without_dead_zone_or_leakage_are_the_paper_laws():
    rng = np.random.default_rng(11)
    q, v, xi = random_state(rng)
    vhat, theta_hat = v + rng.normal(size=3), random_theta(rng)
    gains = gains_for()
    assert (robust_law_rates(gains, 0.0, 0.0, PAPER_INITIAL_ESTIMATE,
                                           q, v, xi, vhat, theta_hat)
            == law_rates(gains, q, v, xi, vhat, theta_hat))


def test_dead_zone_stops_adaptation_inside_and_scales_it_outside():
    rng = np.random.default_rng(12)
    q, v, xi = random_state(rng)
    theta_hat, gains = random_theta(rng), gains_for()
    dv = np.array([0.03, -0.04, 0.0])  # ||dv|| = 0.05
    plain = np.array(law_rates(gains, q, v, xi, v + dv, theta_hat))
    inside = np.array(robust_law_rates(gains, 0.06, 0.0, PAPER_INITIAL_ESTIMATE,
                                                     q, v, xi, v + dv, theta_hat))
    assert np.all(inside[3:] == 0.0) and np.abs(plain[3:]).max() > 1e-3
    np.testing.assert_array_equal(inside[:3], plain[:3])  # vhat keeps its law
    outside = np.array(robust_law_rates(gains, 0.02, 0.0, PAPER_INITIAL_ESTIMATE,
                                                      q, v, xi, v + dv, theta_hat))
    np.testing.assert_allclose(outside[3:], (1 - 0.02 / 0.05) * plain[3:], rtol=1e-12)


def test_leakage_keeps_the_line_of_the_initial_estimate_and_pulls_towards_it():
    rng = np.random.default_rng(13)
    q, v, xi = random_state(rng)
    no_adaptation = gains_for(*([1.0] + [0.0] * 6))
    theta0 = PAPER_INITIAL_ESTIMATE
    on_line = robust_law_rates(no_adaptation, 0.0, 0.5, theta0,
                                             q, v, xi, v, 2.5 * theta0)
    np.testing.assert_allclose(on_line[3:], 0.0, atol=1e-12)  # no pull on the scale
    w = rng.normal(size=NUM_PARAMETERS)
    w -= (w @ theta0) / (theta0 @ theta0) * theta0  # orthogonal to theta0
    off = robust_law_rates(no_adaptation, 0.0, 0.5, theta0,
                                         q, v, xi, v, 2.5 * theta0 + w)
    np.testing.assert_allclose(off[3:], -0.5 * w, atol=1e-12)


@pytest.mark.parametrize("trial", range(20))
def test_lyapunov_rate_with_dead_zone_and_leakage_has_the_known_extra_terms(trial):
    # Vdot = -alpha dv^T M dv - (1 - f) theta_tilde^T Gamma^-1 th_dot_paper
    #        - leakage theta_tilde^T Gamma^-1 (theta_hat - s theta0),  f = max(0, 1 - d/||dv||)
    rng = np.random.default_rng(2000 + trial)
    dead_zone, leakage = 0.5 * rng.random(), rng.random()
    gains = gains_for(*(0.2 + 5 * rng.random(7)), dead_zone=dead_zone, leakage=leakage)
    theta, theta_hat, theta0 = random_theta(rng), random_theta(rng), random_theta(rng)
    q, v, xi = random_state(rng)
    vhat = v + rng.normal(size=3)
    robust = np.array(robust_law_rates(gains, dead_zone, leakage, theta0,
                                                     q, v, xi, vhat, theta_hat))
    plain = np.array(law_rates(gains, q, v, xi, vhat, theta_hat))
    vdot = np.array(uuv3dof.acceleration(theta, q, v, xi))
    dv = vhat - v
    m = uuv3dof.mass_matrix(theta)
    gamma = MODEL.gamma_per_parameter(gains.gammas)
    tilde = theta_hat - theta
    v_dot = dv @ m @ (robust[:3] - vdot) + tilde @ (robust[3:] / gamma)
    f = max(0.0, 1.0 - dead_zone / np.linalg.norm(dv))
    s = theta0 @ theta_hat / (theta0 @ theta0)
    expected = (-gains.alpha * dv @ m @ dv - (1 - f) * tilde @ (plain[3:] / gamma)
                - leakage * tilde @ ((theta_hat - s * theta0) / gamma))
    np.testing.assert_allclose(v_dot, expected, rtol=1e-9, atol=1e-9)


def test_projection_stops_only_outward_rates_at_zero():
    rng = np.random.default_rng(14)
    q, v, xi = random_state(rng)
    gains = gains_for(projection=True)
    theta_hat, vhat = np.abs(random_theta(rng)), v + rng.normal(size=3)  # inside the bounds
    i = INDEX["d2_22"]
    for at, sign in ((0.0, 1.0), (-0.1, 1.0), (0.0, -1.0)):
        theta = theta_hat.copy()
        theta[i] = at
        # choose dv so the unprojected rate of d2_22 has the sign we want
        rate = law_rates(gains, q, v, xi, vhat, theta)[3 + i]
        e = vhat if np.sign(rate) == sign else 2 * v - vhat  # dv -> -dv flips this rate
        rates = robust_law_rates(gains, 0.0, 0.0, PAPER_INITIAL_ESTIMATE,
                                               q, v, xi, e, theta, NON_NEGATIVE)
        unprojected = law_rates(gains, q, v, xi, e, theta)
        assert np.sign(unprojected[3 + i]) == sign
        assert rates[3 + i] == (unprojected[3 + i] if sign > 0 else 0.0)
        others = [j for j in range(NUM_PARAMETERS) if j != i]
        np.testing.assert_array_equal(np.array(rates)[3:][others],
                                      np.array(unprojected)[3:][others])


@pytest.mark.parametrize("trial", range(20))
def test_projection_never_raises_the_lyapunov_rate(trial):
    rng = np.random.default_rng(3000 + trial)
    gains = gains_for(*(0.2 + 5 * rng.random(7)), projection=True)
    theta, theta_hat = np.abs(random_theta(rng)), random_theta(rng)  # plant: all >= 0
    # Estimates on both sides of the bounds (mass entries not 0: the observer inverts M).
    for i in NON_NEGATIVE:
        theta_hat[i] *= rng.choice([-1.0, 1.0] if i < 4 else [-1.0, 0.0, 1.0])
    q, v, xi = random_state(rng)
    vhat = v + rng.normal(size=3)
    plain, _ = lyapunov_rate(gains, theta, q, v, xi, vhat, theta_hat)
    rates = np.array(robust_law_rates(gains, 0.0, 0.0, PAPER_INITIAL_ESTIMATE,
                                                    q, v, xi, vhat, theta_hat,
                                                    NON_NEGATIVE))
    vdot = np.array(uuv3dof.acceleration(theta, q, v, xi))
    gamma = MODEL.gamma_per_parameter(gains.gammas)
    m = uuv3dof.mass_matrix(theta)
    projected = (vhat - v) @ m @ (rates[:3] - vdot) + (theta_hat - theta) @ (rates[3:] / gamma)
    assert projected <= plain + 1e-9 * (1 + abs(plain))


def two_scaled_truth(s_all, s_pitch):
    """The paper's plant on W theta = 0's two free scales: every parameter x s_all, the
    pitch row's own ones (MODEL.pitch_only) x s_pitch instead."""
    theta = NOMINAL_TRUE * s_all
    for name in MODEL.pitch_only:
        theta[INDEX[name]] = NOMINAL_TRUE[INDEX[name]] * s_pitch
    return theta


NOMINAL_TRUE = np.array(PAPER_TRUE, dtype=float)


@pytest.mark.parametrize("trial", range(20))
def test_lyapunov_rate_with_the_scale_held_is_minus_alpha_dv_m_dv(trial):
    # Holding m11 and m33 at their initial estimates: the plant is the point of the
    # nullspace with those values (two free scales of the paper's plant), and with
    # their rates 0 Vdot keeps eq. (33)'s -alpha dv^T M* dv (fdi.nsaid, "Holding the scale").
    rng = np.random.default_rng(4000 + trial)
    gains = gains_for(*(0.2 + 5 * rng.random(7)))
    held = (INDEX["m11"], INDEX["m33"])
    theta_hat = np.abs(random_theta(rng))
    theta = two_scaled_truth(theta_hat[held[0]] / NOMINAL_TRUE[held[0]],
                             theta_hat[held[1]] / NOMINAL_TRUE[held[1]])
    q, v, xi = random_state(rng)
    vdot = np.array(uuv3dof.acceleration(PAPER_TRUE, q, v, xi))
    # the premise: the two-scaled truth is the same plant
    np.testing.assert_allclose(uuv3dof.regressor(vdot, v, q, xi) @ theta, 0.0, atol=1e-10)
    vhat = v + rng.normal(size=3)
    rates = hold(np.array(law_rates(gains, q, v, xi, vhat, theta_hat)), 3, held)
    assert rates[3 + held[0]] == rates[3 + held[1]] == 0.0
    dv = vhat - v
    m = uuv3dof.mass_matrix(theta)
    gamma = MODEL.gamma_per_parameter(gains.gammas)
    v_dot = dv @ m @ (rates[:3] - vdot) + (theta_hat - theta) @ (rates[3:] / gamma)
    np.testing.assert_allclose(v_dot, -gains.alpha * dv @ m @ dv, rtol=1e-9, atol=1e-9)
    # The free laws would move them off the plant's point (their dtheta would not stay
    # 0), the rest of the rates are the free laws'.
    free = np.array(law_rates(gains, q, v, xi, vhat, theta_hat))
    assert abs(free[3 + held[0]]) > 1e-6 and abs(free[3 + held[1]]) > 1e-6
    others = [3 + i for i in range(NUM_PARAMETERS) if i not in held]
    np.testing.assert_array_equal(rates[others], free[others])
