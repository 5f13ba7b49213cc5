"""The 3-DOF (surge, heave, pitch) UUV model of the paper, eqs. (8)-(23), in plain numpy.

    M vdot + C(v) v + D(v) v + G(q) = tau(xi)                         (8)
    W_pa(vdot, v, q, xi) theta_pa = 0,  W_pa = [W_p(vdot, v, q), -G_a(xi)]   (2)-(3)

Conventions: q = (x, z, pitch) in the world frame, v = (surge, heave, pitch rate) in the
body frame. R(q) is the rotation from world to body, R = [[cos, -sin], [sin, cos]] of the
pitch, so R e2 = (-sin pitch, cos pitch); a thruster's torque is r_x u_z - r_z u_x (notes,
section 4). G(q) is eq. (18) as printed. (This R reproduces the convergence the notes
report, section 5; its transpose leaves the estimate 3 % off the truth at 1200 s: the
surge/heave and pitch blocks of theta are tied only weakly.)

The regressor functions (w_*) and the matrices of eq. (8) are the readable reference; the
same model runs at every derivative evaluation compiled, written with scalars
(``kernels``), and the tests check the two agree.

Ocean current (``fdi_drake.fdi.current``, `relative_velocity`): given the velocity
relative to the water v_r, the drag becomes D(v_r) v_r while the Coriolis and inertia
terms stay on v. That is an
approximation: the paper's M lumps rigid-body and added mass (and C(v) their Coriolis
terms), and only the added-mass part would see v_r, so they cannot be split here. The
regressor W_pa keeps v: the estimator and the nominal model know nothing of the current.
"""

import math

import numpy as np

from .parameters import GRAVITY


def ad_se2(v):
    """The adjoint operator ad_se(2)(v), eq. (14)."""
    return np.array([[0.0, v[2], 0.0], [-v[2], 0.0, 0.0], [v[1], -v[0], 0.0]])


def w_mass(a):
    """W_pM(a): M a = W_pM(a) theta_M, eq. (10)."""
    return np.array([[a[0], a[1], 0.0, 0.0], [0.0, a[0], a[1], 0.0], [0.0, 0.0, 0.0, a[2]]])


def w_sym(v):
    """W_sym(v): D_i v = W_sym(v) theta_Di for a symmetric D_i, eq. (16)."""
    return np.array([
        [v[0], v[1], v[2], 0.0, 0.0, 0.0],
        [0.0, v[0], 0.0, v[1], v[2], 0.0],
        [0.0, 0.0, v[0], 0.0, v[1], v[2]],
    ])


def w_drag(v):
    """W_pD(v) = [|v1| W_sym, |v2| W_sym, |v3| W_sym], eq. (17)."""
    ws = w_sym(v)
    return np.hstack([abs(v[0]) * ws, abs(v[1]) * ws, abs(v[2]) * ws])


def w_gravity(q):
    """W_pG(q), eq. (18)-(19), with theta_G = [m - rho V, r_cb,x rho V, r_cb,z rho V]."""
    s, c = math.sin(q[2]), math.cos(q[2])
    g = GRAVITY
    # force: g R e2 (m - rho V); moment: g r_cb^T J(1) R e2 (-rho V), J(1) w = (-w_z, w_x).
    return np.array([[-g * s, 0.0, 0.0], [g * c, 0.0, 0.0], [0.0, g * c, g * s]])


def thrust_basis(xi):
    """The signed squares xi_j |xi_j| that the thrust is linear in, eq. (21)."""
    xi = np.asarray(xi, dtype=float)
    return xi * np.abs(xi)


def g_actuator(xi):
    """G_a(xi): tau = A (xi |xi|) = G_a(xi) theta_a with theta_a = A row by row, eq. (22)-(23)."""
    return np.kron(np.eye(3), thrust_basis(xi))


def regressor(vdot, v, q, xi):
    """W_pa(vdot, v, q, xi) (3 x 34), eqs. (2)-(3) and (20)."""
    w_m = w_mass(vdot) + ad_se2(v) @ w_mass(v)
    return np.hstack([w_m, w_drag(v), w_gravity(q), -g_actuator(xi)])


def mass_matrix(theta):
    m11, m12, m22, m33 = theta[0:4]
    return np.array([[m11, m12, 0.0], [m12, m22, 0.0], [0.0, 0.0, m33]])


def drag_matrix(theta, v):
    """D(v) = sum_i |v_i| D_i, eq. (16)-(17)."""
    d = np.zeros((3, 3))
    for i in range(3):
        d11, d12, d13, d22, d23, d33 = theta[4 + 6 * i: 10 + 6 * i]
        d += abs(v[i]) * np.array([[d11, d12, d13], [d12, d22, d23], [d13, d23, d33]])
    return d


def actuator_matrix(theta):
    return np.asarray(theta[25:34], dtype=float).reshape(3, 3)


def direct_form_residual(theta, vdot, v, q, xi, v_relative=None):
    """M vdot + C(v) v + D(v_r) v_r + G(q) - tau(xi), written with the matrices of eq. (8);
    v_r = `v_relative` (the velocity relative to the water), v in still water."""
    theta, vdot, v, q = (np.asarray(a, dtype=float) for a in (theta, vdot, v, q))
    v_r = v if v_relative is None else np.asarray(v_relative, dtype=float)
    m = mass_matrix(theta)
    m_t = m[:2, :2]
    j_t = np.array([[0.0, 1.0], [-1.0, 0.0]])  # J(1)^T
    c = np.zeros((3, 3))  # eq. (12)
    c[:2, 2] = j_t @ m_t @ v[:2]
    c[2, :2] = v[:2] @ m_t @ j_t
    gravity = w_gravity(q) @ theta[22:25]
    tau = actuator_matrix(theta) @ thrust_basis(xi)
    return m @ vdot + c @ v + drag_matrix(theta, v_r) @ v_r + gravity - tau


def kinematics(q, v):
    """qdot: world-frame velocity R(q)^T (v1, v2) and pitch rate v3."""
    s, c = math.sin(q[2]), math.cos(q[2])
    return (c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2])


class SingularMassMatrix(ArithmeticError):
    """The (estimated) mass matrix has no inverse."""


def acceleration(theta, q, v, xi, v_relative=None):
    """vdot = M^-1 (tau - C(v) v - D(v_r) v_r - G), eq. (8), written with the matrices of
    `direct_form_residual` (v_r = `v_relative`, v when None): the plain form the compiled
    ``kernels`` are tested against. Raises SingularMassMatrix."""
    theta = np.asarray(theta, dtype=float)
    m11, m12, m22, m33 = theta[0:4]
    det = m11 * m22 - m12 * m12
    if not (abs(det) > 1e-12 * (abs(m11 * m22) + m12 * m12)
            and abs(m33) > 1e-12 * (abs(m11) + abs(m22))):
        raise SingularMassMatrix(
            f"mass matrix is singular: m11={m11:.6g}, m12={m12:.6g}, m22={m22:.6g}, m33={m33:.6g}")
    force = -direct_form_residual(theta, np.zeros(3), v, q, xi, v_relative)
    return np.linalg.solve(mass_matrix(theta), force)


def world_to_body(pitch, world_xz):
    """A world-frame (x, z) vector in the body frame: R(q) c with R = [[cos, -sin],
    [sin, cos]] of the pitch, the inverse of `kinematics` (world = R^T body)."""
    s, c = math.sin(pitch), math.cos(pitch)
    x, z = world_xz
    return c * x - s * z, s * x + c * z


def relative_velocity(q, v, current):
    """v_r = v - (R(q) c, 0): the body-frame velocity relative to the water, for the
    world-frame current `current` = (c_x, c_z); a uniform current adds no pitch rate."""
    u, w = world_to_body(q[2], current)
    return v[0] - u, v[1] - w, v[2]


def acceleration_jacobian_v(theta, q, v, xi):
    """d vdot / d v (3 x 3) of `acceleration` (still water). With p = M v:
    d(ad(v) p)/dv = ad(v) M + [[0, 0, p2], [0, 0, -p1], [-p2, p1, 0]] and
    d(D(v) v)/dv = D(v) + sum_i sign(v_i) (D_i v) e_i^T, df/dv = -M^-1 (sum of both)."""
    theta, v = np.asarray(theta, dtype=float), np.asarray(v, dtype=float)
    m = mass_matrix(theta)
    p = m @ v
    d_coriolis = ad_se2(v) @ m + np.array([[0.0, 0.0, p[1]], [0.0, 0.0, -p[0]],
                                           [-p[1], p[0], 0.0]])
    d_drag = drag_matrix(theta, v)
    for i in range(3):
        d11, d12, d13, d22, d23, d33 = theta[4 + 6 * i: 10 + 6 * i]
        d_i = np.array([[d11, d12, d13], [d12, d22, d23], [d13, d23, d33]])
        d_drag[:, i] += np.sign(v[i]) * (d_i @ v)
    return -np.linalg.solve(m, d_coriolis + d_drag)
