"""Compiled (numba) kernels of the BlueROV2 Heavy: the plant's acceleration, the
kinematics and the NS-AID rates, written with scalars and small loops.

Every argument is a float64 numpy array; theta has the 85 entries of `parameters`.
No `@` or np.linalg: numba maps those to SciPy's BLAS/LAPACK, which is not a dependency
(and loops are faster at 6x6 anyway).
The readable numpy form of the same model is `structure`; tests check they agree.
"""

import math

import numpy as np
from numba import njit

from ..compiled_linalg import matvec
from .parameters import THRUST_COEFFICIENTS as _THRUST

# theta offsets (parameters.SLICE_*). numba freezes these globals at compile time, and its
# cache is keyed on this file: clear __pycache__ if parameters.py's values ever change.
_DL, _DQ, _G, _A = 21, 27, 33, 37


class SingularMassMatrix(ArithmeticError):
    """The (estimated) mass matrix has no inverse."""


@njit(cache=True)
def thrust(xi):
    """T200 thrust F(xi_j) (N) per thruster, the command clipped to [-1, 1]."""
    out = np.empty(xi.shape[0])
    for j in range(xi.shape[0]):
        x = min(1.0, max(-1.0, xi[j]))
        x2 = x * x
        out[j] = x * (_THRUST[0] + x2 * (_THRUST[1] + x2 * (_THRUST[2] + x2 * (
            _THRUST[3] + x2 * _THRUST[4]))))
    return out


@njit(cache=True)
def unit_quaternion(q):
    """(w, x, y, z) of q[3:7], normalised (noise and integration leave it slightly off)."""
    w, x, y, z = q[3], q[4], q[5], q[6]
    n = math.sqrt(w * w + x * x + y * y + z * z)
    return w / n, x / n, y / n, z / n


@njit(cache=True)
def rotation(q):
    """R (body to world) from q's quaternion."""
    w, x, y, z = unit_quaternion(q)
    r = np.empty((3, 3))
    r[0, 0] = 1 - 2 * (y * y + z * z)
    r[0, 1] = 2 * (x * y - w * z)
    r[0, 2] = 2 * (x * z + w * y)
    r[1, 0] = 2 * (x * y + w * z)
    r[1, 1] = 1 - 2 * (x * x + z * z)
    r[1, 2] = 2 * (y * z - w * x)
    r[2, 0] = 2 * (x * z - w * y)
    r[2, 1] = 2 * (y * z + w * x)
    r[2, 2] = 1 - 2 * (x * x + y * y)
    return r


@njit(cache=True)
def down_in_body(q):
    """k = R^T e_z, the world's down direction in the body frame."""
    w, x, y, z = unit_quaternion(q)
    return np.array([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])


@njit(cache=True)
def mass_matrix(theta):
    m = np.empty((6, 6))
    k = 0
    for i in range(6):
        for j in range(i, 6):
            m[i, j] = theta[k]
            m[j, i] = theta[k]
            k += 1
    return m


@njit(cache=True)
def solve(a, b):
    """a^-1 b for a 6x6 a: Gaussian elimination with partial pivoting (no LAPACK here)."""
    n = b.shape[0]
    a = a.copy()
    x = b.copy()
    scale = 0.0
    for i in range(n):
        scale = max(scale, abs(a[i, i]))
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if not abs(a[p, c]) > 1e-12 * scale:
            raise SingularMassMatrix("mass matrix is singular")
        if p != c:
            for k in range(n):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            x[c], x[p] = x[p], x[c]
        for r in range(c + 1, n):
            f = a[r, c] / a[c, c]
            for k in range(c, n):
                a[r, k] -= f * a[c, k]
            x[r] -= f * x[c]
    for c in range(n - 1, -1, -1):
        s = x[c]
        for k in range(c + 1, n):
            s -= a[c, k] * x[k]
        x[c] = s / a[c, c]
    return x


@njit(cache=True)
def generalized_force(theta, q, v, xi, v_relative):
    """A f(xi) - C(nu) nu - D(nu_r) nu_r - g(R): the right-hand side of M nu_dot = ..."""
    m = mass_matrix(theta)
    p = matvec(m, v)                            # (P, H) = M nu
    f = np.zeros(6)
    # C(nu) nu = (omega x P, omega x H + v_lin x P)
    wx, wy, wz = v[3], v[4], v[5]
    ux, uy, uz = v[0], v[1], v[2]
    f[0] -= wy * p[2] - wz * p[1]
    f[1] -= wz * p[0] - wx * p[2]
    f[2] -= wx * p[1] - wy * p[0]
    f[3] -= wy * p[5] - wz * p[4] + uy * p[2] - uz * p[1]
    f[4] -= wz * p[3] - wx * p[5] + uz * p[0] - ux * p[2]
    f[5] -= wx * p[4] - wy * p[3] + ux * p[1] - uy * p[0]
    # D(nu_r) nu_r, diagonal linear and quadratic
    for i in range(6):
        vr = v_relative[i]
        f[i] -= (theta[_DL + i] + theta[_DQ + i] * abs(vr)) * vr
    # g(R) = -((W - B) k, c x k)
    k = down_in_body(q)
    wb, cx, cy, cz = theta[_G], theta[_G + 1], theta[_G + 2], theta[_G + 3]
    f[0] += wb * k[0]
    f[1] += wb * k[1]
    f[2] += wb * k[2]
    f[3] += cy * k[2] - cz * k[1]
    f[4] += cz * k[0] - cx * k[2]
    f[5] += cx * k[1] - cy * k[0]
    # A f(xi)
    t = thrust(xi)
    for i in range(6):
        s = 0.0
        for j in range(8):
            s += theta[_A + 8 * i + j] * t[j]
        f[i] += s
    return f


@njit(cache=True)
def acceleration(theta, q, v, xi, v_relative):
    """nu_dot = M^-1 (A f(xi) - C(nu) nu - D(nu_r) nu_r - g(R))."""
    return solve(mass_matrix(theta), generalized_force(theta, q, v, xi, v_relative))


@njit(cache=True)
def kinematics(q, v):
    """qdot: p_dot = R v_lin, quaternion_dot = 1/2 quaternion (x) (0, omega)."""
    r = rotation(q)
    out = np.empty(7)
    out[0:3] = matvec(r, v[0:3])
    w, x, y, z = q[3], q[4], q[5], q[6]        # the state's own (drift is normalised away)
    p_, q_, r_ = v[3], v[4], v[5]
    out[3] = 0.5 * (-x * p_ - y * q_ - z * r_)
    out[4] = 0.5 * (w * p_ + y * r_ - z * q_)
    out[5] = 0.5 * (w * q_ + z * p_ - x * r_)
    out[6] = 0.5 * (w * r_ + x * q_ - y * p_)
    return out


@njit(cache=True)
def relative_velocity(q, v, current):
    """nu - (R^T current, 0): the body velocity relative to the water."""
    r = rotation(q)
    out = v.copy()
    out[0:3] -= matvec(r.T, current)
    return out


@njit(cache=True)
def observer_acceleration(theta, alpha, q, v, xi, v_obs):
    """eq. (24) with theta held: M^-1 (force under theta at the measured v) - alpha (v_obs - v)."""
    return acceleration(theta, q, v, xi, v) - alpha * (v_obs - v)


@njit(cache=True)
def observer_acceleration_water(theta, alpha, q, v, v_r, xi, v_obs):
    """`observer_acceleration` with the drag on a measured water-relative velocity v_r."""
    return acceleration(theta, q, v, xi, v_r) - alpha * (v_obs - v)


@njit(cache=True)
def nsaid_compensated_rates(gains, weights, q, v, xi, vhat, theta_hat, noise_std):
    """`nsaid_rates` less their mean bias under noise of std `noise_std` (6) in the
    measured v: fdi_drake.fdi.nsaid.noise_compensated_rates, compiled."""
    rates = nsaid_rates(gains, weights, q, v, xi, vhat, theta_hat)
    correction = np.zeros_like(rates)   # summed in the generic form's order
    for i in range(6):
        if noise_std[i] > 0.0:
            up, down = v.copy(), v.copy()
            up[i] += noise_std[i]
            down[i] -= noise_std[i]
            correction += (nsaid_rates(gains, weights, q, up, xi, vhat, theta_hat)
                           + nsaid_rates(gains, weights, q, down, xi, vhat, theta_hat)
                           - 2.0 * rates)
    return rates - 0.5 * correction


@njit(cache=True)
def nsaid_compensated_rates_water(gains, weights, q, v, v_r, xi, vhat, theta_hat, noise_std):
    """`nsaid_rates_water` less their mean bias under independent noise of std
    `noise_std` (6) in both the measured v and v_r (``fdi_drake.models.base``,
    `nsaid_compensated_state_rates_water`), compiled."""
    rates = nsaid_rates_water(gains, weights, q, v, v_r, xi, vhat, theta_hat)
    correction = np.zeros_like(rates)
    for i in range(6):
        if noise_std[i] > 0.0:
            up, down = v.copy(), v.copy()
            up[i] += noise_std[i]
            down[i] -= noise_std[i]
            correction += (nsaid_rates_water(gains, weights, q, up, v_r, xi, vhat, theta_hat)
                           + nsaid_rates_water(gains, weights, q, down, v_r, xi, vhat,
                                               theta_hat)
                           - 2.0 * rates)
            up, down = v_r.copy(), v_r.copy()
            up[i] += noise_std[i]
            down[i] -= noise_std[i]
            correction += (nsaid_rates_water(gains, weights, q, v, up, xi, vhat, theta_hat)
                           + nsaid_rates_water(gains, weights, q, v, down, xi, vhat,
                                               theta_hat)
                           - 2.0 * rates)
    return rates - 0.5 * correction


@njit(cache=True)
def nsaid_rates(gains, weights, q, v, xi, vhat, theta_hat):
    """(vhat_dot, theta_hat_dot) (6 + 85) of the NS-AID laws (`model` docstring).

    gains = [alpha, gamma_M, gamma_Dl, gamma_Dq, gamma_G, gamma_a]; weights (85) the fixed
    per-parameter factors on them (parameters.GAIN_WEIGHTS).
    """
    return _nsaid_rates(gains, weights, q, v, xi, vhat, theta_hat, v)


@njit(cache=True)
def nsaid_rates_water(gains, weights, q, v, v_r, xi, vhat, theta_hat):
    """`nsaid_rates` with the drag on a measured water-relative velocity v_r: the
    observer's force at (v, v_r), the drag laws on v_r (``fdi_drake.models.base``,
    "Water-track velocity")."""
    return _nsaid_rates(gains, weights, q, v, xi, vhat, theta_hat, v_r)


@njit(cache=True)
def _nsaid_rates(gains, weights, q, v, xi, vhat, theta_hat, v_relative):
    """The laws with the drag on `v_relative` (v itself: the paper's)."""
    alpha = gains[0]
    dv = vhat - v
    psi2 = acceleration(theta_hat, q, v, xi, v_relative)    # = vhat_dot + alpha dv
    out = np.empty(6 + 85)
    out[0:6] = psi2 - alpha * dv
    # psi1 = A(nu)^T dv = (dv_lin x omega + dv_ang x v_lin, dv_ang x omega)
    wx, wy, wz = v[3], v[4], v[5]
    ux, uy, uz = v[0], v[1], v[2]
    psi1 = np.empty(6)
    psi1[0] = dv[1] * wz - dv[2] * wy + dv[4] * uz - dv[5] * uy
    psi1[1] = dv[2] * wx - dv[0] * wz + dv[5] * ux - dv[3] * uz
    psi1[2] = dv[0] * wy - dv[1] * wx + dv[3] * uy - dv[4] * ux
    psi1[3] = dv[4] * wz - dv[5] * wy
    psi1[4] = dv[5] * wx - dv[3] * wz
    psi1[5] = dv[3] * wy - dv[4] * wx
    # theta_M: w_mass(v)^T psi1 + w_mass(dv)^T psi2, w_mass(a)[:, (i, j)] = a_j e_i + a_i e_j
    g = gains[1]
    k = 6
    for i in range(6):
        for j in range(i, 6):
            s = psi1[i] * v[j] + dv[j] * psi2[i]
            if j != i:
                s += psi1[j] * v[i] + dv[i] * psi2[j]
            out[k] = g * s
            k += 1
    for i in range(6):
        vr = v_relative[i]
        out[6 + _DL + i] = gains[2] * vr * dv[i]
        out[6 + _DQ + i] = gains[3] * abs(vr) * vr * dv[i]
    # restoring: W_g = [[-k, 0], [0, S(k)]], so W_g^T dv = (-k . dv_lin, dv_ang x k)
    kd = down_in_body(q)
    gg = gains[4]
    out[6 + _G] = -gg * (kd[0] * dv[0] + kd[1] * dv[1] + kd[2] * dv[2])
    out[6 + _G + 1] = gg * (dv[4] * kd[2] - dv[5] * kd[1])
    out[6 + _G + 2] = gg * (dv[5] * kd[0] - dv[3] * kd[2])
    out[6 + _G + 3] = gg * (dv[3] * kd[1] - dv[4] * kd[0])
    # actuators: -G_a(xi)^T dv, entry (i, j) = -dv_i f_j
    t = thrust(xi)
    ga = gains[5]
    for i in range(6):
        for j in range(8):
            out[6 + _A + 8 * i + j] = -ga * dv[i] * t[j]
    for i in range(85):
        out[6 + i] *= weights[i]
    return out


def bound_kernels(weights):
    """The compiled laws with the model's fixed gain weights bound (`CompiledKernels`:
    what compiled code composing them calls, ``models.asymmetric``). Closures: compiled
    on first use in each process (numba cannot cache them)."""
    from ..base import CompiledKernels

    weights = np.ascontiguousarray(weights, dtype=np.float64)

    @njit
    def laws(gains, q, v, v_r, xi, vhat, theta_hat):
        return nsaid_rates_water(gains, weights, q, v, v_r, xi, vhat, theta_hat)

    @njit
    def compensated(gains, q, v, xi, vhat, theta_hat, noise_std):
        return nsaid_compensated_rates(gains, weights, q, v, xi, vhat, theta_hat, noise_std)

    @njit
    def compensated_water(gains, q, v, v_r, xi, vhat, theta_hat, noise_std):
        return nsaid_compensated_rates_water(gains, weights, q, v, v_r, xi, vhat, theta_hat,
                                             noise_std)

    return CompiledKernels(laws=laws, acceleration=acceleration, compensated=compensated,
                           compensated_water=compensated_water)
