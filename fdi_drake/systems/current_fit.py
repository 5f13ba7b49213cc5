"""The fitted current's velocity through the water as a Drake system, for simulated runs
with ``sensors.current_fit_time`` (a log's replay fits it beforehand, in one pass:
``fdi.current_fit.water_velocity``, the same sums)."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.current_fit import current_columns, current_of, fit_step
from ._fast import input_array


class FittedCurrentWaterTrack(LeafSystem):
    """v_r = v - Phi(q) c with c fitted to v minus the measured water track
    (``fdi.current_fit``), the sums updated every `period` s, forgetting over `fit_time`.

    Input ports: ``q`` (nq), ``v`` (nv) (as measured), ``v_water`` (nv) (the water track).
    Output port: ``v_water`` (nv): the velocity through the water the FDI systems use.
    Discrete state: the running sums Phi' Phi (nc x nc, row-major) and Phi' (v - v_w) (nc),
    zero until the first update (at t = 0), which does not forget.
    """

    def __init__(self, model, fit_time, period):
        super().__init__()
        self._model = model
        self._nc = nc = len(model.current_labels)
        self._forget = math.exp(-period / fit_time)
        self._q = self.DeclareVectorInputPort("q", model.nq)
        self._v = self.DeclareVectorInputPort("v", model.nv)
        self._v_water = self.DeclareVectorInputPort("v_water", model.nv)
        self._sums = self.DeclareDiscreteState(nc * nc + nc)
        self._started = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("v_water", model.nv, self._calc_v_r)

    def _update(self, context, discrete_state):
        nc = self._nc
        sums = context.get_discrete_state(self._sums).get_value()
        started = context.get_discrete_state(self._started).get_value()[0]
        q, v = input_array(self._q, context), input_array(self._v, context)
        phi = current_columns(self._model, q)
        gram, moment = fit_step(sums[:nc * nc].reshape(nc, nc), sums[nc * nc:], phi,
                                v - input_array(self._v_water, context),
                                self._forget if started else 0.0)
        discrete_state.get_mutable_vector(self._sums).SetFromVector(
            np.concatenate([gram.ravel(), moment]))
        discrete_state.get_mutable_vector(self._started).SetFromVector([1.0])

    def _calc_v_r(self, context, output: BasicVector):
        nc = self._nc
        sums = context.get_discrete_state(self._sums).get_value()
        q, v = input_array(self._q, context), input_array(self._v, context)
        current = current_of(sums[:nc * nc].reshape(nc, nc), sums[nc * nc:])
        output.SetFromVector(v - current_columns(self._model, q) @ current)
