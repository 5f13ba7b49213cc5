"""The EKF baseline estimator as a Drake system (the math is in fdi_drake.ekf)."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector

from ..ekf import ekf_update, initial_covariance
from ..nsaid import EstimatorDiverged, observer_acceleration
from ..uuv3dof import acceleration
from ._fast import continuous_state_list, input_list
from ._fixed_scale import FixedScaleEstimator


class EkfEstimator(FixedScaleEstimator):
    """Joint state-parameter EKF on [v, theta without the fixed parameters], in NS-AID's place.

    Input ports: ``q``, ``v``, ``xi`` (3 each).
    Output ports: ``vhat`` (3), ``theta_hat`` (34, the fixed parameters in place) (both
    state only), ``dv`` = vhat - v (3).
    Continuous state: [vhat (3): NS-AID's observer (eq. 24) with theta held at the
    estimate, v_ekf (3): the EKF's v, following the model between updates].
    Discrete state: [theta without the fixed parameters (32 by default), P (35 x 35)
    row-major]. Every `sample_period` s an unrestricted update corrects v_ekf, theta and
    P with the measured v.
    """

    def __init__(self, theta_hat0, fixed_indices, alpha, sample_period, parameter_variance,
                 process_std_v, process_std_theta, measurement_std, vhat0=(0.0, 0.0, 0.0)):
        super().__init__()
        fixed_indices = self._declare_inputs(theta_hat0, fixed_indices)
        self._alpha = float(alpha)
        self._noise = (float(sample_period), float(process_std_v), float(process_std_theta),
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
        x = continuous_state_list(context)
        if not math.isfinite(sum(x)):
            raise EstimatorDiverged(f"EKF state is not finite at t = {context.get_time():.6g} s")
        q, v, xi = (input_list(self._q, context), input_list(self._v, context),
                    input_list(self._xi, context))
        theta = self._theta_hat(context).tolist()
        rates = (list(observer_acceleration(theta, self._alpha, q, v, xi, x[:3]))
                 + list(acceleration(theta, q, x[3:], xi)))
        derivatives.get_mutable_vector().SetFromVector(np.array(rates))

    def _update(self, context, state):
        d = context.get_discrete_state(self._estimate).CopyToVector()
        n = self._n
        x = context.get_continuous_state_vector().CopyToVector()
        v_post, theta, covariance = ekf_update(
            x[3:], d[:n], d[n:].reshape(n + 3, n + 3), self._q.Eval(context),
            self._v.Eval(context), self._xi.Eval(context), *self._fixed, *self._noise)
        if not (np.all(np.isfinite(theta)) and np.all(np.isfinite(v_post))):
            raise EstimatorDiverged(f"EKF estimate is not finite at t = {context.get_time():.6g} s")
        state.get_mutable_discrete_state(self._estimate).SetFromVector(
            np.concatenate([theta, covariance.ravel()]))
        x[3:] = v_post
        state.get_mutable_continuous_state().SetFromVector(x)
