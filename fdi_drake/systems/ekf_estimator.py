"""The EKF baseline estimator as a Drake system (the math is in fdi_drake.fdi.ekf)."""

import numpy as np
from pydrake.systems.framework import BasicVector

from ..fdi.ekf import ekf_update, initial_covariance
from ..fdi.nsaid import EstimatorDiverged
from ._fixed_scale import FixedScaleEstimator


class EkfEstimator(FixedScaleEstimator):
    """Joint state-parameter EKF on [v, theta without the fixed parameters], in NS-AID's place.

    Input ports: ``q`` (nq), ``v`` (nv), ``xi`` (nu).
    Output ports: ``vhat`` (nv), ``theta_hat`` (p, the fixed parameters in place) (both
    state only), ``dv`` = vhat - v (nv).
    Continuous state: [vhat (nv): NS-AID's observer (eq. 24) with theta held at the
    estimate, v_ekf (nv): the EKF's v, following the model between updates].
    Discrete state: [theta without the fixed parameters (`fixed_indices`, default the
    model's scale_indices), P ((nv + free) x (nv + free)) row-major].
    `parameter_variance` (P(0)) and `process_std_theta` are one number or one per free
    parameter. Every
    `sample_period` s an unrestricted update corrects v_ekf, theta and P with the
    measured v.
    """

    def __init__(self, model, theta_hat0, fixed_indices, alpha, sample_period,
                 parameter_variance, process_std_v, process_std_theta, measurement_std,
                 vhat0=None):
        super().__init__()
        theta_hat0, fixed_indices = self._declare_inputs(model, theta_hat0, fixed_indices)
        vhat0 = model.v0 if vhat0 is None else vhat0
        self._alpha = float(alpha)
        self._noise = (float(sample_period), float(process_std_v),
                       np.asarray(process_std_theta, dtype=float),
                       np.asarray(measurement_std, dtype=float))
        n = self._n
        self.DeclareContinuousState(BasicVector(np.concatenate([vhat0, vhat0]).astype(float)))
        theta_free0 = np.delete(np.asarray(theta_hat0, dtype=float), fixed_indices)
        p0 = initial_covariance(n, parameter_variance, measurement_std)
        self._estimate = self.DeclareDiscreteState(np.concatenate([theta_free0, p0.ravel()]))
        self.DeclarePeriodicUnrestrictedUpdateEvent(
            period_sec=sample_period, offset_sec=sample_period, update=self._update)
        self._declare_outputs()

    def DoCalcTimeDerivatives(self, context, derivatives):
        x, q, v, xi = self._state_and_inputs(context, "EKF")
        nv, model = self._nv, self.model
        theta = self._theta_hat(context).tolist()
        rates = (list(model.observer_acceleration(theta, self._alpha, q, v, xi, x[:nv]))
                 + list(model.acceleration(theta, q, x[nv:], xi)))
        derivatives.get_mutable_vector().SetFromVector(np.array(rates))

    def _update(self, context, state):
        d = context.get_discrete_state(self._estimate).CopyToVector()
        n = self._n
        x = context.get_continuous_state_vector().CopyToVector()
        nv = self._nv
        v_post, theta, covariance = ekf_update(
            self.model, x[nv:], d[:n], d[n:].reshape(n + nv, n + nv), self._q.Eval(context),
            self._v.Eval(context), self._xi.Eval(context), *self._fixed, *self._noise)
        if not (np.all(np.isfinite(theta)) and np.all(np.isfinite(v_post))):
            raise EstimatorDiverged(f"EKF estimate is not finite at t = {context.get_time():.6g} s")
        state.get_mutable_discrete_state(self._estimate).SetFromVector(
            np.concatenate([theta, covariance.ravel()]))
        x[nv:] = v_post
        state.get_mutable_continuous_state().SetFromVector(x)
