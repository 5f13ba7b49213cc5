"""Scenario files: what to simulate, with which faults, estimator gains and FDI settings.

A scenario is a YAML mapping loaded into the :class:`Scenario` dataclass with
``pydrake.common.yaml.yaml_load_typed``. Every field is optional; an empty file
(or ``{}``) is the paper's study without faults. See ``scenarios/paper_3dof.yaml``
for every knob written out.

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
import difflib
import math
import numbers
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from fdi_drake import parameters
from fdi_drake.nsaid import NsAidGains
from fdi_drake.rls import PITCH_ONLY

#: Mirrors ``fdi_drake.isolation.METHODS`` (hard-coded to avoid an import cycle).
ISOLATION_METHODS: tuple[str, ...] = ("exhaustive", "fast", "relative")
#: Choices of ``isolation.nominal``.
NOMINAL_SOURCES: tuple[str, ...] = ("given", "latched")
#: Number of thrusters, i.e. of entries of each ``inputs`` list.
NUM_INPUTS = 3
#: Choices of ``estimator.method``.
ESTIMATOR_METHODS: tuple[str, ...] = ("nsaid", "rls", "ekf")
#: Choices of ``detection.statistic``.
DETECTION_STATISTICS: tuple[str, ...] = ("instantaneous", "rms", "cusum")
#: Sizes of the measured q and v (x, z, pitch; surge, heave, pitch rate).
NUM_Q = NUM_V = 3
#: World-frame current components (x, z).
NUM_CURRENT = 2


# --------------------------------------------------------------------------- schema


@dataclass
class Fault:
    """A change of the plant's parameters: theta <- scale * theta and/or + offset."""

    time: float = 0.0  # s; the fault takes effect exactly then
    scale: dict[str, float] = field(default_factory=dict)  # name -> factor (multiplies)
    offset: dict[str, float] = field(default_factory=dict)  # name -> offset (adds)
    ramp: float = 0.0  # s; 0 = abrupt, > 0 = linear ramp over this duration


#: NS-AID gains, paper Sec. V-C (the dataclass lives with the laws that use them).
Gains = NsAidGains


@dataclass
class Inputs:
    """Thruster commands xi_j(t) = amplitude_j * sin(frequency_j * t + phase_j)."""

    amplitude: list[float] = field(default_factory=lambda: [1.0, 1.0, 1.0])
    frequency: list[float] = field(default_factory=lambda: [0.7, 1.1, 2.0])  # rad/s
    phase: list[float] = field(
        default_factory=lambda: [0.0, -math.pi / 4, -math.pi / 3]
    )  # rad


@dataclass
class Detection:
    """MB-FD thresholds (chosen from the paper study's data: README, "Detection")."""

    velocity_error_threshold: float = 0.02  # on the velocity-error statistic
    nominal_error_threshold: float = 0.05  # on the nominal-error statistic
    arm_time: float = 600.0  # s; detections are only reported after this
    hold_time: float = 30.0  # s; an alarm ends once its signal stayed under threshold this long
    statistic: str = "instantaneous"  # one of DETECTION_STATISTICS: what is thresholded
    window: float = 5.0  # s; the rms statistic's window
    # rms and cusum: per-channel noise levels (surge, heave, pitch rate) that normalise
    # each residual, z = sum_i (r_i / s_i)^2 (fdi-drake calibrate measures them)
    velocity_error_scale: list[float] = field(default_factory=lambda: [1.0] * NUM_V)
    nominal_error_scale: list[float] = field(default_factory=lambda: [1.0] * NUM_V)
    cusum_drift: float = 18.0  # subtracted from z per sample: 6 x z's mean on noise (3)
    cusum_cap: float = 2.0  # the CUSUM is held at most this x its threshold (> 1)


@dataclass
class SensorChannels:
    """One number per measured channel: q = (x, z, pitch), v = (surge, heave, pitch rate)."""

    q: list[float] = field(default_factory=lambda: [0.0] * NUM_Q)  # m, m, rad
    v: list[float] = field(default_factory=lambda: [0.0] * NUM_V)  # m/s, m/s, rad/s


@dataclass
class Sensors:
    """What the FDI systems measure: q and v plus zero-order-held Gaussian noise (drawn
    every `period` s) and a constant bias. All zero (the default): exact measurements."""

    seed: int = 1
    period: float = 0.1  # s
    noise_std: SensorChannels = field(default_factory=SensorChannels)
    bias: SensorChannels = field(default_factory=SensorChannels)

    def enabled(self) -> bool:
        return any(x != 0.0 for c in (self.noise_std, self.bias) for x in (*c.q, *c.v))


@dataclass
class Current:
    """Ocean current in the world frame (x, z): a constant part plus a first-order
    Gauss-Markov part of stationary std `std` and correlation time `time_constant`.
    Unknown to the estimator and the nominal model. All zero (the default): still water."""

    velocity: list[float] = field(default_factory=lambda: [0.0] * NUM_CURRENT)  # m/s
    std: float = 0.0  # m/s, per component
    time_constant: float = 100.0  # s
    seed: int = 1

    def enabled(self) -> bool:
        return self.std != 0.0 or any(x != 0.0 for x in self.velocity)


@dataclass
class Estimator:
    """Which parameter estimator feeds the detector and the isolator, and the settings of
    the two baselines (rls, ekf; unused by nsaid, whose settings are `gains`)."""

    method: str = "nsaid"  # one of ESTIMATOR_METHODS
    # rls and ekf: W theta = 0 fixes theta only up to scale, so this parameter stays at its
    # initial estimate. A mass entry is always non-zero and well excited; m11 is the
    # surge mass, known as well as a vehicle's weight (the paper starts it at the truth).
    fixed_parameter: str = "m11"
    # ... and this one of the pitch row's own parameters (rls.PITCH_ONLY; "" leaves it
    # free): with m11 = m22, m12 = 0 and no D_i 13/23 entries, as in the paper's plant, the
    # pitch row shares no parameter with the others and has a scale of its own.
    pitch_fixed_parameter: str = "m33"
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
    # m/s, rad/s per channel; empty: the sensors' noise_std.v where > 0, else 1e-3
    measurement_noise_std: list[float] = field(default_factory=list)

    def fixed_indices(self) -> list[int]:
        """Indices of the parameters the baselines keep at their initial estimates."""
        names = [self.fixed_parameter] + ([self.pitch_fixed_parameter]
                                          if self.pitch_fixed_parameter else [])
        return [parameters.INDEX[name] for name in names]


@dataclass
class Isolation:
    """QS-FI settings."""

    method: str = "exhaustive"  # one of ISOLATION_METHODS
    eps: float = 0.05
    k_max: int = 5
    period: float = 10.0  # s; evaluations at t = period, 2 period, ...
    nominal: str = "given"  # "given" (the scenario's nominal) or "latched"
    latch_time: float = 1000.0  # s; with nominal: latched, theta_hat(latch_time)
    rel_tol: float = 0.2  # relative method: tolerance on |theta_hat_i - s theta*_i| / |s theta*_i|
    zero_floor: float = 0.1  # relative method: bound on zero nominals' estimates, x typical size
    gate: bool = False  # report only while the estimator is settled
    gate_window: float = 50.0  # s
    gate_rate_tol: float = 5e-4  # 1/s; max rate of the estimate's direction over the window
    # Relative method, per parameter (fdi_drake.isolation_calibration makes them): name ->
    # tolerance, overriding rel_tol (non-zero nominals) and zero_floor (zero nominals).
    rel_tols: dict[str, float] = field(default_factory=dict)
    zero_floors: dict[str, float] = field(default_factory=dict)
    average_window: float = 0.0  # s; > 0: isolate the mean estimate of the evaluations in it
    persistence: int = 1  # report a result once this many consecutive evaluations agree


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

    duration: float = 3600.0  # s
    true_parameters: dict[str, float] = field(default_factory=dict)  # on PAPER_TRUE
    initial_estimate: dict[str, float] = field(default_factory=dict)  # on PAPER_INITIAL_ESTIMATE
    nominal: dict[str, float] = field(default_factory=dict)  # on the true parameters
    gains: Gains = field(default_factory=Gains)
    inputs: Inputs = field(default_factory=Inputs)
    faults: list[Fault] = field(default_factory=list)
    detection: Detection = field(default_factory=Detection)
    isolation: Isolation = field(default_factory=Isolation)
    integrator: Integrator = field(default_factory=Integrator)
    sensors: Sensors = field(default_factory=Sensors)
    current: Current = field(default_factory=Current)
    estimator: Estimator = field(default_factory=Estimator)
    log_period: float = 0.1  # s, sampling period of the logs
    seed: int = 0  # for reproducibility of any random parts
    name: str = ""  # optional label

    def theta_true(self) -> np.ndarray:
        """The plant's parameters before any fault (PAPER_TRUE + true_parameters)."""
        return parameters.from_overrides(parameters.PAPER_TRUE, self.true_parameters)

    def theta_initial_estimate(self) -> np.ndarray:
        """The estimator's initial parameters (PAPER_INITIAL_ESTIMATE + initial_estimate)."""
        return parameters.from_overrides(
            parameters.PAPER_INITIAL_ESTIMATE, self.initial_estimate
        )

    def measurement_noise_std(self) -> np.ndarray:
        """The ekf's v measurement noise std: estimator.measurement_noise_std, else the
        sensors' noise_std.v where > 0, else 1e-3 (a floor: exact v is still a model)."""
        if self.estimator.measurement_noise_std:
            return np.array(self.estimator.measurement_noise_std, dtype=float)
        sensed = np.array(self.sensors.noise_std.v, dtype=float)
        return np.where(sensed > 0.0, sensed, 1e-3)

    def theta_nominal(self) -> np.ndarray:
        """The fault-free reference parameters (theta_true() + nominal)."""
        return parameters.from_overrides(self.theta_true(), self.nominal)


# --------------------------------------------------------------------------- errors


class ScenarioError(ValueError):
    """A user's mistake in a scenario: a one-line message naming the file and the field.

    ``str(error)`` is ``"<source>: <field>: <problem>"`` (the field part is left
    out for file-level problems). The pieces are kept as attributes ``source``,
    ``field``, ``problem`` and ``line`` (1-based, or None).
    """

    def __init__(self, problem, *, source=None, field=None, line=None):
        self.source = source
        self.field = field
        self.problem = problem
        self.line = line
        parts = [p for p in (source, field) if p]
        text = str(problem)
        if line is not None:
            text += f" (line {line})"
        message = ": ".join([*parts, text])
        super().__init__(" ".join(message.split()))  # always exactly one line


class _Failure(Exception):
    """Internal: a problem found while walking, converted to ScenarioError by the caller."""

    def __init__(self, field, problem, where=None):
        super().__init__(problem)
        self.field = field
        self.problem = problem
        self.where = where  # the path whose line to show, if different from field


# --------------------------------------------------------------------------- YAML reading


class _Loader(yaml.SafeLoader):
    """SafeLoader that rejects duplicate keys and remembers where each key/item is."""

    def __init__(self, stream):
        super().__init__(stream)
        self.container_marks = {}  # id(container) -> {key or index: yaml Mark}


def _construct_map(loader, node):
    data = {}
    yield data
    marks = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            continue  # construct_mapping reports unhashable keys
        if key in marks:
            raise yaml.constructor.ConstructorError(
                None, None,
                f"duplicate key {key!r} (first at line {marks[key].line + 1})",
                key_node.start_mark,
            )
        marks[key] = key_node.start_mark
    data.update(loader.construct_mapping(node, deep=True))
    loader.container_marks[id(data)] = marks


def _construct_seq(loader, node):
    data = []
    yield data
    data.extend(loader.construct_sequence(node, deep=True))
    loader.container_marks[id(data)] = dict(enumerate(item.start_mark for item in node.value))


_Loader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)


def _parse_yaml(text, source):
    """Returns (raw document, marks) or raises ScenarioError for invalid YAML."""
    loader = _Loader(text)
    try:
        document = loader.get_single_data()
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        problem = e.problem or e.context or "invalid YAML"
        if e.context and e.problem:
            problem = f"{e.problem} ({e.context})"
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else None
        raise ScenarioError(f"invalid YAML: {problem}", source=source, field=where) from None
    except yaml.YAMLError as e:
        raise ScenarioError(f"invalid YAML: {e}", source=source) from None
    finally:
        loader.dispose()
    return document, loader.container_marks


# --------------------------------------------------------------------------- schema walk


def _optional_inner(schema):
    """X for Optional[X], else None."""
    if typing.get_origin(schema) in (typing.Union, types.UnionType):
        args = typing.get_args(schema)
        if len(args) == 2 and args[1] is type(None):
            return args[0]
    return None


def _describe(value):
    """A short, one-line rendering of a YAML value for messages."""
    if value is None:
        return "null (an empty value)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _schema_name(schema):
    if schema is float:
        return "a number"
    if schema is int:
        return "an integer"
    if schema is bool:
        return "true or false"
    if schema is str:
        return "a string"
    origin = typing.get_origin(schema)
    if origin is list:
        return "a list"
    if origin is dict or dataclasses.is_dataclass(schema):
        return "a mapping"
    return str(schema)


def _edit_distance(a, b):
    """Levenshtein distance."""
    previous = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        current = [i]
        for j, cb in enumerate(b, 1):
            current.append(min(previous[j] + 1, current[j - 1] + 1,
                               previous[j - 1] + (ca != cb)))
        previous = current
    return previous[-1]


def _suggest(word, choices):
    """ " (did you mean 'x'?)", " (did you mean 'x' or 'y'?)" or ""."""
    choices = list(choices)
    word = str(word)
    close = difflib.get_close_matches(word, choices, n=5, cutoff=0.6)
    if not close:
        return ""
    best = min(_edit_distance(word, c) for c in close)
    close = [c for c in choices if c in close and _edit_distance(word, c) == best][:3]
    names = [repr(c) for c in close]
    listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
    return f" (did you mean {listed}?)"


_PARAMETER_HINT = "valid names: m11..m33, d1_11..d3_33, net_weight, buoy_x, buoy_z, a11..a33"


def _unknown_parameter(key):
    hint = _suggest(key, parameters.PARAMETER_NAMES) or f" ({_PARAMETER_HINT})"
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

#: Most subsets (sum over k <= k_max of C(n, k)) the exhaustive search may test per
#: evaluation: about 0.6 s at its 29 ns per subset; k_max 8 of 34 parameters needs 2.5e7.
EXHAUSTIVE_MAX_SUBSETS = 20_000_000


class _Walker:
    """Checks a raw YAML tree (or a typed Scenario) against the dataclass schema."""

    def __init__(self, marks=None, raw=True):
        self.marks = marks if marks is not None else {}
        self.raw = raw  # raw YAML: strings are accepted as numbers, like yaml_load_typed
        self.lines = {}  # field path -> 1-based line

    def _note(self, path, container, key):
        mark = self.marks.get(id(container), {}).get(key)
        if mark is not None:
            self.lines.setdefault(path, mark.line + 1)

    def walk(self, value, schema, path, parameter_keys=False):
        inner = _optional_inner(schema)
        if inner is not None:
            if value is None:
                return
            schema = inner

        if dataclasses.is_dataclass(schema):
            self._walk_dataclass(value, schema, path)
            return
        origin = typing.get_origin(schema)
        if origin is list:
            (item_schema,) = typing.get_args(schema)
            if not isinstance(value, list):
                raise _Failure(path, f"expected a list, got {_describe(value)}")
            for i, item in enumerate(value):
                item_path = f"{path}[{i}]"
                self._note(item_path, value, i)
                self.walk(item, item_schema, item_path)
            return
        if origin is dict:
            _, item_schema = typing.get_args(schema)
            if not isinstance(value, dict):
                raise _Failure(path, f"expected a mapping, got {_describe(value)}")
            for key, item in value.items():
                item_path = f"{path}.{key}"
                self._note(item_path, value, key)
                if not isinstance(key, str):
                    what = "parameter names" if parameter_keys else "string keys"
                    raise _Failure(path, f"expected {what}, got key {_describe(key)}",
                                   where=item_path)
                if parameter_keys and key not in parameters.INDEX:
                    raise _Failure(path, _unknown_parameter(key), where=item_path)
                self.walk(item, item_schema, item_path)
            return
        self._check_primitive(value, schema, path)

    def _walk_dataclass(self, value, schema, path):
        fields = {f.name: f for f in dataclasses.fields(schema)}
        if isinstance(value, schema):
            for name in fields:
                field_path = f"{path}.{name}" if path else name
                self.walk(getattr(value, name), fields[name].type, field_path,
                          parameter_keys=(schema, name) in _PARAMETER_DICTS)
            return
        if not self.raw:
            raise _Failure(path or "(top level)",
                           f"expected a {schema.__name__}, got {type(value).__name__}")
        if not isinstance(value, dict):
            expected = f"a mapping of {schema.__name__} fields"
            raise _Failure(path or "(top level)", f"expected {expected}, got {_describe(value)}")
        for key in value:
            key_path = f"{path}.{key}" if path else str(key)
            if key not in fields:
                self._note(key_path, value, key)
                hint = _suggest(key, fields) or f" (expected one of: {', '.join(fields)})"
                raise _Failure(key_path, f"unknown field{hint}")
        for key, item in value.items():
            key_path = f"{path}.{key}" if path else key
            self._note(key_path, value, key)
            self.walk(item, fields[key].type, key_path,
                      parameter_keys=(schema, key) in _PARAMETER_DICTS)

    def _check_primitive(self, value, schema, path):
        def fail():
            hint = " (quote it)" if schema is str and value is not None else ""
            raise _Failure(path, f"expected {_schema_name(schema)}, got {_describe(value)}{hint}")

        if schema is bool:
            if isinstance(value, (bool, np.bool_)):
                return
            if self.raw and value in ("true", "false"):
                return
            fail()
        if schema is str:
            if not isinstance(value, str):
                fail()
            return
        if schema is int:
            if isinstance(value, bool):
                fail()
            if isinstance(value, numbers.Integral):
                return
            if isinstance(value, float) and self.raw:
                if value.is_integer():
                    return
                fail()
            if isinstance(value, str) and self.raw:
                try:
                    int(value)
                    return
                except ValueError:
                    pass
            fail()
        if schema is float:
            if isinstance(value, (bool, np.bool_)):
                fail()
            if isinstance(value, str) and self.raw:
                try:
                    number = float(value)
                except ValueError:
                    fail()
            elif isinstance(value, numbers.Real):
                number = float(value)
            else:
                fail()
            if not math.isfinite(number):
                raise _Failure(path, f"must be a finite number, got {_describe(value)}")
            return
        raise _Failure(path, f"unsupported schema type {schema}")  # a bug in this module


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
    walker = _Walker(raw=False)
    try:
        walker.walk(scenario, Scenario, "")
    except _Failure as f:
        raise error(f.field, f.problem, f.where) from None

    s = scenario

    def positive(path, value):
        if not value > 0:
            raise error(path, f"must be > 0, got {value!r}")

    def non_negative(path, value):
        if not value >= 0:
            raise error(path, f"must be >= 0, got {value!r}")

    def one_of(path, value, choices):
        if value not in choices:
            hint = _suggest(value, choices)
            raise error(path, f"must be one of {', '.join(choices)}; got {value!r}{hint}")

    positive("duration", s.duration)
    positive("log_period", s.log_period)
    if s.log_period > s.duration:  # the detector samples at log_period: never, then
        raise error("log_period", f"must be <= duration ({s.duration:g} s), got "
                                  f"{s.log_period:g}")
    non_negative("seed", s.seed)

    positive("gains.alpha", s.gains.alpha)
    for name in ("gamma_M", "gamma_D1", "gamma_D2", "gamma_D3", "gamma_G", "gamma_a",
                 "dead_zone", "leakage"):
        non_negative(f"gains.{name}", getattr(s.gains, name))

    for name in ("amplitude", "frequency", "phase"):
        values = getattr(s.inputs, name)
        if len(values) != NUM_INPUTS:
            raise error(f"inputs.{name}",
                        f"expected exactly {NUM_INPUTS} entries (one per thruster), "
                        f"got {len(values)}")

    for i, fault in enumerate(s.faults):
        non_negative(f"faults[{i}].time", fault.time)
        non_negative(f"faults[{i}].ramp", fault.ramp)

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
        if len(values) != NUM_V:
            raise error(f"detection.{name}", f"expected exactly {NUM_V} entries (surge, "
                                             f"heave, pitch rate), got {len(values)}")
        for i, x in enumerate(values):
            positive(f"detection.{name}[{i}]", x)
    non_negative("detection.cusum_drift", s.detection.cusum_drift)
    if not s.detection.cusum_cap > 1.0:
        raise error("detection.cusum_cap", f"must be > 1 (a multiple of the threshold), "
                                           f"got {s.detection.cusum_cap!r}")

    def length(path, values, expected, what):
        if len(values) != expected:
            raise error(path, f"expected exactly {expected} entries ({what}), got {len(values)}")

    sensors = s.sensors
    non_negative("sensors.seed", sensors.seed)
    positive("sensors.period", sensors.period)
    for section in ("noise_std", "bias"):
        channels = getattr(sensors, section)
        length(f"sensors.{section}.q", channels.q, NUM_Q, "x, z, pitch")
        length(f"sensors.{section}.v", channels.v, NUM_V, "surge, heave, pitch rate")
    for name, value in (("q", sensors.noise_std.q), ("v", sensors.noise_std.v)):
        for i, x in enumerate(value):
            non_negative(f"sensors.noise_std.{name}[{i}]", x)

    current = s.current
    length("current.velocity", current.velocity, NUM_CURRENT, "world-frame x, z")
    non_negative("current.std", current.std)
    positive("current.time_constant", current.time_constant)
    non_negative("current.seed", current.seed)

    est = s.estimator
    one_of("estimator.method", est.method, ESTIMATOR_METHODS)
    fixed = [("estimator.fixed_parameter", est.fixed_parameter)]
    if est.pitch_fixed_parameter:  # "" leaves the pitch row's scale free
        fixed.append(("estimator.pitch_fixed_parameter", est.pitch_fixed_parameter))
    for path, name in fixed:
        if name not in parameters.INDEX:
            raise error(path, _unknown_parameter(name))
        # theta = 0 would then fit W theta = 0: the scale fix needs a non-zero value.
        # (Checked only where used, so an nsaid scenario may start m11 at 0.)
        if est.method != "nsaid" and s.theta_initial_estimate()[parameters.INDEX[name]] == 0.0:
            raise error(path, f"{name!r} is 0 in the initial estimate; fix a non-zero one")
    if est.pitch_fixed_parameter:
        if est.pitch_fixed_parameter not in PITCH_ONLY:
            raise error("estimator.pitch_fixed_parameter",
                        f"must be one of the pitch row's own parameters "
                        f"({', '.join(PITCH_ONLY)}) or empty; got {est.pitch_fixed_parameter!r}")
        if est.fixed_parameter in PITCH_ONLY:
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
    if est.measurement_noise_std:
        length("estimator.measurement_noise_std", est.measurement_noise_std, NUM_V,
               "surge, heave, pitch rate; or empty for the sensors' noise")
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
    n = parameters.NUM_PARAMETERS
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
            # (A latched nominal is an estimate, zero nowhere: there rel_tols is read.)
            if iso.nominal == "given" and nonzero[parameters.INDEX[name]] == zero:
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
    the end of the run (they never take effect). Not errors: a study's file is often run
    shortened, its later faults then simply not reached."""
    notes = []
    for i, fault in enumerate(scenario.faults):
        if fault.time >= scenario.duration:
            notes.append(f"{source}: faults[{i}].time: {fault.time:g} s is not before the end "
                         f"of the run (duration {scenario.duration:g} s): this fault never "
                         f"takes effect")
    return notes


def load_scenario_text(text, source="<string>") -> Scenario:
    """Parses and validates a scenario from YAML text; every problem -> ScenarioError."""
    source = str(source)
    document, marks = _parse_yaml(text, source)
    if document is None:  # empty file, only comments, or `null`
        return validate(Scenario(), source)
    if isinstance(document, dict):
        # Like yaml_load_typed: top-level keys starting with '_' are private (anchors).
        public = {k: v for k, v in document.items()
                  if not (isinstance(k, str) and k.startswith("_"))}
        marks[id(public)] = marks.get(id(document), {})
        document = public
    walker = _Walker(marks=marks, raw=True)
    try:
        walker.walk(document, Scenario, "")
    except _Failure as f:
        raise ScenarioError(f.problem, source=source, field=f.field,
                            line=walker.lines.get(f.where or f.field)) from None
    try:
        scenario = yaml_load_typed(schema=Scenario, data=text)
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


def scenario_to_yaml(scenario) -> str:
    """The (resolved) scenario as YAML text that load_scenario_text() reads back."""
    return yaml_dump_typed(scenario, schema=Scenario)


__all__ = [
    "Current",
    "DETECTION_STATISTICS",
    "Detection",
    "ESTIMATOR_METHODS",
    "EXHAUSTIVE_MAX_SUBSETS",
    "Estimator",
    "Fault",
    "Gains",
    "ISOLATION_METHODS",
    "Inputs",
    "Integrator",
    "Isolation",
    "NOMINAL_SOURCES",
    "NUM_INPUTS",
    "Scenario",
    "ScenarioError",
    "SensorChannels",
    "Sensors",
    "load_scenario",
    "load_scenario_text",
    "scenario_to_yaml",
    "scenario_warnings",
    "validate",
]
