"""The vehicle plant as a Drake system, for any `VehicleModel`."""

import numpy as np
from pydrake.common.containers import namedview
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.unmodelled_drag import UnmodelledDrag
from ._fast import continuous_state_array, input_array


def plant_state_view(model):
    """The plant's continuous state [q, v] as a namedview: ``q_<label>``, ``v_<label>``."""
    return namedview(f"{model.name}_state", [f"q_{n}" for n in model.q_labels]
                     + [f"v_{n}" for n in model.v_labels])


class VehiclePlant(LeafSystem):
    """The model's plant, M vdot + C(v) v + D(v) v + G(q) = tau(xi) (for the 3-DOF,
    eqs. (8)-(23)), qdot from its kinematics.

    Input ports: ``xi`` (nu, thruster commands), ``theta_pa`` (p, true parameters), and
    with `with_current` ``current`` (the model's current_labels, world-frame water
    velocity, m/s): the drag then acts on the velocity relative to the water (the model's
    `relative_velocity`). Without it the plant is the still-water model, at no cost.
    Output ports: ``q`` (nq) and ``v`` (nv, over ground): state only, so the plant has no
    direct feedthrough from xi or theta_pa; ``x`` = [q, v] (nq + nv), the state itself,
    computed in C++ (no Python call per evaluation: what the FDI systems read, through a
    Demultiplexer).
    With `water_track`, also ``v_water`` (nv): the velocity relative to the water (the
    model's `relative_velocity` of the current; v itself without one), what a DVL's
    water track measures.
    Continuous state: [q, v] (`plant_state_view`).
    """

    def __init__(self, model, q0=None, v0=None, with_current=False, unmodelled_drag=None,
                 water_track=False):
        super().__init__()
        self.model = model
        q0 = model.q0 if q0 is None else q0
        v0 = model.v0 if v0 is None else v0
        nq, nv = model.nq, model.nv
        self._nq = nq
        self._drag = (None if unmodelled_drag is None else
                      UnmodelledDrag(np.reshape(unmodelled_drag, nv), model.mass_matrix))
        self._xi = self.DeclareVectorInputPort("xi", model.nu)
        self._theta = self.DeclareVectorInputPort("theta_pa", model.num_parameters)
        self._current = (self.DeclareVectorInputPort("current", len(model.current_labels))
                         if with_current else None)
        state = self.DeclareContinuousState(BasicVector(np.concatenate([q0, v0]).astype(float)))
        self.DeclareStateOutputPort("x", state)
        self.DeclareVectorOutputPort("q", nq, self._calc_q,
                                     prerequisites_of_calc={self.xc_ticket()})
        self.DeclareVectorOutputPort("v", nv, self._calc_v,
                                     prerequisites_of_calc={self.xc_ticket()})
        if water_track:
            tickets = {self.xc_ticket()}
            if self._current is not None:  # direct feedthrough from the current only
                tickets.add(self.input_port_ticket(self._current.get_index()))
            self.DeclareVectorOutputPort("v_water", nv, self._calc_v_water,
                                         prerequisites_of_calc=tickets)

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = continuous_state_array(context)
        current = None if self._current is None else input_array(self._current, context)
        theta, q, v = input_array(self._theta, context), x[:self._nq], x[self._nq:]
        rates = self.model.plant_rates(theta, q, v, input_array(self._xi, context), current)
        if self._drag is not None:
            rates = np.asarray(rates, dtype=float)  # a new array per call: added to in place
            v_relative = v if current is None else self.model.relative_velocity(q, v, current)
            rates[self._nq:] += self._drag.acceleration(theta, v_relative)
        derivatives.get_mutable_vector().SetFromVector(np.asarray(rates, dtype=float))

    def _calc_q(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[:self._nq])

    def _calc_v(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[self._nq:])

    def _calc_v_water(self, context, output: BasicVector):
        x = continuous_state_array(context)
        q, v = x[:self._nq], x[self._nq:]
        output.SetFromVector(v if self._current is None else np.asarray(
            self.model.relative_velocity(q, v, input_array(self._current, context)), float))
