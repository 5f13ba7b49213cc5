"""The 3-DOF UUV plant as a Drake system."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..current import relative_velocity
from ..parameters import NUM_PARAMETERS
from ..uuv3dof import acceleration, kinematics
from ._fast import continuous_state_list, input_list


class Uuv3DofPlant(LeafSystem):
    """M vdot + C(v) v + D(v) v + G(q) = tau(xi), eqs. (8)-(23).

    Input ports: ``xi`` (3, thruster commands), ``theta_pa`` (34, true parameters), and
    with `with_current` ``current`` (2, world-frame (x, z) water velocity, m/s): the drag
    then acts on the velocity relative to the water, D(v_r) v_r with v_r = v - R(q) c
    (``fdi_drake.uuv3dof``). Without it the plant is the still-water model, at no cost.
    Output ports: ``q`` (x, z, pitch) and ``v`` (surge, heave, pitch rate, over ground):
    state only, so the plant has no direct feedthrough. Continuous state: [q, v].
    """

    def __init__(self, q0=(0.0, 0.0, 0.0), v0=(0.0, 0.0, 0.0), with_current=False):
        super().__init__()
        self._xi = self.DeclareVectorInputPort("xi", 3)
        self._theta = self.DeclareVectorInputPort("theta_pa", NUM_PARAMETERS)
        self._current = self.DeclareVectorInputPort("current", 2) if with_current else None
        self.DeclareContinuousState(BasicVector(np.concatenate([q0, v0]).astype(float)))
        self.DeclareVectorOutputPort("q", 3, self._calc_q,
                                     prerequisites_of_calc={self.xc_ticket()})
        self.DeclareVectorOutputPort("v", 3, self._calc_v,
                                     prerequisites_of_calc={self.xc_ticket()})

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = continuous_state_list(context)
        q, v = x[:3], x[3:]
        v_relative = (None if self._current is None else
                      relative_velocity(q, v, input_list(self._current, context)))
        vdot = acceleration(input_list(self._theta, context), q, v,
                            input_list(self._xi, context), v_relative)
        derivatives.get_mutable_vector().SetFromVector(np.array(kinematics(q, v) + vdot))

    def _calc_q(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[:3])

    def _calc_v(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[3:])
