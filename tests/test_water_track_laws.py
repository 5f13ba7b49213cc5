"""The NS-AID laws and the nominal observer with the drag on a measured water-relative
velocity (``fdi_drake.models.base``, "Water-track velocity"), for both models, in numpy
and numba alone (no Drake)."""

import numpy as np
import pytest

from fdi_drake.fdi.nsaid import EstimatorDiverged
from fdi_drake.models import get_model, reference_nsaid_rates
from fdi_drake.models.base import VehicleModel

MODELS = ("uuv3dof", "bluerov2_heavy", "remus100")


def random_theta(model, rng):
    """Random parameters with a well-conditioned, positive-definite mass matrix."""
    theta = rng.normal(size=model.num_parameters)
    nv = model.nv
    b = rng.normal(size=(nv, nv))
    m = b @ b.T / nv + np.diag(rng.uniform(0.5, 2.0, nv))
    if model.name == "uuv3dof":  # M = [[m11, m12, 0], [m12, m22, 0], [0, 0, m33]]
        theta[0:4] = m[0, 0], 0.3 * m[0, 1] / np.sqrt(m[0, 0] * m[1, 1]), m[1, 1], m[2, 2]
    elif model.name == "remus100":  # the diagonal and two couplings m15, m24
        theta[0:8] = [*rng.uniform(0.5, 2.0, 6), *(0.2 * rng.uniform(-1, 1, 2))]
    else:
        theta[model.block("M").slice] = [m[i, j] for i in range(nv) for j in range(i, nv)]
    assert np.linalg.eigvalsh(model.mass_matrix(theta)).min() > 0.1
    return theta


def random_case(model, rng):
    """q (a unit quaternion for the 6-DOF), v, a current's v_r, xi, vhat, theta_hat, gains."""
    q = rng.normal(size=model.nq)
    q = model.normalize_q(q)
    v = rng.normal(size=model.nv)
    current = rng.normal(size=len(model.current_labels))
    v_r = np.asarray(model.relative_velocity(q, v, current), dtype=float)
    xi = rng.uniform(-1.0, 1.0, size=model.nu)
    vhat = v + 0.3 * rng.normal(size=model.nv)
    gains = rng.uniform(0.2, 5.0, size=len(model.gain_names))
    return q, v, v_r, xi, vhat, random_theta(model, rng), gains


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("trial", range(8))
def test_fast_and_composed_forms_equal_the_reference(name, trial):
    model = get_model(name)
    q, v, v_r, xi, vhat, theta_hat, gains = random_case(model, np.random.default_rng(trial))
    reference = reference_nsaid_rates(model, gains, q, v, xi, vhat, theta_hat, v_r=v_r)
    scale = np.abs(reference).max()
    compiled = model.nsaid_rates_water(gains, q, v, v_r, xi, vhat, theta_hat)
    np.testing.assert_allclose(compiled, reference, rtol=0, atol=1e-12 * scale)
    # the base class's composition, for the models that keep its water-track columns
    if type(model).coriolis_columns_water is VehicleModel.coriolis_columns_water:
        composed = VehicleModel.nsaid_rates_water(model, gains, q, v, v_r, xi, vhat, theta_hat)
        np.testing.assert_allclose(composed, reference, rtol=0, atol=1e-12 * scale)
    # ... and the drag on v_r makes a difference the test can see
    plain = reference_nsaid_rates(model, gains, q, v, xi, vhat, theta_hat)
    assert np.abs(plain - reference).max() > 1e-3 * scale
    # the observer: M^-1 (force at v with the drag on v_r) - alpha (v_obs - v)
    expected = model.acceleration(theta_hat, q, v, xi, v_relative=v_r) - gains[0] * (vhat - v)
    for form in (model.observer_acceleration_water,
                 lambda *a: VehicleModel.observer_acceleration_water(model, *a)):
        np.testing.assert_allclose(form(theta_hat, gains[0], q, v, v_r, xi, vhat), expected,
                                   rtol=0, atol=1e-12 * np.abs(expected).max())
    # the state form: the same laws on [vhat, theta_hat]
    state = np.concatenate([vhat, theta_hat])
    np.testing.assert_allclose(model.nsaid_state_rates_water(gains, q, v, v_r, xi, state),
                               compiled, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("name", MODELS)
def test_with_v_r_equal_to_v_they_are_the_plain_laws(name):
    model = get_model(name)
    for trial in range(5):
        q, v, _, xi, vhat, theta_hat, gains = random_case(model, np.random.default_rng(50 + trial))
        plain = model.nsaid_rates(gains, q, v, xi, vhat, theta_hat)
        # the compiled form is the plain kernel with v in both places: the same bits
        np.testing.assert_array_equal(
            model.nsaid_rates_water(gains, q, v, v.copy(), xi, vhat, theta_hat), plain)
        np.testing.assert_allclose(
            VehicleModel.nsaid_rates_water(model, gains, q, v, v.copy(), xi, vhat, theta_hat),
            plain, rtol=0, atol=1e-12 * np.abs(plain).max())
        np.testing.assert_array_equal(
            model.observer_acceleration_water(theta_hat, gains[0], q, v, v.copy(), xi, vhat),
            model.observer_acceleration(theta_hat, gains[0], q, v, xi, vhat))


def lyapunov_rates(model, laws, theta, gains, q, v, v_r, xi, vhat, theta_hat):
    """(Vdot of eq. (33), -alpha dv^T M dv) for the plant `theta` in a current (drag on
    v_r) and the NS-AID rates `laws`."""
    rates = np.asarray(laws, dtype=float)
    vdot = np.asarray(model.acceleration(theta, q, v, xi, v_relative=v_r))
    dv = vhat - v
    m = model.mass_matrix(theta)
    gamma = model.gamma_per_parameter(dict(zip(model.gain_names, gains)))
    v_dot = dv @ m @ (rates[:model.nv] - vdot) + (theta_hat - theta) @ (
        rates[model.nv:] / gamma)
    return v_dot, -gains[0] * dv @ m @ dv


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("trial", range(10))
def test_lyapunov_rate_in_a_current_is_minus_alpha_dv_m_dv(name, trial):
    model = get_model(name)
    rng = np.random.default_rng(1000 + trial)
    q, v, v_r, xi, vhat, theta_hat, gains = random_case(model, rng)
    theta = random_theta(model, rng)
    v_dot, dissipation = lyapunov_rates(
        model, model.nsaid_rates_water(gains, q, v, v_r, xi, vhat, theta_hat),
        theta, gains, q, v, v_r, xi, vhat, theta_hat)
    scale = abs(dissipation)
    assert scale > 1e-6
    np.testing.assert_allclose(v_dot, dissipation, rtol=1e-9, atol=1e-9 * scale)
    # the plain laws (drag on v) do not have it on this plant: the current is a model error
    v_dot_plain, _ = lyapunov_rates(model, model.nsaid_rates(gains, q, v, xi, vhat, theta_hat),
                                    theta, gains, q, v, v_r, xi, vhat, theta_hat)
    assert abs(v_dot_plain - dissipation) > 1e-6 * scale


@pytest.mark.parametrize("name", MODELS)
def test_regressor_with_the_water_track_vanishes_along_the_plant_in_a_current(name):
    model = get_model(name)
    for trial in range(5):
        rng = np.random.default_rng(300 + trial)
        q, v, v_r, xi, _, theta, _ = random_case(model, rng)
        vdot = np.asarray(model.acceleration(theta, q, v, xi, v_relative=v_r))
        size = np.abs(model.regressor_water(vdot, v, v_r, q, xi)).max() * np.abs(theta).max()
        np.testing.assert_allclose(model.regressor_water(vdot, v, v_r, q, xi) @ theta, 0.0,
                                   atol=1e-11 * size)
        # without the water track the regressor sees the current as a residual
        assert np.abs(model.regressor(vdot, v, q, xi) @ theta).max() > 1e-4 * size
        # in still water it is the plain regressor
        np.testing.assert_allclose(model.regressor_water(vdot, v, v, q, xi),
                                   model.regressor(vdot, v, q, xi), rtol=0, atol=1e-14)


def test_uuv3dof_drag_laws_by_hand():
    """The 3-DOF's D1 law, (|v_r,1| W_sym(v_r))^T dv, at a v_r that is not v."""
    model = get_model("uuv3dof")
    q, v, xi = np.zeros(3), np.array([1.0, 0.5, 0.2]), np.zeros(3)
    v_r = np.array([-2.0, 0.5, 0.2])  # a 3 m/s current along surge at pitch 0
    vhat = v + np.array([0.1, 0.0, 0.0])  # dv = (0.1, 0, 0)
    gains = model.gain_vector(model.default_gains)
    rates = model.nsaid_rates_water(gains, q, v, v_r, xi, vhat, model.theta_true)
    d1 = model.block("D1").slice
    g_d1 = model.default_gains["gamma_D1"]
    # W_sym(v_r)^T dv = (v_r1 dv1, v_r2 dv1, v_r3 dv1, 0, 0, 0); times |v_r1| = 2
    np.testing.assert_allclose(rates[3:][d1], g_d1 * 2.0 * np.array(
        [-2.0 * 0.1, 0.5 * 0.1, 0.2 * 0.1, 0.0, 0.0, 0.0]), rtol=1e-14)


@pytest.mark.parametrize("name", MODELS)
def test_noise_compensation_with_the_water_track(name):
    model = get_model(name)
    q, v, v_r, xi, vhat, theta_hat, gains = random_case(model, np.random.default_rng(7))
    state = np.concatenate([vhat, theta_hat])
    plain = model.nsaid_state_rates_water(gains, q, v, v_r, xi, state)
    zero = model.nsaid_compensated_state_rates_water(gains, q, v, v_r, xi, state,
                                                     np.zeros(model.nv))
    np.testing.assert_allclose(zero, plain, rtol=0, atol=1e-12 * np.abs(plain).max())
    std = np.full(model.nv, 0.05)
    fast = model.nsaid_compensated_state_rates_water(gains, q, v, v_r, xi, state, std)
    generic = VehicleModel.nsaid_compensated_state_rates_water(model, gains, q, v, v_r, xi,
                                                               state, std)
    np.testing.assert_allclose(fast, generic, rtol=0, atol=1e-11 * np.abs(plain).max())
    # the drag's |v_r| v_r terms are where the correction is: it is not zero
    assert np.abs(fast - plain).max() > 1e-8 * np.abs(plain).max()
    with pytest.raises(EstimatorDiverged):
        model.nsaid_state_rates_water(gains, q, v, v_r, xi, np.full(state.size, np.nan))


def test_noise_compensation_removes_the_mean_bias_of_independent_noise():
    """3-DOF: averaged over a symmetric set of noise samples in v and v_r (antithetic
    Gaussian pairs), the compensated laws are the noise-free ones to O(sigma^4), the plain
    laws off by O(sigma^2)."""
    model = get_model("uuv3dof")
    rng = np.random.default_rng(11)
    q, v, v_r, xi, vhat, theta_hat, gains = random_case(model, rng)
    v, v_r = v + 1.0, v_r + 1.0   # away from |x|'s kink, where the Taylor argument holds
    state = np.concatenate([vhat, theta_hat])
    sigma = np.array([0.02, 0.02, 0.01])
    truth = model.nsaid_state_rates_water(gains, q, v, v_r, xi, state)
    n = 4000
    noise_v = rng.normal(size=(n, 3)) * sigma
    noise_r = rng.normal(size=(n, 3)) * sigma
    plain = np.zeros_like(truth)
    compensated = np.zeros_like(truth)
    for a, b in zip(noise_v, noise_r):
        for s in (1.0, -1.0):
            # vhat follows the measured v (dv = vhat - v_m)
            st = state.copy()
            plain += model.nsaid_state_rates_water(gains, q, v + s * a, v_r + s * b, xi, st)
            compensated += model.nsaid_compensated_state_rates_water(
                gains, q, v + s * a, v_r + s * b, xi, st, sigma)
    plain, compensated = plain / (2 * n), compensated / (2 * n)
    theta = slice(3, None)
    bias_plain = np.abs(plain[theta] - truth[theta]).max()
    bias_compensated = np.abs(compensated[theta] - truth[theta]).max()
    assert bias_compensated < 0.2 * bias_plain


def test_a_model_without_water_kernels_gets_the_composed_form():
    """The 1-DOF mass-damper of the tests (no compiled forms): the base class's laws from
    two nsaid_rates calls equal the reference, and by hand: with dv = vhat - v,
    m^ vhat_dot = a^ xi - d1^ v_r - d2^ |v_r| v_r - m^ alpha dv, the drag laws on v_r."""
    from _fake_models import MASS_DAMPER as model
    gains = np.array([1.5, 0.7, 3.0, 2.0])  # alpha, gamma_M, gamma_D, gamma_a
    theta_hat = np.array([2.0, 0.5, 0.3, 4.0])
    q, v, v_r, xi, vhat = [0.0], np.array([0.4]), np.array([-0.6]), [0.5], np.array([0.5])
    rates = model.nsaid_rates_water(gains, q, v, v_r, xi, vhat, theta_hat)
    np.testing.assert_allclose(rates, reference_nsaid_rates(model, gains, q, v, xi, vhat,
                                                            theta_hat, v_r=v_r), atol=1e-14)
    dv = 0.1
    vhat_dot = (4.0 * 0.5 - 0.5 * -0.6 - 0.3 * 0.6 * -0.6) / 2.0 - 1.5 * dv
    np.testing.assert_allclose(rates, [
        vhat_dot,
        0.7 * dv * (vhat_dot + 1.5 * dv),       # mass: w_mass(dv)^T psi2 (A = 0)
        3.0 * -0.6 * dv, 3.0 * 0.6 * -0.6 * dv,  # drag on v_r
        2.0 * -0.5 * dv], rtol=1e-13)


@pytest.mark.parametrize("name, drag_blocks", [("uuv3dof", ("D1", "D2", "D3")),
                                               ("bluerov2_heavy", ("Dl", "Dq"))])
def test_w_other_depends_on_v_only_through_the_drag_columns(name, drag_blocks):
    """The model-interface requirement of the water-track laws: the restoring and actuator
    columns of w_other are functions of q and xi alone, and the drag blocks are exactly
    what `acceleration` puts on v_relative (the force changes with v_r by their columns)."""
    model = get_model(name)
    rng = np.random.default_rng(21)
    q, v, v_r, xi, _, theta, _ = random_case(model, rng)
    m = model.blocks[0].stop
    drag = np.zeros(model.num_parameters - m, dtype=bool)
    for b in drag_blocks:
        drag[model.block(b).start - m:model.block(b).stop - m] = True
    a, b = model.w_other(v, q, xi), model.w_other(v_r, q, xi)
    np.testing.assert_array_equal(a[:, ~drag], b[:, ~drag])
    assert np.abs(a[:, drag] - b[:, drag]).max() > 1e-3
    # M (vdot at v_r - vdot at v) = -(w_other(v_r) - w_other(v)) theta_other
    change = model.mass_matrix(theta) @ (model.acceleration(theta, q, v, xi, v_relative=v_r)
                                         - model.acceleration(theta, q, v, xi))
    np.testing.assert_allclose(change, -(b - a) @ theta[m:], atol=1e-10 * np.abs(change).max())


@pytest.mark.parametrize("name", MODELS)
def test_shared_noise_compensation_moves_v_and_v_r_together(name):
    """``shared_noise`` (v_r from a fitted current, ``fdi.current_fit``): every model's
    form equals the base class's, which is the still-water compensation of the laws as a
    function of v alone with v_r = v + (v_r - v) carried along; it differs from the
    independent-noise one."""
    model = get_model(name)
    q, v, v_r, xi, vhat, theta_hat, gains = random_case(model, np.random.default_rng(8))
    state = np.concatenate([vhat, theta_hat])
    std = np.full(model.nv, 0.05)
    shared = model.nsaid_compensated_state_rates_water(gains, q, v, v_r, xi, state, std,
                                                       shared_noise=True)
    generic = VehicleModel.nsaid_compensated_state_rates_water(model, gains, q, v, v_r, xi,
                                                               state, std, shared_noise=True)
    scale = np.abs(shared).max()
    np.testing.assert_allclose(shared, generic, rtol=0, atol=1e-11 * scale)
    # by hand: the second differences along (e_i, e_i) in (v, v_r)
    base = model.nsaid_state_rates_water(gains, q, v, v_r, xi, state)
    correction = sum(model.nsaid_state_rates_water(gains, q, v + s * step, v_r + s * step,
                                                   xi, state) - base
                     for step in np.diag(std) for s in (1.0, -1.0))
    np.testing.assert_allclose(shared, base - 0.5 * correction, rtol=0, atol=1e-11 * scale)
    independent = model.nsaid_compensated_state_rates_water(gains, q, v, v_r, xi, state, std)
    assert np.abs(shared - independent).max() > 1e-8 * scale
    for shared_noise in (False, True):
        with pytest.raises(EstimatorDiverged):
            model.nsaid_compensated_state_rates_water(gains, q, v, v_r, xi,
                                                      np.full(state.size, np.inf), std,
                                                      shared_noise=shared_noise)
