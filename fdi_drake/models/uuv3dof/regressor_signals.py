"""The 3-DOF regressor's vdot-free part as 20 signals (the RLS baseline filters them,
``fdi_drake.fdi.rls``): every column of W_pa(0, v, q, xi) is linear in the products
v_i v_j, |v_i| v_j, sin and cos of the pitch and xi_j |xi_j|, so 20 filter states do the
work of the 102 entries."""

import math

import numpy as np

from .dynamics import w_mass, w_sym
from .parameters import GRAVITY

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
    unfiltered signals of (v, q, xi) it equals `dynamics.regressor(vdot, v, q, xi)`."""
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
