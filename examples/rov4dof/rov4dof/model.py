"""A 4-DOF ROV (surge, sway, heave, yaw) as an fdi-drake `VehicleModel`, in plain numpy.

State: q = (x, y, z, psi) in a NED world frame (z down, psi the heading), v = (u, v, w, r)
the body velocity. Roll and pitch are taken as held at zero by the vehicle's
metacentric height (an observation-class ROV's usual 4-DOF model), so the restoring
force is the net weight along z and nothing else. The plant is

    M vdot + C(v) v + Dl v + Dq |v| v + g = A xi,
    M = diag(m11, m22, m33, m44)                  (rigid body + added mass)
    C(v) v = (-m22 v r, m11 u r, 0, (m22 - m11) u v)   (Kirchhoff: omega x p, and the
                                                  Munk moment v_lin x p in yaw)
    g = (0, 0, -(W - B), 0)                       (W - B > 0 sinks; z is down)

with 29 parameters entering linearly: M (4), Dl (4), Dq (4), W - B (1) and the actuator
matrix A (4 x 4, row X Y Z N, column thruster; commands xi in [-1, 1], A in N or N m per
unit command). The Kirchhoff form the method needs is C(v) v = A(v) M v with

    A(v) = [[0, -r, 0, 0], [r, 0, 0, 0], [0, 0, 0, 0], [-v, u, 0, 0]]

(check: A(v) M v = (-r m22 v, r m11 u, 0, -v m11 u + u m22 v)), so

    W_pa(vdot, v, q, xi) = [diag(vdot) + A(v) diag(v), diag(v), diag(|v| v), -e_z, -G_a(xi)]

with G_a(xi) = I_4 (x) xi^T. The NS-AID laws are fdi-drake's generic ones
(``fdi_drake.models.base``); `nsaid_rates` writes them with scalars for speed, and the
tests check them against ``reference_nsaid_rates``.

The thrusters, and why this layout: a 4-DOF vehicle needs a rank-4 actuator matrix, and
each thruster's column must differ from the others' for a fault to be named.

- t1, t2: the two aft horizontal thrusters, at (-0.20, -/+0.12) m, pointing forward and
  vectored 20 deg towards the centreline, so each makes surge, sway and yaw;
- t3: the lateral thruster, 0.10 m ahead of the centre: sway and a little yaw;
- t4: the vertical thruster at the centre: heave alone.

Two vertical thrusters would have identical columns (nothing in a model without roll and
pitch tells them apart), and four vectored horizontal ones would leave heave unactuated.

The values are representative of a 10-12 kg observation-class ROV (its rigid-body mass
and yaw inertia, added masses of 40-130 % of the mass, drag of the size reported for
such frames); they are not one published vehicle's identification.
"""

import math

import numpy as np

from fdi_drake.models import ParameterBlock, VehicleModel

PARAMETER_NAMES = (
    ("m11", "m22", "m33", "m44")
    + ("dl1", "dl2", "dl3", "dl4")           # linear drag, N s/m (N m s/rad for yaw)
    + ("dq1", "dq2", "dq3", "dq4")           # quadratic drag, N s^2/m^2 (N m s^2/rad^2)
    + ("net_weight",)                        # W - B, N
    + tuple(f"a{row}{col}" for row in range(1, 5) for col in range(1, 5))
)
INDEX = {name: i for i, name in enumerate(PARAMETER_NAMES)}
SLICE_M, SLICE_DL, SLICE_DQ, SLICE_G, SLICE_A = (
    slice(0, 4), slice(4, 8), slice(8, 12), slice(12, 13), slice(13, 29))

#: Thruster positions (x, y) in m, horizontal directions as angles (rad) from the bow,
#: and each thruster's thrust per unit command (N). t4 is the vertical (pushes along +z).
THRUSTER_XY = np.array([[-0.20, -0.12], [-0.20, 0.12], [0.10, 0.0]])
_VECTORING = math.radians(20.0)
THRUSTER_ANGLES = np.array([-_VECTORING, _VECTORING, math.pi / 2])
THRUST_PER_COMMAND = np.array([30.0, 30.0, 20.0, 25.0])


def actuator_matrix(xy, angles, gains):
    """A (4 x 4): column j = gain_j (cos a_j, sin a_j, 0, x_j sin a_j - y_j cos a_j) for
    the horizontal thrusters, gain_4 e_z for the vertical one."""
    a = np.zeros((4, 4))
    for j, ((x, y), angle) in enumerate(zip(xy, angles)):
        c, s = math.cos(angle), math.sin(angle)
        a[:, j] = gains[j] * np.array([c, s, 0.0, x * s - y * c])
    a[2, 3] = gains[3]
    a[np.abs(a) < 1e-12] = 0.0   # cos(90 deg): the structural zeros exactly zero
    return a


def theta_from(mass, linear_drag, quadratic_drag, net_weight, a):
    return np.concatenate([mass, linear_drag, quadratic_drag, [net_weight],
                           np.asarray(a, dtype=float).ravel()]).astype(float)


#: The plant: rigid body 11.5 kg and 0.25 kg m^2, plus added mass (4.5, 9.5, 14.5 kg,
#: 0.2 kg m^2); slightly buoyant (2 N), as a tethered ROV is trimmed to float.
TRUE = theta_from(
    mass=[16.0, 21.0, 26.0, 0.45],
    linear_drag=[6.0, 9.0, 12.0, 0.5],
    quadratic_drag=[25.0, 45.0, 60.0, 1.2],
    net_weight=-2.0,
    a=actuator_matrix(THRUSTER_XY, THRUSTER_ANGLES, THRUST_PER_COMMAND),
)

#: What a user knows before identifying the vehicle: the dry mass and a rough added mass
#: (25-35 % low), one drag coefficient per kind from a similar frame (20-40 % off each
#: way), neutral buoyancy as designed, and the thrusters from a drawing rounded to
#: 25 deg vectoring at 75 % of the datasheet thrust (a low battery): A's sparsity right,
#: its entries 25-28 % off (the sway components of t1, t2: 7 %).
INITIAL_ESTIMATE = theta_from(
    mass=[12.0, 14.0, 17.0, 0.32],
    linear_drag=[8.0, 6.0, 8.0, 0.35],
    quadratic_drag=[35.0, 35.0, 35.0, 0.8],
    net_weight=0.0,
    a=actuator_matrix(np.array([[-0.2, -0.1], [-0.2, 0.1], [0.1, 0.0]]),
                      np.array([-math.radians(25.0), math.radians(25.0), math.pi / 2]),
                      0.75 * THRUST_PER_COMMAND),
)

#: The adaptation gains from the model's natural scales (fdi_drake.models.natural_gains:
#: Gamma_i = gamma / (sum_r E[W_ri^2] / m_r) gives every parameter the same nominal rate
#: gamma / alpha, whatever its units): these weights are `natural_gain_weights(MODEL)`
#: (300 s of the plant under `default_inputs`) rounded to two figures, the tests check
#: them, with one gamma for every block. Written out so that the model's gains are in its
#: source; a model that leaves out `default_gains` gets the same rule unrounded.
GAIN_WEIGHTS = np.array([
    30.0, 32.0, 520.0, 1.4,                   # m11 m22 m33 m44
    100.0, 250.0, 470.0, 0.45,                # dl1..dl4
    360.0, 1700.0, 5300.0, 0.28,              # dq1..dq4
    26.0,                                     # net_weight
    260.0, 260.0, 130.0, 130.0,               # a11..a14 (surge row)
    340.0, 340.0, 170.0, 170.0,               # a21..a24 (sway)
    430.0, 420.0, 210.0, 210.0,               # a31..a34 (heave)
    7.4, 7.4, 3.6, 3.6,                       # a41..a44 (yaw)
])

#: Each parameter's size relative to its block's translational entries: L^n, n the number
#: of rotational indices (m44 ~ m L^2, dl4 ~ dl L^2, dq4 ~ dq L^3, a4j ~ a L). What
#: `natural_scales` measures a zero parameter in (campaign offsets, the EKF's covariance).
CHARACTERISTIC_LENGTH = 0.15  # m, about the horizontal thrusters' moment arm
_ROTATIONAL_ORDER = np.array([0, 0, 0, 2] + [0, 0, 0, 2] + [0, 0, 0, 3] + [0]
                             + [0] * 12 + [1] * 4)
SIZES = CHARACTERISTIC_LENGTH ** _ROTATIONAL_ORDER


class Rov4Dof(VehicleModel):
    name = "rov4dof"
    nq = nv = nu = 4
    parameter_names = PARAMETER_NAMES
    blocks = (
        ParameterBlock("M", 0, 4, "mass and yaw inertia, diagonal (rigid body + added mass)"),
        ParameterBlock("Dl", 4, 8, "linear drag, diagonal"),
        ParameterBlock("Dq", 8, 12, "quadratic drag, diagonal"),
        ParameterBlock("G", 12, 13, "net weight W - B"),
        ParameterBlock("a", 13, 29, "actuator matrix A (4 x 4), row by row"),
    )
    q_labels = ("x", "y", "z", "psi")
    v_labels = ("u", "v", "w", "r")
    xi_labels = ("t1", "t2", "t3", "t4")
    current_labels = ("x", "y", "z")
    theta_true = TRUE
    # Representative values, not one vehicle's identification (module docstring): its
    # scenarios compare with the vehicle's own converged estimate (nominal: latched).
    trusted_values = False
    theta_initial_estimate = INITIAL_ESTIMATE
    gain_weights = GAIN_WEIGHTS
    non_negative = tuple(range(0, 12))      # the mass and drag diagonals
    # W theta = 0 has a 2-D nullspace: the heave row (m33, dl3, dq3, net_weight, a31..a34)
    # shares no parameter with the others (no roll or pitch to couple it), so it has a
    # scale of its own, as the paper's 3-DOF pitch row; the baselines fix m11 and m33.
    scale_indices = (0, 2)
    q0 = (0.0, 0.0, 0.0, 0.0)
    v0 = (0.0, 0.0, 0.0, 0.0)
    parameter_hint = "m11..m44, dl1..dl4, dq1..dq4, net_weight, a11..a44"
    # The parts a fault set is read as: each thruster is its column of A.
    components = (
        ("mass", PARAMETER_NAMES[SLICE_M]),
        ("drag", PARAMETER_NAMES[SLICE_DL.start:SLICE_DQ.stop]),
        ("restoring", ("net_weight",)),
        *((f"t{c}", tuple(f"a{r}{c}" for r in range(1, 5))) for c in range(1, 5)),
    )
    # One sinusoid per thruster at distinct frequencies (rad/s) around the vehicle's
    # time constants (m / (dl + 2 dq |v|): 0.5-2 s), so each column of A is told apart:
    # peaks of about 0.4 m/s in surge and heave and 1 rad/s in yaw.
    default_inputs = {"amplitude": [0.35, 0.35, 0.5, 0.5],
                      "frequency": [0.31, 0.53, 0.71, 0.97],
                      "phase": [0.0, 1.3, 2.1, 0.7]}
    # alpha: the observer's bandwidth, about the vehicle's 1/(0.5-2 s); one gamma, the
    # nominal rate x alpha (GAIN_WEIGHTS): 0.3 settles in 500-700 s; 1.0 is no faster
    # (dl1 against dq1, the two surge drags, sets the pace) and swings further on the way.
    default_gains = {"alpha": 1.0, "gamma_M": 0.3, "gamma_Dl": 0.3, "gamma_Dq": 0.3,
                     "gamma_G": 0.3, "gamma_a": 0.3}

    # ---------------------------------------------------------------- structure (numpy)
    def w_mass(self, a):
        return np.diag(np.asarray(a, dtype=float))

    def coriolis_operator(self, v):
        u, v_, _, r = np.asarray(v, dtype=float)
        return np.array([[0.0, -r, 0.0, 0.0], [r, 0.0, 0.0, 0.0],
                         [0.0, 0.0, 0.0, 0.0], [-v_, u, 0.0, 0.0]])

    def w_other(self, v, q, xi):
        v, xi = np.asarray(v, dtype=float), np.asarray(xi, dtype=float)
        restoring = np.array([[0.0], [0.0], [-1.0], [0.0]])
        return np.hstack([np.diag(v), np.diag(np.abs(v) * v), restoring,
                          -np.kron(np.eye(4), xi)])

    def mass_matrix(self, theta):
        return np.diag(np.asarray(theta, dtype=float)[SLICE_M])

    def natural_scales(self, theta):
        """Per block, the RMS of its non-zero entries brought to one size (÷ SIZES), times
        each entry's own size (the base class's rule, with SIZES for sqrt(gain_weights):
        this model's weights are rates, not sizes)."""
        theta = np.asarray(theta, dtype=float)
        scales = np.full(theta.size, np.nan)
        for block in self.blocks:
            reduced = theta[block.slice] / SIZES[block.slice]
            reduced = reduced[reduced != 0.0]
            if reduced.size:
                scales[block.slice] = SIZES[block.slice] * math.sqrt(np.mean(reduced ** 2))
        return scales

    # ---------------------------------------------------------------- fast forms
    # Scalar Python: at 4 DOF faster than numpy's small-array calls, and fast enough
    # without numba (about 60 simulated s per wall s: a 3000 s run in under a minute).
    def acceleration(self, theta, q, v, xi, v_relative=None):
        return np.array(_acceleration(_floats(theta), _floats(v), _floats(xi),
                                      _floats(v if v_relative is None else v_relative)))

    def kinematics(self, q, v):
        c, s = math.cos(q[3]), math.sin(q[3])
        return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2], v[3]], dtype=float)

    def relative_velocity(self, q, v, current):
        # The current's horizontal part turned into the body frame; z is shared.
        c, s = math.cos(q[3]), math.sin(q[3])
        return np.array([v[0] - (c * current[0] + s * current[1]),
                         v[1] - (-s * current[0] + c * current[1]),
                         v[2] - current[2], v[3]], dtype=float)

    def nsaid_rates(self, gain_vector, q, v, xi, vhat, theta_hat):
        return np.array(_nsaid_rates(_floats(gain_vector), _floats(v), _floats(xi),
                                     _floats(vhat), _floats(theta_hat)))


def _floats(x):
    return np.asarray(x, dtype=float).tolist()


def _forces(theta, v, xi, v_r):
    """The force on each axis except the inertial M vdot: A xi - C(v) v - D(v_r) v_r - g."""
    u, sway, _, r = v
    thrust = [sum(theta[13 + 4 * i + j] * xi[j] for j in range(4)) for i in range(4)]
    drag = [theta[4 + i] * v_r[i] + theta[8 + i] * abs(v_r[i]) * v_r[i] for i in range(4)]
    coriolis = [-theta[1] * sway * r, theta[0] * u * r, 0.0,
                (theta[1] - theta[0]) * u * sway]
    forces = [thrust[i] - coriolis[i] - drag[i] for i in range(4)]
    forces[2] += theta[12]                    # the net weight pushes along +z (down)
    return forces


def _acceleration(theta, v, xi, v_r):
    forces = _forces(theta, v, xi, v_r)
    return [forces[i] / theta[i] for i in range(4)]


def _nsaid_rates(gains, v, xi, vhat, theta_hat):
    """base.reference_nsaid_rates for this structure: vhat_dot = M^-1 (force) - alpha dv;
    m_ii' = gamma_M w_i (psi1_i v_i + psi2_i dv_i), psi1 = A(v)^T dv, psi2 = vhat_dot +
    alpha dv; dl_i' = gamma_Dl w_i v_i dv_i, dq_i' = gamma_Dq w_i |v_i| v_i dv_i,
    (W - B)' = -gamma_G w_G dv_z, a_ij' = -gamma_a w_ij xi_j dv_i (w: GAIN_WEIGHTS)."""
    alpha, g_m, g_dl, g_dq, g_g, g_a = gains
    dv = [vhat[i] - v[i] for i in range(4)]
    psi2 = _acceleration(theta_hat, v, xi, v)
    vhat_dot = [psi2[i] - alpha * dv[i] for i in range(4)]
    u, sway, _, r = v
    psi1 = [r * dv[1] - sway * dv[3], -r * dv[0] + u * dv[3], 0.0, 0.0]
    w = GAIN_WEIGHTS_LIST
    rates = vhat_dot
    rates += [g_m * w[i] * (psi1[i] * v[i] + psi2[i] * dv[i]) for i in range(4)]
    rates += [g_dl * w[4 + i] * v[i] * dv[i] for i in range(4)]
    rates += [g_dq * w[8 + i] * abs(v[i]) * v[i] * dv[i] for i in range(4)]
    rates += [-g_g * w[12] * dv[2]]
    rates += [-g_a * w[13 + 4 * i + j] * xi[j] * dv[i] for i in range(4) for j in range(4)]
    return rates


GAIN_WEIGHTS_LIST = GAIN_WEIGHTS.tolist()

MODEL = Rov4Dof()

