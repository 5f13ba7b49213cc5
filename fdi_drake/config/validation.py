"""The checks of a scenario: every mistake is a :class:`ScenarioError`, a one-line
message ``<file>: <field path>: <what is wrong>``.

Two stages: the schema walk (``fdi_drake.config.yamlcheck.Walker`` with the model's
parameter names and gains: types, finiteness, unknown names with suggestions), run on
the raw YAML by ``fdi_drake.config.scenario_yaml`` and on the loaded object here; then
:func:`validate`, the semantic checks against the model (lengths, ranges, choices, faults
that would do nothing, the exhaustive search's size). `scenario_warnings` notes what a
valid scenario will not do.
"""

import math

import numpy as np

from ..models import ModelError, UnknownModel, get_model, natural_gains
from .schema import Scenario, scenario_schema
from .sections import (ARM_TIME_AUTO, DETECTION_STATISTICS, ESTIMATOR_METHODS, INPUT_FIELDS,
                       ISOLATION_METHODS, ISOLATION_SCALES, NOMINAL_SOURCES, Fault,
                       Isolation, _is_rows)
from .yamlcheck import CheckError, Failure, Walker, suggest

#: At most this many log samples (duration / log_period) a run: the summary reads the
#: detection and isolation logs whole, ~170 B a sample (README, "Memory": 392 MB at 1 h,
#: 532 MB at 24 h, at 0.1 s), so 1e8 samples (1e7 s, 116 days, at 0.1 s) are ~17 GB and
#: ~6 h of wall time at ~450 simulated s per wall s: more is a typo, not a study.
MAX_LOG_SAMPLES = 1e8
BYTES_PER_LOG_SAMPLE = 170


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


def _check_log_columns(log, model, error):
    """The `log:` section against the model's sizes (the file's columns are checked when
    it is read: ``app.log_columns``)."""
    from .sections import LOG_UNITS
    if not log.mapped:
        for name in ("position", "euler", "q", "v", "water_track", "xi", "units"):
            if getattr(log, name):
                raise error(f"log.{name}", "needs log.time: the log's time column")
        return
    if log.q and (log.position or log.euler):
        raise error("log.q", "give log.q or log.position with log.euler, not both")
    sizes = [("v", log.v, (model.nv,)), ("xi", log.xi, (model.nu,))]
    if log.q:
        sizes.append(("q", log.q, (model.nq,)))
    else:
        sizes += [("position", log.position, (3,)), ("euler", log.euler, (3,))]
    if log.water_track:
        sizes.append(("water_track", log.water_track,
                      (model.nv, 3) if model.nv == 6 else (model.nv,)))
    for name, columns, allowed in sizes:
        if len(columns) not in allowed:
            what = " or ".join(str(n) for n in allowed)
            raise error(f"log.{name}", f"expected {what} column name(s) for model "
                                       f"{model.name}, got {len(columns)}")
    for column, unit in log.units.items():
        if unit not in LOG_UNITS:
            hint = suggest(unit, list(LOG_UNITS))
            raise error(f"log.units.{column}", f"unknown unit {unit!r}{hint}; one of "
                                               f"{', '.join(u for u in LOG_UNITS if u)}")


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
    if isinstance(s.detection.arm_time, str):
        if s.detection.arm_time != ARM_TIME_AUTO:
            raise error("detection.arm_time", f"must be a number of seconds or "
                                              f"{ARM_TIME_AUTO!r}, got {s.detection.arm_time!r}")
    else:
        non_negative("detection.arm_time", s.detection.arm_time)
    non_negative("detection.hold_time", s.detection.hold_time)
    one_of("detection.nominal", s.detection.nominal, NOMINAL_SOURCES)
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
    non_negative("sensors.current_fit_time", sensors.current_fit_time)
    if sensors.current_fit_time > 0.0 and not sensors.water_track:
        raise error("sensors.current_fit_time", "fits the current to the water track: it "
                                                "needs sensors.water_track: true")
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
    _check_log_columns(s.log, model, error)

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
    one_of("isolation.scales", iso.scales, ISOLATION_SCALES)
    if iso.scales != "one" and iso.method != "relative":
        raise error("isolation.scales", f"{iso.scales} is for method: relative (the QS-FI "
                                        f"methods compare directions), got method "
                                        f"{iso.method!r}")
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
    positive("isolation.thruster_min_parameters", iso.thruster_min_parameters)
    non_negative("isolation.naming_max_tolerance", iso.naming_max_tolerance)
    for name, least in iso.component_min_parameters.items():
        path = f"isolation.component_min_parameters.{name}"
        if name not in model.component_names:
            raise error(path, f"{name!r} is not a component of the model (its components: "
                              f"{', '.join(model.component_names)})")
        positive(path, least)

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
    notes += _natural_gains_notes(scenario, source)
    for i, fault in enumerate(scenario.faults):
        if fault.time >= scenario.duration:
            notes.append(f"{source}: faults[{i}].time: {fault.time:g} s is not before the end "
                         f"of the run (duration {scenario.duration:g} s): this fault never "
                         f"takes effect")
    return notes


def _natural_gains_notes(scenario, source):
    """A note when NS-AID runs on gains from the model's own scales (it gives no
    `default_gains`) under other inputs than the model's `default_inputs`, which those
    gains were measured under (``models.natural_gains``)."""
    model = scenario.vehicle()
    if model.gives_gains:
        return []
    natural = natural_gains(model)
    if any(getattr(scenario.gains, name) != value for name, value in natural.items()):
        return []                      # the scenario gives gains of its own
    rows = scenario.inputs.rows()
    defaults = tuple(np.atleast_2d(np.asarray(model.default_inputs[k], dtype=float))
                     for k in INPUT_FIELDS)
    if all(a.shape == b.shape and np.array_equal(a, b) for a, b in zip(rows, defaults)):
        return []
    return [f"{source}: gains: {scenario.model} gives no default_gains, and its natural "
            f"ones are measured under its default_inputs, not this scenario's inputs: a "
            f"parameter these excite more adapts faster than nominal (stiff); give gains:"]

