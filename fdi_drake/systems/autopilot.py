"""A vehicle under its own autopilot as a Drake diagram: the scenario's plant (its true
parameters, faults, actuator stage, current and sensors, as a run's) with the commands
from a digital autopilot that reads the measured q and v, instead of the scenario's
sinusoidal inputs. No FDI systems: it makes logs as a vehicle's logger would
(``tools/remus100_twin_logs.py``), which ``fdi-drake analyze`` then reads."""

import dataclasses
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput, VectorLogSink

from ._fast import input_array
from .actuators import add_actuator_stage
from .diagram import add_measurements, add_plant
from .sensors import add_water_track, seed_random_source


class Autopilot(LeafSystem):
    """Commands `law(t, q, v)` (nu) sampled every `period` s, held in between (a digital
    autopilot: the commands are its state, so the output has no direct feedthrough).

    Input ports: ``q`` (nq), ``v`` (nv) (as measured).
    Output port: ``xi`` (nu): the commands as sent.
    Discrete state: the commands of the last sample; `xi0` until the first (t = 0).
    """

    def __init__(self, law, nq, nv, xi0, period):
        super().__init__()
        self._law = law
        self._q = self.DeclareVectorInputPort("q", nq)
        self._v = self.DeclareVectorInputPort("v", nv)
        self._xi = self.DeclareDiscreteState(np.asarray(xi0, dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("xi", self._xi)

    def _update(self, context, discrete_state):
        xi = self._law(context.get_time(), input_array(self._q, context),
                       input_array(self._v, context))
        discrete_state.get_mutable_vector(self._xi).SetFromVector(xi)


@dataclass
class AutopilotVehicle:
    """`build_autopilot_vehicle`'s diagram and its loggers (``q``, ``v`` and, with a water
    track, ``v_water``: as measured; ``xi``: as sent)."""
    diagram: Diagram
    loggers: dict[str, VectorLogSink]
    random_sources: list

    def simulate(self, duration, accuracy=1e-4):
        """Run for `duration` s (error-controlled RK3): {signal: (times, values)}."""
        simulator = Simulator(self.diagram)
        context = simulator.get_mutable_context()
        for source, seed in self.random_sources:
            seed_random_source(source, self.diagram, context, seed)
        simulator.get_mutable_integrator().set_target_accuracy(accuracy)
        simulator.AdvanceTo(duration)
        return {name: (np.array(log.FindLog(context).sample_times()),
                       np.array(log.FindLog(context).data()).T.copy())
                for name, log in self.loggers.items()}


def build_autopilot_vehicle(scenario, law, xi0, period, command_bounds,
                            water_track_std=None) -> AutopilotVehicle:
    """The scenario's vehicle (plant model, ``true_parameters``, ``faults``, ``plant:``,
    ``current``, ``sensors`` with its water track) driven by `law` (see `Autopilot`),
    logged every `period` s. `command_bounds` (nu): the largest command of each input,
    for the actuator stage's reverse-thrust table. `water_track_std` (nv): the water
    track's noise, when it is not the sensors' v noise (a DVL's is often larger)."""
    model = scenario.plant_model()
    builder = DiagramBuilder()
    _, plant = add_plant(builder, scenario)
    water_track = scenario.sensors.water_track
    random_sources = []
    _, _, q, v = add_measurements(builder, scenario, plant, random_sources)
    autopilot = builder.AddNamedSystem("autopilot", Autopilot(law, model.nq, model.nv, xi0,
                                                              period))
    builder.Connect(q, autopilot.GetInputPort("q"))
    builder.Connect(v, autopilot.GetInputPort("v"))
    xi = autopilot.GetOutputPort("xi")
    builder.Connect(add_actuator_stage(builder, xi, model, scenario.plant,
                                       np.atleast_2d(command_bounds)),
                    plant.GetInputPort("xi"))
    logged = {"q": q, "v": v, "xi": xi}
    if water_track:
        sensors_settings = scenario.sensors
        if water_track_std is not None:
            sensors_settings = dataclasses.replace(
                sensors_settings, noise_std=dataclasses.replace(
                    sensors_settings.noise_std, v=[float(x) for x in water_track_std]))
        logged["v_water"], water_sensor = add_water_track(
            builder, plant.GetOutputPort("v_water"), sensors_settings)
        if water_sensor is not None:
            random_sources.append(water_sensor)
    loggers = {name: LogVectorOutput(port, builder, period) for name, port in logged.items()}
    diagram = builder.Build()
    diagram.set_name(f"{model.name}_under_autopilot")
    return AutopilotVehicle(diagram=diagram, loggers=loggers, random_sources=random_sources)
