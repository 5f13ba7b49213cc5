"""A joint state-parameter extended Kalman filter (a baseline for NS-AID), in plain numpy.

State x = [v (3), theta without the fixed parameters (32)]: the same scale fix as the RLS
baseline (`fdi_drake.rls`: m11 and, for the pitch row's own scale, m33), since
W theta = 0 only determines theta up to scale. Between
updates v follows the model vdot = f(theta, q, v, xi) (`uuv3dof.acceleration`, integrated
by the simulator) and theta is a random walk; every `period` s the covariance is carried
over the period with the first-order transition I + period A and v is measured.

The Jacobians: M(theta) vdot - (tau - C v - D v - G) = W_pa(vdot, v, q, xi) theta = 0
holds for every theta when vdot = f(theta, ...). Differentiating in theta, W_pa itself
depends on theta only through vdot, and d(W_pa theta)/d vdot = M(theta), so

    W_pa(f, v, q, xi) + M(theta) df/dtheta = 0   =>   df/dtheta = -M^-1 W_pa(f, v, q, xi)

and in v, with p = M v: d(ad(v) p)/dv = ad(v) M + [[0, 0, p2], [0, 0, -p1], [-p2, p1, 0]]
and d(D(v) v)/dv = D(v) + sum_i sign(v_i) (D_i v) e_i^T, df/dv = -M^-1 (sum of both).
"""

import numpy as np

from .rls import with_fixed
from .uuv3dof import acceleration, ad_se2, drag_matrix, mass_matrix, regressor


def acceleration_jacobians(theta, q, v, xi):
    """(vdot, df/dv (3 x 3), df/dtheta (3 x 34)) of vdot = f(theta, q, v, xi)."""
    theta, v = np.asarray(theta, dtype=float), np.asarray(v, dtype=float)
    vdot = np.array(acceleration(theta, q, v, xi))
    m = mass_matrix(theta)
    d_theta = -np.linalg.solve(m, regressor(vdot, v, q, xi))
    p = m @ v
    d_coriolis = ad_se2(v) @ m + np.array([[0.0, 0.0, p[1]], [0.0, 0.0, -p[0]],
                                           [-p[1], p[0], 0.0]])
    d_drag = drag_matrix(theta, v)
    for i in range(3):
        d11, d12, d13, d22, d23, d33 = theta[4 + 6 * i: 10 + 6 * i]
        d_i = np.array([[d11, d12, d13], [d12, d22, d23], [d13, d23, d33]])
        d_drag[:, i] += np.sign(v[i]) * (d_i @ v)
    d_v = -np.linalg.solve(m, d_coriolis + d_drag)
    return vdot, d_v, d_theta


def initial_covariance(num_free, parameter_variance, measurement_std):
    """P(0): v as uncertain as one measurement, each free parameter `parameter_variance`."""
    return np.diag(np.concatenate([np.square(measurement_std),
                                   np.full(num_free, float(parameter_variance))]))


def ekf_update(v_prior, theta_free, covariance, q, v_measured, xi, fixed_indices, fixed_values,
               period, process_std_v, process_std_theta, measurement_std):
    """One EKF step at a sample: covariance prediction over `period`, then the update with
    the measured v. `v_prior` is the model's v propagated from the last posterior.

    Returns (v_posterior, theta_free, covariance).
    """
    theta = with_fixed(theta_free, fixed_indices, fixed_values)
    _, d_v, d_theta = acceleration_jacobians(theta, q, v_prior, xi)
    n = 3 + len(theta_free)
    transition = np.eye(n)
    transition[:3, :3] += period * d_v
    transition[:3, 3:] = period * np.delete(d_theta, fixed_indices, axis=1)
    process = np.concatenate([np.full(3, process_std_v ** 2),
                              np.full(n - 3, process_std_theta ** 2)])
    p = transition @ covariance @ transition.T + np.diag(process)
    # H = [I 0]: the innovation covariance is P's v block plus the measurement noise.
    innovation_cov = p[:3, :3] + np.diag(np.square(measurement_std))
    gain = np.linalg.solve(innovation_cov, p[:3, :]).T
    x = np.concatenate([v_prior, theta_free]) + gain @ (np.asarray(v_measured) - v_prior)
    p = p - gain @ p[:3, :]
    return x[:3], x[3:], 0.5 * (p + p.T)
