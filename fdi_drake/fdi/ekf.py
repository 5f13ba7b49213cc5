"""A joint state-parameter extended Kalman filter (a baseline for NS-AID), in plain numpy.

State x = [v (nv), theta without the fixed parameters]: the same scale fix as the RLS
baseline (`fdi_drake.fdi.rls`: the model's `scale_indices`; 3-DOF: m11 and, for the pitch
row's own scale, m33), since
W theta = 0 only determines theta up to scale. Between
updates v follows the model vdot = f(theta, q, v, xi) (the model's `acceleration`, integrated
by the simulator) and theta is a random walk; every `period` s the covariance is carried
over the period with the first-order transition I + period A and v is measured.

The Jacobians: M(theta) vdot - (tau - C v - D v - G) = W_pa(vdot, v, q, xi) theta = 0
holds for every theta when vdot = f(theta, ...). Differentiating in theta, W_pa itself
depends on theta only through vdot, and d(W_pa theta)/d vdot = M(theta), so

    W_pa(f, v, q, xi) + M(theta) df/dtheta = 0   =>   df/dtheta = -M^-1 W_pa(f, v, q, xi)

and df/dv is the model's `acceleration_jacobian_v` (analytic for the 3-DOF, central
differences by default).
"""

import numpy as np

from .rls import with_fixed


def acceleration_jacobians(model, theta, q, v, xi):
    """(vdot, df/dv (nv x nv), df/dtheta (nv x p)) of vdot = f(theta, q, v, xi) for the
    `model` (a VehicleModel): df/dtheta from its regressor, df/dv its
    `acceleration_jacobian_v`."""
    theta, v = np.asarray(theta, dtype=float), np.asarray(v, dtype=float)
    vdot = np.array(model.acceleration(theta, q, v, xi))
    d_theta = -np.linalg.solve(model.mass_matrix(theta), model.regressor(vdot, v, q, xi))
    return vdot, model.acceleration_jacobian_v(theta, q, v, xi), d_theta


def parameter_scales(model, theta):
    """s_i, each parameter's natural size, for a covariance relative to it: |theta_i|
    where it is non-zero; for a zero entry the model's `natural_scales` (its block's size
    in the entry's dimension: a zero cross-inertia is sized as an inertia, not as a mass).
    A block that is zero throughout has no size: ValueError."""
    theta = np.asarray(theta, dtype=float)
    scales = np.where(theta != 0.0, np.abs(theta), model.natural_scales(theta))
    if np.isnan(scales).any():
        first = int(np.flatnonzero(np.isnan(scales))[0])
        raise ValueError(f"parameter {model.parameter_names[first]}'s block is all zero")
    return scales


def initial_covariance(num_free, parameter_variance, measurement_std):
    """P(0): v as uncertain as one measurement, each free parameter `parameter_variance`
    (one number, or one per free parameter)."""
    variance = np.broadcast_to(np.asarray(parameter_variance, dtype=float), (num_free,))
    return np.diag(np.concatenate([np.square(measurement_std), variance]))


def ekf_update(model, v_prior, theta_free, covariance, q, v_measured, xi, fixed_indices,
               fixed_values, period, process_std_v, process_std_theta, measurement_std):
    """One EKF step at a sample: covariance prediction over `period`, then the update with
    the measured v. `v_prior` is the model's v propagated from the last posterior;
    `process_std_theta` is one number or one per free parameter.

    Returns (v_posterior, theta_free, covariance).
    """
    theta = with_fixed(theta_free, fixed_indices, fixed_values)
    _, d_v, d_theta = acceleration_jacobians(model, theta, q, v_prior, xi)
    nv = model.nv
    n = nv + len(theta_free)
    transition = np.eye(n)
    transition[:nv, :nv] += period * d_v
    transition[:nv, nv:] = period * np.delete(d_theta, fixed_indices, axis=1)
    process = np.concatenate([np.full(nv, process_std_v ** 2),
                              np.broadcast_to(np.square(process_std_theta), (n - nv,))])
    p = transition @ covariance @ transition.T + np.diag(process)
    # H = [I 0]: the innovation covariance is P's v block plus the measurement noise.
    innovation_cov = p[:nv, :nv] + np.diag(np.square(measurement_std))
    gain = np.linalg.solve(innovation_cov, p[:nv, :]).T
    x = np.concatenate([v_prior, theta_free]) + gain @ (np.asarray(v_measured) - v_prior)
    p = p - gain @ p[:nv, :]
    return x[:nv], x[nv:], 0.5 * (p + p.T)
