"""The model interface: what a vehicle model gives every layer of fdi-drake.

A model is a second-order vehicle whose plant and actuator parameters enter linearly,
W_pa(vdot, v, q, xi) theta_pa = 0 (paper eqs. (2)-(3)), of the Kirchhoff form

    M vdot + C(v) v + (the rest: drag, restoring terms) = tau(xi),   C(v) v = A(v) M v,

so that the regressor splits as

    W_pa(vdot, v, q, xi) = [w_mass(vdot) + A(v) w_mass(v),  w_other(v, q, xi)]

with theta_M = theta[blocks["M"]] the mass block (first) and w_other the columns of every
other block (drag, restoring, and -G_a(xi) for the actuators). From this structure the
NS-AID laws (Lyapunov function of eq. (33), notes section 1) are the same for every model:

    M^ vhat_dot = (the model's force under theta_hat at the measured v) - alpha M^ dv
    theta_M_dot = gamma_M (w_mass(v)^T A(v)^T dv + w_mass(dv)^T (vhat_dot + alpha dv))
    theta_k_dot = +gamma_k w_other(v, q, xi)[:, block k]^T dv        (every other block)

(gamma times the model's fixed `gain_weights`, per parameter, when it has them: any positive
diagonal Gamma keeps Vdot = -alpha dv^T M dv)

so that Vdot = -alpha dv^T M dv (M the plant's; psi2 = vhat_dot + alpha dv uses the
symmetry of M: dv^T M(dtheta) psi2 = psi2^T M(dtheta) dv).

`reference_nsaid_rates` writes them with numpy from the structure; a model's
`nsaid_rates` is the fast (compiled) form of the same, and tests check the two agree.

Water-track velocity (a DVL's velocity relative to the water, v_r): the plant in a current
has its drag on v_r and its mass and Coriolis terms on v (`plant_rates`), so

    W_pa(vdot, v, v_r, q, xi) = [w_mass(vdot) + A(v) w_mass(v),  w_other(v_r, q, xi)]

(`regressor_water`) has W_pa theta_pa = 0 along its motion, current or not. This needs of
a model that w_other depends on v only through its drag columns, and that its
`acceleration(..., v_relative=v_r)` puts exactly those on v_r (both built-in models do:
their restoring and actuator columns are functions of q and xi alone). With a measured
v_r the laws are the same derivation with w_other(v_r, q, xi) and the observer's force at
(v, v_r) (`reference_nsaid_rates` with `v_r`; `nsaid_rates_water` their fast form from
two calls of `nsaid_rates`), and Vdot = -alpha dv^T M dv holds on a plant in a current.

A new model is a subclass of `VehicleModel` filling in the attributes and methods below,
and an instance of it that a scenario's ``model:`` names (``fdi_drake.models.registry``):
in the user's own package, declared as an entry point in the group ``fdi_drake.models``
or named by its module path ``package.module:NAME``; a built-in one is a folder under
``fdi_drake/models/`` listed in ``fdi_drake.models.MODELS``.

Size: the interface is one class, every method a model may override beside its default,
read as a whole by whoever writes a model; the reference laws share its structure.
"""

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..fdi.nsaid import EstimatorDiverged, noise_compensated_rates
from .scale_blocks import rows_blocks


@dataclass(frozen=True)
class ParameterBlock:
    """A block of theta_pa sharing one adaptation gain, ``gamma_<name>``."""
    name: str          # "M" for the mass block (it must be the first); e.g. "D1", "G", "a"
    start: int
    stop: int
    description: str   # one line, for the scenario's comments and error messages

    @property
    def slice(self) -> slice:
        return slice(self.start, self.stop)

    @property
    def gain_name(self) -> str:
        return f"gamma_{self.name}"


class VehicleModel:
    """Base class of the vehicle models. Subclasses set the class attributes and
    implement the methods marked `NotImplementedError`.

    Attributes:
      name: the scenario's ``model:`` key, e.g. "uuv3dof".
      nq, nv, nu: sizes of q (configuration), v (body velocity), xi (commands).
      parameter_names: theta_pa's entries, in order (names used by faults, overrides).
      blocks: the ParameterBlocks, in order, covering theta_pa; blocks[0] is "M".
      q_labels, v_labels, xi_labels: short ASCII names of each entry (CSV columns
        "q_<label>", figure axes), e.g. ("x", "z", "pitch").
      current_labels: world-frame current components the plant takes, e.g. ("x", "z").
      theta_true: the published (or paper's) true parameters.
      theta_initial_estimate: the estimator's default start.
      default_gains: {"alpha": ..., "gamma_<block>": ...} for every block. A model that
        leaves it out gets gains from its own scales (``models.natural_gains``: alpha 1,
        every gamma 0.3) with the natural `gain_weights` below, measured once on first use.
      gain_weights: None, or fixed positive per-parameter factors on gamma_<block>
        (Gamma = diag(gamma_block(i) w_i)): for blocks whose entries differ in scale,
        e.g. the translational and rotational rows of a 6-DOF vehicle. Left out: None
        for a model that gives `default_gains`, else ``natural_gain_weights`` (each
        parameter's error decaying at the same nominal rate).
      trusted_values: whether `theta_true` are values to compare with (published or
        identified; the default): False for a model whose values are guesses, whose
        scenarios then default to the vehicle's own converged estimate as the nominal,
        the detector's and the isolator's (``nominal: latched``).
      default_arm_time: the detector's arm time (s) when a scenario gives none, e.g. the
        paper's 600 s; left out, "auto": armed once the estimate of a fault-free pilot
        run has converged (``fdi_drake.app.arm_pilot``).
      non_negative: indices of parameters >= 0 for any vehicle (projection).
      scale_indices: indices the baselines (RLS, EKF) fix to remove W theta = 0's
        nullspace (the scale, and any other symmetric direction of the model).
      q0, v0: the default initial state.
      default_inputs: {"amplitude", "frequency", "phase"}: nu values each, the scenario's
        default sinusoidal commands xi_j = amplitude_j sin(frequency_j t + phase_j).
      components: the vehicle's parts as (name, parameter names) pairs, each parameter
        in at most one: what a fault set is read as (``fdi_drake.fdi.components``), e.g.
        ("t5", column 5 of A), ("drag", the drag coefficients). By default one per block.
    """

    name: str
    nq: int
    nv: int
    nu: int
    parameter_names: tuple[str, ...]
    blocks: tuple[ParameterBlock, ...]
    q_labels: tuple[str, ...]
    v_labels: tuple[str, ...]
    xi_labels: tuple[str, ...]
    current_labels: tuple[str, ...]
    theta_true: np.ndarray
    theta_initial_estimate: np.ndarray
    trusted_values: bool = True
    default_arm_time: float | str = "auto"
    non_negative: tuple[int, ...] = ()
    scale_indices: tuple[int, ...] = (0,)
    q0: tuple[float, ...]
    v0: tuple[float, ...]
    default_inputs: dict
    components: tuple[tuple[str, tuple[str, ...]], ...] | None = None

    # ---------------------------------------------------------------- derived

    # Non-data descriptors: a subclass's class attribute, or an instance attribute set in
    # __init__ (models.asymmetric), replaces them.
    @functools.cached_property
    def default_gains(self) -> dict:
        """A model that gives no `default_gains`: ``natural_gains`` (docstring above)."""
        from .natural_gains import natural_gains
        return natural_gains(self)

    @functools.cached_property
    def gain_weights(self) -> np.ndarray | None:
        """Left out: None beside the model's own `default_gains`, else the natural
        weights of its plant under its `default_inputs` (``natural_gain_weights``)."""
        if self.gives_gains:
            return None
        from .natural_gains import natural_gain_weights
        return natural_gain_weights(self)

    @property
    def gives_gains(self) -> bool:
        """Whether the model states its `default_gains` (else they are natural)."""
        return not isinstance(getattr(type(self), "default_gains", None),
                              functools.cached_property)

    @property
    def component_list(self) -> tuple[tuple[str, tuple[str, ...]], ...]:
        """`components`, or one component per block (named as the block) without them."""
        if self.components is not None:
            return tuple(self.components)
        return tuple((b.name, tuple(self.parameter_names[b.slice])) for b in self.blocks)

    @property
    def component_names(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.component_list)

    @property
    def num_parameters(self) -> int:
        return len(self.parameter_names)

    @property
    def index(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.parameter_names)}

    @functools.cached_property
    def scale_blocks(self) -> np.ndarray:
        """An integer label per parameter (0, 1, ... in order of first parameter): the
        blocks of parameters that share a row of W_pa, directly or through others
        (`rows_blocks`). A block's rows involve no other parameter, so W theta = 0 leaves
        each block a scale of its own (the 4-DOF example's heave row); what the relative
        isolation fits one scale on with ``isolation.scales: per_block``. A model whose
        rows decouple only at particular parameter values (the 3-DOF's pitch row, at
        m11 = m22) says so by overriding this."""
        return rows_blocks(self)

    @property
    def dof_blocks(self) -> np.ndarray:
        """An integer label per parameter, as `scale_blocks`: groups of the equations (one
        per degree of freedom, or several) that W theta = 0 ties only through terms the
        vehicle's motion seldom excites (Coriolis products of velocities, off-diagonal
        mass entries that are zero on the vehicle), so that the estimate pins each group's
        scale well and the scale between groups poorly; what ``isolation.scales: per_dof``
        fits one scale on. By default the exact blocks (`scale_blocks`): a model says
        where its rows are tied weakly by overriding this."""
        return self.scale_blocks

    def from_plant_parameters(self, theta) -> np.ndarray:
        """The plant's parameters (its model's; along the last axis) as this model writes
        them: the same array for a model that is its plant's (``models.asymmetric`` adds
        reverse copies)."""
        return np.asarray(theta, dtype=float)

    def fault_parameters(self, name) -> tuple[str, ...]:
        """The parameters of this model that a fault on the plant's `name` changes."""
        return (name,)

    def block(self, name) -> ParameterBlock:
        return next(b for b in self.blocks if b.name == name)

    @property
    def gain_names(self) -> tuple[str, ...]:
        """alpha, then gamma_<block> for each block: the order of `gain_vector`."""
        return ("alpha",) + tuple(b.gain_name for b in self.blocks)

    def gain_vector(self, gains: dict) -> np.ndarray:
        """[alpha, gamma per block] as the kernels take it."""
        return np.array([float(gains[n]) for n in self.gain_names])

    def gamma_per_parameter(self, gains: dict) -> np.ndarray:
        gamma = np.empty(self.num_parameters)
        for b in self.blocks:
            gamma[b.slice] = float(gains[b.gain_name])
        return gamma if self.gain_weights is None else gamma * self.gain_weights

    # ---------------------------------------------------------------- structure (numpy)

    def w_mass(self, a) -> np.ndarray:
        """(nv, |M block|): M a = w_mass(a) theta_M."""
        raise NotImplementedError

    def coriolis_operator(self, v) -> np.ndarray:
        """A(v) (nv, nv) with C(v) v = A(v) M v."""
        raise NotImplementedError

    def w_other(self, v, q, xi) -> np.ndarray:
        """(nv, p - |M block|): the columns of every block after M (actuators as -G_a)."""
        raise NotImplementedError

    def regressor(self, vdot, v, q, xi) -> np.ndarray:
        """W_pa(vdot, v, q, xi) (nv, p) with W_pa theta_pa = 0 along the plant's motion."""
        w_m = self.w_mass(vdot) + self.coriolis_operator(v) @ self.w_mass(v)
        return np.hstack([w_m, self.w_other(v, q, xi)])

    def regressor_water(self, vdot, v, v_r, q, xi) -> np.ndarray:
        """W_pa with the drag on the velocity relative to the water `v_r` (module
        docstring): W_pa theta_pa = 0 along the plant's motion in a current."""
        w_m = self.w_mass(vdot) + self.coriolis_columns_water(v, v_r)
        return np.hstack([w_m, self.w_other_water(v, v_r, q, xi)])

    def coriolis_columns_water(self, v, v_r) -> np.ndarray:
        """The mass block's columns of W_pa besides w_mass(vdot) with a measured `v_r`:
        A(v) w_mass(v) (module docstring). A model whose whole equation is in v_r
        (``models.remus100``) overrides this and `w_other_water`, and then its own
        `nsaid_rates_water` (the composition below assumes these defaults)."""
        return self.coriolis_operator(v) @ self.w_mass(v)

    def w_other_water(self, v, v_r, q, xi) -> np.ndarray:
        """w_other with a measured `v_r`: w_other(v_r, q, xi) (module docstring)."""
        return self.w_other(v_r, q, xi)

    def mass_matrix(self, theta) -> np.ndarray:
        """M(theta) (nv, nv), from theta_M."""
        raise NotImplementedError

    def thrust_curve(self, xi) -> np.ndarray:
        """Each thruster's thrust as a function of its own command, up to the actuator
        matrix's gain: tau = A thrust_curve(xi). Elementwise on any array of commands
        whose last axis is the inputs (nu). Default: linear, thrust proportional to the
        command. What the plant's reverse thrust ratio acts on (``fdi.actuators``)."""
        return np.asarray(xi, dtype=float)

    # ---------------------------------------------------------------- RLS signals

    @property
    def num_regressor_signals(self) -> int:
        return self.nv * self.num_parameters

    def regressor_signals(self, v, q, xi):
        """Signals that W_pa(0, v, q, xi) is linear in (the RLS baseline filters them):
        by default its entries; a model may give a shorter list."""
        return self.regressor(np.zeros(self.nv), v, q, xi).ravel().tolist()

    def regressor_from_signals(self, vdot, signals) -> np.ndarray:
        """W_pa from vdot and (possibly filtered) `regressor_signals`:
        W_pa(0, ...) + [w_mass(vdot), 0]."""
        w = np.array(signals, dtype=float).reshape(self.nv, self.num_parameters)
        w[:, self.blocks[0].slice] += self.w_mass(vdot)
        return w

    # ---------------------------------------------------------------- fast kernels

    def acceleration(self, theta, q, v, xi, v_relative=None) -> np.ndarray:
        """vdot of the plant (nv), drag on `v_relative` when given (a current)."""
        raise NotImplementedError

    def kinematics(self, q, v) -> np.ndarray:
        """qdot (nq) from the body velocity."""
        raise NotImplementedError

    def relative_velocity(self, q, v, current) -> np.ndarray:
        """The body velocity relative to the water for a world-frame `current`."""
        raise NotImplementedError

    def plant_rates(self, theta, q, v, xi, current=None) -> np.ndarray:
        """[qdot, vdot] of the plant (nq + nv), drag on the velocity relative to a
        world-frame `current` when given: one call per plant derivative evaluation."""
        v_relative = None if current is None else self.relative_velocity(q, v, current)
        return np.concatenate([self.kinematics(q, v),
                               self.acceleration(theta, q, v, xi, v_relative)])

    def observer_acceleration(self, theta, alpha, q, v, xi, v_obs) -> np.ndarray:
        """eq. (24) with theta held: M^-1 (force under theta at v) - alpha (v_obs - v)."""
        return (np.asarray(self.acceleration(theta, q, v, xi))
                - alpha * (np.asarray(v_obs, float) - np.asarray(v, float)))

    def observer_acceleration_water(self, theta, alpha, q, v, v_r, xi, v_obs) -> np.ndarray:
        """`observer_acceleration` with the drag on the measured water-relative velocity
        `v_r` (module docstring, "Water-track velocity")."""
        return (np.asarray(self.acceleration(theta, q, v, xi, v_relative=v_r))
                - alpha * (np.asarray(v_obs, float) - np.asarray(v, float)))

    def nsaid_rates(self, gain_vector, q, v, xi, vhat, theta_hat) -> np.ndarray:
        """(vhat_dot, theta_hat_dot) (nv + p): the compiled form of
        `reference_nsaid_rates`; the base class falls back to the reference."""
        return reference_nsaid_rates(self, gain_vector, q, v, xi, vhat, theta_hat)

    def nsaid_state_rates(self, gain_vector, q, v, xi, state) -> np.ndarray:
        """`nsaid_rates` on the estimator's whole state [vhat, theta_hat] (float64 arrays,
        as the NsAidEstimator passes them), raising EstimatorDiverged if it is not finite:
        one call per derivative evaluation, so a model may compile the check with the laws."""
        state = np.asarray(state, dtype=float)
        if not math.isfinite(state.sum()):  # one sum: NaN and inf both survive it
            raise EstimatorDiverged("NS-AID state is not finite")
        return np.asarray(self.nsaid_rates(gain_vector, q, v, xi, state[:self.nv],
                                           state[self.nv:]), dtype=float)

    def nsaid_rates_water(self, gain_vector, q, v, v_r, xi, vhat, theta_hat) -> np.ndarray:
        """`reference_nsaid_rates` with the drag on the measured water-relative velocity
        `v_r`, composed from the model's fast forms (two `nsaid_rates`, one
        `acceleration`): with dv = vhat - v,

        - the non-mass laws gamma_k w_other(v_r)^T dv are those of `nsaid_rates` at v_r
          with vhat = v_r + dv (w_other's only v is v_r; the mass law's A is not used);
        - the mass law is that of `nsaid_rates` at v, whose psi2 is still water's,
          plus gamma_M w_mass(dv)^T (psi2 - psi2 at v), psi2 = M^-1 (force at v, v_r);
        - vhat_dot = psi2 - alpha dv.
        """
        nv = self.nv
        gain_vector = np.asarray(gain_vector, dtype=float)
        v, v_r = np.asarray(v, dtype=float), np.asarray(v_r, dtype=float)
        vhat = np.asarray(vhat, dtype=float)
        alpha, dv = gain_vector[0], vhat - v
        at_v = np.asarray(self.nsaid_rates(gain_vector, q, v, xi, vhat, theta_hat), float)
        rates = np.array(self.nsaid_rates(gain_vector, q, v_r, xi, v_r + dv, theta_hat),
                         dtype=float)
        psi2 = np.asarray(self.acceleration(theta_hat, q, v, xi, v_relative=v_r), float)
        rates[:nv] = psi2 - alpha * dv
        m = self.blocks[0].slice
        mass = slice(nv + m.start, nv + m.stop)
        gain = gain_vector[1] * (1.0 if self.gain_weights is None
                                 else np.asarray(self.gain_weights, float)[m])
        rates[mass] = at_v[mass] + gain * (self.w_mass(dv).T @ (psi2 - alpha * dv - at_v[:nv]))
        return rates

    def nsaid_state_rates_water(self, gain_vector, q, v, v_r, xi, state) -> np.ndarray:
        """`nsaid_state_rates` with the drag on the measured `v_r` (`nsaid_rates_water`)."""
        state = np.asarray(state, dtype=float)
        if not math.isfinite(state.sum()):
            raise EstimatorDiverged("NS-AID state is not finite")
        return self.nsaid_rates_water(gain_vector, q, v, v_r, xi, state[:self.nv],
                                      state[self.nv:])

    def nsaid_compensated_state_rates_water(self, gain_vector, q, v, v_r, xi, state,
                                            noise_std, shared_noise=False) -> np.ndarray:
        """`nsaid_state_rates_water` compensated for independent noise of std `noise_std`
        in both the measured v and v_r: the second differences of
        ``fdi.nsaid.noise_compensated_rates`` in v and in v_r (independent noise: no cross
        term), 4 nv + 2 evaluations of the laws. `shared_noise`: v_r is v less a fitted
        current (``fdi.current_fit``), one noise in both: v and v_r moved together."""
        if shared_noise:
            offset = np.asarray(v_r, float) - np.asarray(v, float)
            return noise_compensated_rates(
                lambda v_m: self.nsaid_state_rates_water(gain_vector, q, v_m, v_m + offset,
                                                         xi, state), v, noise_std)
        in_v = noise_compensated_rates(
            lambda v_m: self.nsaid_state_rates_water(gain_vector, q, v_m, v_r, xi, state),
            v, noise_std)
        in_v_r = noise_compensated_rates(
            lambda v_rm: self.nsaid_state_rates_water(gain_vector, q, v, v_rm, xi, state),
            v_r, noise_std)
        return in_v + in_v_r - self.nsaid_state_rates_water(gain_vector, q, v, v_r, xi, state)

    def nsaid_compensated_state_rates(self, gain_vector, q, v, xi, state,
                                      noise_std) -> np.ndarray:
        """`nsaid_state_rates` compensated for the mean bias of noise of std `noise_std`
        (nv) in the measured v (``fdi_drake.fdi.nsaid.noise_compensated_rates``): 2 nv + 1
        evaluations of the laws, so a model may compile the loop with them."""
        return noise_compensated_rates(
            lambda v_m: self.nsaid_state_rates(gain_vector, q, v_m, xi, state), v, noise_std)

    def acceleration_jacobian_v(self, theta, q, v, xi) -> np.ndarray:
        """d vdot / d v (nv x nv) in still water; central differences unless a model
        writes it out (the EKF baseline's Jacobian)."""
        v = np.asarray(v, dtype=float)
        jacobian = np.empty((self.nv, self.nv))
        for j in range(self.nv):
            step = 1e-6 * max(1.0, abs(v[j]))
            up, down = v.copy(), v.copy()
            up[j] += step
            down[j] -= step
            jacobian[:, j] = (np.asarray(self.acceleration(theta, q, up, xi))
                              - np.asarray(self.acceleration(theta, q, down, xi))) / (2 * step)
        return jacobian

    def natural_scales(self, theta) -> np.ndarray:
        """Each parameter's natural scale at `theta`: per block,

            s_i = sqrt(w_i) RMS_j(|theta_j| / sqrt(w_j))   over the block's non-zero theta_j,

        w the `gain_weights` (1 without). The weights are a size squared per entry
        (BlueROV2: L^(2 n), n the rotational order), so theta_j / sqrt(w_j) brings every
        entry of a block to one size (a mass, 20-32 kg for M's diagonal with the inertias
        divided by L^2) and sqrt(w_i) gives it back the entry's own dimension: m12 gets a
        mass, m45 an inertia (x L^2), a15 a force per unit thrust, a65 a moment arm. NaN
        for a block with no non-zero entry. What a zero parameter's fault offset is
        measured in (isolability campaigns), and its uncertainty (the EKF's relative
        covariance)."""
        theta = np.asarray(theta, dtype=float)
        size = (np.ones(theta.size) if self.gain_weights is None
                else np.sqrt(np.asarray(self.gain_weights, dtype=float)))
        scales = np.full(theta.size, np.nan)
        for block in self.blocks:
            reduced = theta[block.slice] / size[block.slice]
            reduced = reduced[reduced != 0.0]
            if reduced.size:
                scales[block.slice] = size[block.slice] * math.sqrt(np.mean(reduced ** 2))
        return scales

    def compiled_kernels(self):
        """The model's compiled laws as plain numba functions, for compiled code that
        composes them (``models.asymmetric``), or None (the default: composed in Python).
        A `CompiledKernels` of functions with the signatures of its fields."""
        return None

    def warm_up(self) -> float:
        """Call every fast form once (numba compiles, or loads its cache, on the first
        call), so a run's timing starts after it; the seconds it took."""
        import time
        start = time.perf_counter()
        theta = np.asarray(self.theta_true, dtype=float)
        q, v = np.asarray(self.q0, dtype=float), np.asarray(self.v0, dtype=float) + 0.1
        xi = np.full(self.nu, 0.1)
        current = np.zeros(len(self.current_labels))
        gains = self.gain_vector(self.default_gains)
        self.plant_rates(theta, q, v, xi)
        self.plant_rates(theta, q, v, xi, current)
        self.acceleration(theta, q, v, xi, v)
        self.observer_acceleration(theta, float(gains[0]), q, v, xi, v)
        self.nsaid_rates(gains, q, v, xi, v, theta)
        self.observer_acceleration_water(theta, float(gains[0]), q, v, v, xi, v)
        self.nsaid_rates_water(gains, q, v, v, xi, v, theta)
        return time.perf_counter() - start

    def configuration_from_pose(self, position, euler) -> np.ndarray:
        """q (n, nq) from positions (n, 3: NED, m) and ZYX Euler angles (n, 3: roll,
        pitch, yaw, rad), as a vehicle's log writes them (``LogColumns``). A model that
        cannot say gives None (the log then names its q columns)."""
        return None

    def normalize_q(self, q) -> np.ndarray:
        """q with any unit-norm part (a quaternion) renormalised; identity by default."""
        return np.asarray(q, dtype=float)


@dataclass(frozen=True)
class CompiledKernels:
    """A model's compiled (numba) laws, `VehicleModel.compiled_kernels`:

    - laws(gains, q, v, v_r, xi, vhat, theta): `nsaid_rates_water` (v_r = v: `nsaid_rates`);
    - acceleration(theta, q, v, xi, v_r): `acceleration` with the drag on v_r;
    - compensated(gains, q, v, xi, vhat, theta, noise_std) and
      compensated_water(gains, q, v, v_r, xi, vhat, theta, noise_std): the
      noise-compensated laws, or None where the model has no compiled form of them.
    """
    laws: object
    acceleration: object
    compensated: object = None
    compensated_water: object = None


def reference_nsaid_rates(model, gain_vector, q, v, xi, vhat, theta_hat, v_r=None):
    """The NS-AID laws from the model's structure (module docstring), in numpy; with
    `v_r` (a measured water-relative velocity) the drag on it: the observer's force at
    (v, v_r), and the model's `coriolis_columns_water` and `w_other_water` (by default
    A(v) w_mass(v) and w_other(v_r, q, xi))."""
    gain_vector = np.asarray(gain_vector, dtype=float)
    alpha = gain_vector[0]
    v, vhat = np.asarray(v, float), np.asarray(vhat, float)
    dv = vhat - v
    vhat_dot = np.asarray(
        model.observer_acceleration(theta_hat, alpha, q, v, xi, vhat) if v_r is None else
        model.observer_acceleration_water(theta_hat, alpha, q, v, v_r, xi, vhat))
    water = v_r is not None
    v_r = v if v_r is None else np.asarray(v_r, float)
    m = model.blocks[0].slice
    theta_dot = np.empty(model.num_parameters)
    if water:
        coriolis_dv = model.coriolis_columns_water(v, v_r).T @ dv
        other = model.w_other_water(v, v_r, q, xi)
    else:
        coriolis_dv = model.w_mass(v).T @ (model.coriolis_operator(v).T @ dv)
        other = model.w_other(v, q, xi)
    theta_dot[m] = coriolis_dv + model.w_mass(dv).T @ (vhat_dot + alpha * dv)
    theta_dot[m.stop:] = other.T @ dv
    for k, b in enumerate(model.blocks):
        theta_dot[b.slice] *= gain_vector[1 + k]
    if model.gain_weights is not None:
        theta_dot *= model.gain_weights
    return np.concatenate([vhat_dot, theta_dot])
