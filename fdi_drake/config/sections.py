"""The sections of a scenario file, one dataclass each (``faults``, ``gains``, ``inputs``,
``detection``, ``sensors``, ``current``, ``plant``, ``actuator``, ``estimator``,
``isolation``, ``integrator``), with their defaults and field comments, and the choices
their string fields take.

The defaults are the default model's (``fdi_drake.models.DEFAULT_MODEL``); another
model's sizes and gains come from ``fdi_drake.config.schema.scenario_schema``, which
subclasses these. The whole file is ``fdi_drake.config.schema.Scenario``; the checks
are ``fdi_drake.config.validation``.
"""

import dataclasses
import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ..models import DEFAULT_MODEL, get_model

#: Mirrors ``fdi_drake.fdi.isolation.METHODS`` (hard-coded to avoid an import cycle).
ISOLATION_METHODS: tuple[str, ...] = ("exhaustive", "fast", "relative")
#: Choices of ``isolation.nominal``.
NOMINAL_SOURCES: tuple[str, ...] = ("given", "latched")
#: Choices of ``isolation.scales``.
ISOLATION_SCALES: tuple[str, ...] = ("one", "per_block", "per_dof")
#: Choices of ``estimator.method``.
ESTIMATOR_METHODS: tuple[str, ...] = ("nsaid", "rls", "ekf")
#: ``detection.arm_time``'s one word: armed once a fault-free pilot run's estimate has
#: converged (``fdi_drake.app.arm_pilot``), the default of a model that gives no
#: ``default_arm_time``.
ARM_TIME_AUTO = "auto"
#: Choices of ``detection.statistic``.
DETECTION_STATISTICS: tuple[str, ...] = ("instantaneous", "rms", "cusum")

#: The model a scenario names by default (its schema is the classes below as written).
_DEFAULT = get_model(DEFAULT_MODEL)


# --------------------------------------------------------------------------- sections


@dataclass
class Fault:
    """A change of the plant's parameters: theta <- scale * theta and/or + offset."""

    time: float = 0.0  # s; the fault takes effect exactly then
    scale: dict[str, float] = field(default_factory=dict)  # name -> factor (multiplies)
    offset: dict[str, float] = field(default_factory=dict)  # name -> offset (adds)
    ramp: float = 0.0  # s; 0 = abrupt, > 0 = linear ramp over this duration


def _gains_schema(model):
    """The ``gains`` section for `model`: alpha, gamma_<block> per parameter block (the
    model's defaults), and the robust terms of ``fdi_drake.fdi.nsaid``."""
    fields = [(name, float, field(default=float(model.default_gains[name])))
              for name in model.gain_names]
    fields += [("dead_zone", float, field(default=0.0)),  # m/s; no adaptation below it
               ("leakage", float, field(default=0.0)),  # 1/s; towards the scaled estimate
               ("projection", bool, field(default=False)),  # keep non_negative >= 0
               # hold estimator.fixed_parameter (and pitch_fixed_parameter) at their
               # initial estimates: the free scale W theta = 0 leaves, along which a plant
               # that is not its model drives NS-AID to a singular mass (fdi.nsaid)
               ("hold_scale", bool, field(default=False)),
               # std of the measured v's noise per v channel (m/s, rad/s) that the laws
               # are compensated for (fdi_drake.fdi.nsaid); empty: not compensated
               ("velocity_noise_std", list[float], field(default_factory=list))]
    blocks = "; ".join(f"gamma_{b.name}: {b.description}" for b in model.blocks)
    return dataclasses.make_dataclass("Gains", fields, namespace={
        "__doc__": f"NS-AID gains of {model.name} (alpha: the observer's; {blocks}).",
        "is_gains_section": True})


#: NS-AID gains of the default model (paper Sec. V-C).
Gains = _gains_schema(_DEFAULT)


@dataclass
class Inputs:
    """Thruster commands xi_j(t) = amplitude_j * sin(frequency_j * t + phase_j).

    Each field is one list of nu numbers (one sinusoid per command) or, for sums of
    sinusoids, a list of K rows of nu numbers each (all three fields then have K rows):
    `xi_j(t) = sum_k amplitude[k][j] sin(frequency[k][j] t + phase[k][j])`. A file with rows
    loads into `scenario_schema(model, summed_inputs=True)`, whose fields are typed so."""

    # one per command (the model's nu); defaults: the model's default_inputs
    amplitude: list[float] = field(
        default_factory=lambda: list(_DEFAULT.default_inputs["amplitude"]))
    frequency: list[float] = field(  # rad/s
        default_factory=lambda: list(_DEFAULT.default_inputs["frequency"]))
    phase: list[float] = field(  # rad
        default_factory=lambda: list(_DEFAULT.default_inputs["phase"]))

    def rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(amplitude, frequency, phase) as (K, nu) arrays: K = 1 for one sinusoid each."""
        return tuple(np.atleast_2d(np.array(getattr(self, name), dtype=float))
                     for name in INPUT_FIELDS)


#: The fields of `Inputs`, each one list (nu) or rows (K x nu).
INPUT_FIELDS = ("amplitude", "frequency", "phase")


def _summed_inputs_schema(inputs_schema):
    """`inputs_schema` with rows of sinusoids (list[list[float]]); defaults: one row."""
    defaults = inputs_schema()
    return dataclasses.make_dataclass(inputs_schema.__name__, [
        (name, list[list[float]],
         field(default_factory=functools.partial(lambda v: [list(v)], getattr(defaults, name))))
        for name in INPUT_FIELDS], bases=(inputs_schema,))


def _is_rows(values) -> bool:
    """Whether an `inputs` field's raw value is rows (sums of sinusoids)."""
    return isinstance(values, list) and any(isinstance(v, list) for v in values)


@dataclass
class Detection:
    """MB-FD thresholds (chosen from the paper study's data: README, "Detection")."""

    velocity_error_threshold: float = 0.02  # on the velocity-error statistic
    nominal_error_threshold: float = 0.05  # on the nominal-error statistic
    # s; detections are only reported after this; "auto": from the estimate's convergence
    # on a fault-free pilot run (the default of a model without a default_arm_time)
    arm_time: float | str = 600.0
    hold_time: float = 30.0  # s; an alarm ends once its signal stayed under threshold this long
    # the nominal-model observer's parameters: "given" (the scenario's nominal) or
    # "latched" (the live estimate until arm_time, then the estimate at arm_time; the
    # default of a model whose values are not trusted)
    nominal: str = "given"
    statistic: str = "instantaneous"  # one of DETECTION_STATISTICS: what is thresholded
    window: float = 5.0  # s; the rms statistic's window
    # rms and cusum: per-channel noise levels (one per v entry: for the 3-DOF surge, heave,
    # pitch rate) that normalise each residual, z = sum_i (r_i / s_i)^2 (fdi-drake
    # calibrate measures them)
    velocity_error_scale: list[float] = field(default_factory=lambda: [1.0] * _DEFAULT.nv)
    nominal_error_scale: list[float] = field(default_factory=lambda: [1.0] * _DEFAULT.nv)
    cusum_drift: float = 18.0  # subtracted from z per sample: 6 x z's mean on noise (3)
    cusum_cap: float = 2.0  # the CUSUM is held at most this x its threshold (> 1)


@dataclass
class SensorChannels:
    """One number per measured channel: the model's q and v (3-DOF: q = (x, z, pitch),
    v = (surge, heave, pitch rate))."""

    q: list[float] = field(default_factory=lambda: [0.0] * _DEFAULT.nq)  # m, rad
    v: list[float] = field(default_factory=lambda: [0.0] * _DEFAULT.nv)  # m/s, rad/s


@dataclass
class Sensors:
    """What the FDI systems measure: q and v plus zero-order-held Gaussian noise (drawn
    every `period` s) and a constant bias. All zero (the default): exact measurements.

    `sampled` (default false: the FDI systems see q, v and xi in continuous time): a
    digital vehicle. The commands are sent, and q and v read, every `period` s: the
    plant gets each command held, the FDI systems see q and v interpolated between the
    last two samples, a period late, with the commands of that period
    (``systems.sampled_signal``). ``fdi-drake analyze`` then plays a log's samples
    through the same systems instead of its spline, so a run's exported log replays bit
    for bit (README, "FDI on recorded logs").

    `water_track` (default false): the vehicle also measures its velocity relative to the
    water (a DVL's water track: the plant's ``v_water``, with Gaussian noise of
    `noise_std.v` per channel from a stream of its own), and the NS-AID estimator and the
    nominal model put their drag on it, as the plant does in a current (README,
    "Water-track velocity"); ``fdi-drake analyze`` then needs a log with the columns
    ``vw_<v label>``.

    `current_fit_time` (s, default 0: the water track played as measured): with
    `water_track`, the FDI fits a steady world-frame current to v minus the water track
    (least squares forgetting over this time, causal) and takes its velocity through the
    water as the model's relative velocity in that current: the water track's own noise
    averaged away (``fdi.current_fit``; recorded logs: ``fdi-drake analyze``,
    ``calibrate --logs``)."""

    seed: int = 1
    period: float = 0.1  # s
    noise_std: SensorChannels = field(default_factory=SensorChannels)
    bias: SensorChannels = field(default_factory=SensorChannels)
    sampled: bool = False
    water_track: bool = False  # measured water-relative velocity: the FDI's drag acts on it
    current_fit_time: float = 0.0  # s; > 0: a current fitted to the water track instead

    def enabled(self) -> bool:
        return any(x != 0.0 for c in (self.noise_std, self.bias) for x in (*c.q, *c.v))


@dataclass
class Current:
    """Ocean current in the world frame (the model's current_labels; 3-DOF: x, z): a
    constant part plus a first-order Gauss-Markov part of stationary std `std` and
    correlation time `time_constant`.
    Unknown to the estimator and the nominal model. All zero (the default): still water."""

    velocity: list[float] = field(  # m/s
        default_factory=lambda: [0.0] * len(_DEFAULT.current_labels))
    std: float = 0.0  # m/s, per component
    time_constant: float = 100.0  # s
    seed: int = 1

    def enabled(self) -> bool:
        return self.std != 0.0 or any(x != 0.0 for x in self.velocity)


def _per_input(values, n) -> np.ndarray:
    """A one-or-n list as n numbers (one number: the same for all)."""
    values = np.array(values, dtype=float)
    return np.full(n, values[0]) if values.size == 1 else values


@dataclass
class Plant:
    """How the simulated vehicle differs from its model, as real vehicles do; the FDI
    knows none of it and sees the commands as sent (the logged xi). Each list is empty
    (the default: the plant is the model), one number (every input) or one per input
    (the model's nu; unmodelled_drag: one per v channel). The commands reach the plant
    through the actuator stage lag -> saturation -> reverse thrust
    (``systems.actuators``), built only for what is set."""

    # s, >= 0: a first-order lag between each command and its thruster (0: none)
    thruster_time_constant: list[float] = field(default_factory=list)
    # > 0: a negative command's thrust relative to the model's thrust curve at the same
    # |command| (VehicleModel.thrust_curve; 0.7-0.8 for real propellers, 1: the same)
    reverse_thrust_ratio: list[float] = field(default_factory=list)
    # > 0: the thrusters saturate |command| at this (after the lag)
    input_limit: list[float] = field(default_factory=list)
    # >= 0, one per v channel (3-DOF: surge, heave, pitch rate): c_i of a body force
    # -c_i |v_r,i| v_r,i the plant adds (v_r relative to the water; fdi.unmodelled_drag)
    unmodelled_drag: list[float] = field(default_factory=list)

    def enabled(self) -> bool:
        return bool(any(self.thruster_time_constant) or self.input_limit
                    or any(x != 1.0 for x in self.reverse_thrust_ratio)
                    or any(self.unmodelled_drag))

    def time_constants(self, nu) -> np.ndarray | None:
        """thruster_time_constant per input, or None without any lag."""
        if not any(self.thruster_time_constant):
            return None
        return _per_input(self.thruster_time_constant, nu)

    def reverse_ratios(self, nu) -> np.ndarray | None:
        """reverse_thrust_ratio per input, or None where reverse thrust is as forward."""
        if all(x == 1.0 for x in self.reverse_thrust_ratio):
            return None
        return _per_input(self.reverse_thrust_ratio, nu)

    def input_limits(self, nu) -> np.ndarray | None:
        """input_limit per input, or None without saturation."""
        return _per_input(self.input_limit, nu) if self.input_limit else None

    def drag_coefficients(self) -> np.ndarray | None:
        """unmodelled_drag (nv), or None without it."""
        return np.array(self.unmodelled_drag, dtype=float) if any(self.unmodelled_drag) else None


@dataclass
class Actuator:
    """What the FDI knows of its actuators (its model of them; how the simulated
    vehicle's differ is `plant`)."""

    # s, >= 0: a known first-order lag (as measured on a test stand) the commands pass
    # before the FDI systems see them, in a run as in `fdi-drake analyze` of a log; empty
    # or 0: none. One number (every input) or one per input (the model's nu).
    time_constant: list[float] = field(default_factory=list)
    # forward and reverse coefficients per thruster, both estimated (still linear:
    # fdi_drake.models.asymmetric): the FDI's model gets a reverse copy <name>_rev of each
    # actuator parameter; the plant, its faults and true_parameters keep the model's
    asymmetric: bool = False

    def time_constants(self, nu) -> np.ndarray | None:
        """time_constant per input, or None without a lag."""
        return _per_input(self.time_constant, nu) if any(self.time_constant) else None


#: Units a log's column may be given in (`LogColumns.units`), and the factor to the
#: model's: SI, angles in rad, propeller speed in rpm.
LOG_UNITS = {"": 1.0, "s": 1.0, "ms": 1e-3, "m": 1.0, "m/s": 1.0, "rad": 1.0,
             "deg": math.pi / 180.0, "rad/s": 1.0, "deg/s": math.pi / 180.0, "rpm": 1.0,
             "rev/s": 60.0}


@dataclass
class LogColumns:
    """A vehicle's own CSV log (gzip or not) read as the model's q, v, xi, for
    ``fdi-drake analyze`` and ``calibrate --logs`` (docs/recorded-logs.md). Without
    `time` the log has fdi-drake's own columns (t, q_*, v_*, xi_*, vw_*)."""

    time: str = ""  # the time column (s, or as units says)
    # the configuration: position (3 columns, NED, m) and ZYX Euler angles (roll, pitch,
    # yaw), turned into the model's q by the model (``configuration_from_pose``); or q
    # itself, one column per entry of the model's q
    position: list[str] = field(default_factory=list)
    euler: list[str] = field(default_factory=list)
    q: list[str] = field(default_factory=list)
    v: list[str] = field(default_factory=list)  # one per entry of the model's v (body frame)
    # the velocity through the water (a DVL's water track), optional: one column per
    # entry of v, or the linear part alone (3) of a 6-DOF model, its rates then v's
    water_track: list[str] = field(default_factory=list)
    xi: list[str] = field(default_factory=list)  # one per command, in the model's order
    units: dict[str, str] = field(default_factory=dict)  # column -> one of LOG_UNITS

    @property
    def mapped(self) -> bool:
        return bool(self.time)


@dataclass
class Estimator:
    """Which parameter estimator feeds the detector and the isolator, and the settings of
    the two baselines (rls, ekf; unused by nsaid, whose settings are `gains`)."""

    method: str = "nsaid"  # one of ESTIMATOR_METHODS
    # rls and ekf: W theta = 0 fixes theta only up to scale, so this parameter stays at its
    # initial estimate (default: the model's first scale_indices entry). A mass entry is
    # always non-zero and well excited; the 3-DOF's m11 is the surge mass, known as well as
    # a vehicle's weight (the paper starts it at the truth).
    fixed_parameter: str = field(default_factory=lambda: _scale_parameters(_DEFAULT)[0])
    # ... and this one of the pitch row's own parameters (3-DOF: Uuv3Dof.pitch_only; ""
    # leaves it free): with m11 = m22, m12 = 0 and no D_i 13/23 entries, as in the paper's
    # plant, the pitch row shares no parameter with the others and has a scale of its own.
    pitch_fixed_parameter: str = field(default_factory=lambda: _scale_parameters(_DEFAULT)[1])
    sample_period: float = 0.1  # s; the rls/ekf update period (the sensors' period)
    # rls
    initial_covariance: float = 100.0  # P(0) = this x identity on the free parameters
    # per update, in (0, 1]; memory ~ period / (1 - this) = 20 s: 0.999 (100 s) halves the
    # error under noise but takes 5x longer to follow a fault (README, "Baseline estimators")
    forgetting_factor: float = 0.995
    filter_bandwidth: float = 1.0  # rad/s; lambda of the regressor filter lambda / (s + lambda)
    # ekf: P(0) of each free parameter, and standard deviations per update of the random
    # walks and of the v measurement. A large P(0), or a process_noise_v well below the
    # model error of the initial estimate, lets the first updates explain that error with
    # the mass parameters alone, and the estimated mass matrix turns singular within 1 s.
    initial_parameter_variance: float = 0.01
    process_noise_v: float = 1e-2  # m/s (model and integration error of the v prediction)
    process_noise_theta: float = 3e-3  # parameter units (how fast theta may change)
    # ... or both relative to each parameter's natural size s_i (fdi.ekf.parameter_scales:
    # |initial estimate|, a zero entry VehicleModel.natural_scales), for a model whose
    # parameters span orders of magnitude (BlueROV2: 0.01 to 400): > 0 replaces the two
    # above with P(0)_ii = (this x s_i)^2 and a random walk of process_noise_theta_relative
    # x s_i per update. 0: the absolute settings above.
    parameter_std_relative: float = 0.0
    process_noise_theta_relative: float = 0.0
    # m/s, rad/s per channel; empty: the sensors' noise_std.v where > 0, else 1e-3
    measurement_noise_std: list[float] = field(default_factory=list)

    def fixed_indices(self, model) -> list[int]:
        """Indices of the parameters the baselines keep at their initial estimates."""
        names = [self.fixed_parameter] + ([self.pitch_fixed_parameter]
                                          if self.pitch_fixed_parameter else [])
        return [model.index[name] for name in names]


def _scale_parameters(model):
    """(fixed_parameter, pitch_fixed_parameter) defaults: the model's scale_indices."""
    names = [model.parameter_names[i] for i in model.scale_indices]
    return (names + [""])[:2]


@dataclass
class Isolation:
    """QS-FI settings."""

    method: str = "exhaustive"  # one of ISOLATION_METHODS
    eps: float = 0.05
    k_max: int = 5
    period: float = 10.0  # s; evaluations at t = period, 2 period, ...
    nominal: str = "given"  # "given" (the scenario's nominal) or "latched"
    latch_time: float = 1000.0  # s; with nominal: latched, theta_hat(latch_time) (the
    # nominal's zeros kept: structural, e.g. a thruster's missing force components)
    rel_tol: float = 0.2  # relative method: tolerance on |theta_hat_i - s theta*_i| / |s theta*_i|
    zero_floor: float = 0.1  # relative method: bound on zero nominals' estimates, x typical size
    scales: str = "one"  # relative method: "one" common scale, "per_block": one per block
    # of parameters sharing rows of W (VehicleModel.scale_blocks: each has a free scale),
    # or "per_dof": one per group of equations the motion ties only weakly
    # (VehicleModel.dof_blocks)
    gate: bool = False  # report only while the estimator is settled
    gate_window: float = 50.0  # s
    gate_rate_tol: float = 5e-4  # 1/s; max rate of the estimate's direction over the window
    settle_time: float = 0.0  # s; the gate also stays shut this long after the detector's
    # last unsettled moment (a fault's re-convergence), when longer than gate_window
    # Relative method, per parameter (fdi_drake.fdi.isolation_calibration makes them): name ->
    # tolerance, overriding rel_tol (non-zero nominals) and zero_floor (zero nominals).
    rel_tols: dict[str, float] = field(default_factory=dict)
    zero_floors: dict[str, float] = field(default_factory=dict)
    average_window: float = 0.0  # s; > 0: isolate the mean estimate of the evaluations in it
    persistence: int = 1  # report a result once this many consecutive evaluations agree
    # A thruster (a component named as one of the model's inputs) is named only when at
    # least this many of its parameters are out of tolerance (fdi.components: a thruster's
    # fault moves its whole column; 1: any one of them names it).
    thruster_min_parameters: int = 1
    # Any component by name -> the least count of its flagged parameters that names it,
    # overriding the above (e.g. drag: 2: a hull's drag does not change in one coefficient
    # alone: fdi.components).
    component_min_parameters: dict[str, int] = field(default_factory=dict)
    # > 0: a parameter whose rel_tols entry exceeds this never names its component (its
    # healthy wander too wide to tell its own fault from re-convergence: fdi.components);
    # 0: every flagged parameter names its part
    naming_max_tolerance: float = 0.0
    after_detection: bool = False  # a fault set only once the detector raised an onset
    # undecided until the detector has armed (the default of a model that gives no
    # default_arm_time: its estimate is converging until then)
    from_arming: bool = False


@dataclass
class Integrator:
    """Drake simulator integration settings (see SimulatorConfig)."""

    scheme: str = "runge_kutta3"  # any of GetIntegrationSchemes()
    accuracy: float = 1e-2  # Drake default 1e-4; README "Speed": same results, 4x faster
    max_step_size: float = 0.1
    use_error_control: bool = True
    min_step_size: float = 1e-6  # s; error control asking for less means the run diverged
