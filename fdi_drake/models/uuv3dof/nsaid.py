"""The 3-DOF model's NS-AID laws and nominal-model observer, written with scalars (they
run at every derivative evaluation): ``fdi_drake.fdi.nsaid`` (the module docstring) has the
laws, eqs. (24)-(30) re-derived from the Lyapunov function (33) (notes, section 1):

    M^ vhat_dot  = Ga(xi) th_a - ad(v) M^ v - W_pD(v) th_D - W_pG(q) th_G - alpha M^ dv
    th_M_dot     = gamma_M (W_pM(v)^T psi1 + W_pM(dv)^T psi2),  psi1 = ad(v)^T dv,
                                                               psi2 = vhat_dot + alpha dv
    th_Di_dot    = +gamma_Di (|v_i| W_sym(v))^T dv
    th_G_dot     = +gamma_G W_pG(q)^T dv
    th_a_dot     = -gamma_a Ga(xi)^T dv

with dv = vhat - v; `fdi_drake.models.base.reference_nsaid_rates` is the same from the
regressor's structure, and the tests check the two agree.
"""

import math

from .dynamics import generalized_force, solve_mass
from .parameters import GRAVITY, INDEX


#: Parameters that are >= 0 for any vehicle: the diagonals of M and of each D_i.
NON_NEGATIVE = tuple(INDEX[name] for name in (
    "m11", "m22", "m33", *(f"d{i}_{e}" for i in (1, 2, 3) for e in ("11", "22", "33"))))



def observer_acceleration(theta, alpha, q, v, xi, v_obs):
    """d/dt of an observer velocity under parameters theta: eq. (24) with theta held fixed.

    M vobs_dot = tau - C v - D v - G - alpha M (vobs - v), everything evaluated at the
    measured v, so the observer equals v exactly while theta is the plant's.
    """
    a1, a2, a3 = solve_mass(theta, *generalized_force(theta, q, v, xi))
    return (a1 - alpha * (v_obs[0] - v[0]),
            a2 - alpha * (v_obs[1] - v[1]),
            a3 - alpha * (v_obs[2] - v[2]))


def nsaid_derivatives(gains, q, v, xi, vhat, theta_hat):
    """(vhat_dot, theta_hat_dot) of the NS-AID as a list of 3 + 34 floats."""
    alpha, g_m, g_d1, g_d2, g_d3, g_g, g_a = gains
    v1, v2, v3 = v
    e1, e2, e3 = vhat[0] - v1, vhat[1] - v2, vhat[2] - v3  # dv, eq. (6)
    a1, a2, a3 = observer_acceleration(theta_hat, alpha, q, v, xi, vhat)  # eq. (24)

    # Mass parameters, eq. (25) corrected: W_pM(a)^T b = [a1 b1, a2 b1 + a1 b2, a2 b2, a3 b3].
    psi1_1, psi1_2 = -v3 * e2 + v2 * e3, v3 * e1 - v1 * e3  # ad(v)^T dv; third entry is 0
    psi2_1, psi2_2, psi2_3 = a1 + alpha * e1, a2 + alpha * e2, a3 + alpha * e3
    rates = [
        a1, a2, a3,
        g_m * (v1 * psi1_1 + e1 * psi2_1),
        g_m * (v2 * psi1_1 + v1 * psi1_2 + e2 * psi2_1 + e1 * psi2_2),
        g_m * (v2 * psi1_2 + e2 * psi2_2),
        g_m * (e3 * psi2_3),
    ]
    # Drag, eqs. (26)-(28): (|v_i| W_sym(v))^T dv, W_sym(v)^T dv listed once.
    w1, w2, w3 = v1 * e1, v2 * e1 + v1 * e2, v3 * e1 + v1 * e3
    w4, w5, w6 = v2 * e2, v3 * e2 + v2 * e3, v3 * e3
    k1, k2, k3 = g_d1 * abs(v1), g_d2 * abs(v2), g_d3 * abs(v3)
    # Gravity/buoyancy, eq. (29) with the sign of notes section 1.
    s, c = math.sin(q[2]), math.cos(q[2])
    gg = g_g * GRAVITY
    # Actuators, eq. (30): Ga(xi)^T dv = outer(dv, xi|xi|) row by row.
    x1, x2, x3 = xi
    s1, s2, s3 = x1 * abs(x1), x2 * abs(x2), x3 * abs(x3)
    ka1, ka2, ka3 = -g_a * e1, -g_a * e2, -g_a * e3
    rates += [
        k1 * w1, k1 * w2, k1 * w3, k1 * w4, k1 * w5, k1 * w6,
        k2 * w1, k2 * w2, k2 * w3, k2 * w4, k2 * w5, k2 * w6,
        k3 * w1, k3 * w2, k3 * w3, k3 * w4, k3 * w5, k3 * w6,
        gg * (c * e2 - s * e1), gg * c * e3, gg * s * e3,
        ka1 * s1, ka1 * s2, ka1 * s3, ka2 * s1, ka2 * s2, ka2 * s3, ka3 * s1, ka3 * s2, ka3 * s3,
    ]
    return rates
