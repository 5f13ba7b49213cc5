"""The compiled 3-DOF kernels against the plain numpy model (the matrices of eq. (8), the
regressor) and the NS-AID laws from its structure (no Drake)."""

import numpy as np
import pytest

from fdi_drake.fdi.nsaid import NsAidGains
from fdi_drake.models.uuv3dof import MODEL, kernels
from fdi_drake.models.uuv3dof import dynamics as uuv3dof
from fdi_drake.models import reference_nsaid_rates
from fdi_drake.models.uuv3dof.dynamics import relative_velocity
from fdi_drake.models.uuv3dof.parameters import INDEX

from _helpers import random_theta

GAINS = NsAidGains.for_model(MODEL, alpha=1.3, gamma_M=0.7, gamma_D1=20.0, gamma_D2=30.0,
                             gamma_D3=40.0, gamma_G=1.5, gamma_a=50.0)
GAIN_VECTOR = np.array(GAINS.vector(MODEL), dtype=float)


def cases(seed, n=50):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (random_theta(rng), rng.normal(size=3), rng.normal(size=3), rng.normal(size=3),
               rng.normal(size=3), rng.normal(size=2))  # theta, q, v, xi, vhat, current


def test_acceleration_equals_the_plain_model_and_solves_the_regressor():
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


def test_kinematics_and_plant_rates_equal_the_plain_model():
    for theta, q, v, xi, _, current in cases(2):
        np.testing.assert_allclose(kernels.kinematics(q, v), uuv3dof.kinematics(q, v),
                                   atol=1e-15)
        v_r = kernels.relative_velocity(q, v, current)
        rates = kernels.plant_rates(theta, q, v, xi, v_r)
        expected = np.concatenate([uuv3dof.kinematics(q, v),
                                   uuv3dof.acceleration(theta, q, v, xi, tuple(v_r))])
        np.testing.assert_allclose(rates, expected, rtol=1e-13, atol=1e-13)


def test_observer_and_nsaid_rates_equal_the_plain_model_and_laws():
    for theta, q, v, xi, vhat, _ in cases(3):
        np.testing.assert_allclose(
            kernels.observer_acceleration(theta, GAINS.alpha, q, v, xi, vhat),
            uuv3dof.acceleration(theta, q, v, xi) - GAINS.alpha * (vhat - v),
            rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(
            kernels.nsaid_rates(GAIN_VECTOR, q, v, xi, vhat, theta),
            reference_nsaid_rates(MODEL, GAIN_VECTOR, q, v, xi, vhat, theta),
            rtol=1e-13, atol=1e-12)


def test_model_methods_are_the_kernels_for_arrays_and_sequences():
    """The VehicleModel's fast forms call the kernels, with arrays (the systems' views)
    or plain sequences."""
    for theta, q, v, xi, vhat, current in cases(4, n=5):
        for convert in (np.asarray, list):
            args = [convert(a) for a in (theta, q, v, xi)]
            np.testing.assert_array_equal(MODEL.acceleration(*args),
                                          kernels.acceleration(theta, q, v, xi, v))
            np.testing.assert_array_equal(
                MODEL.plant_rates(*args, convert(current)),
                kernels.plant_rates(theta, q, v, xi, kernels.relative_velocity(q, v, current)))
            np.testing.assert_array_equal(
                MODEL.nsaid_rates(GAINS.vector(MODEL), convert(q), convert(v), convert(xi),
                                  convert(vhat), convert(theta)),
                kernels.nsaid_rates(GAIN_VECTOR, q, v, xi, vhat, theta))


def test_singular_mass_matrix_raises_the_plain_models_error():
    theta, q, v, xi = next(cases(6))[:4]
    theta[INDEX["m12"]] = np.sqrt(theta[INDEX["m11"]] * theta[INDEX["m22"]])  # det = 0
    for call in (lambda: kernels.acceleration(theta, q, v, xi, v),
                 lambda: kernels.plant_rates(theta, q, v, xi, v),
                 lambda: kernels.nsaid_rates(GAIN_VECTOR, q, v, xi, v + 0.1, theta)):
        with pytest.raises(uuv3dof.SingularMassMatrix, match="mass matrix is singular: m11="):
            call()
