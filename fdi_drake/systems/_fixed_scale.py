"""What the RLS and EKF systems share: NS-AID's ports, and the scale fixed by parameters
held at their initial estimates."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.nsaid import EstimatorDiverged
from ..fdi.rls import with_fixed
from ._fast import continuous_state_array, input_array


class FixedScaleEstimator(LeafSystem):
    """Base of the baseline estimators. Subclasses call `_declare_inputs` after
    ``super().__init__()``, declare their states (continuous: vhat first; discrete
    ``self._estimate``: the free parameters first), then `_declare_outputs`.

    Input ports: ``q`` (nq), ``v`` (nv), ``xi`` (nu). Output ports: ``vhat`` (nv),
    ``theta_hat`` (p, the fixed parameters in place) (both state only), ``dv`` = vhat - v.
    """

    def _declare_inputs(self, model, theta_hat0, fixed_indices):
        self.model = model
        self._nv = model.nv
        theta_hat0 = model.theta_initial_estimate if theta_hat0 is None else theta_hat0
        fixed_indices = [int(i) for i in (model.scale_indices if fixed_indices is None
                                          else fixed_indices)]
        self._fixed = (fixed_indices, [float(theta_hat0[i]) for i in fixed_indices])
        self._n = model.num_parameters - len(fixed_indices)
        self._q = self.DeclareVectorInputPort("q", model.nq)
        self._v = self.DeclareVectorInputPort("v", model.nv)
        self._xi = self.DeclareVectorInputPort("xi", model.nu)
        return theta_hat0, fixed_indices

    def _declare_outputs(self):
        self.DeclareVectorOutputPort("vhat", self._nv, self._calc_vhat,
                                     prerequisites_of_calc={self.xc_ticket()})
        self.DeclareVectorOutputPort("theta_hat", self.model.num_parameters,
                                     self._calc_theta_hat,
                                     prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("dv", self._nv, self._calc_dv)

    def _state_and_inputs(self, context, name):
        """(continuous state, q, v, xi) as lists of floats (the baselines' Python
        arithmetic is faster on them than on numpy scalars), raising EstimatorDiverged
        (`name` says whose) if the state is not finite."""
        x = continuous_state_array(context).tolist()
        if not math.isfinite(sum(x)):  # one sum: NaN and inf both survive it
            raise EstimatorDiverged(
                f"{name} state is not finite at t = {context.get_time():.6g} s")
        return (x, input_array(self._q, context).tolist(), input_array(self._v, context).tolist(),
                input_array(self._xi, context).tolist())

    def _theta_hat(self, context):
        theta_free = context.get_discrete_state(self._estimate).value()[:self._n]
        return with_fixed(theta_free, *self._fixed)

    def _calc_vhat(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().CopyToVector()[:self._nv])

    def _calc_theta_hat(self, context, output: BasicVector):
        output.SetFromVector(self._theta_hat(context))

    def _calc_dv(self, context, output: BasicVector):
        vhat = context.get_continuous_state_vector().CopyToVector()[:self._nv]
        output.SetFromVector(vhat - np.asarray(self._v.Eval(context)))
