"""The 85 plant and actuator parameters of the BlueROV2 Heavy and their published values.

theta_pa = [M upper triangle (21), dl (6), dq (6), (W - B, c) (4), A row by row (48)]
(/work/shared/MODELS-6DOF.md; values from von Benzon et al. 2022, Table A1, with the added
mass and damping as physical magnitudes).
"""

import numpy as np

#: (i, j), i <= j, of the upper triangle of M, row by row: the order of theta_M.
MASS_ENTRIES = tuple((i, j) for i in range(6) for j in range(i, 6))

PARAMETER_NAMES: tuple[str, ...] = (
    tuple(f"m{i + 1}{j + 1}" for i, j in MASS_ENTRIES)
    + tuple(f"dl{i}" for i in range(1, 7))
    + tuple(f"dq{i}" for i in range(1, 7))
    + ("net_weight", "moment_x", "moment_y", "moment_z")   # W - B, c = r_g W - r_b B
    # A: row r = 1..6 for X Y Z K M N, column c = 1..8 for the thruster
    + tuple(f"a{r}{c}" for r in range(1, 7) for c in range(1, 9))
)

SLICE_M = slice(0, 21)
SLICE_DL = slice(21, 27)
SLICE_DQ = slice(27, 33)
SLICE_G = slice(33, 37)
SLICE_A = slice(37, 85)

# The thrusters: positions r_j (m, body frame) and directions d_j (unit).
_H = 0.7071
THRUSTER_POSITIONS = np.array([
    [0.156, 0.111, 0.085], [0.156, -0.111, 0.085], [-0.156, 0.111, 0.085], [-0.156, -0.111, 0.085],
    [0.120, 0.218, 0.0], [0.120, -0.218, 0.0], [-0.120, 0.218, 0.0], [-0.120, -0.218, 0.0],
])
THRUSTER_DIRECTIONS = np.array([
    [_H, -_H, 0.0], [_H, _H, 0.0], [-_H, -_H, 0.0], [-_H, _H, 0.0],
    [0.0, 0.0, -1.0], [0.0, 0.0, -1.0], [0.0, 0.0, -1.0], [0.0, 0.0, -1.0],
])

#: T200 static thrust curve F(xi) (N) for a normalised command xi in [-1, 1]: odd
#: polynomial coefficients of xi^1, xi^3, ..., xi^9.
THRUST_COEFFICIENTS = (8.9, 176.0, -404.1, 389.9, -140.3)


def actuator_matrix(positions, directions, gains=None):
    """A (6x8): column j = gain_j (d_j, r_j x d_j)."""
    gains = np.ones(len(positions)) if gains is None else np.asarray(gains, float)
    return np.vstack([directions.T, np.cross(positions, directions).T]) * gains


def theta_from(mass_matrix, dl, dq, net_weight, moment, a):
    """theta_pa from the physical description."""
    m = np.asarray(mass_matrix, float)
    return np.concatenate([
        [m[i, j] for i, j in MASS_ENTRIES], dl, dq, [net_weight], moment,
        np.asarray(a, float).ravel()]).astype(float)


_W, _B = 13.5 * 9.82, 1000.0 * 0.0134 * 9.82           # weight, buoyancy (N)
_R_G = np.zeros(3)                                       # centre of gravity (m)
_R_B = np.array([0.0, 0.0, -0.01])                       # centre of buoyancy (m)
RIGID_BODY_MASS = np.diag([13.5, 13.5, 13.5, 0.26, 0.23, 0.37])
ADDED_MASS = np.diag([6.36, 7.12, 18.68, 0.189, 0.135, 0.222])

#: The plant's parameters as published.
TRUE = theta_from(
    RIGID_BODY_MASS + ADDED_MASS,
    dl=[13.7, 0.0, 33.0, 0.0, 0.8, 0.0],
    dq=[141.0, 217.0, 190.0, 1.19, 0.47, 1.50],
    net_weight=_W - _B, moment=_R_G * _W - _R_B * _B,
    a=actuator_matrix(THRUSTER_POSITIONS, THRUSTER_DIRECTIONS),
)

#: The estimator's default start: what a user knows before identifying the vehicle.
#: - M: the rigid-body mass and inertia only (scales and CAD), no added mass, no
#:   off-diagonal terms: 30-60 % low on the translational entries.
#: - drag: one generic value per kind, linear 10 N s/m and 0.5 N m s/rad, quadratic
#:   100 N s^2/m^2 and 1 N m s^2/rad^2 (the right order, the wrong shape: dl2, dl4, dl6
#:   start non-zero, dl3 is a third of the truth).
#: - restoring: neutrally buoyant, centre of buoyancy 2 cm above the centre of gravity
#:   (double the truth).
#: - A: the frame's layout from a drawing, rounded (0.15 x 0.1 x 0.1 m and 0.1 x 0.2 m),
#:   with 45 deg vectoring, and 80 % of the thrust curve (a lower battery voltage): the
#:   right sparsity, magnitudes off by 10-40 %.
INITIAL_ESTIMATE = theta_from(
    RIGID_BODY_MASS,
    dl=[10.0, 10.0, 10.0, 0.5, 0.5, 0.5],
    dq=[100.0, 100.0, 100.0, 1.0, 1.0, 1.0],
    net_weight=0.0, moment=[0.0, 0.0, 0.02 * _B],
    a=actuator_matrix(
        np.array([[0.15, 0.1, 0.1], [0.15, -0.1, 0.1], [-0.15, 0.1, 0.1], [-0.15, -0.1, 0.1],
                  [0.1, 0.2, 0.0], [0.1, -0.2, 0.0], [-0.1, 0.2, 0.0], [-0.1, -0.2, 0.0]]),
        THRUSTER_DIRECTIONS, gains=np.full(8, 0.8)),
)

#: Per-parameter factors on the block gains (base.VehicleModel.gain_weights). A rotational
#: entry is smaller than a translational one by the vehicle's size: with a length L (m),
#: M_ij ~ m L^n (n = the number of rotational indices i, j), dl_rot ~ dl L^2 (a moment from
#: a velocity omega L), dq_rot ~ dq L^3, A's moment rows and the restoring moment c ~ L
#: (a moment is a force times an arm; W - B is a force). Gamma_i ~ (that size)^2, i.e.
#: L^(2 n_i), makes 1/2 dtheta' Gamma^-1 dtheta of eq. (33) a relative error, so no block's
#: entries can swing further (relatively) than another's after a fault: with one gain per
#: block the rotational inertias (0.4 vs 20-30 kg) were free to cross zero and leave M^
#: singular.
CHARACTERISTIC_LENGTH = 0.15   # m, about the thrusters' moment arms


def _rotational_order():
    """n_i: the power of L in each parameter's size, relative to its block's largest."""
    mass = [(i >= 3) + (j >= 3) for i, j in MASS_ENTRIES]
    linear = [2 * (i >= 3) for i in range(6)]
    quadratic = [3 * (i >= 3) for i in range(6)]
    actuators = [int(i >= 3) for i in range(6) for _ in range(8)]
    return np.array(mass + linear + quadratic + [0, 1, 1, 1] + actuators)


GAIN_WEIGHTS = CHARACTERISTIC_LENGTH ** (2.0 * _rotational_order())
