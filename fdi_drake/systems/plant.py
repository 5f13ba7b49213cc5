"""The 3-DOF UUV plant as a Drake system."""

import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from ..models.uuv3dof.kernels import plant_rates, relative_velocity
from ..parameters import NUM_PARAMETERS


class Uuv3DofPlant(LeafSystem):
    """M vdot + C(v) v + D(v) v + G(q) = tau(xi), eqs. (8)-(23).

    Input ports: ``xi`` (3, thruster commands), ``theta_pa`` (34, true parameters), and
    with `with_current` ``current`` (2, world-frame (x, z) water velocity, m/s): the drag
    then acts on the velocity relative to the water, D(v_r) v_r with v_r = v - R(q) c
    (``fdi_drake.uuv3dof``). Without it the plant is the still-water model, at no cost.
    Output ports: ``x`` = [q, v] (6), ``q`` (x, z, pitch) and ``v`` (surge, heave, pitch
    rate, over ground): state only, so the plant has no direct feedthrough.
    Continuous state: [q, v].
    """

    def __init__(self, q0=(0.0, 0.0, 0.0), v0=(0.0, 0.0, 0.0), with_current=False):
        super().__init__()
        self._xi = self.DeclareVectorInputPort("xi", 3)
        self._theta = self.DeclareVectorInputPort("theta_pa", NUM_PARAMETERS)
        self._current = self.DeclareVectorInputPort("current", 2) if with_current else None
        self.DeclareContinuousState(BasicVector(np.concatenate([q0, v0]).astype(float)))
        # [q, v] straight from the state, in C++: a diagram that splits it
        # (Demultiplexer) has no Python output call in its derivative evaluations.
        self.DeclareStateOutputPort("x", ContinuousStateIndex(0))
        self.DeclareVectorOutputPort("q", 3, self._calc_q,
                                     prerequisites_of_calc={self.xc_ticket()})
        self.DeclareVectorOutputPort("v", 3, self._calc_v,
                                     prerequisites_of_calc={self.xc_ticket()})

    def DoCalcTimeDerivatives(self, context, derivatives):
        # Compiled kernel on the context's own arrays (views, no copies); still water
        # passes v as the velocity relative to the water.
        x = context.get_continuous_state_vector().value()
        v_relative = (x[3:] if self._current is None else relative_velocity(
            x[:3], x[3:], self._current.EvalBasicVector(context).value()))
        derivatives.SetFromVector(plant_rates(
            self._theta.EvalBasicVector(context).value(), x,
            self._xi.EvalBasicVector(context).value(), v_relative))

    def _calc_q(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[:3])

    def _calc_v(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[3:])
