"""NS-AID's noise compensation (fdi_drake.fdi.nsaid.noise_compensated_rates): the laws'
mean under noise in the measured v is the noise-free law."""

import itertools

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from fdi_drake.fdi.nsaid import NsAidGains, noise_compensated_rates
from fdi_drake.models import get_model
from fdi_drake.systems.estimator import NsAidEstimator

ROV = get_model("bluerov2_heavy")
DVL_STD = np.array([0.01, 0.01, 0.01, 0.002, 0.002, 0.002])  # the noisy study's sensors


def gaussian_mean(f, v, std, points=5):
    """E[f(v + n)], n ~ N(0, diag(std^2)), by tensor Gauss-Hermite quadrature (exact for
    polynomials of degree < 2 points in each channel)."""
    x, w = np.polynomial.hermite_e.hermegauss(points)
    w = w / w.sum()
    total = 0.0
    for idx in itertools.product(range(points), repeat=len(v)):
        total = total + np.prod(w[list(idx)]) * np.asarray(f(v + std * x[list(idx)]))
    return total


def test_quadratic_laws_lose_exactly_their_noise_bias():
    rng = np.random.default_rng(3)
    a = rng.normal(size=(4, 3, 3))
    b = rng.normal(size=(4, 3))
    std = np.array([0.1, 0.0, 0.3])

    def f(v):
        return np.einsum("kij,i,j->k", a, v, v) + b @ v

    v = rng.normal(size=3)
    expected = f(v) - np.einsum("kii,i->k", a, std ** 2)   # f minus its mean bias
    np.testing.assert_allclose(noise_compensated_rates(f, v, std), expected, rtol=1e-12)
    # and its mean under that noise is the noise-free value
    np.testing.assert_allclose(gaussian_mean(lambda x: noise_compensated_rates(f, x, std),
                                             v, std, points=3), f(v), rtol=1e-10)
    np.testing.assert_array_equal(noise_compensated_rates(f, v, np.zeros(3)), f(v))


def test_bluerov2_laws_are_unbiased_under_dvl_noise():
    """At a state off the truth (theta_hat 20 % off, vhat != v), the laws' mean under
    DVL-grade noise in v is biased (why the noisy study's estimate drifts), and the
    compensated laws' mean is the noise-free law to a small fraction of that bias."""
    rng = np.random.default_rng(7)
    gains = ROV.gain_vector(ROV.default_gains)
    theta_hat = ROV.theta_true * (1.0 + 0.2 * rng.uniform(-1, 1, ROV.num_parameters))
    q = np.array([0.0, 0.0, 0.0, 0.99, 0.05, -0.08, 0.1])
    q[3:] /= np.linalg.norm(q[3:])
    v = np.array([0.12, -0.09, 0.07, 0.05, -0.04, 0.08])   # several std away from |v| kinks
    vhat = v + np.array([0.01, -0.005, 0.004, 0.002, 0.001, -0.003])
    xi = rng.uniform(-0.3, 0.3, ROV.nu)

    def laws(v_m):
        return np.asarray(ROV.nsaid_rates(gains, q, v_m, xi, vhat, theta_hat))

    exact = laws(v)
    bias = gaussian_mean(laws, v, DVL_STD, points=3) - exact
    left = gaussian_mean(lambda x: noise_compensated_rates(laws, x, DVL_STD), v, DVL_STD,
                         points=3) - exact
    theta_rows = slice(ROV.nv, None)
    assert np.linalg.norm(bias[theta_rows]) > 1e-3 * np.linalg.norm(exact[theta_rows])
    assert np.linalg.norm(left[theta_rows]) < 0.02 * np.linalg.norm(bias[theta_rows])
    assert np.linalg.norm(left[:ROV.nv]) <= 0.02 * np.linalg.norm(bias[:ROV.nv]) + 1e-15


def test_compiled_compensated_laws_equal_the_generic_form():
    """The BlueROV2's compiled loop (models.bluerov2_heavy.kernels) is the base class's
    generic `noise_compensated_rates` over its laws."""
    rng = np.random.default_rng(11)
    gains = ROV.gain_vector(ROV.default_gains)
    for _ in range(5):
        q = np.concatenate([rng.normal(size=3), rng.normal(size=4)])
        q[3:] /= np.linalg.norm(q[3:])
        v, xi = rng.normal(scale=0.2, size=6), rng.uniform(-0.5, 0.5, ROV.nu)
        state = np.concatenate([v + rng.normal(scale=0.01, size=6),
                                ROV.theta_true * (1 + 0.1 * rng.normal(size=85))])
        std = DVL_STD * rng.uniform(0.0, 3.0, 6)
        generic = super(type(ROV), ROV).nsaid_compensated_state_rates(gains, q, v, xi,
                                                                      state, std)
        np.testing.assert_allclose(ROV.nsaid_compensated_state_rates(gains, q, v, xi, state,
                                                                     std),
                                   generic, rtol=1e-11, atol=1e-12 * np.abs(generic).max())


@pytest.mark.parametrize("std", [DVL_STD, np.zeros(6)])
def test_estimator_derivatives_are_the_compensated_laws(std):
    gains = NsAidGains.for_model(ROV, velocity_noise_std=list(std))
    estimator = NsAidEstimator(ROV, gains=gains)
    context = estimator.CreateDefaultContext()
    q = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    v = np.array([0.1, 0.05, -0.02, 0.01, 0.03, -0.05])
    xi = np.full(ROV.nu, 0.2)
    for name, value in (("q", q), ("v", v), ("xi", xi)):
        estimator.GetInputPort(name).FixValue(context, value)
    x = context.get_continuous_state_vector().CopyToVector()
    x[:ROV.nv] += 0.01
    context.SetContinuousState(x)
    g = gains.vector(ROV)

    def laws(v_m):
        return ROV.nsaid_state_rates(g, q, v_m, xi, x)

    np.testing.assert_allclose(estimator.EvalTimeDerivatives(context).CopyToVector(),
                               noise_compensated_rates(laws, v, std), rtol=1e-12, atol=0)
    if not std.any():
        np.testing.assert_array_equal(estimator.EvalTimeDerivatives(context).CopyToVector(),
                                      laws(v))
