"""The FDI diagram: control input, fault injector, plant, NS-AID, MB-FD and QS-FI.

`add_fdi_systems` adds the model-free FDI part (estimator, detector, isolator) to any
DiagramBuilder, wired to the caller's q, v and xi ports (the plant's, its sensors', or a
log's): `build_fdi_diagram` puts it behind the simulated vehicle."""

import dataclasses
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Demultiplexer,
    FirstOrderLowPassFilter,
    LinearSystem,
    LogVectorOutput,
    MatrixGain,
    Multiplexer,
    Sine,
    VectorLogSink,
)

from ..fdi import current_fit
from ..fdi.detection import Statistic
from ..fdi.faults import FaultSchedule, ParameterFault
from ..config.scenario import Scenario
from . import (
    CurrentSource,
    EkfEstimator,
    FaultInjector,
    NominalModelDetector,
    NsAidEstimator,
    QsFiIsolator,
    RlsEstimator,
    Sensors,
    VehiclePlant,
    add_current,
    add_sensors,
    seed_random_source,
)
from .actuators import add_actuator_stage, first_order_lag
from .current_fit import FittedCurrentWaterTrack
from .sensors import WaterTrackSensor, add_water_track
from .log_playback import LogPlayback
from .sampled_signal import add_sampled_signal

#: Logged signals: name -> (system attribute of FdiDiagram, output port name).
LOGGED_SIGNALS = {
    "xi": ("control_input", "y0"),
    "theta_pa": ("fault_injector", "theta_pa"),
    "q": ("plant_state_split", "y0"),  # the plant's q and v, split from its state in C++
    "v": ("plant_state_split", "y1"),
    "vhat": ("estimator", "vhat"),
    "theta_hat": ("estimator", "theta_hat"),
    "dv": ("estimator", "dv"),
    "dv_nominal": ("detector", "dv_nominal"),
    "fault_signals": ("detector", "fault_signals"),
    "detection": ("detector", "detection"),
    "isolation": ("isolator", "report"),
    "components": ("isolator", "component_report"),
    "theta_nominal": ("isolator", "theta_nominal"),
}


@dataclass
class FdiSystems:
    """What `add_fdi_systems` added to a builder."""
    estimator: NsAidEstimator | RlsEstimator | EkfEstimator  # as estimator.method says
    detector: NominalModelDetector
    isolator: QsFiIsolator
    # the known lag the commands pass first (actuators.first_order_lag), or None
    actuator_lag: FirstOrderLowPassFilter | LinearSystem | None = None


@dataclass
class FdiDiagram:
    """The built diagram and handles on its parts."""
    diagram: Diagram
    control_input: Sine | MatrixGain  # its output is xi (a MatrixGain: sums of sinusoids)
    fault_injector: FaultInjector
    plant: VehiclePlant
    estimator: NsAidEstimator | RlsEstimator | EkfEstimator  # as estimator.method says
    detector: NominalModelDetector
    isolator: QsFiIsolator
    loggers: dict[str, VectorLogSink]
    sensors: Sensors | None = None  # None: the FDI systems see the plant's exact q, v
    current: CurrentSource | None = None  # None: still water (the plant has no current input)
    water_track: WaterTrackSensor | None = None  # the water track's noise (sensors.water_track)
    #: (random system, seed) pairs: `seed_random_sources` gives each its seed's noise.
    random_sources: list = field(default_factory=list)
    #: with sums of sinusoids: the Sine of all K x nu terms that control_input sums
    input_sinusoids: Sine | None = None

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
    return FaultSchedule(scenario.plant_model().index, scenario.plant_theta(), faults)


def make_estimator(scenario: Scenario, model=None, water_track=False):
    """The scenario's `estimator.method` for `model` (default: the scenario's): NS-AID or
    one of the baselines (RLS, EKF), all with the ports q, v, xi -> vhat, theta_hat, dv
    (`water_track`: NS-AID also has the input v_water; the baselines have none)."""
    model = scenario.vehicle() if model is None else model
    theta0, est = scenario.theta_initial_estimate(), scenario.estimator
    if est.method == "nsaid":
        return NsAidEstimator(model, theta0, scenario.nsaid_gains(), water_track=water_track,
                              shared_water_noise=scenario.sensors.current_fit_time > 0.0)
    fixed = est.fixed_indices(model)
    if est.method == "rls":
        return RlsEstimator(model, theta0, fixed, scenario.gains.alpha, est.sample_period,
                            est.forgetting_factor, est.filter_bandwidth,
                            est.initial_covariance)
    variance, process_std_theta = scenario.ekf_parameter_noise(model)
    return EkfEstimator(model, theta0, fixed, scenario.gains.alpha, est.sample_period,
                        variance, est.process_noise_v, process_std_theta,
                        scenario.measurement_noise_std())


def add_fdi_systems(builder, model, settings: Scenario, q_port, v_port, xi_port,
                    v_water_port=None) -> FdiSystems:
    """Add the FDI systems of `settings` (a scenario: estimator, gains, detection,
    isolation, log_period) for `model` to `builder` and connect them to the caller's
    output ports `q_port`, `v_port`, `xi_port` (measured q, v and the commands).

    Like ``AddIiwaDifferentialIK`` (RussTedrake/manipulation): the caller owns the builder
    and reads the outputs of the returned systems (``estimator``: vhat, theta_hat, dv;
    ``detector``: detection, fault_signals; ``isolator``: report, flags). Nothing here
    needs a plant or a fault injector, so logged signals can drive it as well.

    With ``actuator.time_constant`` the estimator and the detector see the commands
    through that known lag (``actuators.first_order_lag``, "actuator_lag").
    `v_water_port` (a measured water-relative velocity, or None): the drag of NS-AID and
    of the nominal model acts on it (the baselines ignore it).
    """
    actuator_lag = None
    time_constants = settings.actuator.time_constants(model.nu)
    if time_constants is not None:
        actuator_lag = builder.AddNamedSystem("actuator_lag", first_order_lag(time_constants))
        builder.Connect(xi_port, actuator_lag.get_input_port(0))
        xi_port = actuator_lag.get_output_port(0)
    water = v_water_port is not None
    estimator = builder.AddNamedSystem("estimator", make_estimator(settings, model, water))
    d = settings.detection
    if isinstance(d.arm_time, str):  # "auto" is the application's to resolve, before this
        raise ValueError(f"detection.arm_time is {d.arm_time!r}: choose it first "
                         "(fdi_drake.app.arm_pilot.resolve_arm_time, as run.simulate does)")
    detector = builder.AddNamedSystem("detector", NominalModelDetector(
        model, settings.theta_nominal(), settings.gains.alpha, d.velocity_error_threshold,
        d.nominal_error_threshold, d.arm_time, hold_time=d.hold_time,
        sample_period=settings.log_period,
        statistic=Statistic.from_settings(d, settings.log_period), water_track=water,
        latch_time=d.arm_time if d.nominal == "latched" else None))
    iso = settings.isolation
    latched = iso.nominal == "latched"
    isolator = builder.AddNamedSystem("isolator", QsFiIsolator(
        model, settings.theta_nominal(), iso,
        latch_time=iso.latch_time if latched else None))
    for system in (estimator, detector):
        builder.Connect(q_port, system.GetInputPort("q"))
        builder.Connect(v_port, system.GetInputPort("v"))
        builder.Connect(xi_port, system.GetInputPort("xi"))
    builder.Connect(estimator.GetOutputPort("dv"), detector.GetInputPort("dv"))
    for system in (estimator, detector) if water else ():
        if system.HasInputPort("v_water"):
            builder.Connect(v_water_port, system.GetInputPort("v_water"))
    builder.Connect(estimator.GetOutputPort("theta_hat"), isolator.GetInputPort("theta_hat"))
    if detector.HasInputPort("theta_hat"):  # detection.nominal: latched
        builder.Connect(estimator.GetOutputPort("theta_hat"), detector.GetInputPort("theta_hat"))
    builder.Connect(detector.GetOutputPort("detection"), isolator.GetInputPort("detection"))
    return FdiSystems(estimator=estimator, detector=detector, isolator=isolator,
                      actuator_lag=actuator_lag)


def add_loggers(builder, parts, signals, log_period):
    """A VectorLogSink ``log_<name>`` per signal {name: (part, output port)}: {name: sink}."""
    loggers = {}
    for name, (part, port) in signals.items():
        logger = LogVectorOutput(parts[part].GetOutputPort(port), builder,
                                 publish_period=log_period)
        logger.set_name(f"log_{name}")
        loggers[name] = logger
    return loggers


def add_control_input(builder, inputs, nu):
    """The commands xi of the scenario's `inputs`: (control_input, input_sinusoids).

    One sinusoid per command: a Sine (input_sinusoids None). K rows (sums of sinusoids):
    one Sine of all K nu terms ("input_sinusoids", row by row) and a MatrixGain
    [I I ... I] ("control_input") summing the rows: one system evaluation per step
    instead of K Sines and an Adder."""
    amplitude, frequency, phase = inputs.rows()
    terms = Sine(amplitudes=amplitude.ravel(), frequencies=frequency.ravel(),
                 phases=phase.ravel())
    if amplitude.shape[0] == 1:
        return builder.AddNamedSystem("control_input", terms), None
    terms = builder.AddNamedSystem("input_sinusoids", terms)
    total = builder.AddNamedSystem("control_input",
                                   MatrixGain(np.tile(np.eye(nu), amplitude.shape[0])))
    builder.Connect(terms.get_output_port(0), total.get_input_port())
    return total, terms


def sampled_measurements(builder, q_port, v_port, commands, period, v_water_port=None):
    """What the FDI systems of a digital vehicle (``sensors.sampled``) see: the samples
    of q and v (and v_water, if given) every `period`, interpolated a period late, and
    the commands of that period from `commands` (the SampledSignal of xi) ({"q", "v",
    "xi"} and "v_water": output ports)."""
    # q and v through one SampledSignal (its interpolation is one Python call per
    # evaluation), joined and split by C++ systems.
    ports = [q_port, v_port] + ([] if v_water_port is None else [v_water_port])
    sizes = [port.size() for port in ports]
    join = builder.AddNamedSystem("measurements", Multiplexer(sizes))
    for i, port in enumerate(ports):
        builder.Connect(port, join.get_input_port(i))
    sampled = add_sampled_signal(builder, "q_v", join.get_output_port(0), period)
    split = builder.AddNamedSystem("sampled_q_v_split", Demultiplexer(sizes))
    builder.Connect(sampled.GetOutputPort("interpolated"), split.get_input_port(0))
    seen = {"q": split.get_output_port(0), "v": split.get_output_port(1),
            "xi": commands.GetOutputPort("delayed")}
    if v_water_port is not None:
        seen["v_water"] = split.get_output_port(2)
    return seen


def add_plant(builder, scenario: Scenario):
    """The scenario's plant (its model, true parameters, unmodelled drag, water-track
    output) fed by its fault injector: (fault injector, plant); the plant's ``xi`` input
    is left for the caller (through the actuator stage)."""
    injector = builder.AddNamedSystem("fault_injector", FaultInjector(fault_schedule(scenario)))
    plant = builder.AddNamedSystem("plant", VehiclePlant(
        scenario.plant_model(), with_current=scenario.current.enabled(),
        unmodelled_drag=scenario.plant.drag_coefficients(),
        water_track=scenario.sensors.water_track))
    builder.Connect(injector.GetOutputPort("theta_pa"), plant.GetInputPort("theta_pa"))
    return injector, plant


def add_measurements(builder, scenario: Scenario, plant, random_sources):
    """The plant's current (if any) and what is measured of it: (current or None, sensors
    or None, q port, v port), the random sources they add appended to `random_sources`.
    The state reaches the measurement through the plant's C++ state port and a C++
    Demultiplexer ("plant_state_split"), so the ~50 derivative evaluations per simulated
    second make no Python output calls."""
    model = scenario.plant_model()
    current = None
    if scenario.current.enabled():
        current = add_current(builder, plant.GetInputPort("current"), scenario.current)
        random_sources.append((current, scenario.current.seed))
    split = builder.AddNamedSystem("plant_state_split", Demultiplexer([model.nq, model.nv]))
    builder.Connect(plant.GetOutputPort("x"), split.get_input_port(0))
    q, v = split.get_output_port(0), split.get_output_port(1)
    sensors = None
    if scenario.sensors.enabled():
        sensors, _ = add_sensors(builder, q, v, scenario.sensors)
        random_sources.append((sensors, scenario.sensors.seed))
        q, v = sensors.GetOutputPort("q"), sensors.GetOutputPort("v")
    return current, sensors, q, v


def build_fdi_diagram(scenario: Scenario) -> FdiDiagram:
    """Wire the scenario's systems in a DiagramBuilder, with a VectorLogSink per signal.
    The plant runs the scenario's model (`Scenario.plant_model`); the FDI systems the
    model they use (`Scenario.vehicle`: the same, or with asymmetric actuators)."""
    model = scenario.plant_model()
    builder = DiagramBuilder()
    control_input, input_sinusoids = add_control_input(builder, scenario.inputs, model.nu)
    injector, plant = add_plant(builder, scenario)
    water_track = scenario.sensors.water_track

    xi = control_input.get_output_port(0)
    sampled = scenario.sensors.sampled  # a digital vehicle: commands sent every period
    commands = None
    if sampled:
        commands = add_sampled_signal(builder, "xi", xi, scenario.sensors.period)
    # the plant's thrusters see the commands through the actuator stage (scenario.Plant);
    # the FDI systems and the log see them as sent
    actuated = add_actuator_stage(builder, commands.GetOutputPort("held") if sampled else xi,
                                  model, scenario.plant, scenario.inputs.rows()[0])
    builder.Connect(actuated, plant.GetInputPort("xi"))
    # What the FDI systems see: the plant's state, or with sensors its measurement.
    random_sources = []
    current, sensors, measured_q, measured_v = add_measurements(builder, scenario, plant,
                                                                random_sources)
    # The loggers log the measurement itself: with sampled sensors, at each t_k exactly
    # the sample taken then (SampledSignal), so a run's log holds all its FDI saw.
    seen = {"q": measured_q, "v": measured_v, "xi": xi}
    water_sensor = None
    if water_track:  # a DVL's water track: the FDI's drag acts on it
        seen["v_water"], water_sensor = add_water_track(
            builder, plant.GetOutputPort("v_water"), scenario.sensors)
        if water_sensor is not None:
            random_sources.append(water_sensor)
        if scenario.sensors.current_fit_time > 0.0:  # ... through a fitted current
            fit = builder.AddNamedSystem("current_fit", FittedCurrentWaterTrack(
                scenario.vehicle(), scenario.sensors.current_fit_time, scenario.sensors.period))
            for name, port in (("q", measured_q), ("v", measured_v), ("v_water", seen["v_water"])):
                builder.Connect(port, fit.GetInputPort(name))
            seen["v_water"] = fit.GetOutputPort("v_water")
    if sampled:
        seen = sampled_measurements(builder, measured_q, measured_v, commands,
                                    scenario.sensors.period, seen.get("v_water"))
    fdi = add_fdi_systems(builder, scenario.vehicle(), scenario, seen["q"], seen["v"],
                          seen["xi"], seen.get("v_water"))
    detector = fdi.detector

    parts = dict(control_input=control_input, fault_injector=injector, plant=plant,
                 estimator=fdi.estimator, detector=detector, isolator=fdi.isolator)
    if input_sinusoids is not None:
        parts["input_sinusoids"] = input_sinusoids
    signals = dict(LOGGED_SIGNALS)
    if sensors is not None:
        parts["sensors"] = sensors
        signals.update(q_measured=("sensors", "q"), v_measured=("sensors", "v"))
    if current is not None:
        parts["current"] = current
        signals["current"] = ("current", "current")
    if water_track:
        signals["v_water"] = ("plant", "v_water")
        if water_sensor is not None:
            parts["water_track"] = water_sensor[0]
            signals["v_water_measured"] = ("water_track", "v_water")
    if detector.HasOutputPort("sampled_residuals"):  # a statistic with memory
        signals["sampled_residuals"] = ("detector", "sampled_residuals")
    loggers = add_loggers(builder, dict(parts, plant_state_split=builder.GetSubsystemByName(
        "plant_state_split")), signals, scenario.log_period)
    diagram = builder.Build()
    diagram.set_name(f"fdi_{model.name}")
    return FdiDiagram(diagram=diagram, loggers=loggers, random_sources=random_sources, **parts)


@dataclass
class ReplayDiagram:
    """A recorded log played through the FDI systems (`build_replay_diagram`)."""
    diagram: Diagram
    playback: LogPlayback
    estimator: NsAidEstimator | RlsEstimator | EkfEstimator
    detector: NominalModelDetector
    isolator: QsFiIsolator
    loggers: dict[str, VectorLogSink]
    random_sources: list = field(default_factory=list)  # none: a log has its own noise

    def seed_random_sources(self, root_context):
        pass


#: What a replay logs: the log's signals and everything the FDI systems output.
REPLAYED_SIGNALS = {
    "xi": ("playback", "xi"), "q": ("playback", "q"), "v": ("playback", "v"),
    **{name: where for name, where in LOGGED_SIGNALS.items()
       if where[0] in ("estimator", "detector", "isolator")},
}


def build_replay_diagram(scenario: Scenario, log) -> ReplayDiagram:
    """The FDI systems of `scenario` (`add_fdi_systems`, as in the simulated study) fed
    by a RecordedLog's q, v and xi (``LogPlayback``; with ``sensors.sampled`` through
    SampledSignals, as in the run), with a VectorLogSink per signal."""
    model = scenario.vehicle()
    builder = DiagramBuilder()
    sampled = scenario.sensors.sampled
    period = scenario.sensors.period if sampled else None
    water_track = scenario.sensors.water_track
    if water_track and log.v_water is None:  # (analyze says so first, as a LogError)
        columns = ", ".join(f"vw_{label}" for label in model.v_labels)
        raise ValueError(f"{log.source}: sensors.water_track needs a water-track velocity, "
                         f"and the log has none (columns {columns})")
    if water_track and scenario.sensors.current_fit_time > 0.0:  # v_r of the fitted current
        log = dataclasses.replace(log, v_water=current_fit.water_velocity(
            model, log.t, log.q, log.v, log.v_water, scenario.sensors.current_fit_time))
    playback = builder.AddNamedSystem("log_playback", LogPlayback(log, sample_period=period))
    names = ("q", "v", "xi") + (("v_water",) if water_track else ())
    ports = {name: playback.GetOutputPort(name) for name in names}
    if sampled:  # the samples seen as the vehicle's FDI saw them (build_fdi_diagram)
        commands = add_sampled_signal(builder, "xi", ports["xi"], period)
        ports = sampled_measurements(builder, ports["q"], ports["v"], commands, period,
                                     ports.get("v_water"))
    fdi = add_fdi_systems(builder, model, scenario, ports["q"], ports["v"], ports["xi"],
                          ports.get("v_water"))
    parts = dict(playback=playback, estimator=fdi.estimator, detector=fdi.detector,
                 isolator=fdi.isolator)
    signals = dict(REPLAYED_SIGNALS)
    if water_track:
        signals["v_water"] = ("playback", "v_water")
    if fdi.detector.HasOutputPort("sampled_residuals"):
        signals["sampled_residuals"] = ("detector", "sampled_residuals")
    loggers = add_loggers(builder, parts, signals, scenario.log_period)
    diagram = builder.Build()
    diagram.set_name(f"fdi_{model.name}_replay")
    return ReplayDiagram(diagram=diagram, loggers=loggers, **parts)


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
