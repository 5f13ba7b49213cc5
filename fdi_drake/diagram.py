"""The FDI diagram: control input, fault injector, plant, NS-AID, MB-FD and QS-FI."""

from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LogVectorOutput, Sine, VectorLogSink

from .detection import Statistic
from .faults import FaultSchedule, ParameterFault
from .scenario import Scenario
from .systems import (
    CurrentSource,
    EkfEstimator,
    FaultInjector,
    NominalModelDetector,
    NsAidEstimator,
    QsFiIsolator,
    RlsEstimator,
    Sensors,
    Uuv3DofPlant,
    add_current,
    add_sensors,
    seed_random_source,
)

#: Logged signals: name -> (system attribute of FdiDiagram, output port name).
LOGGED_SIGNALS = {
    "xi": ("control_input", "y0"),
    "theta_pa": ("fault_injector", "theta_pa"),
    "q": ("plant", "q"),
    "v": ("plant", "v"),
    "vhat": ("estimator", "vhat"),
    "theta_hat": ("estimator", "theta_hat"),
    "dv": ("estimator", "dv"),
    "dv_nominal": ("detector", "dv_nominal"),
    "fault_signals": ("detector", "fault_signals"),
    "detection": ("detector", "detection"),
    "isolation": ("isolator", "report"),
    "theta_nominal": ("isolator", "theta_nominal"),
}


@dataclass
class FdiDiagram:
    """The built diagram and handles on its parts."""
    diagram: Diagram
    control_input: Sine
    fault_injector: FaultInjector
    plant: Uuv3DofPlant
    estimator: NsAidEstimator | RlsEstimator | EkfEstimator  # as estimator.method says
    detector: NominalModelDetector
    isolator: QsFiIsolator
    loggers: dict[str, VectorLogSink]
    sensors: Sensors | None = None  # None: the FDI systems see the plant's exact q, v
    current: CurrentSource | None = None  # None: still water (the plant has no current input)
    #: (random system, seed) pairs: `seed_random_sources` gives each its seed's noise.
    random_sources: list = field(default_factory=list)

    def seed_random_sources(self, root_context):
        for source, seed in self.random_sources:
            seed_random_source(source, self.diagram, root_context, seed)

    def logs(self, root_context):
        """{signal: (times, values)} from the loggers, copied out of the context."""
        out = {}
        for name, logger in self.loggers.items():
            log = logger.FindLog(root_context)
            out[name] = (np.array(log.sample_times()), np.array(log.data()).T)
        return out


def fault_schedule(scenario: Scenario) -> FaultSchedule:
    faults = [ParameterFault(time=f.time, scale=dict(f.scale), offset=dict(f.offset),
                             ramp=f.ramp) for f in scenario.faults]
    return FaultSchedule(scenario.theta_true(), faults)


def make_estimator(scenario: Scenario):
    """The scenario's `estimator.method`: NS-AID or one of the baselines (RLS, EKF), all
    with the ports q, v, xi -> vhat, theta_hat, dv."""
    theta0, est = scenario.theta_initial_estimate(), scenario.estimator
    if est.method == "nsaid":
        return NsAidEstimator(theta0, scenario.gains)
    fixed = est.fixed_indices()
    if est.method == "rls":
        return RlsEstimator(theta0, fixed, scenario.gains.alpha, est.sample_period,
                            est.forgetting_factor, est.filter_bandwidth,
                            est.initial_covariance)
    return EkfEstimator(theta0, fixed, scenario.gains.alpha, est.sample_period,
                        est.initial_parameter_variance, est.process_noise_v,
                        est.process_noise_theta,
                        scenario.measurement_noise_std())


def build_fdi_diagram(scenario: Scenario) -> FdiDiagram:
    """Wire the scenario's systems in a DiagramBuilder, with a VectorLogSink per signal."""
    builder = DiagramBuilder()
    inputs = scenario.inputs
    control_input = builder.AddNamedSystem("control_input", Sine(
        amplitudes=np.array(inputs.amplitude, dtype=float),
        frequencies=np.array(inputs.frequency, dtype=float),
        phases=np.array(inputs.phase, dtype=float)))
    injector = builder.AddNamedSystem("fault_injector", FaultInjector(fault_schedule(scenario)))
    with_current = scenario.current.enabled()
    plant = builder.AddNamedSystem("plant", Uuv3DofPlant(with_current=with_current))
    estimator = builder.AddNamedSystem("estimator", make_estimator(scenario))
    d = scenario.detection
    detector = builder.AddNamedSystem("detector", NominalModelDetector(
        scenario.theta_nominal(), scenario.gains.alpha, d.velocity_error_threshold,
        d.nominal_error_threshold, d.arm_time, hold_time=d.hold_time,
        sample_period=scenario.log_period,
        statistic=Statistic.from_settings(d, scenario.log_period)))
    iso = scenario.isolation
    latched = iso.nominal == "latched"
    isolator = builder.AddNamedSystem("isolator", QsFiIsolator(
        None if latched else scenario.theta_nominal(), iso,
        latch_time=iso.latch_time if latched else None))

    xi = control_input.get_output_port(0)
    builder.Connect(xi, plant.GetInputPort("xi"))
    builder.Connect(injector.GetOutputPort("theta_pa"), plant.GetInputPort("theta_pa"))
    current, random_sources = None, []
    if with_current:
        current = add_current(builder, plant.GetInputPort("current"), scenario.current)
        random_sources.append((current, scenario.current.seed))
    # What the FDI systems see: the plant's state, or with sensors its measurement. The
    # state is split in C++ (the plant's own q and v ports are Python calls): 2 of the 7
    # Python calls of each derivative evaluation fewer.
    state_split = builder.AddNamedSystem("plant_state_split", Demultiplexer([3, 3]))
    builder.Connect(plant.GetOutputPort("x"), state_split.get_input_port(0))
    measured_q, measured_v = state_split.get_output_port(0), state_split.get_output_port(1)
    sensors = None
    if scenario.sensors.enabled():
        sensors, _ = add_sensors(builder, measured_q, measured_v, scenario.sensors)
        random_sources.append((sensors, scenario.sensors.seed))
        measured_q, measured_v = sensors.GetOutputPort("q"), sensors.GetOutputPort("v")
    for system in (estimator, detector):
        builder.Connect(measured_q, system.GetInputPort("q"))
        builder.Connect(measured_v, system.GetInputPort("v"))
        builder.Connect(xi, system.GetInputPort("xi"))
    builder.Connect(estimator.GetOutputPort("dv"), detector.GetInputPort("dv"))
    builder.Connect(estimator.GetOutputPort("theta_hat"), isolator.GetInputPort("theta_hat"))
    builder.Connect(detector.GetOutputPort("detection"), isolator.GetInputPort("detection"))

    parts = dict(control_input=control_input, fault_injector=injector, plant=plant,
                 estimator=estimator, detector=detector, isolator=isolator)
    signals = dict(LOGGED_SIGNALS)
    if sensors is not None:
        parts["sensors"] = sensors
        signals.update(q_measured=("sensors", "q"), v_measured=("sensors", "v"))
    if current is not None:
        parts["current"] = current
        signals["current"] = ("current", "current")
    if detector.HasOutputPort("sampled_residuals"):  # a statistic with memory
        signals["sampled_residuals"] = ("detector", "sampled_residuals")
    loggers = {}
    for name, (part, port) in signals.items():
        logger = LogVectorOutput(parts[part].GetOutputPort(port), builder,
                                 publish_period=scenario.log_period)
        logger.set_name(f"log_{name}")
        loggers[name] = logger
    diagram = builder.Build()
    diagram.set_name("fdi_uuv3dof")
    return FdiDiagram(diagram=diagram, loggers=loggers, random_sources=random_sources, **parts)


def make_simulator(fdi: FdiDiagram, scenario: Scenario) -> Simulator:
    """A Simulator for the diagram, with the scenario's integrator settings."""
    simulator = Simulator(fdi.diagram)
    fdi.seed_random_sources(simulator.get_mutable_context())
    s = scenario.integrator
    ApplySimulatorConfig(SimulatorConfig(
        integration_scheme=s.scheme, max_step_size=s.max_step_size, accuracy=s.accuracy,
        use_error_control=s.use_error_control, target_realtime_rate=0.0), simulator)
    # A diverging estimate drives error control towards zero steps; stop it early
    # rather than grinding down to Drake's default minimum of 1e-14 s.
    if s.use_error_control:
        integrator = simulator.get_mutable_integrator()
        integrator.set_requested_minimum_step_size(s.min_step_size)
        integrator.set_throw_on_minimum_step_size_violation(True)
    return simulator
