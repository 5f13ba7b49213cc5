"""The vehicle's sensors as a Drake system: q and v with noise and bias."""

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    AffineSystem,
    ConstantVectorSource,
    Demultiplexer,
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


def add_sensors(builder, q_port, v_port, settings):
    """Add the scenario's sensors (``fdi_drake.app.scenario.Sensors``) behind the plant's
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
