"""Scenario files: what to simulate, with which faults, estimator gains and FDI settings.

A scenario is a YAML mapping loaded into the :class:`Scenario` dataclass with
``pydrake.common.yaml.yaml_load_typed``. Every field is optional; an empty file
(or ``{}``) is the paper's study without faults. See ``scenarios/paper_3dof.yaml``
for every knob written out (but ``plant:`` and ``actuator:``, below).

``model:`` names the vehicle (default ``uuv3dof``): a built-in model, an installed
package's (entry point group ``fdi_drake.models``), or ``package.module:NAME``
(``fdi_drake.models.registry``); the rest is checked against it: parameter names
(faults, overrides, tolerances), the gains (``alpha``, ``gamma_<block>`` per parameter
block, the robust terms), and the lengths of the lists (inputs: one per command; sensor
channels: its q and v; the current's components), whose defaults also come from the
model (`scenario_schema`).

``plant:`` makes the simulated vehicle differ from its model as real ones do (a thruster
lag, saturation, weaker reverse thrust, a quadratic drag the model lacks; `Plant`), while
``actuator:`` is what the FDI knows of its actuators (a known lag; `Actuator`): both off
when absent, their lists one number for every input or one per input.

Error handling is the point of this module: every mistake in a scenario raises
:class:`ScenarioError`, whose ``str()`` is a single line of the form
``<file>: <field path>: <what is wrong>``, for example::

    bad.yaml: faults[1].scale: unknown parameter 'a44' (did you mean 'a33'?) (line 7)

The raw YAML is first checked against the dataclass schema here, which gives
precise field paths and line numbers; only then is it handed to
``yaml_load_typed``, and the resulting object is checked semantically by
:func:`validate` (which can also be used on a :class:`Scenario` built in Python).

YAML conveniences inherited from Drake's loader: top-level keys starting with an
underscore are ignored (handy for anchors, ``_base: &base {...}``), and merge keys
(``<<: *base``) work. Duplicate keys are rejected.
"""

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from ..fdi.ekf import parameter_scales
from ..fdi.nsaid import NsAidGains
from ..models import DEFAULT_MODEL, ModelError, UnknownModel, get_model
from ..models.asymmetric import asymmetric
from .yamlcheck import CheckError, Failure, Walker, parse_yaml, suggest

#: Mirrors ``fdi_drake.fdi.isolation.METHODS`` (hard-coded to avoid an import cycle).
ISOLATION_METHODS: tuple[str, ...] = ("exhaustive", "fast", "relative")
#: Choices of ``isolation.nominal``.
NOMINAL_SOURCES: tuple[str, ...] = ("given", "latched")
#: Choices of ``estimator.method``.
ESTIMATOR_METHODS: tuple[str, ...] = ("nsaid", "rls", "ekf")
#: Choices of ``detection.statistic``.
DETECTION_STATISTICS: tuple[str, ...] = ("instantaneous", "rms", "cusum")
#: At most this many log samples (duration / log_period) a run: the summary reads the
#: detection and isolation logs whole, ~170 B a sample (README, "Memory": 392 MB at 1 h,
#: 532 MB at 24 h, at 0.1 s), so 1e8 samples (1e7 s, 116 days, at 0.1 s) are ~17 GB and
#: ~6 h of wall time at ~450 simulated s per wall s: more is a typo, not a study.
MAX_LOG_SAMPLES = 1e8
BYTES_PER_LOG_SAMPLE = 170

#: The model a scenario names by default (its schema is the classes below as written).
_DEFAULT = get_model(DEFAULT_MODEL)


# --------------------------------------------------------------------------- schema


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
    arm_time: float = 600.0  # s; detections are only reported after this
    hold_time: float = 30.0  # s; an alarm ends once its signal stayed under threshold this long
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
    ``vw_<v label>``."""

    seed: int = 1
    period: float = 0.1  # s
    noise_std: SensorChannels = field(default_factory=SensorChannels)
    bias: SensorChannels = field(default_factory=SensorChannels)
    sampled: bool = False
    water_track: bool = False  # measured water-relative velocity: the FDI's drag acts on it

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
    after_detection: bool = False  # a fault set only once the detector raised an onset


@dataclass
class Integrator:
    """Drake simulator integration settings (see SimulatorConfig)."""

    scheme: str = "runge_kutta3"  # any of GetIntegrationSchemes()
    accuracy: float = 1e-2  # Drake default 1e-4; README "Speed": same results, 4x faster
    max_step_size: float = 0.1
    use_error_control: bool = True
    min_step_size: float = 1e-6  # s; error control asking for less means the run diverged


@dataclass
class Scenario:
    """One simulation study. All fields default to the paper's study."""

    model: str = DEFAULT_MODEL  # built-in, entry point (fdi-drake models) or package.module:NAME
    duration: float = 3600.0  # s
    true_parameters: dict[str, float] = field(default_factory=dict)  # on the model's theta_true
    initial_estimate: dict[str, float] = field(default_factory=dict)  # on its initial estimate
    nominal: dict[str, float] = field(default_factory=dict)  # on the true parameters
    gains: Gains = field(default_factory=Gains)
    inputs: Inputs = field(default_factory=Inputs)
    faults: list[Fault] = field(default_factory=list)
    detection: Detection = field(default_factory=Detection)
    isolation: Isolation = field(default_factory=Isolation)
    integrator: Integrator = field(default_factory=Integrator)
    sensors: Sensors = field(default_factory=Sensors)
    current: Current = field(default_factory=Current)
    plant: Plant = field(default_factory=Plant)
    actuator: Actuator = field(default_factory=Actuator)
    estimator: Estimator = field(default_factory=Estimator)
    log_period: float = 0.1  # s, sampling period of the logs
    seed: int = 0  # for reproducibility of any random parts
    name: str = ""  # optional label

    def vehicle(self):
        """The model the FDI uses: the VehicleModel named by `model`, with forward and
        reverse actuator coefficients when ``actuator.asymmetric``."""
        return fdi_model(get_model(self.model), self.actuator.asymmetric)

    def plant_model(self):
        """The VehicleModel the simulated plant runs (named by `model`, never wrapped)."""
        return get_model(self.model)

    def plant_theta(self) -> np.ndarray:
        """The plant's parameters before any fault (its model's theta_true +
        true_parameters): what the fault injector starts from."""
        model = self.plant_model()
        return _with_overrides(model, model.theta_true, self.true_parameters)

    def theta_true(self) -> np.ndarray:
        """The plant's parameters before any fault as the FDI's model writes them
        (`plant_theta`; with asymmetric actuators, the reverse coefficients equal to the
        forward ones, as the model's published thrust curve has them)."""
        return self.vehicle().from_plant_parameters(self.plant_theta())

    def theta_initial_estimate(self) -> np.ndarray:
        """The estimator's initial parameters (the model's + initial_estimate)."""
        model = self.vehicle()
        return _with_overrides(model, model.theta_initial_estimate, self.initial_estimate)

    def nsaid_gains(self) -> NsAidGains:
        """The `gains` section as the estimator takes it."""
        g = self.gains
        return NsAidGains(alpha=g.alpha,
                          gammas={n: getattr(g, n) for n in self.vehicle().gain_names[1:]},
                          dead_zone=g.dead_zone, leakage=g.leakage, projection=g.projection,
                          held=(tuple(self.estimator.fixed_indices(self.vehicle()))
                                if g.hold_scale else ()),
                          velocity_noise_std=tuple(g.velocity_noise_std))

    def measurement_noise_std(self) -> np.ndarray:
        """The ekf's v measurement noise std: estimator.measurement_noise_std, else the
        sensors' noise_std.v where > 0, else 1e-3 (a floor: exact v is still a model)."""
        if self.estimator.measurement_noise_std:
            return np.array(self.estimator.measurement_noise_std, dtype=float)
        sensed = np.array(self.sensors.noise_std.v, dtype=float)
        return np.where(sensed > 0.0, sensed, 1e-3)

    def ekf_parameter_noise(self, model=None):
        """(P(0) variances, random-walk stds per update) of the ekf's free parameters:
        the absolute estimator settings, or with estimator.parameter_std_relative > 0
        those relative to each parameter's natural size (fdi.ekf.parameter_scales)."""
        model = self.vehicle() if model is None else model
        est = self.estimator
        if est.parameter_std_relative == 0.0:
            return est.initial_parameter_variance, est.process_noise_theta
        scales = np.delete(parameter_scales(model, self.theta_initial_estimate()),
                           est.fixed_indices(model))
        return (np.square(est.parameter_std_relative * scales),
                est.process_noise_theta_relative * scales)

    def theta_nominal(self) -> np.ndarray:
        """The fault-free reference parameters (theta_true() + nominal)."""
        return _with_overrides(self.vehicle(), self.theta_true(), self.nominal)


def fdi_model(model, asymmetric_actuators=False):
    """`model`, or it with forward and reverse actuator coefficients."""
    return asymmetric(model) if asymmetric_actuators else model


def _with_overrides(model, base, overrides):
    """A copy of `base` with the named entries replaced."""
    theta = np.array(base, dtype=float)
    for name, value in overrides.items():
        theta[model.index[name]] = value
    return theta


def scenario_schema(model_name=DEFAULT_MODEL, summed_inputs=False):
    """The Scenario dataclass for the model `model_name`: `Scenario` itself for the default
    model; for another, subclasses whose list defaults are sized for it and whose
    ``gains`` are its gains. `summed_inputs`: a subclass of that whose `inputs` are rows of
    sinusoids (`Inputs`). One class per (model, summed_inputs), however it is called."""
    return _scenario_schema(model_name, bool(summed_inputs))


@functools.cache
def _scenario_schema(model_name, summed_inputs):
    if summed_inputs:
        base = _scenario_schema(model_name, False)
        inputs = _summed_inputs_schema(base.__dataclass_fields__["inputs"].default_factory)
        return dataclasses.make_dataclass(base.__name__, [
            ("inputs", inputs, field(default_factory=inputs))], bases=(base,))
    if model_name == DEFAULT_MODEL:
        return Scenario
    model = get_model(model_name)

    def with_defaults(base, **factories):
        """A subclass of `base` with new default factories; a dataclass factory is also
        the field's new type (the schema walked and loaded)."""
        types = {f.name: f.type for f in dataclasses.fields(base)}
        return dataclasses.make_dataclass(base.__name__, [
            (name, factory if dataclasses.is_dataclass(factory) else types[name],
             field(default_factory=factory))
            for name, factory in factories.items()], bases=(base,))

    inputs = {k: functools.partial(list, model.default_inputs[k])
              for k in ("amplitude", "frequency", "phase")}
    ones, zeros = [1.0] * model.nv, {"q": [0.0] * model.nq, "v": [0.0] * model.nv}
    channels = with_defaults(SensorChannels, **{k: functools.partial(list, v)
                                                for k, v in zeros.items()})
    fixed, pitch_fixed = _scale_parameters(model)
    return with_defaults(
        Scenario,
        model=lambda: model_name,
        gains=_gains_schema(model),
        inputs=with_defaults(Inputs, **inputs),
        detection=with_defaults(Detection, velocity_error_scale=functools.partial(list, ones),
                                nominal_error_scale=functools.partial(list, ones)),
        sensors=with_defaults(Sensors, noise_std=channels, bias=channels),
        current=with_defaults(Current, velocity=functools.partial(
            list, [0.0] * len(model.current_labels))),
        estimator=with_defaults(Estimator, fixed_parameter=lambda: fixed,
                                pitch_fixed_parameter=lambda: pitch_fixed),
        # a small model may have fewer than k_max + 1 parameters
        isolation=with_defaults(Isolation, k_max=lambda: min(Isolation.k_max,
                                                             model.num_parameters - 1)),
    )


def new_scenario(model_name=DEFAULT_MODEL, summed_inputs=False, **fields) -> Scenario:
    """A Scenario for the model `model_name` with its defaults, `fields` set
    (`summed_inputs`: its inputs are rows of sinusoids)."""
    return scenario_schema(model_name, summed_inputs)(**fields)


# --------------------------------------------------------------------------- errors


class ScenarioError(CheckError):
    """A user's mistake in a scenario: a one-line message naming the file and the field
    (``fdi_drake.config.yamlcheck.CheckError``)."""


# --------------------------------------------------------------------------- schema walk


def parameter_hint(model):
    """ "valid names: ..." for error messages: the model's `parameter_hint`, else its names."""
    names = getattr(model, "parameter_hint", None)
    if names is None:
        names = ", ".join(model.parameter_names)
        names = names if len(names) <= 120 else names[:117] + "..."
    return f"valid names: {names}"


def unknown_parameter(model, key):
    hint = suggest(key, model.parameter_names) or f" ({parameter_hint(model)})"
    return f"unknown parameter {key!r}{hint}"


#: Dict fields whose keys are parameter names.
_PARAMETER_DICTS = {
    (Scenario, "true_parameters"),
    (Scenario, "initial_estimate"),
    (Scenario, "nominal"),
    (Fault, "scale"),
    (Fault, "offset"),
    (Isolation, "rel_tols"),
    (Isolation, "zero_floors"),
}

def _is_parameter_dict(schema, name):
    return any(issubclass(schema, cls) and name == field_name
               for cls, field_name in _PARAMETER_DICTS)


def _walker(model, **settings):
    """A yamlcheck Walker knowing the model's parameter names and gains."""
    def key_problem(schema, name, key):
        if not _is_parameter_dict(schema, name):
            return None
        return "" if key in model.index else unknown_parameter(model, key)

    def unknown_field(schema, key):
        return "unknown gain" if getattr(schema, "is_gains_section", False) else None

    return Walker(key_problem=key_problem, unknown_field=unknown_field, **settings)


def _check_model_name(name, error):
    """ScenarioError unless `name` leads to a VehicleModel (importing its module)."""
    try:
        get_model(name)
    except UnknownModel as e:
        raise error("model", str(UnknownModel(name, e.choices,
                                              suggest(name, e.choices)))) from None
    except ModelError as e:  # "model 'x': ..." is said once by the field path
        raise error("model", str(e).removeprefix("model ")) from None


#: Most subsets (sum over k <= k_max of C(n, k)) the exhaustive search may test per
#: evaluation: about 0.6 s at its 29 ns per subset; k_max 8 of 34 parameters needs 2.5e7.
EXHAUSTIVE_MAX_SUBSETS = 20_000_000


def _integration_schemes():
    from pydrake.systems.analysis import GetIntegrationSchemes

    return tuple(GetIntegrationSchemes())


# --------------------------------------------------------------------------- API


def validate(scenario, source="<scenario>", *, _lines=None) -> Scenario:
    """Checks `scenario` (types, finiteness, names, ranges); returns it unchanged.

    Raises ScenarioError on the first problem found.
    """
    lines = _lines or {}

    def error(field, problem, where=None):
        return ScenarioError(problem, source=source, field=field,
                             line=lines.get(where or field))

    if not isinstance(scenario, Scenario):
        raise error(None, f"expected a Scenario, got {type(scenario).__name__}")
    _check_model_name(scenario.model, error)
    model = scenario.vehicle()
    walker = _walker(model, raw=False)
    try:
        walker.walk(scenario, type(scenario), "")
    except Failure as f:
        raise error(f.field, f.problem, f.where) from None
    schema = scenario_schema(scenario.model)
    if not isinstance(scenario.gains, schema.__dataclass_fields__["gains"].type):
        raise error("gains", f"these are not {model.name}'s gains (make the scenario with "
                             f"new_scenario({scenario.model!r}))")

    s = scenario

    def positive(path, value):
        if not value > 0:
            raise error(path, f"must be > 0, got {value!r}")

    def non_negative(path, value):
        if not value >= 0:
            raise error(path, f"must be >= 0, got {value!r}")

    def one_of(path, value, choices):
        if value not in choices:
            hint = suggest(value, choices)
            raise error(path, f"must be one of {', '.join(choices)}; got {value!r}{hint}")

    positive("duration", s.duration)
    positive("log_period", s.log_period)
    if s.log_period > s.duration:  # the detector samples at log_period: never, then
        raise error("log_period", f"must be <= duration ({s.duration:g} s), got "
                                  f"{s.log_period:g}")
    samples = s.duration / s.log_period
    if samples > MAX_LOG_SAMPLES:
        raise error("duration", f"{s.duration:g} s at log_period {s.log_period:g} s is "
                                f"{samples:.3g} log samples, ~"
                                f"{samples * BYTES_PER_LOG_SAMPLE / 1e9:.3g} GB of memory (at "
                                f"most {MAX_LOG_SAMPLES:.0e} samples): shorten the run or "
                                f"lengthen log_period")
    non_negative("seed", s.seed)

    positive("gains.alpha", s.gains.alpha)
    for name in (*model.gain_names[1:], "dead_zone", "leakage"):
        non_negative(f"gains.{name}", getattr(s.gains, name))

    def length(path, values, expected, what):
        if len(values) != expected:
            raise error(path, f"expected exactly {expected} entries ({what}), got {len(values)}")

    if s.gains.velocity_noise_std:
        length("gains.velocity_noise_std", s.gains.velocity_noise_std, model.nv,
               f"one per v channel: {', '.join(model.v_labels)}")
        for i, x in enumerate(s.gains.velocity_noise_std):
            non_negative(f"gains.velocity_noise_std[{i}]", x)

    commands = f"one per command: {', '.join(model.xi_labels)}"
    v_channels = ", ".join(model.v_labels)
    row_counts = {}  # field -> its number of rows (sums of sinusoids)
    for name in INPUT_FIELDS:
        values = getattr(s.inputs, name)
        if not _is_rows(values):
            length(f"inputs.{name}", values, model.nu, commands)
            continue
        for k, row in enumerate(values):
            if not isinstance(row, list):  # a Python-built mix of numbers and rows
                raise error(f"inputs.{name}[{k}]", f"expected a row of {model.nu} numbers "
                                                   f"(the other entries are rows), got {row!r}")
            length(f"inputs.{name}[{k}]", row, model.nu, commands)
        row_counts[name] = len(values)
    if row_counts and (len(row_counts) < len(INPUT_FIELDS)
                       or len(set(row_counts.values())) > 1):
        first, count = next(iter(row_counts.items()))
        for name in INPUT_FIELDS:
            if row_counts.get(name) != count:
                got = (f"{row_counts[name]} rows" if name in row_counts
                       else "one list (a single sinusoid per command)")
                raise error(f"inputs.{name}", f"expected {count} rows of {model.nu} numbers, "
                                              f"as inputs.{first} (a sum of sinusoids), got "
                                              f"{got}")

    plant_names = s.plant_model().index
    for name in s.true_parameters:
        if name not in plant_names:  # a reverse copy: the FDI's, not the plant's
            raise error(f"true_parameters.{name}", f"{name!r} is a parameter of the FDI's "
                                                   "asymmetric actuator model, not of the "
                                                   "plant: name the plant's")
    for i, fault in enumerate(s.faults):
        non_negative(f"faults[{i}].time", fault.time)
        non_negative(f"faults[{i}].ramp", fault.ramp)
        for section in ("scale", "offset"):
            for name in getattr(fault, section):
                if name not in plant_names:
                    raise error(f"faults[{i}].{section}.{name}",
                                f"{name!r} is a parameter of the FDI's asymmetric actuator "
                                "model, not of the plant: a fault on the plant's "
                                f"{name.removesuffix('_rev')!r} changes both its copies")
    # A scale whose every parameter is 0 then is a silent no-op (a column of A scaled
    # whole, zeros included, is not: its non-zero entries change).
    theta = s.theta_true()  # as the faults leave it, in time order (fdi.faults)
    for i, fault in sorted(enumerate(s.faults), key=lambda pair: pair[1].time):
        scaled = [n for n, factor in fault.scale.items() if factor != 1.0]
        if scaled and all(theta[model.index[n]] == 0.0 for n in scaled):
            names = ", ".join(scaled)
            raise error(f"faults[{i}].scale", f"{names} {'is' if len(scaled) == 1 else 'are'} "
                                              f"0 in the plant at {fault.time:g} s, so "
                                              f"scaling does nothing: use offset: "
                                              f"{{{scaled[0]}: ...}} (it adds)")
        for name, factor in fault.scale.items():
            theta[model.index[name]] *= factor
        for name, value in fault.offset.items():
            theta[model.index[name]] += value

    positive("detection.velocity_error_threshold", s.detection.velocity_error_threshold)
    positive("detection.nominal_error_threshold", s.detection.nominal_error_threshold)
    non_negative("detection.arm_time", s.detection.arm_time)
    non_negative("detection.hold_time", s.detection.hold_time)
    one_of("detection.statistic", s.detection.statistic, DETECTION_STATISTICS)
    positive("detection.window", s.detection.window)
    if s.detection.statistic == "rms" and s.detection.window < s.log_period:
        raise error("detection.window", f"must be >= log_period ({s.log_period:g} s, the "
                                        f"detector's sample period), got {s.detection.window!r}")
    for name in ("velocity_error_scale", "nominal_error_scale"):
        values = getattr(s.detection, name)
        length(f"detection.{name}", values, model.nv, v_channels)
        for i, x in enumerate(values):
            positive(f"detection.{name}[{i}]", x)
    non_negative("detection.cusum_drift", s.detection.cusum_drift)
    if not s.detection.cusum_cap > 1.0:
        raise error("detection.cusum_cap", f"must be > 1 (a multiple of the threshold), "
                                           f"got {s.detection.cusum_cap!r}")

    sensors = s.sensors
    non_negative("sensors.seed", sensors.seed)
    positive("sensors.period", sensors.period)
    if sensors.sampled and sensors.period != s.log_period:
        raise error("sensors.period", f"must equal log_period ({s.log_period:g} s) with "
                                      f"sensors.sampled (the log holds every sample), got "
                                      f"{sensors.period:g}")
    for section in ("noise_std", "bias"):
        channels = getattr(sensors, section)
        length(f"sensors.{section}.q", channels.q, model.nq, ", ".join(model.q_labels))
        length(f"sensors.{section}.v", channels.v, model.nv, v_channels)
    for name, value in (("q", sensors.noise_std.q), ("v", sensors.noise_std.v)):
        for i, x in enumerate(value):
            non_negative(f"sensors.noise_std.{name}[{i}]", x)

    current = s.current
    length("current.velocity", current.velocity, len(model.current_labels),
           f"world-frame {', '.join(model.current_labels)}")
    non_negative("current.std", current.std)
    positive("current.time_constant", current.time_constant)
    non_negative("current.seed", current.seed)

    def per_input(path, values, check):
        """An empty, one-number or one-per-input list of values passing `check`."""
        if len(values) not in (0, 1, model.nu):
            raise error(path, f"expected 1 entry (every command) or {model.nu} ({commands}), "
                              f"or none, got {len(values)}")
        for i, x in enumerate(values):
            check(f"{path}[{i}]", x)

    plant = s.plant
    per_input("plant.thruster_time_constant", plant.thruster_time_constant, non_negative)
    per_input("plant.reverse_thrust_ratio", plant.reverse_thrust_ratio, positive)
    per_input("plant.input_limit", plant.input_limit, positive)
    if plant.unmodelled_drag:
        length("plant.unmodelled_drag", plant.unmodelled_drag, model.nv,
               f"one per v channel: {v_channels}; or none")
        for i, x in enumerate(plant.unmodelled_drag):
            non_negative(f"plant.unmodelled_drag[{i}]", x)
    per_input("actuator.time_constant", s.actuator.time_constant, non_negative)

    est = s.estimator
    one_of("estimator.method", est.method, ESTIMATOR_METHODS)
    fixed = [("estimator.fixed_parameter", est.fixed_parameter)]
    if est.pitch_fixed_parameter:  # "" leaves the pitch row's scale free
        fixed.append(("estimator.pitch_fixed_parameter", est.pitch_fixed_parameter))
    for path, name in fixed:
        if name not in model.index:
            raise error(path, unknown_parameter(model, name))
        # theta = 0 would then fit W theta = 0: the scale fix needs a non-zero value.
        # (Checked only where used, so an nsaid scenario may start m11 at 0 unless it
        # holds the scale, gains.hold_scale.)
        uses_fixed = est.method != "nsaid" or s.gains.hold_scale
        if uses_fixed and s.theta_initial_estimate()[model.index[name]] == 0.0:
            raise error(path, f"{name!r} is 0 in the initial estimate; fix a non-zero one")
    pitch_only = getattr(model, "pitch_only", None)  # a model with a second scale
    if est.pitch_fixed_parameter and pitch_only is not None:
        if est.pitch_fixed_parameter not in pitch_only:
            raise error("estimator.pitch_fixed_parameter",
                        f"must be one of the pitch row's own parameters "
                        f"({', '.join(pitch_only)}) or empty; got {est.pitch_fixed_parameter!r}")
        if est.fixed_parameter in pitch_only:
            raise error("estimator.fixed_parameter",
                        f"{est.fixed_parameter!r} is in the pitch row with "
                        "pitch_fixed_parameter; fix one outside it (e.g. 'm11')")
    positive("estimator.sample_period", est.sample_period)
    positive("estimator.initial_covariance", est.initial_covariance)
    positive("estimator.initial_parameter_variance", est.initial_parameter_variance)
    if not 0.0 < est.forgetting_factor <= 1.0:
        raise error("estimator.forgetting_factor",
                    f"must be in (0, 1], got {est.forgetting_factor!r}")
    positive("estimator.filter_bandwidth", est.filter_bandwidth)
    non_negative("estimator.process_noise_v", est.process_noise_v)
    non_negative("estimator.process_noise_theta", est.process_noise_theta)
    non_negative("estimator.parameter_std_relative", est.parameter_std_relative)
    non_negative("estimator.process_noise_theta_relative", est.process_noise_theta_relative)
    if est.process_noise_theta_relative and not est.parameter_std_relative:
        raise error("estimator.process_noise_theta_relative",
                    "is used only with estimator.parameter_std_relative > 0 (set it, or "
                    "use the absolute process_noise_theta)")
    if est.parameter_std_relative:
        theta0 = s.theta_initial_estimate()
        for b in model.blocks:
            if not np.any(theta0[b.slice]):
                raise error("estimator.parameter_std_relative",
                            f"block {b.name!r} is zero throughout in the initial estimate, "
                            "so its parameters have no size to be relative to")
    if est.measurement_noise_std:
        length("estimator.measurement_noise_std", est.measurement_noise_std, model.nv,
               f"{v_channels}; or empty for the sensors' noise")
        for i, x in enumerate(est.measurement_noise_std):
            positive(f"estimator.measurement_noise_std[{i}]", x)

    iso = s.isolation
    one_of("isolation.method", iso.method, ISOLATION_METHODS)
    positive("isolation.eps", iso.eps)
    non_negative("isolation.k_max", iso.k_max)
    positive("isolation.period", iso.period)
    one_of("isolation.nominal", iso.nominal, NOMINAL_SOURCES)
    non_negative("isolation.latch_time", iso.latch_time)
    positive("isolation.rel_tol", iso.rel_tol)
    positive("isolation.zero_floor", iso.zero_floor)
    positive("isolation.gate_window", iso.gate_window)
    positive("isolation.gate_rate_tol", iso.gate_rate_tol)
    non_negative("isolation.settle_time", iso.settle_time)
    n = model.num_parameters
    if iso.k_max > n - 1:
        raise error("isolation.k_max", f"must be <= {n - 1} (the number of parameters minus "
                                       f"1: removing all leaves nothing to compare), got "
                                       f"{iso.k_max}")
    subsets = sum(math.comb(n, k) for k in range(iso.k_max + 1))
    if iso.method == "exhaustive" and subsets > EXHAUSTIVE_MAX_SUBSETS:
        raise error("isolation.k_max", f"{iso.k_max} makes the exhaustive search test "
                                       f"{subsets:.3g} subsets per evaluation (at most "
                                       f"{EXHAUSTIVE_MAX_SUBSETS:.0e}): use method: fast "
                                       f"(the same flags in polynomial time) or a smaller "
                                       f"k_max")
    nonzero = s.theta_nominal() != 0.0
    for section, zero in (("rel_tols", False), ("zero_floors", True)):
        for name, tol in getattr(iso, section).items():
            path = f"isolation.{section}.{name}"
            (non_negative if zero else positive)(path, tol)
            # (A latched nominal keeps the given nominal's zeros.)
            if nonzero[model.index[name]] == zero:
                other = "rel_tols" if zero else "zero_floors"
                raise error(path, f"{name}'s nominal is {'non-' if zero else ''}zero: its "
                                  f"tolerance goes in isolation.{other}")
    non_negative("isolation.average_window", iso.average_window)
    positive("isolation.persistence", iso.persistence)

    one_of("integrator.scheme", s.integrator.scheme, _integration_schemes())
    positive("integrator.accuracy", s.integrator.accuracy)
    positive("integrator.max_step_size", s.integrator.max_step_size)
    positive("integrator.min_step_size", s.integrator.min_step_size)
    return scenario


def scenario_warnings(scenario, source="<scenario>") -> list[str]:
    """One-line notes on a valid scenario that will not do all it says: faults at or after
    the end of the run (they never take effect), a water track a baseline estimator
    ignores. Not errors: a study's file is often run
    shortened, its later faults then simply not reached."""
    notes = []
    if scenario.sensors.water_track and scenario.estimator.method != "nsaid":
        notes.append(f"{source}: sensors.water_track: the {scenario.estimator.method} "
                     f"estimator does not take the water track (its drag stays on v); "
                     f"only the nominal model's does")
    for i, fault in enumerate(scenario.faults):
        if fault.time >= scenario.duration:
            notes.append(f"{source}: faults[{i}].time: {fault.time:g} s is not before the end "
                         f"of the run (duration {scenario.duration:g} s): this fault never "
                         f"takes effect")
    return notes


def load_scenario_text(text, source="<string>") -> Scenario:
    """Parses and validates a scenario from YAML text; every problem -> ScenarioError."""
    source = str(source)
    document, marks = parse_yaml(text, source, ScenarioError)
    if document is None:  # empty file, only comments, or `null`
        return validate(Scenario(), source)  # the default model's
    if isinstance(document, dict):
        # Like yaml_load_typed: top-level keys starting with '_' are private (anchors).
        public = {k: v for k, v in document.items()
                  if not (isinstance(k, str) and k.startswith("_"))}
        marks[id(public)] = marks.get(id(document), {})
        document = public
    name = document.get("model", DEFAULT_MODEL) if isinstance(document, dict) else DEFAULT_MODEL
    line = marks.get(id(document), {}).get("model")

    def model_error(field, problem):
        return ScenarioError(problem, source=source, field=field,
                             line=None if line is None else line.line + 1)

    _check_model_name(name, model_error)
    raw_inputs = document.get("inputs") if isinstance(document, dict) else None
    summed = isinstance(raw_inputs, dict) and any(
        _is_rows(raw_inputs.get(k)) for k in INPUT_FIELDS)
    if summed:  # every field given must then be rows (a clear message, not the walker's)
        for k in INPUT_FIELDS:
            values = raw_inputs.get(k)
            if isinstance(values, list) and not all(isinstance(v, list) for v in values):
                mark = marks.get(id(raw_inputs), {}).get(k)
                raise ScenarioError(
                    "mixes rows and numbers: give one list of numbers (one sinusoid per "
                    "command) or only rows (a sum of sinusoids)" if _is_rows(values) else
                    "expected rows of numbers as the other inputs fields (a sum of "
                    "sinusoids), got one list", source=source, field=f"inputs.{k}",
                    line=None if mark is None else mark.line + 1)
    schema = scenario_schema(name, summed)
    actuator = document.get("actuator") if isinstance(document, dict) else None
    wrapped = isinstance(actuator, dict) and actuator.get("asymmetric") is True
    walker = _walker(fdi_model(get_model(name), wrapped), marks=marks, raw=True)
    try:
        walker.walk(document, schema, "")
    except Failure as f:
        raise ScenarioError(f.problem, source=source, field=f.field,
                            line=walker.lines.get(f.where or f.field)) from None
    try:
        scenario = yaml_load_typed(schema=schema, data=text)
    except Exception as e:  # noqa: BLE001 - anything left is still the user's file
        raise ScenarioError(f"cannot load scenario: {e}", source=source) from None
    return validate(scenario, source, _lines=walker.lines)


def load_scenario(path) -> Scenario:
    """Reads, parses and validates a scenario file; every problem -> ScenarioError."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise ScenarioError("no such scenario file", source=source) from None
    except IsADirectoryError:
        raise ScenarioError("is a directory, not a scenario file", source=source) from None
    except UnicodeDecodeError as e:
        raise ScenarioError(f"not a UTF-8 text file ({e.reason} at byte {e.start})",
                            source=source) from None
    except OSError as e:
        raise ScenarioError(f"cannot read scenario file: {e.strerror or e}",
                            source=source) from None
    return load_scenario_text(text, source)


def with_seed(scenario, seed) -> Scenario:
    """The scenario with `seed` for its sensor noise and its current (one run of a
    calibration, a Monte Carlo or a tuning)."""
    return dataclasses.replace(
        scenario, sensors=dataclasses.replace(scenario.sensors, seed=int(seed)),
        current=dataclasses.replace(scenario.current, seed=int(seed)))


def scenario_to_yaml(scenario) -> str:
    """The (resolved) scenario as YAML text that load_scenario_text() reads back."""
    return yaml_dump_typed(scenario, schema=type(scenario))


__all__ = [
    "Actuator",
    "Current",
    "DETECTION_STATISTICS",
    "Detection",
    "ESTIMATOR_METHODS",
    "EXHAUSTIVE_MAX_SUBSETS",
    "Estimator",
    "Fault",
    "Gains",
    "INPUT_FIELDS",
    "ISOLATION_METHODS",
    "Inputs",
    "Integrator",
    "Isolation",
    "NOMINAL_SOURCES",
    "Plant",
    "Scenario",
    "ScenarioError",
    "SensorChannels",
    "Sensors",
    "load_scenario",
    "load_scenario_text",
    "new_scenario",
    "scenario_schema",
    "scenario_to_yaml",
    "scenario_warnings",
    "validate",
    "with_seed",
]
