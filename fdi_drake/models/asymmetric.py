"""Asymmetric actuators: forward and reverse coefficients per thruster, both estimated.

A real thruster pushes less in reverse than forward (70-80 % is typical), which a model
with one coefficient per thruster and direction of force cannot express: the estimate of
A then depends on how often each thruster ran backwards, and the FDI reads a change in
that mix as a fault. Splitting each command into its forward and reverse parts,
xi = xi+ + xi- (xi+ = max(xi, 0), xi- = min(xi, 0)), and giving each part its own copy of
the actuator block,

    tau = G_a(xi+) theta_a + G_a(xi-) theta_a_rev,

keeps the model linear in its parameters (W_pa theta_pa = 0 with W's actuator columns
-G_a(xi+) and -G_a(xi-)), so NS-AID and QS-FI apply unchanged. It needs of the base model
only that its actuator block comes last and that G_a(xi) is linear in a thrust f_j(xi_j)
per input with f_j(0) = 0 (both vehicles here: the 3-DOF's f = xi |xi|, the BlueROV2's
T200 curve); then G_a(xi) = G_a(xi+) + G_a(xi-), and with theta_a_rev = theta_a the model is
the base model exactly.

The reverse copy of a parameter is named ``<name>_rev`` and sits in the actuator block
(one gain, ``gamma_a``). A fault that names a base actuator parameter changes both its
copies (a thruster that loses a blade loses it in both directions): `fault_parameters`.
Each component of the base model gets the reverse copies of its parameters.

The fast forms are the base model's kernels, composed (no new compiled code): with
theta_r the parameters with theta_a replaced by theta_a_rev, the reverse thrust's
acceleration is Delta = acc(theta_r, xi-) - acc(theta_r, 0) (the rest cancels), and the
NS-AID laws, whose only dependence on the actuators is through vhat_dot (in the mass
block's law, linearly) and through the actuator block's own law, are

    rates = r(xi+, theta) + [r(xi-, theta_r) - r(0, theta_r)]   on vhat and the mass block,
    theta_a_dot = r(xi+, theta)[a],   theta_a_rev_dot = r(xi-, theta_r)[a],

r the base model's `nsaid_rates` (the other blocks' laws do not depend on xi or theta).
Tests check these against `reference_nsaid_rates` of the wrapped structure.
"""

import math

import numba
import numpy as np

from ..fdi.nsaid import EstimatorDiverged
from .base import ParameterBlock, VehicleModel

REVERSE_SUFFIX = "_rev"


class AsymmetricActuators(VehicleModel):
    """`base` with forward and reverse coefficients per thruster (module docstring)."""

    def __init__(self, base: VehicleModel, actuator_block: str = "a"):
        blocks = tuple(base.blocks)
        if blocks[-1].name != actuator_block:
            raise ValueError(f"{base.name}: asymmetric actuators need the actuator block "
                             f"{actuator_block!r} last, found {blocks[-1].name!r}")
        self.base = base
        a = blocks[-1]
        self._a = a.slice
        n_a = a.stop - a.start
        p = base.num_parameters
        self._rev = slice(p, p + n_a)
        forward = tuple(base.parameter_names[a.slice])
        self.reverse_names = {name: name + REVERSE_SUFFIX for name in forward}
        self.name = base.name
        self.nq, self.nv, self.nu = base.nq, base.nv, base.nu
        self.parameter_names = tuple(base.parameter_names) + tuple(self.reverse_names.values())
        self.blocks = blocks[:-1] + (ParameterBlock(
            a.name, a.start, p + n_a, a.description + "; forward, then reverse (_rev)"),)
        for attribute in ("q_labels", "v_labels", "xi_labels", "current_labels",
                          "default_gains", "default_arm_time", "trusted_values",
                          "non_negative", "scale_indices", "q0", "v0", "default_inputs"):
            setattr(self, attribute, getattr(base, attribute))
        self.theta_true = self.with_reverse(base.theta_true)
        self.theta_initial_estimate = self.with_reverse(base.theta_initial_estimate)
        self.gain_weights = (None if base.gain_weights is None
                             else self.with_reverse(base.gain_weights))
        self.components = tuple(
            (name, tuple(names) + tuple(self.reverse_names[n] for n in names
                                        if n in self.reverse_names))
            for name, names in base.component_list)
        if getattr(base, "pitch_only", None) is not None:
            self.pitch_only = tuple(base.pitch_only) + tuple(
                self.reverse_names[n] for n in base.pitch_only if n in self.reverse_names)
        # The base model's compiled laws, composed in compiled code (`_fused_kernels`):
        # else the composition runs in Python (a few us of overhead per call each).
        compiled = base.compiled_kernels()
        self._fused = (None if compiled is None else
                       _fused_kernels(compiled, a.start, a.stop, p, base.nv))
        hint = getattr(base, "parameter_hint", None)
        if hint:
            self.parameter_hint = f"{hint}, and each actuator's reverse <name>_rev"

    # ---------------------------------------------------------------- parameters

    @property
    def gives_gains(self) -> bool:
        return self.base.gives_gains

    @property
    def scale_blocks(self) -> np.ndarray:
        """The base model's blocks, each reverse copy in its forward parameter's."""
        return self.with_reverse(self.base.scale_blocks).astype(int)

    @property
    def dof_blocks(self) -> np.ndarray:
        """The base model's groups, each reverse copy in its forward parameter's."""
        return self.with_reverse(self.base.dof_blocks).astype(int)

    def with_reverse(self, theta_base) -> np.ndarray:
        """The base model's parameters (along the last axis: one vector, or one per row)
        with the reverse copies equal to the forward ones (the base model's own,
        symmetric actuators)."""
        theta_base = np.asarray(theta_base, dtype=float)
        return np.concatenate([theta_base, theta_base[..., self._a]], axis=-1)

    def from_plant_parameters(self, theta) -> np.ndarray:
        """A plant of the base model's parameters: `with_reverse`."""
        return self.with_reverse(theta)

    def fault_parameters(self, name) -> tuple[str, ...]:
        """The parameters a fault on `name` changes: a base actuator parameter and its
        reverse copy; any other just itself."""
        return (name, self.reverse_names[name]) if name in self.reverse_names else (name,)

    def _split(self, theta):
        """(forward theta: the base's, theta_r: theta_a replaced by theta_a_rev)."""
        return _split_parameters(np.asarray(theta, dtype=float), self._a.start, self._a.stop,
                                 self._rev.start)

    @staticmethod
    def _parts(xi):
        """(xi+, xi-, 0)."""
        return _split_commands(np.asarray(xi, dtype=float))

    # ---------------------------------------------------------------- structure (numpy)

    def w_mass(self, a):
        return self.base.w_mass(a)

    def coriolis_operator(self, v):
        return self.base.coriolis_operator(v)

    def w_other(self, v, q, xi):
        xi_f, xi_r, _ = self._parts(xi)
        forward = self.base.w_other(v, q, xi_f)
        m = self.blocks[0].stop  # w_other starts after the mass block
        reverse = self.base.w_other(v, q, xi_r)[:, self._a.start - m:self._a.stop - m]
        return np.hstack([forward, reverse])

    def mass_matrix(self, theta):
        return self.base.mass_matrix(np.asarray(theta, dtype=float)[:self._rev.start])

    def thrust_curve(self, xi):
        return self.base.thrust_curve(xi)

    # ---------------------------------------------------------------- fast forms

    def acceleration(self, theta, q, v, xi, v_relative=None):
        if self._fused is not None:
            v = _f64(v)
            return self._fused["acceleration"](_f64(theta), _f64(q), v, _f64(xi),
                                               v if v_relative is None else _f64(v_relative))
        forward, reverse = self._split(theta)
        xi_f, xi_r, zero = self._parts(xi)
        base = self.base
        return (np.asarray(base.acceleration(forward, q, v, xi_f, v_relative))
                + np.asarray(base.acceleration(reverse, q, v, xi_r))
                - np.asarray(base.acceleration(reverse, q, v, zero)))

    def kinematics(self, q, v):
        return self.base.kinematics(q, v)

    def relative_velocity(self, q, v, current):
        return self.base.relative_velocity(q, v, current)

    def nsaid_rates(self, gain_vector, q, v, xi, vhat, theta_hat):
        if self._fused is not None:
            v = _f64(v)
            return self._fused["laws"](_f64(gain_vector), _f64(q), v, v, _f64(xi), _f64(vhat),
                                       _f64(theta_hat))
        forward, reverse = self._split(theta_hat)
        xi_f, xi_r, zero = self._parts(xi)
        base, gain_vector = self.base, np.asarray(gain_vector, dtype=float)
        r_f = np.asarray(base.nsaid_rates(gain_vector, q, v, xi_f, vhat, forward), dtype=float)
        r_r = np.asarray(base.nsaid_rates(gain_vector, q, v, xi_r, vhat, reverse), dtype=float)
        r_0 = np.asarray(base.nsaid_rates(gain_vector, q, v, zero, vhat, reverse), dtype=float)
        return _combined_rates(r_f, r_r, r_0, self.nv + self._a.start, self.nv + self._a.stop)

    def nsaid_rates_water(self, gain_vector, q, v, v_r, xi, vhat, theta_hat):
        """`nsaid_rates` with the drag on a measured water-relative `v_r`: the same
        composition of the base model's own water-track laws (whose actuators enter the
        same way)."""
        if self._fused is not None:
            return self._fused["laws"](_f64(gain_vector), _f64(q), _f64(v), _f64(v_r),
                                       _f64(xi), _f64(vhat), _f64(theta_hat))
        forward, reverse = self._split(theta_hat)
        xi_f, xi_r, zero = self._parts(xi)
        base, gain_vector = self.base, np.asarray(gain_vector, dtype=float)
        r_f, r_r, r_0 = (np.asarray(base.nsaid_rates_water(gain_vector, q, v, v_r, x, vhat, t),
                                    dtype=float)
                         for x, t in ((xi_f, forward), (xi_r, reverse), (zero, reverse)))
        return _combined_rates(r_f, r_r, r_0, self.nv + self._a.start, self.nv + self._a.stop)

    # Noise compensation (fdi.nsaid.noise_compensated_rates) is linear in the laws it
    # corrects, and the composition above is linear in the three base evaluations: the
    # compensated laws are the composition of the base model's compensated laws.
    def _compensated(self, rates_of_base, xi, state):
        state = np.asarray(state, dtype=float)
        if not math.isfinite(state.sum()):
            raise EstimatorDiverged("NS-AID state is not finite")
        nv = self.nv
        forward, reverse = self._split(state[nv:])
        xi_f, xi_r, zero = self._parts(xi)
        r_f, r_r, r_0 = (np.asarray(rates_of_base(x, np.concatenate([state[:nv], t])),
                                    dtype=float)
                         for x, t in ((xi_f, forward), (xi_r, reverse), (zero, reverse)))
        return _combined_rates(r_f, r_r, r_0, nv + self._a.start, nv + self._a.stop)

    def nsaid_state_rates(self, gain_vector, q, v, xi, state):
        if self._fused is None:
            return super().nsaid_state_rates(gain_vector, q, v, xi, state)
        v = _f64(v)
        return self._fused["state_laws"](_f64(gain_vector), _f64(q), v, v, _f64(xi),
                                         _f64(state))

    def nsaid_state_rates_water(self, gain_vector, q, v, v_r, xi, state):
        if self._fused is None:
            return super().nsaid_state_rates_water(gain_vector, q, v, v_r, xi, state)
        return self._fused["state_laws"](_f64(gain_vector), _f64(q), _f64(v), _f64(v_r),
                                         _f64(xi), _f64(state))

    def nsaid_compensated_state_rates(self, gain_vector, q, v, xi, state, noise_std):
        if self._fused is not None and "compensated" in self._fused:
            return self._fused["compensated"](_f64(gain_vector), _f64(q), _f64(v), _f64(xi),
                                              _f64(state), _f64(noise_std))
        base = self.base
        return self._compensated(lambda x, s: base.nsaid_compensated_state_rates(
            gain_vector, q, v, x, s, noise_std), xi, state)

    def nsaid_compensated_state_rates_water(self, gain_vector, q, v, v_r, xi, state,
                                            noise_std, shared_noise=False):
        if not shared_noise and self._fused is not None and "compensated_water" in self._fused:
            return self._fused["compensated_water"](
                _f64(gain_vector), _f64(q), _f64(v), _f64(v_r), _f64(xi), _f64(state),
                _f64(noise_std))
        base = self.base
        return self._compensated(lambda x, s: base.nsaid_compensated_state_rates_water(
            gain_vector, q, v, v_r, x, s, noise_std, shared_noise), xi, state)

    # The nominal observer (eq. 24 with theta held), in one compiled call: the detector
    # runs it at every derivative evaluation, where numpy's arithmetic on the result
    # cost about as much as the kernels.
    def observer_acceleration(self, theta, alpha, q, v, xi, v_obs):
        if self._fused is None:
            return super().observer_acceleration(theta, alpha, q, v, xi, v_obs)
        v = _f64(v)
        return self._fused["observer"](_f64(theta), float(alpha), _f64(q), v, v, _f64(xi),
                                       _f64(v_obs))

    def observer_acceleration_water(self, theta, alpha, q, v, v_r, xi, v_obs):
        if self._fused is None:
            return super().observer_acceleration_water(theta, alpha, q, v, v_r, xi, v_obs)
        return self._fused["observer"](_f64(theta), float(alpha), _f64(q), _f64(v), _f64(v_r),
                                       _f64(xi), _f64(v_obs))

    def normalize_q(self, q):
        return self.base.normalize_q(q)

    def warm_up(self) -> float:
        """The base class's warm-up and the state forms the estimator calls: the compiled
        closures cannot be cached on disk, so they compile here, before a run's clock."""
        import time
        start = time.perf_counter()
        super().warm_up()
        gains = self.gain_vector(self.default_gains)
        q, v = np.asarray(self.q0, dtype=float), np.asarray(self.v0, dtype=float) + 0.1
        xi, noise = np.full(self.nu, 0.1), np.full(self.nv, 1e-3)
        state = np.concatenate([v, np.asarray(self.theta_true, dtype=float)])
        self.nsaid_state_rates(gains, q, v, xi, state)
        self.nsaid_state_rates_water(gains, q, v, v, xi, state)
        self.nsaid_compensated_state_rates(gains, q, v, xi, state, noise)
        self.nsaid_compensated_state_rates_water(gains, q, v, v, xi, state, noise)
        self.observer_acceleration_water(np.asarray(self.theta_true, dtype=float), 1.0, q, v,
                                         v, xi, v)
        return time.perf_counter() - start


# Small compiled helpers: the wrapper runs at every derivative evaluation of the estimator,
# where numpy's per-call overhead (a few us per ufunc) would cost more than the kernels.
@numba.njit(cache=True)
def _split_commands(xi):
    forward, reverse = np.zeros_like(xi), np.zeros_like(xi)
    for j in range(xi.size):
        if xi[j] > 0.0:
            forward[j] = xi[j]
        else:
            reverse[j] = xi[j]
    return forward, reverse, np.zeros_like(xi)


@numba.njit(cache=True)
def _split_parameters(theta, a_start, a_stop, p):
    forward = theta[:p].copy()
    reverse = theta[:p].copy()
    reverse[a_start:a_stop] = theta[p:]
    return forward, reverse


@numba.njit(cache=True)
def _combined_rates(r_f, r_r, r_0, a_start, a_stop):
    """r_f + (r_r - r_0) on vhat_dot and the laws before the actuators, r_f's actuator
    laws, then r_r's as the reverse copies' (module docstring)."""
    n, n_a = r_f.size, a_stop - a_start
    out = np.empty(n + n_a)
    for i in range(n):
        out[i] = r_f[i] + (r_r[i] - r_0[i]) if i < a_start else r_f[i]
    for k in range(n_a):
        out[n + k] = r_r[a_start + k]
    return out


_FLOAT64 = np.dtype(np.float64)  # a singleton: `is` is the cheap test


def _f64(x):
    """x as a float64 array; the systems' views (already one) pass through untouched,
    cheaper than np.asarray's own check."""
    return x if type(x) is np.ndarray and x.dtype is _FLOAT64 else np.asarray(x, dtype=np.float64)


def _fused_kernels(kernels, a_start, a_stop, p, nv):
    """The composition of the module docstring in compiled code, over the base model's
    `CompiledKernels`: {"acceleration", "laws", "state_laws", and "compensated" /
    "compensated_water" where the base model has them} (closures over its kernels,
    compiled on first call)."""
    laws, acc = kernels.laws, kernels.acceleration
    lo, hi = nv + a_start, nv + a_stop

    @numba.njit
    def fused_acceleration(theta, q, v, xi, v_r):
        forward, reverse = _split_parameters(theta, a_start, a_stop, p)
        xi_f, xi_r, zero = _split_commands(xi)
        return (acc(forward, q, v, xi_f, v_r) + acc(reverse, q, v, xi_r, v_r)
                - acc(reverse, q, v, zero, v_r))

    @numba.njit
    def fused_laws(gains, q, v, v_r, xi, vhat, theta):
        forward, reverse = _split_parameters(theta, a_start, a_stop, p)
        xi_f, xi_r, zero = _split_commands(xi)
        return _combined_rates(laws(gains, q, v, v_r, xi_f, vhat, forward),
                               laws(gains, q, v, v_r, xi_r, vhat, reverse),
                               laws(gains, q, v, v_r, zero, vhat, reverse), lo, hi)

    @numba.njit
    def fused_state_laws(gains, q, v, v_r, xi, state):
        if not math.isfinite(state.sum()):
            raise EstimatorDiverged("NS-AID state is not finite")
        return fused_laws(gains, q, v, v_r, xi, state[:nv], state[nv:])

    @numba.njit
    def fused_observer(theta, alpha, q, v, v_r, xi, v_obs):
        return fused_acceleration(theta, q, v, xi, v_r) - alpha * (v_obs - v)

    fused = {"acceleration": fused_acceleration, "laws": fused_laws,
             "state_laws": fused_state_laws, "observer": fused_observer}
    if kernels.compensated is not None:
        compensated = kernels.compensated

        @numba.njit
        def fused_compensated(gains, q, v, xi, state, noise_std):
            if not math.isfinite(state.sum()):
                raise EstimatorDiverged("NS-AID state is not finite")
            vhat = state[:nv]
            forward, reverse = _split_parameters(state[nv:], a_start, a_stop, p)
            xi_f, xi_r, zero = _split_commands(xi)
            return _combined_rates(compensated(gains, q, v, xi_f, vhat, forward, noise_std),
                                   compensated(gains, q, v, xi_r, vhat, reverse, noise_std),
                                   compensated(gains, q, v, zero, vhat, reverse, noise_std),
                                   lo, hi)
        fused["compensated"] = fused_compensated
    if kernels.compensated_water is not None:
        compensated_water = kernels.compensated_water

        @numba.njit
        def fused_compensated_water(gains, q, v, v_r, xi, state, noise_std):
            if not math.isfinite(state.sum()):
                raise EstimatorDiverged("NS-AID state is not finite")
            vhat = state[:nv]
            forward, reverse = _split_parameters(state[nv:], a_start, a_stop, p)
            xi_f, xi_r, zero = _split_commands(xi)
            return _combined_rates(
                compensated_water(gains, q, v, v_r, xi_f, vhat, forward, noise_std),
                compensated_water(gains, q, v, v_r, xi_r, vhat, reverse, noise_std),
                compensated_water(gains, q, v, v_r, zero, vhat, reverse, noise_std), lo, hi)
        fused["compensated_water"] = fused_compensated_water
    return fused


def asymmetric(base: VehicleModel) -> AsymmetricActuators:
    """`base` with forward and reverse actuator coefficients (one wrapper per model)."""
    cached = _WRAPPED.get(id(base))
    if cached is None or cached.base is not base:
        cached = _WRAPPED[id(base)] = AsymmetricActuators(base)
    return cached


_WRAPPED: dict[int, AsymmetricActuators] = {}
