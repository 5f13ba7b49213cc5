"""The NS-AID estimator as a Drake system."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..models.uuv3dof.kernels import nsaid_state_rates, robust_nsaid_state_rates
from ..nsaid import (
    NON_NEGATIVE,
    EstimatorDiverged,
    NsAidGains,
)
from ..parameters import NUM_PARAMETERS


class NsAidEstimator(LeafSystem):
    """Nullspace-based adaptive identifier, eqs. (24)-(30) as corrected in the notes.

    Input ports: ``q`` (3), ``v`` (3), ``xi`` (3).
    Output ports: ``vhat`` (3), ``theta_hat`` (34) (state only), ``dv`` = vhat - v (3).
    Continuous state: [vhat, theta_hat]; vhat(0) should equal v(0) (paper Sec. V-B).
    With `gains.dead_zone`, `gains.leakage` or `gains.projection` set, theta_hat adapts
    by ``robust_nsaid_derivatives`` (leaking towards the scaled `theta_hat0`).
    """

    def __init__(self, theta_hat0, gains=NsAidGains(), vhat0=(0.0, 0.0, 0.0)):
        super().__init__()
        self.gains = tuple(gains)
        self._gain_vector = np.array(self.gains, dtype=float)  # as the kernels take it
        # None keeps the paper's laws exactly (and their cost) when nothing robust is set.
        self._robust = ((float(gains.dead_zone), float(gains.leakage),
                         np.array(theta_hat0, dtype=float)) if gains.robust() else None)
        self._non_negative = np.array(NON_NEGATIVE if gains.projection else (), dtype=np.int64)
        self._q = self.DeclareVectorInputPort("q", 3)
        self._v = self.DeclareVectorInputPort("v", 3)
        self._xi = self.DeclareVectorInputPort("xi", 3)
        self.DeclareContinuousState(
            BasicVector(np.concatenate([vhat0, theta_hat0]).astype(float)))
        state_only = {self.xc_ticket()}
        self.DeclareVectorOutputPort("vhat", 3, self._calc_vhat, prerequisites_of_calc=state_only)
        self.DeclareVectorOutputPort("theta_hat", NUM_PARAMETERS, self._calc_theta_hat,
                                     prerequisites_of_calc=state_only)
        self.DeclareVectorOutputPort("dv", 3, self._calc_dv)

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = context.get_continuous_state_vector().value()  # a view: no copy
        q, v, xi = (self._q.EvalBasicVector(context).value(),
                    self._v.EvalBasicVector(context).value(),
                    self._xi.EvalBasicVector(context).value())
        try:
            if self._robust is None:
                rates = nsaid_state_rates(self._gain_vector, q, v, xi, x)
            else:
                rates = robust_nsaid_state_rates(self._gain_vector, *self._robust, q, v, xi, x,
                                                 self._non_negative)
        except EstimatorDiverged:
            raise EstimatorDiverged(
                f"NS-AID state is not finite at t = {context.get_time():.6g} s") from None
        derivatives.SetFromVector(rates)

    def _calc_vhat(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[:3])

    def _calc_theta_hat(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().value()[3:])

    def _calc_dv(self, context, output: BasicVector):
        vhat = context.get_continuous_state_vector().value()[:3]
        output.SetFromVector(vhat - self._v.EvalBasicVector(context).value())
