"""The NS-AID estimator as a Drake system."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..nsaid import (
    NON_NEGATIVE,
    EstimatorDiverged,
    NsAidGains,
    nsaid_derivatives,
    robust_nsaid_derivatives,
)
from ..parameters import NUM_PARAMETERS
from ._fast import continuous_state_list, input_list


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
        self.gains = tuple(gains)  # a plain tuple: unpacked at every evaluation
        # None keeps the paper's laws exactly (and their cost) when nothing robust is set.
        self._robust = ((float(gains.dead_zone), float(gains.leakage),
                         [float(x) for x in theta_hat0]) if gains.robust() else None)
        self._non_negative = NON_NEGATIVE if gains.projection else ()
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
        x = continuous_state_list(context)
        if not math.isfinite(sum(x)):  # one sum: NaN and inf both survive it
            raise EstimatorDiverged(f"NS-AID state is not finite at t = {context.get_time():.6g} s")
        q, v, xi = (input_list(self._q, context), input_list(self._v, context),
                    input_list(self._xi, context))
        if self._robust is None:
            rates = nsaid_derivatives(self.gains, q, v, xi, x[:3], x[3:])
        else:
            rates = robust_nsaid_derivatives(self.gains, *self._robust, q, v, xi, x[:3], x[3:],
                                             self._non_negative)
        derivatives.get_mutable_vector().SetFromVector(np.array(rates))

    def _calc_vhat(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().CopyToVector()[:3])

    def _calc_theta_hat(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().CopyToVector()[3:])

    def _calc_dv(self, context, output: BasicVector):
        vhat = context.get_continuous_state_vector().CopyToVector()[:3]
        output.SetFromVector(vhat - self._v.Eval(context))
