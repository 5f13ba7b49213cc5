"""The REMUS 100: an underactuated torpedo-shaped AUV with a rudder, stern planes and one
propeller (MODELS-REMUS100.md; Fossen 2021, section 8.4.2).

q = (x, y, z, roll, pitch, yaw) (NED, ZYX Euler angles), nu = (u, v, w, p, q, r) about
the centre of buoyancy, xi = (rudder, stern planes, propeller speed) as commanded (rad,
rad, rpm; the FDI's `actuator:` section lags them as the fins' 0.1 s and the propeller's
1 s). Linear in 27 parameters (`parameters`, `structure`):

    W_pa theta_pa = [w_mass(nu_dot) + A(nu) w_mass(nu), W_drag(nu), W_g(q), -G_a(nu, xi)]

The published model is written in the velocity through the water nu_r (Fossen's
property 10.1 for a constant irrotational current). With the DVL's bottom track v and
water track v_r both measured, it is exact in the measured signals:

    M nu_r_dot = M v_dot + M (omega x (v - v_r), 0)      (nu_c's rate in the body frame)

so with a water track the mass block's columns are w_mass(omega x nu_c) + A(v_r)
w_mass(v_r), every hydrodynamic column is on v_r, and the propeller's advance speed is
the speed over ground |v|: the speed the logs' vehicle uses (on healthy_1 its surge
residual is 0.16 N RMS so, 3.9 N with the speed through the water:
tools/remus100_equation_fit.py).

Left out, each under 1 % of its equation's forces on the logs (docs/models.md):
surge and sway linear damping (faded by e^(-3 U_r) to < 0.1 N above 1 m/s), the hull's
induced drag (C_L^2 term: alpha^2 < 0.01), and the m z_g terms of v x (M v) in pitch and
yaw (1e-4 N m). The fins' and propeller's saturation is in the regressor (15 deg, 0-1525
rpm), applied to the lagged commands.
"""

import functools
import math

import numpy as np

from ...fdi.nsaid import EstimatorDiverged
from ..base import ParameterBlock, VehicleModel
from . import kernels, structure
from . import parameters as P


def _f64(a):
    return np.asarray(a, dtype=np.float64)


def _finite_state(state):
    state = _f64(state)
    if not math.isfinite(state.sum()):
        raise EstimatorDiverged("NS-AID state is not finite")
    return state


class Remus100(VehicleModel):
    name = "remus100"
    nq, nv, nu = 6, 6, 3
    parameter_names = P.PARAMETER_NAMES
    blocks = (
        ParameterBlock("M", P.SLICE_M.start, P.SLICE_M.stop,
                       "mass matrix: diagonal (rigid body + added mass), m z_g couplings"),
        ParameterBlock("D", P.SLICE_DRAG.start, P.SLICE_DRAG.stop,
                       "hull damping: linear, lift and drag, cross-flow"),
        ParameterBlock("G", P.SLICE_G.start, P.SLICE_G.stop,
                       "restoring: net weight W - B and moment c = r_g W - r_b B"),
        ParameterBlock("a", P.SLICE_ACT.start, P.SLICE_ACT.stop,
                       "fins' lift per U^2 delta and propeller coefficients"),
    )
    q_labels = ("x", "y", "z", "roll", "pitch", "yaw")
    v_labels = ("u", "v", "w", "p", "q", "r")
    xi_labels = ("rudder", "stern", "rpm")
    current_labels = ("x", "y", "z")
    theta_true = P.TRUE
    theta_initial_estimate = P.TRUE.copy()  # a start at the published values
    non_negative = tuple(range(6)) + (9, 10, 11, 12, 13, 14)  # M's diagonal, dl4.. cross_flow
    scale_indices = (0,)
    q0 = (0.0, 0.0, 10.0, 0.0, 0.0, 0.0)
    v0 = (0.0,) * 6  # at rest, as a log starts
    # Only what a sinusoid can be: fins swept about zero; the propeller's command is
    # clipped at 0, so it runs half the time (a simulated REMUS needs its own inputs).
    default_inputs = {"amplitude": [0.1, 0.05, 1500.0], "frequency": [0.2, 0.13, 0.01],
                      "phase": [0.0, 1.0, 0.5]}
    components = (
        ("mass", P.PARAMETER_NAMES[P.SLICE_M]),
        ("drag", P.PARAMETER_NAMES[P.SLICE_DRAG]),
        ("restoring", P.PARAMETER_NAMES[P.SLICE_G]),
        ("rudder", P.PARAMETER_NAMES[P.SLICE_RUDDER]),
        ("stern_planes", P.PARAMETER_NAMES[P.SLICE_STERN]),
        ("propeller", P.PARAMETER_NAMES[P.SLICE_PROP]),
    )

    @functools.cached_property
    def gain_weights(self) -> np.ndarray:
        """The natural weights (``models.natural_gains``: w_i = 1 / sum_r E[W_ri^2] / m_r)
        over the published operating envelope (`envelope_samples`), not along a
        simulation under sinusoids: the vehicle only moves as it does under its
        autopilot, at speed."""
        from ..natural_gains import weights_from_power
        vdot, v, q, xi = envelope_samples()
        masses = np.diag(self.mass_matrix(self.theta_true))
        power = sum((self.regressor(vdot[k], v[k], q[k], xi[k]) ** 2 / masses[:, None]).sum(axis=0)
                    for k in range(len(v)))
        return weights_from_power(self, power, len(v), "the envelope's states")

    # structure (numpy)
    def w_mass(self, a):
        return structure.w_mass(a)

    def coriolis_operator(self, v):
        return structure.coriolis_operator(v)

    def w_other(self, v, q, xi):
        return structure.w_other(v, q, xi)

    def coriolis_columns_water(self, v, v_r):
        """w_mass(omega x (v - v_r)) + A(v_r) w_mass(v_r) (module docstring)."""
        v, v_r = np.asarray(v, float), np.asarray(v_r, float)
        current_rate = np.concatenate([np.cross(v[3:], v[:3] - v_r[:3]), np.zeros(3)])
        return self.w_mass(current_rate) + self.coriolis_operator(v_r) @ self.w_mass(v_r)

    def w_other_water(self, v, v_r, q, xi):
        v = np.asarray(v, float)  # the speed over ground as g_actuator writes |v|
        ground_speed = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        return structure.w_other(v_r, q, xi, ground_speed=ground_speed)

    def mass_matrix(self, theta):
        return structure.mass_matrix(theta)

    # fast kernels (numba): both velocities, v_r = v in still water
    def acceleration(self, theta, q, v, xi, v_relative=None):
        v = _f64(v)
        return kernels.acceleration(_f64(theta), _f64(q), v, _f64(xi),
                                    v if v_relative is None else _f64(v_relative))

    def kinematics(self, q, v):
        q, v = np.asarray(q, float), np.asarray(v, float)
        phi, theta = q[3], q[4]
        rotation = structure.euler_rotation(*q[3:6])
        t = np.array([[1.0, np.sin(phi) * np.tan(theta), np.cos(phi) * np.tan(theta)],
                      [0.0, np.cos(phi), -np.sin(phi)],
                      [0.0, np.sin(phi) / np.cos(theta), np.cos(phi) / np.cos(theta)]])
        return np.concatenate([rotation @ v[:3], t @ v[3:]])

    def relative_velocity(self, q, v, current):
        # MODELS-REMUS100.md: nu_c = [V_c cos(beta_c - psi), V_c sin(beta_c - psi), 0, ...],
        # the current turned by the heading alone (its vertical part unused); on the logs
        # v - water track fits this to the noise (0.0223 m/s in w) and not the full
        # rotation (0.0235 m/s: a 0.3 m/s current's share c sin(pitch) in w)
        psi = float(np.asarray(q, float)[5])
        c, s = math.cos(psi), math.sin(psi)
        cx, cy = float(current[0]), float(current[1])
        return np.asarray(v, float) - np.array([c * cx + s * cy, -s * cx + c * cy,
                                                0.0, 0.0, 0.0, 0.0])

    # The laws: in still water as with a water track v_r = v (bit for bit the same).
    def nsaid_rates(self, gain_vector, q, v, xi, vhat, theta_hat):
        v = _f64(v)
        return kernels.laws(_f64(gain_vector), self.gain_weights, _f64(q), v, v, _f64(xi),
                            _f64(vhat), _f64(theta_hat))

    def nsaid_rates_water(self, gain_vector, q, v, v_r, xi, vhat, theta_hat):
        return kernels.laws(_f64(gain_vector), self.gain_weights, _f64(q), _f64(v), _f64(v_r),
                            _f64(xi), _f64(vhat), _f64(theta_hat))

    def nsaid_compensated_state_rates(self, gain_vector, q, v, xi, state, noise_std):
        state, v = _finite_state(state), _f64(v)
        return kernels.compensated_laws(_f64(gain_vector), self.gain_weights, _f64(q), v, v,
                                        _f64(xi), state[:6], state[6:], _f64(noise_std), False)

    def nsaid_compensated_state_rates_water(self, gain_vector, q, v, v_r, xi, state,
                                            noise_std, shared_noise=False):
        # the estimator's hot call (13 laws per derivative evaluation): the finiteness
        # check in the same compiled call
        rates = kernels.compensated_state_laws(
            _f64(gain_vector), self.gain_weights, _f64(q), _f64(v), _f64(v_r), _f64(xi),
            _f64(state), _f64(noise_std), not shared_noise)
        if rates.size == 0:
            raise EstimatorDiverged("NS-AID state is not finite")
        return rates

    def observer_acceleration_water(self, theta, alpha, q, v, v_r, xi, v_obs):
        return kernels.observer_acceleration(_f64(theta), float(alpha), _f64(q), _f64(v),
                                             _f64(v_r), _f64(xi), _f64(v_obs))

    def configuration_from_pose(self, position, euler):
        return np.column_stack([position, euler])  # q is the pose itself


def envelope_samples(count=400, seed=0):
    """(vdot, v, q, xi) drawn over MODELS-REMUS100.md's operating envelope: 1-2.5 m/s
    through the water, small sway and heave, yaw rates of a heading autopilot and roll and
    pitch rates near zero, fins within a few degrees, 700-1500 rpm."""
    rng = np.random.default_rng(seed)
    v = np.column_stack([rng.uniform(1.0, 2.5, count),
                         rng.normal(0.0, [[0.05, 0.05, 0.005, 0.005, 0.03]], (count, 5))])
    vdot = rng.normal(0.0, [[0.02, 0.01, 0.01, 0.005, 0.002, 0.005]], (count, 6))
    q = np.column_stack([np.zeros((count, 3)), rng.normal(0.0, [[0.02, 0.05]], (count, 2)),
                         rng.uniform(-np.pi, np.pi, count)])
    xi = np.column_stack([rng.normal(0.0, 0.08, count), rng.normal(0.0, 0.04, count),
                          rng.uniform(700.0, 1500.0, count)])
    return vdot, v, q, xi


MODEL = Remus100()

__all__ = ["MODEL", "Remus100", "envelope_samples"]
