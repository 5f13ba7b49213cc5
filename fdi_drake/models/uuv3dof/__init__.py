"""The paper's 3-DOF (surge, heave, pitch) UUV as a `VehicleModel`: 34 parameters in the
blocks M, D1, D2, D3, G, a (``parameters``), the dynamics of eqs. (8)-(23) (``dynamics``,
plain numpy) and the same with its NS-AID laws compiled (``kernels``)."""

import math

import numpy as np

from ..base import CompiledKernels, ParameterBlock, VehicleModel
from . import dynamics, kernels, regressor_signals
from .parameters import (
    INDEX,
    NON_NEGATIVE,
    PAPER_INITIAL_ESTIMATE,
    PAPER_TRUE,
    PARAMETER_NAMES,
)


_ARRAY = np.ndarray
_FLOAT64 = np.dtype(np.float64)  # the builtin dtypes are singletons: `is` is the cheap test


def _floats(x):
    """A list of floats: the scalar code is 5-10x slower on numpy scalars."""
    return x.tolist() if type(x) is _ARRAY else x


def _array(x):
    """x as the float64 array the kernels take (the systems' views pass through)."""
    return x if type(x) is _ARRAY and x.dtype is _FLOAT64 else np.asarray(x, dtype=float)


class Uuv3Dof(VehicleModel):
    name = "uuv3dof"
    nq = nv = nu = 3
    parameter_names = PARAMETER_NAMES
    blocks = (
        ParameterBlock("M", 0, 4, "mass (m11, m12, m22, m33; eq. 10)"),
        ParameterBlock("D1", 4, 10, "drag D1 (weighted by |surge|; eqs. 16-17)"),
        ParameterBlock("D2", 10, 16, "drag D2 (weighted by |heave|)"),
        ParameterBlock("D3", 16, 22, "drag D3 (weighted by |pitch rate|)"),
        ParameterBlock("G", 22, 25, "gravity/buoyancy (eqs. 18-19)"),
        ParameterBlock("a", 25, 34, "actuators (A: row body axis, column thruster; "
                                    "eqs. 22-23)"),
    )
    q_labels = ("x", "z", "pitch")
    v_labels = ("surge", "heave", "pitch_rate")
    xi_labels = ("t1", "t2", "t3")
    current_labels = ("x", "z")
    theta_true = PAPER_TRUE
    theta_initial_estimate = PAPER_INITIAL_ESTIMATE
    default_arm_time = 600.0  # s: from the paper study's data (docs/method.md, "Detection")
    # Paper Sec. V-C.
    default_gains = {"alpha": 1.0, "gamma_M": 1.0, "gamma_D1": 20.0, "gamma_D2": 30.0,
                     "gamma_D3": 40.0, "gamma_G": 1.0, "gamma_a": 50.0}
    non_negative = NON_NEGATIVE
    # m11 fixes the scale; m33 the pitch row's own (``fdi_drake.fdi.rls``: the paper's
    # plant has a 2-D nullspace of W theta = 0).
    scale_indices = (INDEX["m11"], INDEX["m33"])
    q0 = (0.0, 0.0, 0.0)
    v0 = (0.0, 0.0, 0.0)
    default_inputs = {"amplitude": [1.0, 1.0, 1.0], "frequency": [0.7, 1.1, 2.0],  # rad/s
                      "phase": [0.0, -math.pi / 4, -math.pi / 3]}  # rad
    # The parts a fault set is read as: the hull's mass and drag (D1-D3 are one drag,
    # split by which speed weights it), weight and buoyancy, and each thruster (its
    # column of A).
    components = (
        ("mass", PARAMETER_NAMES[0:4]),
        ("drag", PARAMETER_NAMES[4:22]),
        ("restoring", PARAMETER_NAMES[22:25]),
        *((f"t{c}", tuple(f"a{r}{c}" for r in (1, 2, 3))) for c in (1, 2, 3)),
    )
    #: Parameters that appear only in the pitch row of W_pa (``fdi_drake.fdi.rls``).
    pitch_only = regressor_signals.PITCH_ONLY
    parameter_hint = "m11..m33, d1_11..d3_33, net_weight, buoy_x, buoy_z, a11..a33"
    num_regressor_signals = regressor_signals.NUM_SIGNALS

    @property
    def scale_blocks(self):
        """The pitch-only parameters as a block of their own (label 1): the pitch row
        shares m11, m22, m12 with the others through C(v) v, but at the paper's plant
        (m11 = m22, m12 = 0) their terms in it vanish, leaving it a scale of its own
        (``fdi_drake.fdi.rls``), which the structure alone (`rows_blocks`) cannot see."""
        return np.array([int(name in self.pitch_only) for name in self.parameter_names])

    # ---------------------------------------------------------------- structure
    def w_mass(self, a):
        return dynamics.w_mass(a)

    def coriolis_operator(self, v):
        return dynamics.ad_se2(v)

    def w_other(self, v, q, xi):
        return np.hstack([dynamics.w_drag(v), dynamics.w_gravity(q), -dynamics.g_actuator(xi)])

    def regressor(self, vdot, v, q, xi):
        return dynamics.regressor(vdot, v, q, xi)

    def mass_matrix(self, theta):
        return dynamics.mass_matrix(theta)

    def thrust_curve(self, xi):
        return dynamics.thrust_basis(xi)  # xi |xi|, eq. (21)

    # ---------------------------------------------------------------- fast forms
    # The compiled kernels (``kernels``: the scalar arithmetic of ``dynamics`` and ``nsaid``
    # in the same order) run at every derivative evaluation of the plant, the NS-AID and
    # the nominal observer; the systems pass float64 arrays (views of the context).
    def acceleration(self, theta, q, v, xi, v_relative=None):
        v = _array(v)
        return kernels.acceleration(_array(theta), _array(q), v, _array(xi),
                                    v if v_relative is None else _array(v_relative))

    def kinematics(self, q, v):
        return kernels.kinematics(_array(q), _array(v))

    def relative_velocity(self, q, v, current):
        return kernels.relative_velocity(_array(q), _array(v), _array(current))

    def plant_rates(self, theta, q, v, xi, current=None):
        q, v = _array(q), _array(v)
        if current is None:
            return kernels.plant_rates(_array(theta), q, v, _array(xi), v)
        return kernels.plant_rates_in_current(_array(theta), q, v, _array(xi), _array(current))

    def observer_acceleration(self, theta, alpha, q, v, xi, v_obs):
        return kernels.observer_acceleration(_array(theta), float(alpha), _array(q), _array(v),
                                             _array(xi), _array(v_obs))

    def nsaid_rates(self, gain_vector, q, v, xi, vhat, theta_hat):
        return kernels.nsaid_rates(_array(gain_vector), _array(q), _array(v), _array(xi),
                                   _array(vhat), _array(theta_hat))

    def nsaid_state_rates(self, gain_vector, q, v, xi, state):
        # The estimator's hot path passes float64 arrays: straight to the kernel.
        return kernels.nsaid_state_rates(gain_vector, q, v, xi, state)

    # With a water-track velocity v_r: one compiled call, not the base class's three.
    def observer_acceleration_water(self, theta, alpha, q, v, v_r, xi, v_obs):
        return kernels.observer_acceleration_water(_array(theta), float(alpha), _array(q),
                                                   _array(v), _array(v_r), _array(xi),
                                                   _array(v_obs))

    def nsaid_rates_water(self, gain_vector, q, v, v_r, xi, vhat, theta_hat):
        return kernels.nsaid_rates_water(_array(gain_vector), _array(q), _array(v),
                                         _array(v_r), _array(xi), _array(vhat),
                                         _array(theta_hat))

    def nsaid_state_rates_water(self, gain_vector, q, v, v_r, xi, state):
        return kernels.nsaid_state_rates_water(gain_vector, q, v, v_r, xi, state)

    def regressor_signals(self, v, q, xi):
        return regressor_signals.regressor_signals(_floats(v), _floats(q), _floats(xi))

    def regressor_from_signals(self, vdot, signals):
        return regressor_signals.regressor_from_signals(vdot, signals)

    def compiled_kernels(self):
        return CompiledKernels(laws=kernels.nsaid_rates_water, acceleration=kernels.acceleration)

    def acceleration_jacobian_v(self, theta, q, v, xi):
        """d vdot / d v (3 x 3), analytic (``fdi_drake.fdi.ekf``'s derivation)."""
        return dynamics.acceleration_jacobian_v(theta, q, v, xi)

    def configuration_from_pose(self, position, euler):
        """(x, z, pitch): the vertical plane's part of the pose."""
        position, euler = np.asarray(position, float), np.asarray(euler, float)
        return np.column_stack([position[:, 0], position[:, 2], euler[:, 1]])


MODEL = Uuv3Dof()

__all__ = ["MODEL", "Uuv3Dof"]
