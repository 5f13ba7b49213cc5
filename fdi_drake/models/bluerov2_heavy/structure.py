"""The BlueROV2 Heavy's regressor, in readable numpy (the reference the kernels are
checked against; MODELS-6DOF.md for the model).

    M nu_dot + C(nu) nu + D(nu) nu + g(R) = A f(xi),   C(nu) nu = A(nu) M nu
    W_pa theta_pa = [w_mass(nu_dot) + A(nu) w_mass(nu), W_dl, W_dq, W_g, -G_a(xi)] theta_pa = 0
"""

import numpy as np

from ..rigid_body import skew, symmetric_mass_columns
from . import parameters as P


def w_mass(a):
    """(6, 21): M a = w_mass(a) theta_M; column (i, j) is a_j e_i + a_i e_j (a_i e_i if i = j)."""
    return symmetric_mass_columns(a, P.MASS_ENTRIES)


def coriolis_operator(v):
    """A(nu) = [[S(omega), 0], [S(v_lin), S(omega)]]: C(nu) nu = A(nu) M nu."""
    a = np.zeros((6, 6))
    a[:3, :3] = a[3:, 3:] = skew(v[3:])
    a[3:, :3] = skew(v[:3])
    return a


def quaternion_rotation(quaternion):
    """R (body to world) of a (w, x, y, z) quaternion, normalised first."""
    w, x, y, z = np.asarray(quaternion, float) / np.linalg.norm(quaternion)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def thrust(xi):
    """T200 thrust F(xi) (N), xi clipped to [-1, 1]."""
    x = np.clip(np.asarray(xi, float), -1.0, 1.0)
    return sum(c * x ** (2 * n + 1) for n, c in enumerate(P.THRUST_COEFFICIENTS))


def w_restoring(q):
    """(6, 4): g(R) = W_g theta_G = -((W - B) k, c x k), k = R^T e_z."""
    k = quaternion_rotation(q[3:7]).T @ np.array([0.0, 0.0, 1.0])
    w = np.zeros((6, 4))
    w[:3, 0] = -k
    w[3:, 1:] = skew(k)             # -(c x k) = k x c
    return w


def g_actuator(xi):
    """G_a(xi) (6, 48): A f(xi) = G_a(xi) theta_a with theta_a = A row by row."""
    return np.kron(np.eye(6), thrust(xi))


def w_other(v, q, xi):
    """(6, 64): [W_dl(v), W_dq(v), W_g(q), -G_a(xi)]."""
    v = np.asarray(v, float)
    return np.hstack([np.diag(v), np.diag(np.abs(v) * v), w_restoring(q), -g_actuator(xi)])


def mass_matrix(theta):
    m = np.zeros((6, 6))
    for k, (i, j) in enumerate(P.MASS_ENTRIES):
        m[i, j] = m[j, i] = theta[k]
    return m


def actuator_matrix(theta):
    return np.asarray(theta[P.SLICE_A], float).reshape(6, 8)


def direct_form_residual(theta, vdot, v, q, xi, v_relative=None):
    """M nu_dot + C(nu) nu + D(nu_r) nu_r + g(R) - A f(xi), written with the vectors of
    MODELS-6DOF.md (cross products, not the regressor); nu_r = v in still water."""
    theta, vdot, v, q = (np.asarray(a, float) for a in (theta, vdot, v, q))
    v_r = v if v_relative is None else np.asarray(v_relative, float)
    m = mass_matrix(theta)
    p, h = (m @ v)[:3], (m @ v)[3:]
    coriolis = np.concatenate([np.cross(v[3:], p), np.cross(v[3:], h) + np.cross(v[:3], p)])
    drag = theta[P.SLICE_DL] * v_r + theta[P.SLICE_DQ] * np.abs(v_r) * v_r
    k = quaternion_rotation(q[3:7]).T @ np.array([0.0, 0.0, 1.0])
    net_weight, c = theta[P.SLICE_G][0], theta[P.SLICE_G][1:]
    restoring = -np.concatenate([net_weight * k, np.cross(c, k)])
    return m @ vdot + coriolis + drag + restoring - actuator_matrix(theta) @ thrust(xi)
