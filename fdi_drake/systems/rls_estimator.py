"""The RLS baseline estimator as a Drake system (the math is in fdi_drake.fdi.rls)."""

import numpy as np
from pydrake.systems.framework import BasicVector

from ..fdi.nsaid import EstimatorDiverged
from ..fdi.rls import (
    filter_rates,
    filtered_regressor,
    rls_update,
    split_fixed,
)
from ._fixed_scale import FixedScaleEstimator


class RlsEstimator(FixedScaleEstimator):
    """Recursive least squares with forgetting on the filtered regressor, in NS-AID's place.

    Input ports: ``q`` (nq), ``v`` (nv), ``xi`` (nu).
    Output ports: ``vhat`` (nv), ``theta_hat`` (p, the fixed parameters in place) (both
    state only), ``dv`` = vhat - v (nv).
    Continuous state: [vhat (nv): NS-AID's observer (eq. 24) with theta held at the
    estimate, v_f (nv), filtered regressor signals (the model's; 20 for the 3-DOF)].
    Discrete state: [theta without the fixed parameters (`fixed_indices`, default the
    model's scale_indices), P row-major], updated every `sample_period` s.
    """

    def __init__(self, model, theta_hat0, fixed_indices, alpha, sample_period,
                 forgetting_factor, filter_bandwidth, initial_covariance, vhat0=None):
        super().__init__()
        theta_hat0, fixed_indices = self._declare_inputs(model, theta_hat0, fixed_indices)
        vhat0 = model.v0 if vhat0 is None else vhat0
        self._alpha = float(alpha)
        self._forgetting = float(forgetting_factor)
        self._bandwidth = float(filter_bandwidth)
        n = self._n
        # v_f(0) = vhat0 = v(0) makes Y_f theta = 0 hold from t = 0 (zero-state filters).
        self.DeclareContinuousState(BasicVector(np.concatenate(
            [vhat0, vhat0, np.zeros(model.num_regressor_signals)]).astype(float)))
        theta_free0 = np.delete(np.asarray(theta_hat0, dtype=float), fixed_indices)
        self._estimate = self.DeclareDiscreteState(np.concatenate(
            [theta_free0, (initial_covariance * np.eye(n)).ravel()]))
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=sample_period, offset_sec=sample_period, update=self._update)
        self._declare_outputs()

    def DoCalcTimeDerivatives(self, context, derivatives):
        x, q, v, xi = self._state_and_inputs(context, "RLS")
        nv, model = self._nv, self.model
        vhat_rates = model.observer_acceleration(self._theta_hat(context).tolist(),
                                                 self._alpha, q, v, xi, x[:nv])
        rates = list(vhat_rates) + filter_rates(model, self._bandwidth, v, q, xi,
                                                x[nv:2 * nv], x[2 * nv:])
        derivatives.get_mutable_vector().SetFromVector(np.array(rates))

    def _update(self, context, discrete_state):
        d = context.get_discrete_state(self._estimate).CopyToVector()
        n = self._n
        x = context.get_continuous_state_vector().CopyToVector()
        nv = self._nv
        regressor = filtered_regressor(self.model, self._bandwidth, self._v.Eval(context),
                                       x[nv:2 * nv], x[2 * nv:])
        y, phi = split_fixed(regressor, *self._fixed)
        theta, covariance = rls_update(d[:n], d[n:].reshape(n, n), y, phi, self._forgetting)
        if not np.all(np.isfinite(theta)):
            raise EstimatorDiverged(f"RLS estimate is not finite at t = {context.get_time():.6g} s")
        discrete_state.get_mutable_vector(self._estimate).SetFromVector(
            np.concatenate([theta, covariance.ravel()]))
