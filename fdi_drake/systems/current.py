"""The ocean current as a Drake system."""

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import AffineSystem, ConstantVectorSource, RandomSource

from ..fdi.current import gauss_markov_coefficients, sample_period


class CurrentSource(Diagram):
    """The world-frame current (the model's current_labels, 3-DOF: x, z): `velocity` plus
    a first-order Gauss-Markov part of stationary std `std` and correlation time
    `time_constant` (``fdi_drake.fdi.current``), sampled every
    ``sample_period(time_constant)`` s and held.

    Built from Drake's C++ primitives: ``noise`` (RandomSource, a unit Gaussian per
    component and period) -> ``gauss_markov`` (discrete AffineSystem x+ = a x + b w,
    y = x + velocity, random initial state N(0, std^2)); with std = 0 only a ConstantVectorSource. Seed it
    with ``seed_random_source(current, diagram, root_context, seed)`` (``make_simulator``
    does): a default context starts the Gauss-Markov part at 0 and draws the default noise.

    Output port: ``current`` (one per component, m/s). Discrete state: x and the noise
    sample (one per component each).
    """

    def __init__(self, velocity, std=0.0, time_constant=100.0):
        super().__init__()
        velocity = np.asarray(velocity, dtype=float)
        n = len(velocity)
        builder = DiagramBuilder()
        if std > 0.0:
            self.sample_period = sample_period(time_constant)
            a, b = gauss_markov_coefficients(std, time_constant, self.sample_period)
            noise = builder.AddNamedSystem("noise", RandomSource(
                RandomDistribution.kGaussian, n, self.sample_period))
            eye = np.eye(n)
            source = builder.AddNamedSystem("gauss_markov", AffineSystem(
                A=a * eye, B=b * eye, f0=np.zeros(n), C=eye, D=np.zeros((n, n)), y0=velocity,
                time_period=self.sample_period))
            source.configure_random_state(std * std * eye)
            builder.Connect(noise.get_output_port(0), source.get_input_port(0))
        else:
            self.sample_period = None
            source = builder.AddNamedSystem("velocity", ConstantVectorSource(velocity))
        builder.ExportOutput(source.get_output_port(0), "current")
        builder.BuildInto(self)


def add_current(builder, current_port, settings):
    """Add the scenario's current (``fdi_drake.config.scenario.Current``) and connect it to
    `current_port` (the plant's); returns the CurrentSource."""
    current = builder.AddNamedSystem("current", CurrentSource(
        settings.velocity, settings.std, settings.time_constant))
    builder.Connect(current.GetOutputPort("current"), current_port)
    return current
