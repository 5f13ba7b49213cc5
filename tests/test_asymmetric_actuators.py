"""Asymmetric actuators (forward and reverse coefficients per thruster), for both models,
in numpy and numba alone (no Drake): the tests every model has."""

import numpy as np
import pytest

from fdi_drake.models import get_model, reference_nsaid_rates
from fdi_drake.models.asymmetric import AsymmetricActuators, asymmetric

MODELS = ("uuv3dof", "bluerov2_heavy")


def random_theta(model, rng):
    """Random parameters of the wrapped `model` with a well-conditioned, positive-definite
    mass matrix (each base model's mass block layout), reverse coefficients independent."""
    theta = rng.normal(size=model.num_parameters)
    base = model.base
    if base.name == "uuv3dof":
        index = base.index
        theta[[index["m11"], index["m22"], index["m33"]]] = 1.0 + rng.random(3)
        theta[index["m12"]] = 0.3 * rng.uniform(-1, 1)
    else:
        b = rng.normal(size=(base.nv, base.nv))
        m = b @ b.T / base.nv + np.diag(rng.uniform(0.5, 2.0, base.nv))
        theta[base.block("M").slice] = [m[i, j] for i in range(base.nv)
                                        for j in range(i, base.nv)]
    return theta


def random_state(model, rng):
    q = rng.normal(size=model.nq)
    if model.nq == 7:
        q[3:] = rng.normal(size=4)  # a quaternion, not unit: the kernels normalise it
    return q, rng.normal(size=model.nv), rng.uniform(-1.0, 1.0, size=model.nu)


@pytest.fixture(params=MODELS)
def model(request):
    return asymmetric(get_model(request.param))


def test_names_blocks_components_and_faults(model):
    base = model.base
    n_a = base.blocks[-1].stop - base.blocks[-1].start
    assert model.num_parameters == base.num_parameters + n_a
    assert model.parameter_names[:base.num_parameters] == base.parameter_names
    first = base.parameter_names[base.blocks[-1].start]
    assert model.parameter_names[base.num_parameters] == first + "_rev"
    assert model.blocks[-1].stop == model.num_parameters  # one actuator block, one gain
    assert model.gain_names == base.gain_names
    assert model.fault_parameters(first) == (first, first + "_rev")
    assert model.fault_parameters(base.parameter_names[0]) == (base.parameter_names[0],)
    parts = dict(model.component_list)
    assert parts["t1"] == tuple(dict(base.component_list)["t1"]) + tuple(
        n + "_rev" for n in dict(base.component_list)["t1"])
    assert parts["mass"] == tuple(dict(base.component_list)["mass"])
    assert asymmetric(base) is model  # one wrapper per model
    np.testing.assert_array_equal(model.theta_true[base.num_parameters:],
                                  base.theta_true[base.blocks[-1].slice])


def test_an_actuator_block_that_is_not_last_is_refused():
    base = get_model("uuv3dof")
    with pytest.raises(ValueError, match="actuator block 'G' last"):
        AsymmetricActuators(base, actuator_block="G")


@pytest.mark.parametrize("trial", range(10))
def test_with_equal_coefficients_it_is_the_base_model(model, trial):
    rng = np.random.default_rng(10 + trial)
    base = model.base
    theta = model.with_reverse(model.base.theta_true)
    q, v, xi = random_state(base, rng)
    np.testing.assert_allclose(model.acceleration(theta, q, v, xi),
                               base.acceleration(base.theta_true, q, v, xi), atol=1e-10)
    vhat = v + 0.1 * rng.normal(size=base.nv)
    gains = base.gain_vector(base.default_gains)
    rates = model.nsaid_rates(gains, q, v, xi, vhat, theta)
    plain = base.nsaid_rates(gains, q, v, xi, vhat, base.theta_true)
    np.testing.assert_allclose(rates[:base.nv + base.num_parameters - len(model.reverse_names)],
                               plain[:base.nv + base.num_parameters - len(model.reverse_names)],
                               rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("trial", range(10))
def test_thrust_by_hand_for_the_3dof(trial):
    # tau = A+ f(xi+) + A- f(xi-), the 3-DOF's thrust f(xi) = xi |xi| (eq. (22)): with every other
    # parameter of the acceleration's force at zero speed and level, compare.
    model = asymmetric(get_model("uuv3dof"))
    rng = np.random.default_rng(20 + trial)
    theta = random_theta(model, rng)
    q, v, xi = np.zeros(3), np.zeros(3), rng.uniform(-1, 1, size=3)
    a_f = theta[25:34].reshape(3, 3)
    a_r = theta[34:43].reshape(3, 3)
    no_thrust = theta.copy()
    no_thrust[25:] = 0.0
    force = a_f @ np.maximum(xi, 0) ** 2 - a_r @ np.minimum(xi, 0) ** 2
    expected = (model.acceleration(no_thrust, q, v, xi)
                + np.linalg.solve(model.mass_matrix(theta), force))
    np.testing.assert_allclose(model.acceleration(theta, q, v, xi), expected, atol=1e-10)


@pytest.mark.parametrize("trial", range(10))
def test_acceleration_is_in_the_nullspace_of_the_regressor(model, trial):
    rng = np.random.default_rng(30 + trial)
    theta = random_theta(model, rng)
    q, v, xi = random_state(model, rng)
    vdot = model.acceleration(theta, q, v, xi)
    np.testing.assert_allclose(model.regressor(vdot, v, q, xi) @ theta, 0.0, atol=1e-9)
    # ... and the base model's actuator columns are the sum of the two parts'
    base_w = model.base.regressor(vdot, v, q, xi)
    w = model.regressor(vdot, v, q, xi)
    a = model.base.blocks[-1].slice
    np.testing.assert_allclose(w[:, a] + w[:, model.base.num_parameters:], base_w[:, a],
                               atol=1e-12)


@pytest.mark.parametrize("trial", range(10))
def test_composed_nsaid_rates_equal_the_reference(model, trial):
    rng = np.random.default_rng(40 + trial)
    theta_hat = random_theta(model, rng)
    q, v, xi = random_state(model, rng)
    vhat = v + 0.1 * rng.normal(size=model.nv)
    gains = rng.uniform(0.1, 10.0, size=len(model.gain_names))
    fast = model.nsaid_rates(gains, q, v, xi, vhat, theta_hat)
    reference = reference_nsaid_rates(model, gains, q, v, xi, vhat, theta_hat)
    np.testing.assert_allclose(fast, reference, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("trial", range(10))
def test_lyapunov_rate_is_minus_alpha_dv_m_dv(model, trial):
    # eq. (33) on a plant with asymmetric thrust: Vdot = -alpha dv^T M dv.
    rng = np.random.default_rng(50 + trial)
    theta, theta_hat = random_theta(model, rng), random_theta(model, rng)
    q, v, xi = random_state(model, rng)
    vhat = v + rng.normal(size=model.nv)
    gains = rng.uniform(0.2, 5.0, size=len(model.gain_names))
    rates = model.nsaid_rates(gains, q, v, xi, vhat, theta_hat)
    vdot = model.acceleration(theta, q, v, xi)
    dv = vhat - v
    m = model.mass_matrix(theta)
    gamma = model.gamma_per_parameter(dict(zip(model.gain_names, gains)))
    v_dot = dv @ m @ (rates[:model.nv] - vdot) + (theta_hat - theta) @ (rates[model.nv:] / gamma)
    np.testing.assert_allclose(v_dot, -gains[0] * dv @ m @ dv, rtol=1e-8, atol=1e-8)


# ----------------------------------------------------------------------------- scenarios

def test_a_scenario_with_asymmetric_actuators():
    from fdi_drake.config.scenario import ScenarioError, load_scenario_text
    from fdi_drake.fdi.metrics import changed_parameters

    text = ("actuator: {asymmetric: true}\n"
            "faults: [{time: 100, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}]\n"
            "isolation: {method: relative, rel_tols: {a11_rev: 0.3}}\n")
    s = load_scenario_text(text)
    base = get_model("uuv3dof")
    assert s.plant_model() is base and s.vehicle() is asymmetric(base)
    assert s.plant_theta().size == 34 and s.theta_true().size == 43
    np.testing.assert_array_equal(s.theta_true()[34:], base.theta_true[25:34])
    # a thruster that loses half its thrust loses it both ways; a21 is 0 (unchanged)
    assert changed_parameters(s, 150.0) == {"a11", "a31", "a11_rev", "a31_rev"}
    assert changed_parameters(s, 50.0) == frozenset()
    # the reverse copies are the FDI's: not the plant's, not without asymmetric
    for bad, where in (("faults: [{time: 1, scale: {a11_rev: 0.5}}]\n", "faults[0].scale"),
                       ("true_parameters: {a11_rev: 4.0}\n", "true_parameters")):
        with pytest.raises(ScenarioError, match=r"not of the plant") as info:
            load_scenario_text("actuator: {asymmetric: true}\n" + bad, source="s.yaml")
        assert where in str(info.value) and "\n" not in str(info.value)
    with pytest.raises(ScenarioError, match=r"unknown parameter 'a11_rev'"):
        load_scenario_text("isolation: {rel_tols: {a11_rev: 0.3}}\n")


def test_the_diagram_runs_the_plant_on_its_model_and_the_fdi_on_the_wrapped_one():
    from fdi_drake.config.scenario import load_scenario_text
    from fdi_drake.app.run import simulate

    s = load_scenario_text("duration: 3\nactuator: {asymmetric: true}\n"
                           "plant: {reverse_thrust_ratio: [0.8]}\n")
    result = simulate(s)
    assert result.error is None
    assert result.logs["theta_pa"][1].shape[1] == 34
    assert result.logs["theta_hat"][1].shape[1] == 43
    assert result.fdi.plant.get_input_port(1).size() == 34


@pytest.mark.parametrize("trial", range(5))
def test_water_track_laws_equal_the_reference(model, trial):
    rng = np.random.default_rng(60 + trial)
    theta_hat = random_theta(model, rng)
    q, v, xi = random_state(model, rng)
    v_r = v + 0.2 * rng.normal(size=model.nv)
    vhat = v + 0.1 * rng.normal(size=model.nv)
    gains = rng.uniform(0.1, 10.0, size=len(model.gain_names))
    fast = model.nsaid_rates_water(gains, q, v, v_r, xi, vhat, theta_hat)
    reference = reference_nsaid_rates(model, gains, q, v, xi, vhat, theta_hat, v_r=v_r)
    np.testing.assert_allclose(fast, reference, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(
        model.observer_acceleration_water(theta_hat, gains[0], q, v, v_r, xi, vhat),
        model.acceleration(theta_hat, q, v, xi, v_relative=v_r) - gains[0] * (vhat - v),
        atol=1e-12)


@pytest.mark.parametrize("trial", range(3))
def test_compiled_observer_equals_the_composition_in_python(model, trial):
    # the fused observer kernel against the Python composition of the base model's own
    # accelerations (the wrapper without its compiled forms)
    import copy
    rng = np.random.default_rng(80 + trial)
    theta, (q, v, xi) = random_theta(model, rng), random_state(model, rng)
    v_r, v_obs = v + 0.2 * rng.normal(size=model.nv), v + 0.1 * rng.normal(size=model.nv)
    python = copy.copy(model)
    python._fused = None
    np.testing.assert_allclose(model.observer_acceleration(theta, 1.7, q, v, xi, v_obs),
                               python.observer_acceleration(theta, 1.7, q, v, xi, v_obs),
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(
        model.observer_acceleration_water(theta, 1.7, q, v, v_r, xi, v_obs),
        python.observer_acceleration_water(theta, 1.7, q, v, v_r, xi, v_obs),
        rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("water", [False, True])
def test_noise_compensated_laws_are_the_generic_compensation_of_the_composed_laws(model,
                                                                                  water):
    # the composed form (three compensated base calls) against the base class's generic
    # compensation of the wrapper's own laws (2 nv + 1 evaluations each)
    from fdi_drake.fdi.nsaid import noise_compensated_rates
    from fdi_drake.models.base import VehicleModel

    rng = np.random.default_rng(70)
    theta_hat = random_theta(model, rng)
    q, v, xi = random_state(model, rng)
    v_r = v + 0.2 * rng.normal(size=model.nv)
    state = np.concatenate([v + 0.1 * rng.normal(size=model.nv), theta_hat])
    gains = rng.uniform(0.1, 10.0, size=len(model.gain_names))
    noise = rng.uniform(0.001, 0.02, size=model.nv)
    if water:
        fast = model.nsaid_compensated_state_rates_water(gains, q, v, v_r, xi, state, noise)
        generic = VehicleModel.nsaid_compensated_state_rates_water(model, gains, q, v, v_r,
                                                                   xi, state, noise)
    else:
        fast = model.nsaid_compensated_state_rates(gains, q, v, xi, state, noise)
        generic = noise_compensated_rates(
            lambda v_m: model.nsaid_state_rates(gains, q, v_m, xi, state), v, noise)
    np.testing.assert_allclose(fast, generic, rtol=1e-8, atol=1e-8)


def test_the_python_composition_equals_the_compiled_one(model):
    # a base model without compiled kernels gets the same laws composed in Python
    slow = AsymmetricActuators(model.base)
    slow._fused = None
    rng = np.random.default_rng(80)
    for _ in range(3):
        theta_hat = random_theta(model, rng)
        q, v, xi = random_state(model, rng)
        v_r = v + 0.2 * rng.normal(size=model.nv)
        vhat = v + 0.1 * rng.normal(size=model.nv)
        state = np.concatenate([vhat, theta_hat])
        gains = rng.uniform(0.1, 10.0, size=len(model.gain_names))
        noise = rng.uniform(0.001, 0.02, size=model.nv)
        for name, args in (("nsaid_rates", (gains, q, v, xi, vhat, theta_hat)),
                           ("nsaid_rates_water", (gains, q, v, v_r, xi, vhat, theta_hat)),
                           ("nsaid_state_rates", (gains, q, v, xi, state)),
                           ("nsaid_compensated_state_rates", (gains, q, v, xi, state, noise)),
                           ("nsaid_compensated_state_rates_water",
                            (gains, q, v, v_r, xi, state, noise)),
                           ("acceleration", (theta_hat, q, v, xi))):
            np.testing.assert_allclose(getattr(model, name)(*args), getattr(slow, name)(*args),
                                       rtol=1e-9, atol=1e-9, err_msg=name)
