"""The vehicle's sensors as a Drake system: q and v with noise and bias."""

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import RandomSource


class Sensors(LeafSystem):
    """Measured q and v: the plant's plus `noise_std` times a unit Gaussian sample held
    over each sensor period (from the ``noise`` input, a RandomSource), plus `bias`.

    Input ports: ``q``, ``v`` (3 each, the plant's), ``noise`` (6, unit variance).
    Output ports: ``q``, ``v`` (3 each, as measured).
    """

    def __init__(self, noise_std_q, noise_std_v, bias_q, bias_v):
        super().__init__()
        self._std = np.concatenate([noise_std_q, noise_std_v]).astype(float)
        self._bias = np.concatenate([bias_q, bias_v]).astype(float)
        self._q = self.DeclareVectorInputPort("q", 3)
        self._v = self.DeclareVectorInputPort("v", 3)
        self._noise = self.DeclareVectorInputPort("noise", 6)
        self.DeclareVectorOutputPort("q", 3, self._calc_q)
        self.DeclareVectorOutputPort("v", 3, self._calc_v)

    def _error(self, context, part):
        return self._std[part] * self._noise.Eval(context)[part] + self._bias[part]

    def _calc_q(self, context, output: BasicVector):
        output.SetFromVector(self._q.Eval(context) + self._error(context, slice(0, 3)))

    def _calc_v(self, context, output: BasicVector):
        output.SetFromVector(self._v.Eval(context) + self._error(context, slice(3, 6)))


def add_sensors(builder, q_port, v_port, settings):
    """Add the scenario's sensors (``fdi_drake.scenario.Sensors``) behind the plant's
    `q_port` and `v_port`: returns (sensors, noise source). Seed the source with
    ``seed_random_source(noise, root_context, settings.seed)`` (``make_simulator`` does)."""
    noise = builder.AddNamedSystem("sensor_noise", RandomSource(
        RandomDistribution.kGaussian, 6, settings.period))
    sensors = builder.AddNamedSystem("sensors", Sensors(
        settings.noise_std.q, settings.noise_std.v, settings.bias.q, settings.bias.v))
    builder.Connect(q_port, sensors.GetInputPort("q"))
    builder.Connect(v_port, sensors.GetInputPort("v"))
    builder.Connect(noise.get_output_port(0), sensors.GetInputPort("noise"))
    return sensors, noise


def seed_random_source(source, diagram, root_context, seed):
    """Give `source` (a RandomSource in `diagram`) the noise of `seed`: the same seed gives
    the same samples bit for bit, whatever else the diagram holds. (pydrake does not bind
    RandomSource.set_fixed_seed; its seed is drawn from a generator made from `seed`.)"""
    context = diagram.GetMutableSubsystemContext(source, root_context)
    source.SetRandomContext(context, RandomGenerator(int(seed)))
