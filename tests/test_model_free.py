"""Every layer takes the model: systems sized by it, scenarios checked against it, and a
whole diagram built and simulated for a 1-DOF fake model (``_fake_models``)."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from fdi_drake.app.run import simulate, write_outputs
from fdi_drake.config.scenario import (
    Fault,
    ScenarioError,
    load_scenario_text,
    new_scenario,
    validate,
)
from fdi_drake.fdi import ekf
from fdi_drake.fdi.detection import DETECTION_FIELDS
from fdi_drake.fdi.nsaid import EstimatorDiverged, NsAidGains
from fdi_drake.models import reference_nsaid_rates
from fdi_drake.models.uuv3dof import MODEL as UUV3DOF
from fdi_drake.systems import (
    EkfEstimator,
    NominalModelDetector,
    NsAidEstimator,
    QsFiIsolator,
    RlsEstimator,
    VehiclePlant,
    estimator_state_view,
    plant_state_view,
)
from fdi_drake.systems.diagram import add_fdi_systems, build_fdi_diagram

from _helpers import ports


@pytest.fixture(params=["uuv3dof", "mass_damper"])
def model(request, mass_damper):
    return UUV3DOF if request.param == "uuv3dof" else mass_damper


def test_systems_are_sized_by_the_model(model):
    nq, nv, nu, p = model.nq, model.nv, model.nu, model.num_parameters
    plant = VehiclePlant(model)
    assert ports(plant) == ({"xi": nu, "theta_pa": p}, {"q": nq, "v": nv, "x": nq + nv})
    assert plant.CreateDefaultContext().num_continuous_states() == nq + nv
    with_current = VehiclePlant(model, with_current=True)
    assert ports(with_current)[0]["current"] == len(model.current_labels)

    est = NsAidEstimator(model)
    assert ports(est) == ({"q": nq, "v": nv, "xi": nu}, {"vhat": nv, "theta_hat": p, "dv": nv})
    assert est.CreateDefaultContext().num_continuous_states() == nv + p

    det = NominalModelDetector(model, model.theta_true, 1.0, 0.02, 0.05, arm_time=10.0)
    assert ports(det) == ({"q": nq, "v": nv, "xi": nu, "dv": nv},
                          {"dv_nominal": nv, "fault_signals": 2,
                           "detection": len(DETECTION_FIELDS)})
    assert det.CreateDefaultContext().num_continuous_states() == nv

    iso = QsFiIsolator(model, model.theta_true, new_scenario(model.name).isolation)
    assert ports(iso) == ({"theta_hat": p, "detection": len(DETECTION_FIELDS)},
                          {"flags": p, "k": 1, "report": 2 + p,
                           "component_report": 2 + len(model.component_list),
                           "theta_nominal": p})

    free = p - len(model.scale_indices)
    rls = RlsEstimator(model, None, None, 1.0, 0.1, 0.995, 1.0, 100.0)
    ekf_system = EkfEstimator(model, None, None, 1.0, 0.1, 0.01, 1e-2, 3e-3, [1e-3] * nv)
    for system, states, covariance in ((rls, 2 * nv + model.num_regressor_signals, free),
                                       (ekf_system, 2 * nv, free + nv)):
        assert ports(system) == ports(est)
        context = system.CreateDefaultContext()
        assert context.num_continuous_states() == states
        assert context.get_discrete_state_vector().size() == free + covariance ** 2


def test_the_state_layouts_are_named(model):
    plant_state = plant_state_view(model)(np.arange(model.nq + model.nv, dtype=float))
    assert getattr(plant_state, f"v_{model.v_labels[-1]}") == model.nq + model.nv - 1
    estimator_state = estimator_state_view(model)(np.arange(model.nv + model.num_parameters))
    assert getattr(estimator_state, model.parameter_names[0]) == model.nv


@pytest.mark.parametrize("trial", range(5))
def test_model_rates_are_the_reference_laws(model, trial):
    # The fast form (3-DOF: scalar code; the fake model: the base class) equals the laws
    # written from the regressor's structure.
    rng = np.random.default_rng(trial)
    theta_hat = np.abs(model.theta_initial_estimate + 0.1 * rng.normal(size=model.num_parameters))
    q, v = rng.normal(size=model.nq), rng.normal(size=model.nv)
    xi, vhat = rng.normal(size=model.nu), v + 0.1 * rng.normal(size=model.nv)
    gains = model.gain_vector(model.default_gains)
    np.testing.assert_allclose(model.nsaid_rates(gains, q, v, xi, vhat, theta_hat),
                               reference_nsaid_rates(model, gains, q, v, xi, vhat, theta_hat),
                               rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_state_rates_are_the_rates_and_refuse_a_non_finite_state(model, bad):
    # The estimator's one call per evaluation (3-DOF: compiled with its check; the fake
    # model: the base class) gives nsaid_rates on [vhat, theta_hat], and diverges on
    # any non-finite entry of either part.
    rng = np.random.default_rng(3)
    theta_hat = np.abs(model.theta_initial_estimate + 0.1 * rng.normal(size=model.num_parameters))
    q, v = rng.normal(size=model.nq), rng.normal(size=model.nv)
    xi, vhat = rng.normal(size=model.nu), v + 0.1 * rng.normal(size=model.nv)
    gains = model.gain_vector(model.default_gains)
    state = np.concatenate([vhat, theta_hat])
    np.testing.assert_array_equal(model.nsaid_state_rates(gains, q, v, xi, state),
                                  model.nsaid_rates(gains, q, v, xi, vhat, theta_hat))
    for i in (0, model.nv, len(state) - 1):
        broken = state.copy()
        broken[i] = bad
        with pytest.raises(EstimatorDiverged, match="not finite"):
            model.nsaid_state_rates(gains, q, v, xi, broken)


def test_generic_rls_signals_and_ekf_jacobians_for_the_fake_model(mass_damper):
    rng = np.random.default_rng(3)
    theta = mass_damper.theta_true
    q, v, xi, vdot = rng.normal(size=(4, 1))
    np.testing.assert_allclose(
        mass_damper.regressor_from_signals(vdot, mass_damper.regressor_signals(v, q, xi)),
        mass_damper.regressor(vdot, v, q, xi), atol=1e-15)
    f, d_v, d_theta = ekf.acceleration_jacobians(mass_damper, theta, q, v, xi)
    m, d1, d2, a = theta
    np.testing.assert_allclose(d_v, [[-(d1 + 2 * d2 * abs(v[0])) / m]], rtol=1e-6)
    np.testing.assert_allclose(d_theta, [[-f[0] / m, -v[0] / m, -abs(v[0]) * v[0] / m,
                                          xi[0] / m]], rtol=1e-12)


def test_fdi_systems_run_on_signals_without_a_plant(mass_damper):
    # What `fdi-drake analyze` will do with a log: constant signals stand in for it.
    builder = DiagramBuilder()
    q, v, xi = (builder.AddSystem(ConstantVectorSource(np.array(x)))
                for x in ([0.0], [0.5], [0.3]))
    scenario = new_scenario("mass_damper", duration=1.0)
    fdi = add_fdi_systems(builder, mass_damper, scenario, q.get_output_port(),
                          v.get_output_port(), xi.get_output_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    theta_hat = fdi.estimator.GetOutputPort("theta_hat").Eval(
        fdi.estimator.GetMyContextFromRoot(context))
    np.testing.assert_array_equal(theta_hat, mass_damper.theta_initial_estimate)
    assert context.num_continuous_states() == (1 + 4) + 1  # NS-AID, nominal observer


def test_a_fake_model_diagram_simulates_detects_and_isolates(mass_damper, tmp_path):
    scenario = new_scenario(
        "mass_damper", duration=300.0, initial_estimate={"d1": 0.5, "d2": 0.3, "a": 4.0},
        faults=[Fault(time=150.0, scale={"a": 0.5})])
    scenario.detection.arm_time = 50.0
    scenario.isolation.k_max = 1
    validate(scenario)
    fdi = build_fdi_diagram(scenario)
    assert fdi.diagram.get_name() == "fdi_mass_damper"
    result = simulate(scenario)
    assert result.error is None
    assert result.logs["theta_hat"][1].shape[1] == 4
    onsets = [d["time"] for d in result.summary["detections"]
              if d["signal"] == "nominal_error"]
    assert onsets and 150.0 < onsets[0] < 160.0
    # Started at the truth, the estimate follows the halved thruster gain, and QS-FI
    # names it alone at the end.
    last = result.summary["isolations"][-1]
    assert last["status"] == "fault" and last["faulty"] == ["a"], last
    assert result.summary["parameter_names"] == ["m", "d1", "d2", "a"]
    write_outputs(result, tmp_path / "out")  # figures and summary for a 1-DOF model
    assert (tmp_path / "out" / "parameter_estimates.png").is_file()


@pytest.mark.parametrize("text, message", [
    ("model: uuv3dfo", r"^<string>: model: unknown model 'uuv3dfo' \(did you mean "
                       r"'uuv3dof'\?\) \(choose from .*\) \(line 1\)$"),
    ("model: mass_damper\nfaults: [{time: 1.0, scale: {m11: 0.5}}]",
     r"faults\[0\]\.scale: unknown parameter 'm11' .*\(line 2\)$"),
    ("inputs: {amplitude: [1.0, 1.0]}",
     r"inputs\.amplitude: expected exactly 3 entries \(one per command: t1, t2, t3\), got 2"),
    ("model: mass_damper\ninputs: {amplitude: [1.0, 1.0, 1.0]}",
     r"inputs\.amplitude: expected exactly 1 entries \(one per command: t1\), got 3"),
    ("gains: {gamma_D4: 2.0}", r"gains\.gamma_D4: unknown gain \(did you mean 'gamma_D1', "
                              r"'gamma_D2' or 'gamma_D3'\?\)"),
    ("model: mass_damper\ngains: {gamma_D1: 2.0}",
     r"gains\.gamma_D1: unknown gain \(did you mean 'gamma_D'\?\)"),
    ("model: mass_damper\nsensors: {noise_std: {v: [0.1, 0.1, 0.1]}}",
     r"sensors\.noise_std\.v: expected exactly 1 entries \(u\), got 3"),
])
def test_scenario_is_checked_against_its_model(mass_damper, text, message):
    with pytest.raises(ScenarioError, match=message) as info:
        load_scenario_text(text)
    assert "\n" not in str(info.value)


def test_a_scenario_takes_the_model_defaults_and_gains(mass_damper):
    scenario = load_scenario_text("model: mass_damper\ngains: {gamma_D: 2.0}")
    assert scenario.inputs.amplitude == [1.0] and scenario.sensors.noise_std.v == [0.0]
    assert scenario.estimator.fixed_parameter == "m"
    assert scenario.nsaid_gains() == NsAidGains(alpha=1.0, gammas={
        "gamma_M": 1.0, "gamma_D": 2.0, "gamma_a": 5.0})
    np.testing.assert_array_equal(scenario.theta_true(), mass_damper.theta_true)
    # A 3-DOF scenario object cannot silently be relabelled as another model.
    three_dof = load_scenario_text("")
    three_dof.model = "mass_damper"
    with pytest.raises(ScenarioError, match=r"gains: these are not mass_damper's gains"):
        validate(three_dof)


@pytest.mark.parametrize("name", ["uuv3dof", "bluerov2_heavy"])
def test_warm_up_calls_every_fast_form_of_the_model(name):
    """`warm_up` (run and analyze call it before timing the simulation) goes through the
    model's fast forms with its own sizes and gains."""
    from fdi_drake.models import get_model

    seconds = get_model(name).warm_up()
    assert isinstance(seconds, float) and seconds >= 0.0
