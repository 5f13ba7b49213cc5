"""Gains from a model's own scales (``fdi_drake.models.natural_gains``) for a model that
leaves its gains out: the weights against hand values on a linear mass-damper, what such
a model and its scenario get, and NS-AID converging with them."""

import numpy as np
import pytest

from _fake_models import MASS_DAMPER, NaturalMassDamper
from fdi_drake import models
from fdi_drake.config.scenario import load_scenario_text
from fdi_drake.models import natural_gain_weights, natural_gains, reference_nsaid_rates
from fdi_drake.models.asymmetric import asymmetric

NATURAL = NaturalMassDamper()


def test_the_weights_on_a_linear_mass_damper_are_the_hand_values():
    """m vdot + d1 v = a sin(w t) (d2 = 0): in steady state v = V sin(w t + phi) with
    V^2 = a^2 / (d1^2 + (m w)^2) = 12.8, so E[vdot^2] = w^2 V^2 / 2, E[v^2] = V^2 / 2,
    E[(|v| v)^2] = 3 V^4 / 8, E[xi^2] = 1 / 2; each weight is m over its column's power."""
    m, d1, a, w = 2.0, 0.5, 4.0, 0.5
    amplitude2 = a ** 2 / (d1 ** 2 + (m * w) ** 2)
    power = np.array([w ** 2 * amplitude2 / 2, amplitude2 / 2, 3 * amplitude2 ** 2 / 8, 0.5])
    weights = natural_gain_weights(NATURAL, theta=[m, d1, 0.0, a])
    np.testing.assert_allclose(weights, m / power, rtol=0.02)


def test_a_model_that_leaves_out_its_gains_gets_natural_ones():
    assert not NATURAL.gives_gains and MASS_DAMPER.gives_gains
    assert NATURAL.default_gains == {"alpha": 1.0, "gamma_M": 0.3, "gamma_D": 0.3,
                                     "gamma_a": 0.3} == natural_gains(NATURAL)
    np.testing.assert_array_equal(NATURAL.gain_weights, natural_gain_weights(NATURAL))
    assert MASS_DAMPER.gain_weights is None          # its own gains, no weights
    np.testing.assert_allclose(NATURAL.gamma_per_parameter(NATURAL.default_gains),
                               0.3 * NATURAL.gain_weights)


def test_the_asymmetric_actuators_carry_the_natural_weights():
    wrapped = asymmetric(NATURAL)
    assert not wrapped.gives_gains
    np.testing.assert_array_equal(wrapped.gain_weights,
                                  wrapped.with_reverse(NATURAL.gain_weights))


def test_a_scenario_of_such_a_model_takes_them(monkeypatch):
    monkeypatch.setitem(models.MODELS, "natural_mass_damper", "_fake_models:NATURAL_DAMPER")
    scenario = load_scenario_text("model: natural_mass_damper\n")
    assert scenario.gains.alpha == 1.0 and scenario.gains.gamma_D == 0.3
    model = scenario.vehicle()
    assert not model.gives_gains and model.gain_weights is not None


def test_nsaid_converges_with_natural_gains():
    """The plant with its quadratic drag (not the hand case), NS-AID from the model's
    initial estimate (drag and thrust 2-4 x off): at 300 s the thrust per unit mass is
    within 1 % and the direction error (0.72 at the start) below 0.05 and falling. The
    rest is d1 against d2, whose columns v and |v| v one sinusoid barely tells apart."""
    theta = np.asarray(NATURAL.theta_true, dtype=float)
    gains = NATURAL.gain_vector(NATURAL.default_gains)
    x = np.concatenate([[0.0], [0.0], [0.0], NATURAL.theta_initial_estimate])  # q v vhat th

    def rates(t, x):
        q, v, vhat, theta_hat = x[:1], x[1:2], x[2:3], x[3:]
        xi = np.array([np.sin(0.5 * t)])
        return np.concatenate([NATURAL.plant_rates(theta, q, v, xi),
                               reference_nsaid_rates(NATURAL, gains, q, v, xi, vhat,
                                                     theta_hat)])

    def direction_error(theta_hat):
        return np.linalg.norm(theta_hat / np.linalg.norm(theta_hat)
                              - theta / np.linalg.norm(theta))

    h, errors = 0.02, []
    for k in range(int(300 / h) + 1):
        t = k * h
        if k % int(100 / h) == 0:
            errors.append(direction_error(x[3:]))
        k1 = rates(t, x)
        k2 = rates(t + h / 2, x + h / 2 * k1)
        k3 = rates(t + h / 2, x + h / 2 * k2)
        k4 = rates(t + h, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    theta_hat = x[3:]
    assert abs(theta_hat[3] / theta_hat[0] / (theta[3] / theta[0]) - 1.0) < 0.01
    assert errors[0] > 0.7 and errors[-1] < 0.05
    assert all(later < earlier for earlier, later in zip(errors, errors[1:]))


@pytest.mark.parametrize("problem, model", [
    ("left finite values", type("Unstable", (NaturalMassDamper,), {
        "theta_true": np.array([2.0, -3.0, 0.0, 4.0])})()),
    ("excite no column", type("Idle", (NaturalMassDamper,), {
        "default_inputs": {"amplitude": [0.0], "frequency": [0.5], "phase": [0.0]},
        "q0": (0.0,), "v0": (0.0,)})()),
])
def test_a_plant_the_rule_cannot_measure_is_refused(problem, model):
    with pytest.raises(ValueError, match=problem):
        natural_gain_weights(model)


def test_a_scenario_says_when_natural_gains_meet_other_inputs(monkeypatch):
    """The natural weights are measured under the model's default_inputs: a scenario with
    other inputs and no gains of its own is told (one line); with its own gains, or the
    default inputs, it is not."""
    from fdi_drake.config.validation import scenario_warnings

    monkeypatch.setitem(models.MODELS, "natural_mass_damper", "_fake_models:NATURAL_DAMPER")
    other = ("model: natural_mass_damper\n"
             "inputs: {amplitude: [3.0], frequency: [0.5], phase: [0.0]}\n")
    notes = scenario_warnings(load_scenario_text(other), "s.yaml")
    assert len(notes) == 1 and "natural" in notes[0] and "give gains:" in notes[0]
    assert "\n" not in notes[0]
    assert scenario_warnings(load_scenario_text("model: natural_mass_damper\n")) == []
    own = other + "gains: {alpha: 1.0, gamma_M: 0.1, gamma_D: 0.3, gamma_a: 0.3}\n"
    assert scenario_warnings(load_scenario_text(own)) == []
