"""The REMUS 100's regressor, in readable numpy (MODELS-REMUS100.md for the model).

About the origin CO (the centre of buoyancy), in the body velocity through the water
nu = (u, v, w, p, q, r) (a constant irrotational current: Fossen 2021, property 10.1,
so that the whole equation is in nu_r and the FDI is given the water-track velocity):

    M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau(nu, xi),    C(nu) nu = A(nu) M nu
    W_pa theta_pa = [w_mass(nu_dot) + A(nu) w_mass(nu), W_drag, W_g, -G_a(nu, xi)] theta_pa

A(nu) is the Kirchhoff form [[S(omega), 0], [S(v), S(omega)]] with the pitch and yaw
rows of S(v) left out: the published model drops the added-mass Munk moments there, and
v x (M v) in those rows is only those moments plus m z_g terms of q w and r u size
(1e-4 N m on the logs). Attitude as ZYX Euler angles (q = x, y, z, phi, theta, psi):
the vehicle never pitches near 90 deg.
"""

import numpy as np

from ..rigid_body import skew, symmetric_mass_columns
from . import parameters as P


def w_mass(a):
    """(6, 8): M a = w_mass(a) theta_M; column (i, j) is a_j e_i + a_i e_j (a_i e_i if i = j)."""
    return symmetric_mass_columns(a, P.MASS_ENTRIES)


def coriolis_operator(v):
    """A(nu): C(nu) nu = A(nu) M nu (module docstring: no Munk moments)."""
    a = np.zeros((6, 6))
    a[:3, :3] = a[3:, 3:] = skew(v[3:])
    a[3, :3] = skew(v[:3])[0]
    return a


def euler_rotation(phi, theta, psi):
    """R (body to NED world) of ZYX Euler angles."""
    cf, sf, ct, st, cp, sp = (np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta),
                              np.cos(psi), np.sin(psi))
    return np.array([[cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st],
                     [sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf],
                     [-st, ct * sf, ct * cf]])


def down_in_body(q):
    """k = R^T e_z, the world's down in the body frame."""
    phi, theta = q[3], q[4]
    return np.array([-np.sin(theta), np.cos(theta) * np.sin(phi), np.cos(theta) * np.cos(phi)])


def fins_and_rpm(xi):
    """The commands as the actuators can follow them: fins clipped to +-15 deg (rad),
    propeller speed to 0..1525 rpm, then in rev/s."""
    xi = np.asarray(xi, float)
    return (np.clip(xi[0], -P.FIN_LIMIT, P.FIN_LIMIT), np.clip(xi[1], -P.FIN_LIMIT, P.FIN_LIMIT),
            np.clip(xi[2], 0.0, P.RPM_LIMIT) / 60.0)


def strip_positions():
    """x of the cross-flow strips' midpoints along the hull (m) and their length dx."""
    dx = P.LENGTH / P.CROSS_FLOW_STRIPS
    return -P.LENGTH / 2 + dx * (np.arange(P.CROSS_FLOW_STRIPS) + 0.5), dx


def w_drag(v):
    """(6, 7): the drag's terms on the left-hand side, per parameter (dl3 dl4 dl5 dl6,
    hull_drag, hull_lift, cross_flow)."""
    u, sway, w, r = v[0], v[1], v[2], v[5]
    speed2 = u * u + sway * sway + w * w
    alpha = np.arctan2(w, u)
    ca, sa = np.cos(alpha), np.sin(alpha)
    x, dx = strip_positions()
    flow = sway + x * r
    cross = np.abs(flow) * flow * dx
    col = np.zeros((6, 7))
    col[2, 0], col[3, 1], col[4, 2], col[5, 3] = v[2], v[3], v[4], v[5]
    # the hull as a wing: drag along the flow, lift across it (tau = -(these) theta)
    col[0, 4], col[2, 4] = speed2 * ca, speed2 * sa
    col[0, 5], col[2, 5] = -speed2 * alpha * sa, speed2 * alpha * ca
    col[1, 6], col[5, 6] = cross.sum(), (x * cross).sum()
    return col


def w_restoring(q):
    """(6, 4): g(eta) = W_g theta_G = -((W - B) k, c x k)."""
    k = down_in_body(q)
    w = np.zeros((6, 4))
    w[:3, 0] = -k
    w[3:, 1:] = skew(k)             # -(c x k) = k x c
    return w


def g_actuator(v, xi, ground_speed=None):
    """G_a(nu, xi) (6, 8): tau_act = G_a theta_act, theta_act = (rudder_y, rudder_n,
    stern_z, stern_m, prop_x1, prop_x2, prop_k1, prop_k2); the fins on the velocity
    through the water `v`, the propeller's advance on `ground_speed` (default |v|)."""
    u, sway, w = v[0], v[1], v[2]
    rudder, stern, n = fins_and_rpm(xi)
    horizontal2, vertical2 = u * u + sway * sway, u * u + w * w
    speed = np.sqrt(u * u + sway * sway + w * w) if ground_speed is None else ground_speed
    g = np.zeros((6, 8))
    g[0, 0], g[1, 0] = horizontal2 * rudder ** 2, horizontal2 * rudder
    g[5, 1] = horizontal2 * rudder
    g[0, 2], g[2, 2] = vertical2 * stern ** 2, vertical2 * stern
    g[4, 3] = vertical2 * stern
    spin = abs(n) * n
    advance = speed * abs(n) if n > 0 else 0.0   # reverse: the |n| n term alone
    g[0, 4], g[0, 5], g[3, 6], g[3, 7] = spin, advance, spin, advance
    return g


def w_other(v, q, xi, ground_speed=None):
    """(6, 19): [W_drag(nu), W_g(q), -G_a(nu, xi)] (`g_actuator` for `ground_speed`)."""
    v = np.asarray(v, float)
    return np.hstack([w_drag(v), w_restoring(q), -g_actuator(v, xi, ground_speed)])


def mass_matrix(theta):
    m = np.zeros((6, 6))
    for k, (i, j) in enumerate(P.MASS_ENTRIES):
        m[i, j] = m[j, i] = theta[k]
    return m


def direct_form_residual(theta, vdot, v, q, xi, ground_speed=None):
    """M nu_dot + C(nu) nu + D(nu) nu + g(eta) - tau written out force by force as
    MODELS-REMUS100.md states them (not from the regressor's columns), all in the
    velocity through the water `v` but the propeller's advance (`ground_speed`)."""
    theta, vdot, v, q = (np.asarray(a, float) for a in (theta, vdot, v, q))
    (m11, m22, m33, m44, m55, m66, m15, m24, dl3, dl4, dl5, dl6, cd, cl, ccf, wb, cx, cy, cz,
     ry, rn, sz, sm, x1, x2, k1, k2) = theta
    m = mass_matrix(theta)
    p, h = (m @ v)[:3], (m @ v)[3:]
    lin, ang = v[:3], v[3:]
    coriolis = np.concatenate([np.cross(ang, p), np.cross(ang, h)])
    coriolis[3] += np.cross(lin, p)[0]           # roll only: no Munk moments
    u, sway, w = lin
    speed = np.linalg.norm(lin)
    advance = speed if ground_speed is None else ground_speed
    alpha = np.arctan2(w, u)
    drag_force, lift_force = cd * speed ** 2, cl * alpha * speed ** 2
    hull = np.array([-np.cos(alpha) * drag_force + np.sin(alpha) * lift_force, 0.0,
                     -np.sin(alpha) * drag_force - np.cos(alpha) * lift_force, 0, 0, 0])
    x, dx = strip_positions()
    flow = sway + x * v[5]
    cross = np.array([0, -ccf * np.sum(np.abs(flow) * flow * dx), 0, 0, 0,
                      -ccf * np.sum(x * np.abs(flow) * flow * dx)])
    damping = np.array([0, 0, dl3 * w, dl4 * v[3], dl5 * v[4], dl6 * v[5]])
    k = down_in_body(q)
    restoring = -np.concatenate([wb * k, np.cross([cx, cy, cz], k)])
    rudder, stern, n = fins_and_rpm(xi)
    uh2, uv2 = u * u + sway * sway, u * u + w * w
    y_r, z_s = ry * uh2 * rudder, sz * uv2 * stern
    thrust = x1 * abs(n) * n + (x2 * advance * abs(n) if n > 0 else 0.0)
    torque = k1 * abs(n) * n + (k2 * advance * abs(n) if n > 0 else 0.0)
    tau = np.array([thrust + ry * uh2 * rudder ** 2 + sz * uv2 * stern ** 2, y_r, z_s,
                    torque, sm * uv2 * stern, rn * uh2 * rudder])
    return m @ vdot + coriolis + damping + restoring - hull - cross - tau
