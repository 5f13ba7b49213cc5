"""Recursive least squares on a filtered, acceleration-free regressor (a baseline for
NS-AID), in plain numpy.

W_pa(vdot, v, q, xi) theta = 0 (the model's `regressor`) is linear in vdot only through
w_mass(vdot): W_pa = W_pa(0, v, q, xi) + [w_mass(vdot), 0]. Filtering both sides with
lambda / (s + lambda) keeps the identity and removes vdot: the filtered w_mass(vdot) is
w_mass(lambda (v - v_f)) with v_f' = lambda (v - v_f), and W_pa(0, v, q, xi) is linear in
the model's `regressor_signals` (by default its entries themselves; for the 3-DOF the 20
products v_i v_j, |v_i| v_j, sin and cos of the pitch, xi_j |xi_j|:
``fdi_drake.models.uuv3dof.regressor_signals``), so filtering those signals and placing
them back gives the filtered regressor Y_f exactly:

    Y_f theta = 0     (once the filters' initial transients have died out)

The scale ambiguity is removed by fixing parameters at their initial estimates:
y = -Y_f[:, J] theta_J, phi = Y_f without the columns J, y = phi theta_free, solved by RLS
with a forgetting factor (nv scalar equations per update). One fixed parameter is not
always enough: for the paper's plant (m11 = m22, m12 = 0, no D_i 13/23 entries) the pitch
equation shares no parameter with the surge/heave equations, so the pitch-only block
(``Uuv3Dof.pitch_only``) has a scale of its own and W theta = 0 has a 2-D nullspace; a
second fixed parameter from that block removes it (the model's `scale_indices`).
"""

import numpy as np


def filter_rates(model, bandwidth, v, q, xi, v_filtered, signals_filtered):
    """d/dt of the filter states [v_f (nv), filtered signals (the model's
    `regressor_signals`)]: lambda (input - state)."""
    target = list(v) + list(model.regressor_signals(v, q, xi))
    state = list(v_filtered) + list(signals_filtered)
    return [bandwidth * (u - x) for u, x in zip(target, state)]


def filtered_regressor(model, bandwidth, v, v_filtered, signals_filtered):
    """Y_f: the regressor filtered by lambda / (s + lambda), from the filter states."""
    vdot_filtered = bandwidth * (np.asarray(v, dtype=float) - np.asarray(v_filtered))
    return model.regressor_from_signals(vdot_filtered, signals_filtered)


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


