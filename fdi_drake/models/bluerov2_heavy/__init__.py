"""The BlueROV2 Heavy: a fully actuated 6-DOF ROV with eight thrusters (MODELS-6DOF.md).

Plant (body frame, NED world, q = (p, quaternion w x y z), nu = (u, v, w, p, q, r)):

    M nu_dot + A(nu) M nu + dl*nu + dq*|nu|*nu + g(R) = A f(xi)            (eq. (8)'s form)
    A(nu) = [[S(omega), 0], [S(v_lin), S(omega)]],  g(R) = -((W - B) k, c x k),  k = R^T e_z

linear in the 85 parameters: W_pa theta_pa = [w_mass(nu_dot) + A(nu) w_mass(nu), diag(nu),
diag(|nu| nu), W_g(k), -G_a(xi)] theta_pa = 0 (eqs. (2)-(3)), W_g = [[-k, 0], [0, S(k)]],
G_a(xi) = I_6 (x) f(xi)^T.

NS-AID laws, derived from the Lyapunov function of eq. (33),
V = 1/2 dv^T M dv + 1/2 dtheta^T Gamma^-1 dtheta, dv = vhat - nu, dtheta = theta_hat - theta
(the plant's theta at any scale), as notes section 1 does for the 3-DOF model. The
estimator (eq. (24)) is

    M^ vhat_dot = A^ f(xi) - A(nu) M^ nu - dl^*nu - dq^*|nu|*nu - g^(R) - alpha M^ dv,

so, with the plant M nu_dot = (the same forces under theta),
M dv_dot = -alpha M dv - w_mass(psi2) dtheta_M - A(nu) w_mass(nu) dtheta_M - W_other dtheta_o,
psi2 = vhat_dot + alpha dv (notes section 2). Using dv^T M(dtheta) psi2 = psi2^T M(dtheta) dv
(M symmetric), Vdot = -alpha dv^T M dv exactly when

    theta_M_dot  = gamma_M (w_mass(nu)^T psi1 + w_mass(dv)^T psi2),   psi1 = A(nu)^T dv
                 = gamma_M (psi1_i nu_j + psi1_j nu_i + psi2_i dv_j + psi2_j dv_i)_(i<j)
                   (halved terms, i.e. psi1_i nu_i + psi2_i dv_i, on the diagonal)
    psi1         = (dv_lin x omega + dv_ang x v_lin, dv_ang x omega)
    dl_i_dot     = +gamma_Dl nu_i dv_i
    dq_i_dot     = +gamma_Dq |nu_i| nu_i dv_i
    net_weight_dot = -gamma_G k . dv_lin,   c_dot = +gamma_G dv_ang x k
    a_ij_dot     = -gamma_a f(xi_j) dv_i

which is base.py's generic result with this model's blocks; each gamma is times the fixed
`gain_weights` (parameters.GAIN_WEIGHTS: L^(2 n), n the rotational order of the entry).
The kernels (`kernels`) write it with scalars; `structure` is the readable regressor.

Ocean current: drag acts on nu_r = nu - (R^T current, 0); Coriolis and inertia stay on nu
(M lumps rigid-body and added mass, as the 3-DOF model's does).
"""

import math

import numpy as np

from ...fdi.nsaid import EstimatorDiverged
from ..base import ParameterBlock, VehicleModel
from . import kernels, structure
from . import parameters as P
from .kernels import SingularMassMatrix


def _f64(a):
    return np.asarray(a, dtype=np.float64)


class BlueROV2Heavy(VehicleModel):
    name = "bluerov2_heavy"
    nq, nv, nu = 7, 6, 8
    parameter_names = P.PARAMETER_NAMES
    blocks = (
        ParameterBlock("M", P.SLICE_M.start, P.SLICE_M.stop,
                       "mass matrix, upper triangle (rigid body + added mass)"),
        ParameterBlock("Dl", P.SLICE_DL.start, P.SLICE_DL.stop, "linear drag, diagonal"),
        ParameterBlock("Dq", P.SLICE_DQ.start, P.SLICE_DQ.stop, "quadratic drag, diagonal"),
        ParameterBlock("G", P.SLICE_G.start, P.SLICE_G.stop,
                       "restoring: net weight W - B and moment c = r_g W - r_b B"),
        ParameterBlock("a", P.SLICE_A.start, P.SLICE_A.stop,
                       "actuator matrix A (6 x 8), row by row"),
    )
    q_labels = ("x", "y", "z", "qw", "qx", "qy", "qz")
    v_labels = ("u", "v", "w", "p", "q", "r")
    xi_labels = tuple(f"t{j}" for j in range(1, 9))
    current_labels = ("x", "y", "z")
    theta_true = P.TRUE
    theta_initial_estimate = P.INITIAL_ESTIMATE
    default_arm_time = 600.0  # s, as the 3-DOF's: every BlueROV2 scenario gives its own
    # scenarios/bluerov2_heavy.yaml's, from a greedy search on a numba simulation: the
    # drag gains are large because their regressors (v, |v| v ~ 0.01-0.3) are small
    default_gains = {"alpha": 0.27, "gamma_M": 486.0, "gamma_Dl": 5400.0, "gamma_Dq": 405000.0,
                     "gamma_G": 13.5, "gamma_a": 0.4}
    gain_weights = P.GAIN_WEIGHTS
    non_negative = (tuple(P.PARAMETER_NAMES.index(f"m{i}{i}") for i in range(1, 7))
                    + tuple(range(P.SLICE_DL.start, P.SLICE_DQ.stop)))
    scale_indices = (0,)
    q0 = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    v0 = (0.0,) * 6
    # One sinusoid per thruster (the "single" design of tools/experiments/bluerov2_numba.py):
    # horizontals slow, verticals above the roll/pitch natural frequencies (~1.7-1.9 rad/s)
    # so roll and pitch stay moderate. The study (scenarios/bluerov2_heavy.yaml) uses sums
    # of sinusoids, which excite heave and yaw harder.
    default_inputs = {"amplitude": [0.15, 0.15, 0.15, 0.15, 0.12, 0.12, 0.12, 0.12],
                      "frequency": [0.31, 0.47, 0.73, 1.13, 2.9, 3.7, 4.3, 5.3],  # rad/s
                      "phase": [0.0, 1.1, 2.3, 0.6, 1.9, 0.3, 2.8, 1.5]}  # rad
    # The parts a fault set is read as: mass and inertia (rigid body and added mass),
    # drag (linear and quadratic), weight and buoyancy (W - B and the moment c), and
    # each thruster (its column of A).
    components = (
        ("mass", P.PARAMETER_NAMES[P.SLICE_M]),
        ("drag", P.PARAMETER_NAMES[P.SLICE_DL.start:P.SLICE_DQ.stop]),
        ("restoring", P.PARAMETER_NAMES[P.SLICE_G]),
        *((f"t{c}", tuple(f"a{r}{c}" for r in range(1, 7))) for c in range(1, 9)),
    )

    @property
    def dof_blocks(self) -> np.ndarray:
        """Surge, sway, heave, roll with pitch, and yaw (labels 0-4): each parameter in the
        equation it mainly enters (m_ij, dl_i, dq_i and a_ij in row i; W - B in heave, where
        k_z = cos(roll) cos(pitch) carries it; c_x in pitch, c_y and c_z in roll, with roll
        and pitch one group because c_z's moment, the largest restoring term, enters both
        at the angles the vehicle reaches). What ties the groups' scales is C(v) v (velocity
        products of 0.01-0.1) and the off-diagonal mass entries, zero on this vehicle: with
        m11 held, one common scale was still moving 3000 s after a mass change, which it
        reads as faults of the groups that lag (docs/plant-mismatch.md: per group, the
        real BlueROV2's wrong component reports fell from 40 % to 24 %)."""
        restoring = {"net_weight": 3, "moment_x": 5, "moment_y": 4, "moment_z": 4}

        def row(name):  # m_ij, a_ij: i; dl_i, dq_i: i
            if name in restoring:
                return restoring[name]
            return int(name[2] if name.startswith("d") else name[1])

        group = {1: 0, 2: 1, 3: 2, 4: 3, 5: 3, 6: 4}
        return np.array([group[row(name)] for name in self.parameter_names])

    # structure (numpy)
    def w_mass(self, a):
        return structure.w_mass(a)

    def coriolis_operator(self, v):
        return structure.coriolis_operator(v)

    def w_other(self, v, q, xi):
        return structure.w_other(v, q, xi)

    def mass_matrix(self, theta):
        return structure.mass_matrix(theta)

    def thrust_curve(self, xi):
        return structure.thrust(xi)  # the T200's

    # fast kernels (numba)
    def acceleration(self, theta, q, v, xi, v_relative=None):
        v = _f64(v)
        return kernels.acceleration(_f64(theta), _f64(q), v, _f64(xi),
                                    v if v_relative is None else _f64(v_relative))

    def kinematics(self, q, v):
        return kernels.kinematics(_f64(q), _f64(v))

    def relative_velocity(self, q, v, current):
        return kernels.relative_velocity(_f64(q), _f64(v), _f64(current))

    def observer_acceleration(self, theta, alpha, q, v, xi, v_obs):
        return kernels.observer_acceleration(_f64(theta), float(alpha), _f64(q), _f64(v),
                                             _f64(xi), _f64(v_obs))

    def nsaid_rates(self, gain_vector, q, v, xi, vhat, theta_hat):
        return kernels.nsaid_rates(_f64(gain_vector), self.gain_weights, _f64(q), _f64(v),
                                   _f64(xi), _f64(vhat), _f64(theta_hat))

    def nsaid_compensated_state_rates(self, gain_vector, q, v, xi, state, noise_std):
        state = _f64(state)
        if not math.isfinite(state.sum()):
            raise EstimatorDiverged("NS-AID state is not finite")
        return kernels.nsaid_compensated_rates(
            _f64(gain_vector), self.gain_weights, _f64(q), _f64(v), _f64(xi), state[:6],
            state[6:], _f64(noise_std))

    # With a water-track velocity v_r: one compiled call, not the base class's three.
    def observer_acceleration_water(self, theta, alpha, q, v, v_r, xi, v_obs):
        return kernels.observer_acceleration_water(_f64(theta), float(alpha), _f64(q),
                                                   _f64(v), _f64(v_r), _f64(xi), _f64(v_obs))

    def nsaid_rates_water(self, gain_vector, q, v, v_r, xi, vhat, theta_hat):
        return kernels.nsaid_rates_water(_f64(gain_vector), self.gain_weights, _f64(q),
                                         _f64(v), _f64(v_r), _f64(xi), _f64(vhat),
                                         _f64(theta_hat))

    def nsaid_compensated_state_rates_water(self, gain_vector, q, v, v_r, xi, state,
                                            noise_std, shared_noise=False):
        if shared_noise:  # a fitted current's v_r (rare): the base class's composition
            return super().nsaid_compensated_state_rates_water(
                gain_vector, q, v, v_r, xi, state, noise_std, shared_noise=True)
        state = _f64(state)
        if not math.isfinite(state.sum()):
            raise EstimatorDiverged("NS-AID state is not finite")
        return kernels.nsaid_compensated_rates_water(
            _f64(gain_vector), self.gain_weights, _f64(q), _f64(v), _f64(v_r), _f64(xi),
            state[:6], state[6:], _f64(noise_std))

    def compiled_kernels(self):
        if getattr(self, "_compiled", None) is None:
            self._compiled = kernels.bound_kernels(self.gain_weights)
        return self._compiled

    def configuration_from_pose(self, position, euler):
        """The (w, x, y, z) quaternion of each row's ZYX Euler angles."""
        half = 0.5 * np.asarray(euler, dtype=float)
        (cr, cp, cy), (sr, sp, sy) = np.cos(half).T, np.sin(half).T
        quaternion = np.column_stack([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                                      cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])
        return np.column_stack([position, quaternion])

    def normalize_q(self, q):
        q = np.array(q, dtype=float)
        q[3:7] /= np.linalg.norm(q[3:7])
        return q


MODEL = BlueROV2Heavy()

__all__ = ["MODEL", "BlueROV2Heavy", "SingularMassMatrix"]
