"""Signals sampled every period, as a digital vehicle's computer sees them."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class SampledSignal(LeafSystem):
    """``u`` sampled at t_k = k `period` (k = 0, 1, ...; at initialisation, ``u`` at t = 0),
    and three ways to see the samples between two:

    - ``held``: the last sample (a zero-order hold: the commands a thruster receives);
    - ``delayed``: the one before, a period late (those commands as the FDI pairs them with
      ``interpolated``);
    - ``interpolated``: linear from the one before to the last, a period late. Causal, and
      off by O(period^2 u''), where a hold is off by O(period u') (a lag of half a period
      on average, which the NS-AID laws turn into a parameter bias).

    The samples are unrestricted updates: Drake computes all those of an instant from the
    state before any of them, and publishes before them, so the sample taken at t_k is
    exactly the value of ``u`` a VectorLogSink logs at t_k, even with a sensor's
    RandomSource noise (redrawn by its own unrestricted update at that instant). A log of
    ``u`` therefore holds every sample, and ``fdi-drake analyze`` replays it through the
    same systems bit for bit (``systems.log_playback``).

    Input port: ``u`` (size). Output ports: ``held``, ``delayed`` (size; state only, in
    C++), ``interpolated`` (size; state and time: one Python call per evaluation, so give
    one system all the signals sampled alike).
    Discrete state: the last sample, the one before (size each) and the last's time.
    """

    def __init__(self, size, period):
        super().__init__()
        self.period = float(period)
        self._u = self.DeclareVectorInputPort("u", size)
        self._last = self.DeclareDiscreteState(np.zeros(size))
        self._before = self.DeclareDiscreteState(np.zeros(size))
        self._time = self.DeclareDiscreteState(np.zeros(1))
        self.DeclareStateOutputPort("held", self._last)
        self.DeclareStateOutputPort("delayed", self._before)
        self.DeclareVectorOutputPort("interpolated", size, self._interpolate,
                                     prerequisites_of_calc={self.xd_ticket(),
                                                            self.time_ticket()})
        self.DeclareInitializationUnrestrictedUpdateEvent(self._initialise)
        self.DeclarePeriodicUnrestrictedUpdateEvent(period_sec=self.period, offset_sec=0.0,
                                                    update=self._sample)

    def _initialise(self, context, state):
        u = self._u.Eval(context)
        state.get_mutable_discrete_state(self._last).SetFromVector(u)
        state.get_mutable_discrete_state(self._before).SetFromVector(u)
        state.get_mutable_discrete_state(self._time).SetFromVector([context.get_time()])

    def _sample(self, context, state):
        state.get_mutable_discrete_state(self._before).SetFromVector(
            context.get_discrete_state(self._last).value())
        state.get_mutable_discrete_state(self._last).SetFromVector(self._u.Eval(context))
        state.get_mutable_discrete_state(self._time).SetFromVector([context.get_time()])

    def _interpolate(self, context, output: BasicVector):
        before = context.get_discrete_state(self._before).value()
        last = context.get_discrete_state(self._last).value()
        # From the last sample's own time, not floor(t / period): at the end of a step onto
        # t_k, before that instant's sample, this is 1 (the last sample), not 0.
        s = (context.get_time() - context.get_discrete_state(self._time).value()[0]) / self.period
        output.SetFromVector(before + s * (last - before))


def add_sampled_signal(builder, name, port, period):
    """A ``SampledSignal`` ``sampled_<name>`` of `period` behind the output `port`."""
    system = builder.AddNamedSystem(f"sampled_{name}", SampledSignal(port.size(), period))
    builder.Connect(port, system.get_input_port(0))
    return system
