"""The REMUS 100's regressor and NS-AID laws compiled with numba: `structure`'s columns
written with scalars, one call per derivative evaluation (tests check them against
`structure` and ``base.reference_nsaid_rates``).

Every form takes both velocities: `v` (over ground, what the observer tracks) and `v_r`
(through the water); in still water v_r = v. M is solved in closed form: its entries
couple only (u, q) through m15 and (v, p) through m24.
"""

import math

import numba
import numpy as np

from ..compiled_linalg import matvec, tmatvec
from . import parameters as P

_N_MASS = len(P.MASS_ENTRIES)
_D, _G, _A = P.SLICE_DRAG.start, P.SLICE_G.start, P.SLICE_ACT.start
_NP = len(P.PARAMETER_NAMES)
_DX = P.LENGTH / P.CROSS_FLOW_STRIPS
_STRIPS = -P.LENGTH / 2 + _DX * (np.arange(P.CROSS_FLOW_STRIPS) + 0.5)
_FIN, _RPM = P.FIN_LIMIT, P.RPM_LIMIT
_BLOCK = np.array([0] * _N_MASS + [1] * (_G - _D) + [2] * (_A - _G) + [3] * (_NP - _A))


@numba.njit(cache=True)
def _w_mass(a, out):
    """out (6, 8) = structure.w_mass(a): diagonal, then (0, 4) and (1, 3)."""
    out[:] = 0.0
    for k in range(6):
        out[k, k] = a[k]
    out[0, 6], out[4, 6] = a[4], a[0]
    out[1, 7], out[3, 7] = a[3], a[1]


@numba.njit(cache=True)
def _mass_columns(v, v_r, out):
    """w_mass(omega x (v - v_r), 0) + A(v_r) w_mass(v_r) (the model's
    coriolis_columns_water; A with only the roll row of S(v_r's linear part))."""
    p, q, r = v[3], v[4], v[5]
    c0, c1, c2 = v[0] - v_r[0], v[1] - v_r[1], v[2] - v_r[2]
    rate = np.array([q * c2 - r * c1, r * c0 - p * c2, p * c1 - q * c0, 0.0, 0.0, 0.0])
    _w_mass(rate, out)
    w = np.empty((6, _N_MASS))
    _w_mass(v_r, w)
    wp, wq, wr = v_r[3], v_r[4], v_r[5]
    for k in range(_N_MASS):
        x0, x1, x2, x3, x4, x5 = w[0, k], w[1, k], w[2, k], w[3, k], w[4, k], w[5, k]
        out[0, k] += wq * x2 - wr * x1
        out[1, k] += wr * x0 - wp * x2
        out[2, k] += wp * x1 - wq * x0
        out[3, k] += wq * x5 - wr * x4 + (v_r[1] * x2 - v_r[2] * x1)
        out[4, k] += wr * x3 - wp * x5
        out[5, k] += wp * x4 - wq * x3


@numba.njit(cache=True)
def _w_other(v_r, q, xi, ground_speed, out):
    """out (6, 19) = structure.w_other(v_r, q, xi, ground_speed)."""
    out[:] = 0.0
    u, sway, w, r = v_r[0], v_r[1], v_r[2], v_r[5]
    speed2 = u * u + sway * sway + w * w
    alpha = math.atan2(w, u)
    ca, sa = math.cos(alpha), math.sin(alpha)
    out[2, 0], out[3, 1], out[4, 2], out[5, 3] = w, v_r[3], v_r[4], r
    out[0, 4], out[2, 4] = speed2 * ca, speed2 * sa
    out[0, 5], out[2, 5] = -speed2 * alpha * sa, speed2 * alpha * ca
    force = 0.0
    moment = 0.0
    for x in _STRIPS:
        flow = sway + x * r
        cross = abs(flow) * flow * _DX
        force += cross
        moment += x * cross
    out[1, 6], out[5, 6] = force, moment
    phi, theta = q[3], q[4]
    k0, k1, k2 = -math.sin(theta), math.cos(theta) * math.sin(phi), math.cos(theta) * math.cos(phi)
    g = _G - _D
    out[0, g], out[1, g], out[2, g] = -k0, -k1, -k2
    # k x c: rows 3-5 of the moment's columns are S(k)
    out[3, g + 2], out[3, g + 3] = -k2, k1
    out[4, g + 1], out[4, g + 3] = k2, -k0
    out[5, g + 1], out[5, g + 2] = -k1, k0
    rudder = min(max(xi[0], -_FIN), _FIN)
    stern = min(max(xi[1], -_FIN), _FIN)
    n = min(max(xi[2], 0.0), _RPM) / 60.0
    horizontal2, vertical2 = u * u + sway * sway, u * u + w * w
    a = _A - _D
    out[0, a], out[1, a] = -horizontal2 * rudder * rudder, -horizontal2 * rudder
    out[5, a + 1] = -horizontal2 * rudder
    out[0, a + 2], out[2, a + 2] = -vertical2 * stern * stern, -vertical2 * stern
    out[4, a + 3] = -vertical2 * stern
    spin = abs(n) * n
    advance = ground_speed * abs(n) if n > 0 else 0.0
    out[0, a + 4], out[0, a + 5], out[3, a + 6], out[3, a + 7] = -spin, -advance, -spin, -advance


@numba.njit(cache=True)
def _solve_mass(theta, b):
    """M(theta)^-1 b; NaN where M is not positive definite (the estimator then stops:
    its state check)."""
    m11, m22, m33, m44, m55, m66, m15, m24 = theta[0:8]
    out = np.empty(6)
    d1, d2 = m11 * m55 - m15 * m15, m22 * m44 - m24 * m24
    if not (m11 > 0 and m22 > 0 and m33 > 0 and m66 > 0 and d1 > 0 and d2 > 0):
        out[:] = np.nan
        return out
    out[0] = (m55 * b[0] - m15 * b[4]) / d1
    out[4] = (m11 * b[4] - m15 * b[0]) / d1
    out[1] = (m44 * b[1] - m24 * b[3]) / d2
    out[3] = (m22 * b[3] - m24 * b[1]) / d2
    out[2] = b[2] / m33
    out[5] = b[5] / m66
    return out


@numba.njit(cache=True)
def _ground_speed(v):
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


@numba.njit(cache=True)
def acceleration(theta, q, v, xi, v_r):
    """vdot of the vehicle at theta (the model's `acceleration` with `v_relative` v_r)."""
    wm = np.empty((6, _N_MASS))
    wo = np.empty((6, _NP - _D))
    _mass_columns(v, v_r, wm)
    _w_other(v_r, q, xi, _ground_speed(v), wo)
    force = -(matvec(wm, theta[:_D]) + matvec(wo, theta[_D:]))
    return _solve_mass(theta, force)


@numba.njit(cache=True)
def observer_acceleration(theta, alpha, q, v, v_r, xi, v_obs):
    """eq. (24) with theta held, the drag on v_r: `acceleration` - alpha (v_obs - v)
    (the base class's `observer_acceleration_water`, in one compiled call)."""
    out = acceleration(theta, q, v, xi, v_r)
    for i in range(6):
        out[i] -= alpha * (v_obs[i] - v[i])
    return out


@numba.njit(cache=True)
def laws(gains, weights, q, v, v_r, xi, vhat, theta):
    """[vhat_dot, theta_dot] (6 + 27): ``base.reference_nsaid_rates`` with v_r."""
    wm = np.empty((6, _N_MASS))
    wo = np.empty((6, _NP - _D))
    _mass_columns(v, v_r, wm)
    _w_other(v_r, q, xi, _ground_speed(v), wo)
    alpha = gains[0]
    dv = vhat - v
    psi2 = _solve_mass(theta, -(matvec(wm, theta[:_D]) + matvec(wo, theta[_D:])))
    out = np.empty(6 + _NP)
    out[:6] = psi2 - alpha * dv
    wd = np.empty((6, _N_MASS))
    _w_mass(dv, wd)
    out[6:6 + _D] = tmatvec(wm, dv) + tmatvec(wd, psi2)
    out[6 + _D:] = tmatvec(wo, dv)
    for i in range(_NP):
        out[6 + i] *= gains[1 + _BLOCK[i]] * weights[i]
    return out


@numba.njit(cache=True)
def compensated_laws(gains, weights, q, v, v_r, xi, vhat, theta, noise_std, water):
    """`laws` with the mean bias of noise of std `noise_std` (6) removed
    (``fdi.nsaid.noise_compensated_rates``): with a measured water track (`water`) in v
    and in v_r, independent noise, no cross term; else one noise in both (still water,
    v_r is v, or v_r from a fitted current: ``fdi.current_fit``)."""
    base = laws(gains, weights, q, v, v_r, xi, vhat, theta)
    correction = np.zeros_like(base)
    for i in range(6):
        sigma = noise_std[i]
        if sigma > 0.0:
            for sign in (1.0, -1.0):
                shifted = v.copy()
                shifted[i] += sign * sigma
                along = v_r.copy()
                along[i] += sign * sigma
                correction += laws(gains, weights, q, shifted, v_r if water else along, xi,
                                   vhat, theta) - base
                if water:
                    shifted_r = v_r.copy()
                    shifted_r[i] += sign * sigma
                    correction += laws(gains, weights, q, v, shifted_r, xi, vhat, theta) - base
    return base - 0.5 * correction


@numba.njit(cache=True)
def compensated_state_laws(gains, weights, q, v, v_r, xi, state, noise_std, water):
    """`compensated_laws` on the estimator's whole state [vhat, theta]; an empty array
    when the state is not finite (the caller raises EstimatorDiverged)."""
    total = 0.0
    for x in state:
        total += x
    if not math.isfinite(total):
        return np.empty(0)
    return compensated_laws(gains, weights, q, v, v_r, xi, state[:6], state[6:], noise_std,
                            water)
