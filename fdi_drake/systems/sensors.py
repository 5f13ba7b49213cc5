"""The vehicle's sensors as a Drake system: q and v with noise and bias."""

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    AffineSystem,
    ConstantVectorSource,
    Demultiplexer,
    MatrixGain,
    RandomSource,
)


class Sensors(Diagram):
    """Measured q and v: the plant's plus `noise_std` times a unit Gaussian sample held
    over each sensor period, plus `bias`.

    Built from Drake's C++ primitives, since the measured signals are re-evaluated at
    every derivative evaluation: a Python LeafSystem made each evaluation of the diagram
    37 % dearer (53 instead of 39 us), these 5 % (41 us). Inside: ``noise``
    (RandomSource, nq + nv, only if some std > 0) -> ``error`` (affine: diag(noise_std) w
    + bias, or a constant bias) -> ``split`` (nq + nv) -> ``add_q``, ``add_v`` (adders).
    The sizes are those of the channel lists (a model's nq and nv).

    Input ports: ``q`` (nq), ``v`` (nv) (the plant's).
    Output ports: ``q``, ``v`` (as measured).
    Discrete state: the held noise sample (nq + nv), if any noise.
    """

    def __init__(self, noise_std_q, noise_std_v, bias_q, bias_v, period=0.1):
        super().__init__()
        std = np.concatenate([noise_std_q, noise_std_v]).astype(float)
        bias = np.concatenate([bias_q, bias_v]).astype(float)
        sizes = [len(noise_std_q), len(noise_std_v)]
        builder = DiagramBuilder()
        self.noise = None
        if np.any(std != 0.0):
            self.noise = builder.AddNamedSystem(
                "noise", RandomSource(RandomDistribution.kGaussian, len(std), period))
            error = builder.AddNamedSystem("error", AffineSystem(D=np.diag(std), y0=bias))
            builder.Connect(self.noise.get_output_port(0), error.get_input_port(0))
        else:
            error = builder.AddNamedSystem("error", ConstantVectorSource(bias))
        split = builder.AddNamedSystem("split", Demultiplexer(sizes))
        builder.Connect(error.get_output_port(0), split.get_input_port(0))
        for i, name in enumerate(("q", "v")):
            add = builder.AddNamedSystem(f"add_{name}", Adder(2, sizes[i]))
            builder.ExportInput(add.get_input_port(0), name)
            builder.Connect(split.get_output_port(i), add.get_input_port(1))
            builder.ExportOutput(add.get_output_port(0), name)
        builder.BuildInto(self)


class WaterTrackSensor(Diagram):
    """A measured water-relative velocity (a DVL's water track): the plant's ``v_water``
    plus `noise_std` times a unit Gaussian sample held over each period, from a random
    source of its own (seeded apart from the q, v sensors': `water_track_seed`). C++
    primitives, as `Sensors`: ``noise`` -> ``error`` (diag(noise_std)) -> ``add``.

    Input port: ``v_water`` (nv). Output port: ``v_water`` (as measured).
    Discrete state: the held noise sample (nv).
    """

    def __init__(self, noise_std, period=0.1):
        super().__init__()
        std = np.asarray(noise_std, dtype=float)
        builder = DiagramBuilder()
        self.noise = builder.AddNamedSystem(
            "noise", RandomSource(RandomDistribution.kGaussian, len(std), period))
        error = builder.AddNamedSystem("error", MatrixGain(np.diag(std)))
        builder.Connect(self.noise.get_output_port(0), error.get_input_port(0))
        add = builder.AddNamedSystem("add", Adder(2, len(std)))
        builder.Connect(error.get_output_port(0), add.get_input_port(1))
        builder.ExportInput(add.get_input_port(0), "v_water")
        builder.ExportOutput(add.get_output_port(0), "v_water")
        builder.BuildInto(self)


def water_track_seed(sensors_seed) -> int:
    """The water-track noise's seed for the sensors' `sensors_seed`: its own stream (the
    same seed in both sources would draw the water track's noise equal to the q noise's
    first channels), the same for the same seed."""
    return int(np.random.SeedSequence([int(sensors_seed), 0x57a7e4]).generate_state(1)[0])


def add_water_track(builder, v_water_port, settings):
    """The measured water track behind the plant's `v_water_port` (``sensors.water_track``):
    with noise (the sensors' noise_std.v, a period of sensors.period), (its output port,
    (the WaterTrackSensor, its seed)); without, (`v_water_port`, None)."""
    std = np.asarray(settings.noise_std.v, dtype=float)
    if not np.any(std != 0.0):
        return v_water_port, None
    sensor = builder.AddNamedSystem("water_track", WaterTrackSensor(std, settings.period))
    builder.Connect(v_water_port, sensor.GetInputPort("v_water"))
    return sensor.GetOutputPort("v_water"), (sensor, water_track_seed(settings.seed))


def add_sensors(builder, q_port, v_port, settings):
    """Add the scenario's sensors (``fdi_drake.config.scenario.Sensors``) behind the plant's
    `q_port` and `v_port`: returns (sensors, noise source or None). Seed the sensors with
    ``seed_random_source(sensors, diagram, root_context, settings.seed)``
    (``make_simulator`` does)."""
    sensors = builder.AddNamedSystem("sensors", Sensors(
        settings.noise_std.q, settings.noise_std.v, settings.bias.q, settings.bias.v,
        period=settings.period))
    builder.Connect(q_port, sensors.GetInputPort("q"))
    builder.Connect(v_port, sensors.GetInputPort("v"))
    return sensors, sensors.noise


def seed_random_source(source, diagram, root_context, seed):
    """Give `source` (a RandomSource, or a sub-diagram holding random systems, anywhere
    inside `diagram`) the noise of `seed`: the same seed gives the same samples bit for
    bit, whatever else the diagram holds. (pydrake does not bind
    RandomSource.set_fixed_seed; its seed is drawn from a generator made from `seed`.)"""
    del diagram  # the source finds its own context, however deeply it is nested
    context = source.GetMyMutableContextFromRoot(root_context)
    source.SetRandomContext(context, RandomGenerator(int(seed)))
