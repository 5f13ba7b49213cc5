"""Compiled (numba) kernels of the 3-DOF UUV model and its NS-AID laws, written with
scalars: they run at every derivative evaluation. The laws are eqs. (24)-(30) re-derived
from the Lyapunov function (33) (notes, section 1; ``fdi_drake.fdi.nsaid``):

    M^ vhat_dot  = Ga(xi) th_a - ad(v) M^ v - W_pD(v) th_D - W_pG(q) th_G - alpha M^ dv
    th_M_dot     = gamma_M (W_pM(v)^T psi1 + W_pM(dv)^T psi2),  psi1 = ad(v)^T dv,
                                                               psi2 = vhat_dot + alpha dv
    th_Di_dot    = +gamma_Di (|v_i| W_sym(v))^T dv
    th_G_dot     = +gamma_G W_pG(q)^T dv
    th_a_dot     = -gamma_a Ga(xi)^T dv

with dv = vhat - v. The tests check them against the plain forms: ``dynamics``'
matrices of eq. (8) and the regressor, and `fdi_drake.models.base.reference_nsaid_rates`.
Arguments are float64 numpy arrays (e.g. the views
``port.EvalBasicVector(context).value()``); results are new float64 arrays.

``cache=True`` keeps the machine code in ``__pycache__``: only the first process on a
machine pays the compile time (a few seconds for all of them).
"""

import math

import numpy as np
from numba import njit

from ...fdi.nsaid import EstimatorDiverged
from .dynamics import SingularMassMatrix
from .parameters import GRAVITY


class SingularMassMatrixError(SingularMassMatrix):
    """SingularMassMatrix raised from compiled code with (m11, m12, m22, m33) as its
    args (numba cannot format the message); the message is `dynamics.acceleration`'s."""

    def __str__(self):
        if len(self.args) != 4:
            return super().__str__()
        return ("mass matrix is singular: m11=%.6g, m12=%.6g, m22=%.6g, m33=%.6g"
                % tuple(self.args))


@njit(cache=True)
def _generalized_force(theta, q, v, xi, v_relative):
    """tau - C(v) v - D(v_r) v_r - G(q), eqs. (8), (13), (17), (18), (22)."""
    m11, m12, m22 = theta[0], theta[1], theta[2]
    v1, v2, v3 = v[0], v[1], v[2]
    x1, x2, x3 = xi[0], xi[1], xi[2]
    s1, s2, s3 = x1 * abs(x1), x2 * abs(x2), x3 * abs(x3)
    # tau = A (xi |xi|), eq. (22)
    f1 = theta[25] * s1 + theta[26] * s2 + theta[27] * s3
    f2 = theta[28] * s1 + theta[29] * s2 + theta[30] * s3
    f3 = theta[31] * s1 + theta[32] * s2 + theta[33] * s3
    # C(v) v = ad(v) M v, eq. (13)
    p1 = m11 * v1 + m12 * v2
    p2 = m12 * v1 + m22 * v2
    f1 -= v3 * p2
    f2 += v3 * p1
    f3 -= v2 * p1 - v1 * p2
    # D(v_r) v_r = sum_i |v_r,i| D_i v_r, eq. (17)
    v1, v2, v3 = v_relative[0], v_relative[1], v_relative[2]
    w1, w2, w3 = abs(v1), abs(v2), abs(v3)
    e11 = w1 * theta[4] + w2 * theta[10] + w3 * theta[16]
    e12 = w1 * theta[5] + w2 * theta[11] + w3 * theta[17]
    e13 = w1 * theta[6] + w2 * theta[12] + w3 * theta[18]
    e22 = w1 * theta[7] + w2 * theta[13] + w3 * theta[19]
    e23 = w1 * theta[8] + w2 * theta[14] + w3 * theta[20]
    e33 = w1 * theta[9] + w2 * theta[15] + w3 * theta[21]
    f1 -= e11 * v1 + e12 * v2 + e13 * v3
    f2 -= e12 * v1 + e22 * v2 + e23 * v3
    f3 -= e13 * v1 + e23 * v2 + e33 * v3
    # G(q), eq. (18)
    s, c = math.sin(q[2]), math.cos(q[2])
    g = GRAVITY
    f1 += g * s * theta[22]
    f2 -= g * c * theta[22]
    f3 -= g * (c * theta[23] + s * theta[24])
    return f1, f2, f3


@njit(cache=True)
def _solve_mass_into(out, theta, f1, f2, f3):
    """out[:3] = M^-1 f for the block-diagonal M of eq. (10); raises on a singular M."""
    m11, m12, m22, m33 = theta[0], theta[1], theta[2], theta[3]
    det = m11 * m22 - m12 * m12
    scale = abs(m11 * m22) + m12 * m12
    if not (abs(det) > 1e-12 * scale and abs(m33) > 1e-12 * (abs(m11) + abs(m22))):
        raise SingularMassMatrixError(m11, m12, m22, m33)
    out[0] = (m22 * f1 - m12 * f2) / det
    out[1] = (m11 * f2 - m12 * f1) / det
    out[2] = f3 / m33


@njit(cache=True)
def acceleration(theta, q, v, xi, v_relative):
    """vdot = M^-1 (tau - C(v) v - D(v_r) v_r - G), eq. (8); pass v as `v_relative` for
    still water."""
    out = np.empty(3)
    f1, f2, f3 = _generalized_force(theta, q, v, xi, v_relative)
    _solve_mass_into(out, theta, f1, f2, f3)
    return out


@njit(cache=True)
def kinematics(q, v):
    """qdot: world-frame velocity R(q)^T (v1, v2) and pitch rate v3."""
    s, c = math.sin(q[2]), math.cos(q[2])
    out = np.empty(3)
    out[0] = c * v[0] + s * v[1]
    out[1] = -s * v[0] + c * v[1]
    out[2] = v[2]
    return out


@njit(cache=True)
def relative_velocity(q, v, current):
    """v - (R(q) c, 0), ``dynamics.relative_velocity``."""
    s, c = math.sin(q[2]), math.cos(q[2])
    out = np.empty(3)
    out[0] = v[0] - (c * current[0] - s * current[1])
    out[1] = v[1] - (s * current[0] + c * current[1])
    out[2] = v[2]
    return out


@njit(cache=True)
def plant_rates(theta, q, v, xi, v_relative):
    """[qdot, vdot] (6) of the plant: one call per evaluation."""
    out = np.empty(6)
    s, c = math.sin(q[2]), math.cos(q[2])
    out[0] = c * v[0] + s * v[1]
    out[1] = -s * v[0] + c * v[1]
    out[2] = v[2]
    f1, f2, f3 = _generalized_force(theta, q, v, xi, v_relative)
    _solve_mass_into(out[3:], theta, f1, f2, f3)
    return out


@njit(cache=True)
def plant_rates_in_current(theta, q, v, xi, current):
    """`plant_rates` with the drag on v relative to `current`, in one call (a returned
    array costs about 1 us to box: the relative velocity stays inside)."""
    return plant_rates(theta, q, v, xi, relative_velocity(q, v, current))


@njit(cache=True)
def _observer_acceleration_into(out, theta, alpha, q, v, xi, v_obs, v_relative):
    f1, f2, f3 = _generalized_force(theta, q, v, xi, v_relative)
    _solve_mass_into(out, theta, f1, f2, f3)
    out[0] = out[0] - alpha * (v_obs[0] - v[0])
    out[1] = out[1] - alpha * (v_obs[1] - v[1])
    out[2] = out[2] - alpha * (v_obs[2] - v[2])


@njit(cache=True)
def observer_acceleration(theta, alpha, q, v, xi, v_obs):
    """eq. (24) with theta held: M^-1 (force at the measured v) - alpha (v_obs - v)."""
    out = np.empty(3)
    _observer_acceleration_into(out, theta, alpha, q, v, xi, v_obs, v)
    return out


@njit(cache=True)
def observer_acceleration_water(theta, alpha, q, v, v_r, xi, v_obs):
    """`observer_acceleration` with the drag on a measured water-relative velocity v_r."""
    out = np.empty(3)
    _observer_acceleration_into(out, theta, alpha, q, v, xi, v_obs, v_r)
    return out


@njit(cache=True)
def nsaid_rates(gain_vector, q, v, xi, vhat, theta_hat):
    """(vhat_dot, theta_hat_dot) (3 + 34) of the NS-AID laws (module docstring);
    gain_vector = [alpha, gamma_M, gamma_D1, gamma_D2, gamma_D3, gamma_G, gamma_a]."""
    return _nsaid_rates(gain_vector, q, v, xi, vhat, theta_hat, v)


@njit(cache=True)
def nsaid_rates_water(gain_vector, q, v, v_r, xi, vhat, theta_hat):
    """`nsaid_rates` with the drag on a measured water-relative velocity v_r: the
    observer's force at (v, v_r), the drag laws (|v_r,i| W_sym(v_r))^T dv
    (``fdi_drake.models.base``, "Water-track velocity")."""
    return _nsaid_rates(gain_vector, q, v, xi, vhat, theta_hat, v_r)


@njit(cache=True)
def _nsaid_rates(gain_vector, q, v, xi, vhat, theta_hat, v_relative):
    """The laws with the drag on `v_relative` (v itself: the paper's)."""
    alpha, g_m = gain_vector[0], gain_vector[1]
    g_d1, g_d2, g_d3 = gain_vector[2], gain_vector[3], gain_vector[4]
    g_g, g_a = gain_vector[5], gain_vector[6]
    v1, v2, v3 = v[0], v[1], v[2]
    e1, e2, e3 = vhat[0] - v1, vhat[1] - v2, vhat[2] - v3  # dv, eq. (6)
    r = np.empty(37)
    _observer_acceleration_into(r, theta_hat, alpha, q, v, xi, vhat, v_relative)  # eq. (24)
    a1, a2, a3 = r[0], r[1], r[2]
    # Mass parameters, eq. (25) corrected (notes section 1).
    psi1_1, psi1_2 = -v3 * e2 + v2 * e3, v3 * e1 - v1 * e3
    psi2_1, psi2_2, psi2_3 = a1 + alpha * e1, a2 + alpha * e2, a3 + alpha * e3
    r[3] = g_m * (v1 * psi1_1 + e1 * psi2_1)
    r[4] = g_m * (v2 * psi1_1 + v1 * psi1_2 + e2 * psi2_1 + e1 * psi2_2)
    r[5] = g_m * (v2 * psi1_2 + e2 * psi2_2)
    r[6] = g_m * (e3 * psi2_3)
    # Drag, eqs. (26)-(28): (|v_i| W_sym(v))^T dv, v the velocity the drag acts on.
    v1, v2, v3 = v_relative[0], v_relative[1], v_relative[2]
    w1, w2, w3 = v1 * e1, v2 * e1 + v1 * e2, v3 * e1 + v1 * e3
    w4, w5, w6 = v2 * e2, v3 * e2 + v2 * e3, v3 * e3
    k1, k2, k3 = g_d1 * abs(v1), g_d2 * abs(v2), g_d3 * abs(v3)
    r[7], r[8], r[9], r[10], r[11], r[12] = k1 * w1, k1 * w2, k1 * w3, k1 * w4, k1 * w5, k1 * w6
    r[13], r[14], r[15], r[16], r[17], r[18] = (k2 * w1, k2 * w2, k2 * w3, k2 * w4, k2 * w5,
                                                k2 * w6)
    r[19], r[20], r[21], r[22], r[23], r[24] = (k3 * w1, k3 * w2, k3 * w3, k3 * w4, k3 * w5,
                                                k3 * w6)
    # Gravity/buoyancy, eq. (29) with the sign of notes section 1.
    s, c = math.sin(q[2]), math.cos(q[2])
    gg = g_g * GRAVITY
    r[25], r[26], r[27] = gg * (c * e2 - s * e1), gg * c * e3, gg * s * e3
    # Actuators, eq. (30): -gamma_a Ga(xi)^T dv.
    x1, x2, x3 = xi[0], xi[1], xi[2]
    s1, s2, s3 = x1 * abs(x1), x2 * abs(x2), x3 * abs(x3)
    ka1, ka2, ka3 = -g_a * e1, -g_a * e2, -g_a * e3
    r[28], r[29], r[30] = ka1 * s1, ka1 * s2, ka1 * s3
    r[31], r[32], r[33] = ka2 * s1, ka2 * s2, ka2 * s3
    r[34], r[35], r[36] = ka3 * s1, ka3 * s2, ka3 * s3
    return r


@njit(cache=True)
def nsaid_state_rates(gain_vector, q, v, xi, state):
    """`nsaid_rates` on the NS-AID state [vhat, theta_hat] (3 + 34), after checking it is
    finite (a NaN theta_hat would otherwise surface as a singular mass matrix)."""
    if not math.isfinite(state.sum()):
        raise EstimatorDiverged("NS-AID state is not finite")
    return nsaid_rates(gain_vector, q, v, xi, state[:3], state[3:])


@njit(cache=True)
def nsaid_state_rates_water(gain_vector, q, v, v_r, xi, state):
    """`nsaid_state_rates` with the drag on a measured water-relative velocity v_r."""
    if not math.isfinite(state.sum()):
        raise EstimatorDiverged("NS-AID state is not finite")
    return nsaid_rates_water(gain_vector, q, v, v_r, xi, state[:3], state[3:])
