"""The Drake systems: ports, states, derivatives against the numpy model, events."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from fdi_drake.fdi.nsaid import EstimatorDiverged, NsAidGains
from fdi_drake.models import reference_nsaid_rates
from fdi_drake.models.uuv3dof import MODEL
from fdi_drake.models.uuv3dof import dynamics as uuv3dof
from fdi_drake.fdi.detection import DETECTION_FIELDS
from fdi_drake.systems.diagram import build_fdi_diagram, make_simulator
from fdi_drake.fdi.faults import FaultSchedule, ParameterFault
from fdi_drake.models.uuv3dof.parameters import INDEX, PAPER_INITIAL_ESTIMATE, PAPER_TRUE
from fdi_drake.config.scenario import Fault, Isolation, Scenario, load_scenario_text
from fdi_drake.systems import (
    FaultInjector,
    NominalModelDetector,
    NsAidEstimator,
    QsFiIsolator,
    VehiclePlant,
)

from _helpers import ports

Q = np.array([1.0, -2.0, 0.4])
V = np.array([0.3, -0.2, 0.5])
XI = np.array([0.8, -0.5, 0.3])




def test_plant_ports_state_and_derivatives():
    plant = VehiclePlant(MODEL)
    assert ports(plant) == ({"xi": 3, "theta_pa": 34}, {"q": 3, "v": 3, "x": 6})
    context = plant.CreateDefaultContext()
    assert context.num_continuous_states() == 6
    np.testing.assert_array_equal(context.get_continuous_state_vector().CopyToVector(), 0.0)
    context.SetContinuousState(np.concatenate([Q, V]))
    plant.get_input_port(0).FixValue(context, XI)
    plant.get_input_port(1).FixValue(context, PAPER_TRUE)
    xdot = plant.EvalTimeDerivatives(context).CopyToVector()
    # Hand values: world velocity R^T (v1, v2) with R = rotation of the pitch.
    c, s = math.cos(Q[2]), math.sin(Q[2])
    np.testing.assert_allclose(xdot[:3], [c * V[0] + s * V[1], -s * V[0] + c * V[1], V[2]])
    residual = uuv3dof.direct_form_residual(PAPER_TRUE, xdot[3:], V, Q, XI)
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)
    np.testing.assert_array_equal(plant.GetOutputPort("q").Eval(context), Q)
    np.testing.assert_array_equal(plant.GetOutputPort("v").Eval(context), V)
    np.testing.assert_array_equal(plant.GetOutputPort("x").Eval(context), np.concatenate([Q, V]))
    # Output ports read the state only: no direct feedthrough.
    for i in range(2):
        for j in range(3):
            assert not plant.HasDirectFeedthrough(input_port=i, output_port=j)


def test_estimator_ports_state_and_derivatives():
    est = NsAidEstimator(MODEL, PAPER_INITIAL_ESTIMATE)
    assert ports(est) == ({"q": 3, "v": 3, "xi": 3}, {"vhat": 3, "theta_hat": 34, "dv": 3})
    context = est.CreateDefaultContext()
    assert context.num_continuous_states() == 37
    np.testing.assert_array_equal(context.get_continuous_state_vector().CopyToVector()[3:],
                                  PAPER_INITIAL_ESTIMATE)
    vhat = V + [0.1, -0.05, 0.02]
    context.SetContinuousState(np.concatenate([vhat, PAPER_INITIAL_ESTIMATE]))
    for name, value in (("q", Q), ("v", V), ("xi", XI)):
        est.GetInputPort(name).FixValue(context, value)
    expected = reference_nsaid_rates(MODEL, NsAidGains.for_model(MODEL).vector(MODEL), Q, V,
                                     XI, vhat, PAPER_INITIAL_ESTIMATE)
    np.testing.assert_allclose(est.EvalTimeDerivatives(context).CopyToVector(), expected)
    np.testing.assert_allclose(est.GetOutputPort("dv").Eval(context), vhat - V)
    v_port = est.GetInputPort("v").get_index()
    assert not est.HasDirectFeedthrough(input_port=v_port,
                                        output_port=est.GetOutputPort("theta_hat").get_index())
    assert est.HasDirectFeedthrough(input_port=v_port,
                                    output_port=est.GetOutputPort("dv").get_index())


def test_estimator_with_the_scale_held_keeps_those_parameters():
    scenario = load_scenario_text("gains: {hold_scale: true}\n")
    gains = scenario.nsaid_gains()
    held = (MODEL.index["m11"], MODEL.index["m33"])  # the estimator's fixed parameters
    assert gains.held == held
    est = NsAidEstimator(MODEL, PAPER_INITIAL_ESTIMATE, gains)
    context = est.CreateDefaultContext()
    vhat = V + [0.1, -0.05, 0.02]
    context.SetContinuousState(np.concatenate([vhat, PAPER_INITIAL_ESTIMATE]))
    for name, value in (("q", Q), ("v", V), ("xi", XI)):
        est.GetInputPort(name).FixValue(context, value)
    free = reference_nsaid_rates(MODEL, gains.vector(MODEL), Q, V, XI, vhat,
                                 PAPER_INITIAL_ESTIMATE)
    expected = free.copy()
    expected[[3 + i for i in held]] = 0.0
    assert np.all(free[[3 + i for i in held]] != 0.0)
    np.testing.assert_allclose(est.EvalTimeDerivatives(context).CopyToVector(), expected)


def test_estimator_reports_a_non_finite_state():
    est = NsAidEstimator(MODEL, PAPER_INITIAL_ESTIMATE)
    context = est.CreateDefaultContext()
    context.SetContinuousState(np.full(37, np.nan))
    for name, value in (("q", Q), ("v", V), ("xi", XI)):
        est.GetInputPort(name).FixValue(context, value)
    with pytest.raises(EstimatorDiverged, match="not finite"):
        est.EvalTimeDerivatives(context)


def test_detector_observer_is_exact_on_the_nominal_plant():
    det = NominalModelDetector(MODEL, PAPER_TRUE, alpha=1.0, velocity_error_threshold=0.02,
                               nominal_error_threshold=0.05, arm_time=10.0)
    inputs, outputs = ports(det)
    assert inputs == {"q": 3, "v": 3, "xi": 3, "dv": 3}
    assert outputs == {"dv_nominal": 3, "fault_signals": 2, "detection": len(DETECTION_FIELDS)}
    context = det.CreateDefaultContext()
    assert context.num_continuous_states() == 3
    context.SetContinuousState(V)
    for name, value in (("q", Q), ("v", V), ("xi", XI), ("dv", [0.0, 0.03, 0.04])):
        det.GetInputPort(name).FixValue(context, value)
    np.testing.assert_allclose(det.EvalTimeDerivatives(context).CopyToVector(),
                               uuv3dof.acceleration(PAPER_TRUE, Q, V, XI))
    np.testing.assert_allclose(det.GetOutputPort("fault_signals").Eval(context), [0.05, 0.0])


def test_a_latching_detector_follows_the_estimate_until_its_latch_time_then_keeps_it():
    det = NominalModelDetector(MODEL, PAPER_TRUE, alpha=1.0, velocity_error_threshold=0.02,
                               nominal_error_threshold=0.05, arm_time=1.0, latch_time=1.0)
    inputs, _ = ports(det)
    assert inputs == {"q": 3, "v": 3, "xi": 3, "dv": 3, "theta_hat": MODEL.num_parameters}
    context = det.CreateDefaultContext()
    context.SetContinuousState(V)
    estimate = 1.7 * PAPER_INITIAL_ESTIMATE  # another scale: the same acceleration
    estimate[INDEX["a13"]] = 0.3  # where the given nominal is 0
    for name, value in (("q", Q), ("v", V), ("xi", XI), ("dv", np.zeros(3)),
                        ("theta_hat", estimate)):
        det.GetInputPort(name).FixValue(context, value)
    kept = np.where(PAPER_TRUE != 0.0, estimate, 0.0)
    assert PAPER_TRUE[INDEX["a13"]] == 0.0
    # before the latch time: the live estimate
    np.testing.assert_allclose(det.EvalTimeDerivatives(context).CopyToVector(),
                               uuv3dof.acceleration(estimate, Q, V, XI), rtol=1e-12)
    simulator = Simulator(det, context)
    simulator.AdvanceTo(1.05)
    latched = context.get_discrete_state(det._latch).CopyToVector()
    assert latched[0] == 1.0
    np.testing.assert_array_equal(latched[1:], kept)
    # after it: the estimate of that instant (its zeros the given nominal's), whatever
    # the estimate does next
    context.SetContinuousState(V)
    det.GetInputPort("theta_hat").FixValue(context, PAPER_TRUE * 3.0)
    np.testing.assert_allclose(det.EvalTimeDerivatives(context).CopyToVector(),
                               uuv3dof.acceleration(kept, Q, V, XI), rtol=1e-12)
    assert not np.allclose(uuv3dof.acceleration(kept, Q, V, XI),
                           uuv3dof.acceleration(PAPER_TRUE, Q, V, XI))


def test_diagram_runs():
    scenario = Scenario(duration=2.0)
    fdi = build_fdi_diagram(scenario)
    simulator = make_simulator(fdi, scenario)
    simulator.AdvanceTo(scenario.duration)
    logs = fdi.logs(simulator.get_context())
    t, v = logs["v"]
    assert t[-1] == pytest.approx(2.0)
    assert np.all(np.isfinite(v)) and np.abs(v).max() > 0.0


def test_diagram_has_no_algebraic_loop():
    # DiagramBuilder.Build() throws on an algebraic loop; a plant whose outputs fed
    # through its inputs (no state-only prerequisites) would make one with the estimator.
    fdi = build_fdi_diagram(Scenario(duration=1.0))
    context = fdi.diagram.CreateDefaultContext()
    xdot = fdi.diagram.EvalTimeDerivatives(context).CopyToVector()
    assert xdot.shape == (6 + 37 + 3,)
    graph = fdi.diagram.GetGraphvizString()
    for name in ("control_input", "fault_injector", "plant", "estimator", "detector", "isolator"):
        assert name in graph
    builder = DiagramBuilder()
    plant = builder.AddSystem(VehiclePlant(MODEL))
    est = builder.AddSystem(NsAidEstimator(MODEL, PAPER_INITIAL_ESTIMATE))
    builder.Connect(est.GetOutputPort("dv"), plant.GetInputPort("xi"))
    builder.Connect(plant.GetOutputPort("v"), est.GetInputPort("v"))
    builder.Build()  # dv depends on v, but v is state-only: still no loop


def run_injector(faults, times):
    schedule = FaultSchedule(MODEL.index, PAPER_TRUE, faults)
    builder = DiagramBuilder()
    injector = builder.AddSystem(FaultInjector(schedule))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = injector.GetMyContextFromRoot(simulator.get_context())
    values = []
    for t in times:
        simulator.AdvanceTo(t)
        values.append(injector.GetOutputPort("theta_pa").Eval(context).copy())
    return np.array(values)


def test_faults_land_at_their_exact_times_in_a_simulation():
    fault = Fault(time=1.2345, scale={"a11": 0.5})
    scenario = Scenario(duration=2.0, faults=[fault])
    fdi = build_fdi_diagram(scenario)
    simulator = make_simulator(fdi, scenario)
    context = simulator.get_context()
    plant_context = fdi.plant.GetMyContextFromRoot(context)
    simulator.AdvanceTo(1.2345)  # the step lands on the event ...
    a11 = INDEX["a11"]
    assert context.get_time() == 1.2345
    # ... and the parameters before the update are the old ones, after it the new ones.
    assert fdi.plant.GetInputPort("theta_pa").Eval(plant_context)[a11] == 5.0
    simulator.AdvanceTo(1.2345 + 1e-9)
    assert fdi.plant.GetInputPort("theta_pa").Eval(plant_context)[a11] == 2.5


def test_injector_ramps_and_composes_faults():
    faults = [ParameterFault(time=1.0, scale={"d2_11": 1.5}, ramp=2.0),
              ParameterFault(time=4.0, offset={"d2_11": -1.0, "net_weight": 0.2})]
    theta = run_injector(faults, [0.5, 2.0, 3.5, 4.5])
    i, j = INDEX["d2_11"], INDEX["net_weight"]
    np.testing.assert_allclose(theta[:, i], [3.0, 3.75, 4.5, 3.5])
    np.testing.assert_allclose(theta[:, j], [0.2, 0.2, 0.2, 0.4])


def test_isolator_reports_on_its_period_and_latches_the_nominal():
    faulty = PAPER_TRUE.copy()
    faulty[[INDEX["a11"], INDEX["a31"]]] *= 0.5
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(3.0 * faulty))
    detection = builder.AddSystem(ConstantVectorSource(np.zeros(len(DETECTION_FIELDS))))
    given = builder.AddSystem(QsFiIsolator(MODEL, PAPER_TRUE, Isolation(period=10.0)))
    latched = builder.AddSystem(
        QsFiIsolator(MODEL, None, Isolation(period=10.0), latch_time=15.0))
    # Latched with a nominal: its zeros are structural and stay 0 in the latched nominal.
    nominal = PAPER_TRUE.copy()
    nominal[INDEX["a21"]] = 0.0
    latched_zeros = builder.AddSystem(
        QsFiIsolator(MODEL, nominal, Isolation(period=10.0), latch_time=15.0))
    for iso in (given, latched, latched_zeros):
        builder.Connect(source.get_output_port(), iso.GetInputPort("theta_hat"))
        builder.Connect(detection.get_output_port(), iso.GetInputPort("detection"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    root = simulator.get_context()
    simulator.AdvanceTo(9.9)
    assert given.GetOutputPort("k").Eval(given.GetMyContextFromRoot(root))[0] == -1
    simulator.AdvanceTo(10.5)
    report = given.GetOutputPort("report").Eval(given.GetMyContextFromRoot(root))
    assert report[0] == 10.0 and report[1] == 2
    assert set(np.flatnonzero(report[2:] > 0)) == {INDEX["a11"], INDEX["a31"]}
    # The same report by component: column 1 of A is thruster t1, one component.
    parts = given.GetOutputPort("component_report").Eval(given.GetMyContextFromRoot(root))
    assert parts.size == 2 + len(MODEL.component_list) == 8
    assert parts[0] == 10.0 and parts[1] == 1
    assert [MODEL.component_names[i] for i in np.flatnonzero(parts[2:] > 0)] == ["t1"]
    # Latched at 15 s from the (faulty) estimate itself: nothing to isolate against it.
    assert latched.GetOutputPort("k").Eval(latched.GetMyContextFromRoot(root))[0] == -1
    simulator.AdvanceTo(20.5)
    assert latched.GetOutputPort("k").Eval(latched.GetMyContextFromRoot(root))[0] == 0
    np.testing.assert_allclose(
        latched.GetOutputPort("theta_nominal").Eval(latched.GetMyContextFromRoot(root)),
        3.0 * faulty)
    expected = 3.0 * faulty
    expected[INDEX["a21"]] = 0.0
    np.testing.assert_array_equal(latched_zeros.GetOutputPort("theta_nominal").Eval(
        latched_zeros.GetMyContextFromRoot(root)), expected)


def test_isolator_with_persistence_equals_its_replay():
    """The isolator system's persistence (results held back until 3 evaluations agree)
    gives the reports `replay` computes from the logs, and holds back some."""
    from fdi_drake.fdi.isolation_report import replay
    from fdi_drake.app.run import simulate
    from fdi_drake.app.summary import isolations

    scenario = Scenario(duration=400.0, isolation=Isolation(method="relative", period=5.0,
                                                            persistence=3))
    result = simulate(scenario)
    logged = isolations(result.logs["isolation"], MODEL.parameter_names)
    replayed = replay(scenario.isolation, result.logs)
    assert [t for t, _ in replayed] == [r["time"] for r in logged]
    assert [r.k for _, r in replayed] == [r["k"] for r in logged]
    raw = replay(dataclasses.replace(scenario.isolation, persistence=1), result.logs)
    held_back = [t for (t, r), (_, p) in zip(raw, replayed) if r.k is not None and p.k is None]
    assert held_back
    # The component reports, with their own persistence, equal their replay too.
    from fdi_drake.fdi.isolation_report import replay_with_components
    logged = isolations(result.logs["isolation"], MODEL.parameter_names,
                        result.logs["components"], MODEL.component_names)
    both = replay_with_components(scenario.isolation, result.logs, MODEL)
    assert [r.k for _, r, _ in both] == [r["k"] for r in logged]
    assert [[MODEL.component_names[i] for i in c.faulty] for _, _, c in both] == [
        r["components"] for r in logged]
    assert [c.status for _, _, c in both] == [r["component_status"] for r in logged]


def a12_fault_reports_as_replayed(**isolation):
    """The component reports of a run with a12 at 0.3 x from 400 s under the relative
    method and `isolation`, after checking they equal their replay."""
    from fdi_drake.app.run import simulate
    from fdi_drake.app.summary import isolations
    from fdi_drake.fdi.isolation_report import replay_with_components

    scenario = Scenario(duration=900.0, faults=[Fault(time=400.0, scale={"a12": 0.3})],
                        isolation=Isolation(method="relative", period=10.0, **isolation))
    result = simulate(scenario)
    logged = isolations(result.logs["isolation"], MODEL.parameter_names,
                        result.logs["components"], MODEL.component_names)
    both = replay_with_components(scenario.isolation, result.logs, MODEL)
    assert [[MODEL.component_names[i] for i in c.faulty] for _, _, c in both] == [
        r["components"] for r in logged]
    assert [c.status for _, _, c in both] == [r["component_status"] for r in logged]
    return logged


def test_isolator_names_a_thruster_on_its_least_parameters_as_its_replay_does():
    """isolation.thruster_min_parameters = 2: the in-run component report does not name a
    thruster on one coefficient (a12 alone changed here) and equals its replay."""
    logged = a12_fault_reports_as_replayed(thruster_min_parameters=2)
    # a12 is named on its own at the parameter level, and then t2 is not
    lone = [r for r in logged if r["time"] > 400.0 and r["faulty"] == ["a12"]]
    assert len(lone) > 10
    assert all(r["component_status"] == "undecided" for r in lone)


def test_isolator_keeps_a_wide_tolerance_parameter_from_naming_as_its_replay_does():
    """isolation.naming_max_tolerance: a12 given a tolerance over it (and changed alone)
    is flagged at the parameter level and names no thruster, in the run and its replay."""
    logged = a12_fault_reports_as_replayed(rel_tols={"a12": 0.25}, naming_max_tolerance=0.2)
    t2 = set(dict(MODEL.component_list)["t2"])
    # a12 the only one of t2's coefficients flagged: t2 not named
    lone = [r for r in logged if r["time"] > 400.0 and t2 & set(r["faulty"]) == {"a12"}]
    assert len(lone) > 10
    assert all("t2" not in r["components"] for r in lone)
    assert any(r["component_status"] == "undecided" for r in lone)
