"""The compiled 3-DOF kernels against the plain Python model and laws (no Drake)."""

import numpy as np
import pytest

from fdi_drake import nsaid, uuv3dof
from fdi_drake.current import relative_velocity
from fdi_drake.models.uuv3dof import kernels
from fdi_drake.parameters import INDEX, NUM_PARAMETERS

from _helpers import random_theta

GAINS = nsaid.NsAidGains(alpha=1.3, gamma_M=0.7, gamma_D1=20.0, gamma_D2=30.0,
                         gamma_D3=40.0, gamma_G=1.5, gamma_a=50.0)
GAIN_VECTOR = np.array(list(GAINS), dtype=float)


def cases(seed, n=50):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (random_theta(rng), rng.normal(size=3), rng.normal(size=3), rng.normal(size=3),
               rng.normal(size=3), rng.normal(size=2))  # theta, q, v, xi, vhat, current


def test_acceleration_equals_scalar_code_and_solves_the_regressor():
    for theta, q, v, xi, _, current in cases(1):
        vdot = kernels.acceleration(theta, q, v, xi, v)  # still water: v_r = v
        np.testing.assert_allclose(vdot, uuv3dof.acceleration(theta, q, v, xi),
                                   rtol=1e-13, atol=1e-13)
        # W_pa(vdot, v, q, xi) theta = 0 (eq. (2)) for the kernel's own vdot.
        residual = uuv3dof.regressor(vdot, v, q, xi) @ theta
        assert np.max(np.abs(residual)) < 1e-11 * (1.0 + np.max(np.abs(theta)))
        v_r = np.array(relative_velocity(q, v, current))
        np.testing.assert_allclose(kernels.relative_velocity(q, v, current), v_r, atol=1e-15)
        np.testing.assert_allclose(kernels.acceleration(theta, q, v, xi, v_r),
                                   uuv3dof.acceleration(theta, q, v, xi, v_r),
                                   rtol=1e-13, atol=1e-13)
        # ... and the direct matrix form of eq. (8) with the current's drag.
        np.testing.assert_allclose(
            uuv3dof.direct_form_residual(theta, kernels.acceleration(theta, q, v, xi, v_r),
                                         v, q, xi, v_r), 0.0, atol=1e-11)


def test_kinematics_and_plant_rates_equal_scalar_code():
    for theta, q, v, xi, _, current in cases(2):
        np.testing.assert_allclose(kernels.kinematics(q, v), uuv3dof.kinematics(q, v),
                                   atol=1e-15)
        v_r = kernels.relative_velocity(q, v, current)
        rates = kernels.plant_rates(theta, np.concatenate([q, v]), xi, v_r)
        expected = (uuv3dof.kinematics(q, v)
                    + uuv3dof.acceleration(theta, q, v, xi, tuple(v_r)))
        np.testing.assert_allclose(rates, expected, rtol=1e-13, atol=1e-13)


def test_observer_and_nsaid_rates_equal_scalar_code():
    for theta, q, v, xi, vhat, _ in cases(3):
        np.testing.assert_allclose(
            kernels.observer_acceleration(theta, GAINS.alpha, q, v, xi, vhat),
            nsaid.observer_acceleration(theta, GAINS.alpha, q, v, xi, vhat),
            rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(
            kernels.nsaid_rates(GAIN_VECTOR, q, v, xi, vhat, theta),
            nsaid.nsaid_derivatives(tuple(GAINS), q, v, xi, vhat, theta),
            rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize("dead_zone, leakage, projection", [
    (0.3, 0.0, False), (0.0, 0.05, False), (0.0, 0.0, True), (0.3, 0.05, True), (0.0, 0.0, False),
])
def test_robust_nsaid_rates_equal_scalar_code(dead_zone, leakage, projection):
    non_negative = nsaid.NON_NEGATIVE if projection else ()
    for theta, q, v, xi, vhat, current in cases(4):
        theta_hat = theta.copy()
        theta_hat[list(nsaid.NON_NEGATIVE)[::2]] *= -1.0  # some negative: projection acts
        theta_ref = theta + 0.1 * np.resize(current, NUM_PARAMETERS)
        expected = nsaid.robust_nsaid_derivatives(tuple(GAINS), dead_zone, leakage, theta_ref,
                                                  q, v, xi, vhat, theta_hat, non_negative)
        got = kernels.robust_nsaid_rates(GAIN_VECTOR, dead_zone, leakage, theta_ref, q, v, xi,
                                         vhat, theta_hat, np.array(non_negative, dtype=np.int64))
        np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-12)
    # The dead zone at dv = 0 stops adaptation; without one it does not.
    theta, q, v, xi = next(cases(5))[:4]
    got = kernels.robust_nsaid_rates(GAIN_VECTOR, dead_zone, leakage, theta, q, v, xi, v.copy(),
                                     theta, np.array(non_negative, dtype=np.int64))
    expected = nsaid.robust_nsaid_derivatives(tuple(GAINS), dead_zone, leakage, theta, q, v,
                                              xi, v.copy(), theta, non_negative)
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-12)


def test_singular_mass_matrix_raises_the_scalar_codes_error():
    theta, q, v, xi = next(cases(6))[:4]
    theta[INDEX["m12"]] = np.sqrt(theta[INDEX["m11"]] * theta[INDEX["m22"]])  # det = 0
    for call in (lambda: kernels.acceleration(theta, q, v, xi, v),
                 lambda: kernels.plant_rates(theta, np.concatenate([q, v]), xi, v),
                 lambda: kernels.nsaid_rates(GAIN_VECTOR, q, v, xi, v + 0.1, theta)):
        with pytest.raises(uuv3dof.SingularMassMatrix, match="mass matrix is singular: m11="):
            call()


def test_state_rates_equal_the_split_form_and_refuse_a_non_finite_state():
    non_negative = np.array(nsaid.NON_NEGATIVE, dtype=np.int64)
    for theta, q, v, xi, vhat, _ in cases(7, n=10):
        state = np.concatenate([vhat, theta])
        np.testing.assert_array_equal(kernels.nsaid_state_rates(GAIN_VECTOR, q, v, xi, state),
                                      kernels.nsaid_rates(GAIN_VECTOR, q, v, xi, vhat, theta))
        np.testing.assert_array_equal(
            kernels.robust_nsaid_state_rates(GAIN_VECTOR, 0.1, 0.01, theta, q, v, xi, state,
                                             non_negative),
            kernels.robust_nsaid_rates(GAIN_VECTOR, 0.1, 0.01, theta, q, v, xi, vhat, theta,
                                       non_negative))
    for bad in (np.nan, np.inf, -np.inf):
        for i in (0, 3 + INDEX["m33"], 36):  # an infinite m33 alone would give finite rates
            state[:] = np.concatenate([vhat, theta])
            state[i] = bad
            assert not kernels.all_finite(state)
            with pytest.raises(nsaid.EstimatorDiverged, match="not finite"):
                kernels.nsaid_state_rates(GAIN_VECTOR, q, v, xi, state)
            with pytest.raises(nsaid.EstimatorDiverged, match="not finite"):
                kernels.robust_nsaid_state_rates(GAIN_VECTOR, 0.1, 0.0, theta, q, v, xi, state,
                                                 non_negative)
