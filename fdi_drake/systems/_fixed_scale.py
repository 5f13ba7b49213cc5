"""What the RLS and EKF systems share: NS-AID's ports, and the scale fixed by parameters
held at their initial estimates."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..parameters import NUM_PARAMETERS
from ..rls import with_fixed


class FixedScaleEstimator(LeafSystem):
    """Base of the baseline estimators. Subclasses call `_declare_inputs` after
    ``super().__init__()``, declare their states (continuous: vhat first; discrete
    ``self._estimate``: the free parameters first), then `_declare_outputs`.

    Input ports: ``q``, ``v``, ``xi`` (3 each). Output ports: ``vhat`` (3), ``theta_hat``
    (34, the fixed parameters in place) (both state only), ``dv`` = vhat - v (3).
    """

    def _declare_inputs(self, theta_hat0, fixed_indices):
        fixed_indices = [int(i) for i in fixed_indices]
        self._fixed = (fixed_indices, [float(theta_hat0[i]) for i in fixed_indices])
        self._n = NUM_PARAMETERS - len(fixed_indices)
        self._q = self.DeclareVectorInputPort("q", 3)
        self._v = self.DeclareVectorInputPort("v", 3)
        self._xi = self.DeclareVectorInputPort("xi", 3)
        return fixed_indices

    def _declare_outputs(self):
        self.DeclareVectorOutputPort("vhat", 3, self._calc_vhat,
                                     prerequisites_of_calc={self.xc_ticket()})
        self.DeclareVectorOutputPort("theta_hat", NUM_PARAMETERS, self._calc_theta_hat,
                                     prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("dv", 3, self._calc_dv)

    def _theta_hat(self, context):
        theta_free = context.get_discrete_state(self._estimate).value()[:self._n]
        return with_fixed(theta_free, *self._fixed)

    def _calc_vhat(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().CopyToVector()[:3])

    def _calc_theta_hat(self, context, output: BasicVector):
        output.SetFromVector(self._theta_hat(context))

    def _calc_dv(self, context, output: BasicVector):
        vhat = context.get_continuous_state_vector().CopyToVector()[:3]
        output.SetFromVector(vhat - np.asarray(self._v.Eval(context)))
