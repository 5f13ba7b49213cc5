"""The RLS baseline estimator as a Drake system (the math is in fdi_drake.rls)."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector

from ..nsaid import EstimatorDiverged, observer_acceleration
from ..rls import (
    NUM_SIGNALS,
    filter_rates,
    filtered_regressor,
    rls_update,
    split_fixed,
)
from ._fast import continuous_state_list, input_list
from ._fixed_scale import FixedScaleEstimator


class RlsEstimator(FixedScaleEstimator):
    """Recursive least squares with forgetting on the filtered regressor, in NS-AID's place.

    Input ports: ``q``, ``v``, ``xi`` (3 each).
    Output ports: ``vhat`` (3), ``theta_hat`` (34, the fixed parameters in place) (both
    state only), ``dv`` = vhat - v (3).
    Continuous state: [vhat (3): NS-AID's observer (eq. 24) with theta held at the
    estimate, v_f (3), filtered regressor signals (20)]. Discrete state: [theta without
    the fixed parameters (32 by default), P (32 x 32) row-major], updated every
    `sample_period` s.
    """

    def __init__(self, theta_hat0, fixed_indices, alpha, sample_period, forgetting_factor,
                 filter_bandwidth, initial_covariance, vhat0=(0.0, 0.0, 0.0)):
        super().__init__()
        fixed_indices = self._declare_inputs(theta_hat0, fixed_indices)
        self._alpha = float(alpha)
        self._forgetting = float(forgetting_factor)
        self._bandwidth = float(filter_bandwidth)
        n = self._n
        # v_f(0) = vhat0 = v(0) makes Y_f theta = 0 hold from t = 0 (zero-state filters).
        self.DeclareContinuousState(BasicVector(np.concatenate(
            [vhat0, vhat0, np.zeros(NUM_SIGNALS)]).astype(float)))
        theta_free0 = np.delete(np.asarray(theta_hat0, dtype=float), fixed_indices)
        self._estimate = self.DeclareDiscreteState(np.concatenate(
            [theta_free0, (initial_covariance * np.eye(n)).ravel()]))
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=sample_period, offset_sec=sample_period, update=self._update)
        self._declare_outputs()

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = continuous_state_list(context)
        if not math.isfinite(sum(x)):
            raise EstimatorDiverged(f"RLS state is not finite at t = {context.get_time():.6g} s")
        q, v, xi = (input_list(self._q, context), input_list(self._v, context),
                    input_list(self._xi, context))
        vhat_rates = observer_acceleration(self._theta_hat(context).tolist(), self._alpha,
                                           q, v, xi, x[:3])
        rates = list(vhat_rates) + filter_rates(self._bandwidth, v, q, xi, x[3:6], x[6:])
        derivatives.get_mutable_vector().SetFromVector(np.array(rates))

    def _update(self, context, discrete_state):
        d = context.get_discrete_state(self._estimate).CopyToVector()
        n = self._n
        x = context.get_continuous_state_vector().CopyToVector()
        regressor = filtered_regressor(self._bandwidth, self._v.Eval(context), x[3:6], x[6:])
        y, phi = split_fixed(regressor, *self._fixed)
        theta, covariance = rls_update(d[:n], d[n:].reshape(n, n), y, phi, self._forgetting)
        if not np.all(np.isfinite(theta)):
            raise EstimatorDiverged(f"RLS estimate is not finite at t = {context.get_time():.6g} s")
        discrete_state.get_mutable_vector(self._estimate).SetFromVector(
            np.concatenate([theta, covariance.ravel()]))
