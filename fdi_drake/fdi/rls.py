"""Recursive least squares on a filtered, acceleration-free regressor (a baseline for
NS-AID), in plain numpy.

W_pa(vdot, v, q, xi) theta = 0 (`uuv3dof.regressor`) is linear in vdot only through
W_pM(vdot). Filtering both sides with lambda / (s + lambda) keeps the identity and removes
vdot: the filtered W_pM(vdot) is W_pM(lambda (v - v_f)) with v_f' = lambda (v - v_f), and
every other column is linear in the 20 signals of `regressor_signals` (products v_i v_j,
|v_i| v_j, sin and cos of the pitch, xi_j |xi_j|), so filtering those signals and placing
them as `uuv3dof.regressor` places v, q and xi gives the filtered regressor Y_f exactly:

    Y_f theta = 0     (once the filters' initial transients have died out)

The scale ambiguity is removed by fixing parameters at their initial estimates:
y = -Y_f[:, J] theta_J, phi = Y_f without the columns J, y = phi theta_free, solved by RLS
with a forgetting factor (three scalar equations per update). One fixed parameter is not
always enough: for the paper's plant (m11 = m22, m12 = 0, no D_i 13/23 entries) the pitch
equation shares no parameter with the surge/heave equations, so the pitch-only block
(`PITCH_ONLY`) has a scale of its own and W theta = 0 has a 2-D nullspace; a second fixed
parameter from that block removes it.
"""

import math

import numpy as np

from .parameters import GRAVITY
from .uuv3dof import w_mass, w_sym

#: The parameters that appear only in the pitch row of W_pa.
PITCH_ONLY = ("m33", "d1_33", "d2_33", "d3_33", "buoy_x", "buoy_z", "a31", "a32", "a33")

NUM_SIGNALS = 20  # v_i v_j (6), |v_i| v_j (9), sin, cos (2), xi_j |xi_j| (3)


def regressor_signals(v, q, xi):
    """The signals that every vdot-free column of W_pa is linear in (20 floats)."""
    v1, v2, v3 = v
    a1, a2, a3 = abs(v1), abs(v2), abs(v3)
    x1, x2, x3 = xi
    return [v1 * v1, v1 * v2, v1 * v3, v2 * v2, v2 * v3, v3 * v3,
            a1 * v1, a1 * v2, a1 * v3, a2 * v1, a2 * v2, a2 * v3, a3 * v1, a3 * v2, a3 * v3,
            math.sin(q[2]), math.cos(q[2]),
            x1 * abs(x1), x2 * abs(x2), x3 * abs(x3)]


def regressor_from_signals(vdot, signals):
    """W_pa assembled from vdot and (possibly filtered) `regressor_signals`; with the
    unfiltered signals of (v, q, xi) it equals `uuv3dof.regressor(vdot, v, q, xi)`."""
    s = np.asarray(signals, dtype=float)
    v11, v12, v13, v22, v23 = s[0:5]
    # ad(v) W_pM(v), multiplied out: every entry is a product v_i v_j.
    coriolis = np.array([[0.0, v13, v23, 0.0],
                         [-v13, -v23, 0.0, 0.0],
                         [v12, v22 - v11, -v12, 0.0]])
    # |v_i| W_sym(v) = W_sym(|v_i| v): W_sym is linear in its argument.
    drag = [w_sym(s[6 + 3 * i: 9 + 3 * i]) for i in range(3)]
    sin, cos = s[15], s[16]
    g = GRAVITY
    gravity = np.array([[-g * sin, 0.0, 0.0], [g * cos, 0.0, 0.0], [0.0, g * cos, g * sin]])
    actuator = np.kron(np.eye(3), s[17:20])
    return np.hstack([w_mass(vdot) + coriolis, *drag, gravity, -actuator])


def filter_rates(bandwidth, v, q, xi, v_filtered, signals_filtered):
    """d/dt of the filter states [v_f (3), filtered signals (20)]: lambda (input - state)."""
    target = list(v) + regressor_signals(v, q, xi)
    state = list(v_filtered) + list(signals_filtered)
    return [bandwidth * (u - x) for u, x in zip(target, state)]


def filtered_regressor(bandwidth, v, v_filtered, signals_filtered):
    """Y_f: the regressor filtered by lambda / (s + lambda), from the filter states."""
    vdot_filtered = bandwidth * (np.asarray(v, dtype=float) - np.asarray(v_filtered))
    return regressor_from_signals(vdot_filtered, signals_filtered)


def split_fixed(regressor, fixed_indices, fixed_values):
    """(y, phi): W theta = 0 with theta[fixed_indices] = fixed_values is phi theta_free = y."""
    y = -regressor[:, fixed_indices] @ np.asarray(fixed_values, dtype=float)
    phi = np.delete(regressor, fixed_indices, axis=1)
    return y, phi


def with_fixed(theta_free, fixed_indices, fixed_values):
    """The full vector: theta_free with the fixed parameters in their places."""
    free = np.ones(len(theta_free) + len(fixed_indices), dtype=bool)
    free[list(fixed_indices)] = False
    theta = np.empty(len(free))
    theta[free] = theta_free
    theta[list(fixed_indices)] = fixed_values
    return theta


def rls_update(theta, covariance, y, phi, forgetting_factor):
    """One RLS step with a vector measurement y = phi theta (+ noise): (theta, P).

    K = P phi^T (lambda I + phi P phi^T)^-1, theta += K (y - phi theta),
    P = (P - K phi P) / lambda, with P kept symmetric.
    """
    p_phi_t = covariance @ phi.T
    gain = np.linalg.solve(forgetting_factor * np.eye(len(y)) + phi @ p_phi_t, p_phi_t.T).T
    theta = theta + gain @ (y - phi @ theta)
    covariance = (covariance - gain @ p_phi_t.T) / forgetting_factor
    return theta, 0.5 * (covariance + covariance.T)


