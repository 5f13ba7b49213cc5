"""Monte Carlo evaluation: FDI metrics over seeds, estimators, noise levels, currents.

A run is the base scenario with

- ``sensors.seed = current.seed = seed`` for evaluation seeds 1..N (detector calibration
  draws from seeds >= ``CALIBRATION_SEED_START``, never these);
- ``estimator.method`` = one of `estimators`;
- ``sensors.noise_std`` multiplied by a *noise level* (0: exact measurements; the
  scenario's own noise when no levels are given);
- ``current.velocity = [speed, 0, ...]`` (along the model's first current component)
  for a *current speed* (the scenario's current when none are given);
- the faults of a *fault case*: the scenario's own (``scenario``), none (``fault-free``,
  with ``fault_free=True`` or when the scenario has no faults), or the cases of a YAML
  file (:func:`load_fault_cases`); a case may set its own ``duration`` (e.g. longer
  fault-free runs: more armed fault-free hours for the false-alarm rate).

Each run is one task on the campaign engine (``fdi_drake.app.engine``); the worker simulates
it and returns its metrics (``fdi_drake.fdi.metrics.run_metrics``: plain data, no logs).
:func:`summarize` aggregates them into the document of ``metrics.json``, and
:func:`write_montecarlo` writes ``metrics.json``, ``metrics.md``, ``runs.json`` and the
figures. Used by ``fdi-drake montecarlo`` and from Python::

    runs = run_montecarlo(scenario, seeds=5, estimators=("nsaid",), workers=2)
    write_montecarlo(summarize(runs, scenario), runs, "results/mc")

The report (metrics.md, the figures, the files) is ``montecarlo_report``, re-exported here.
"""

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..fdi import metrics as mx
from .campaign import check_methods
from ..config.scenario import (
    ESTIMATOR_METHODS,
    Fault,
    Scenario,
    ScenarioError,
    load_scenario_text,
    scenario_to_yaml,
    with_seed,
)

DEFAULT_METHODS: tuple[str, ...] = ("relative+gate", "exhaustive")
#: Seeds from here on are the detector calibration's; evaluation uses 1..N below it.
CALIBRATION_SEED_START = 1001
SCENARIO_CASE, FAULT_FREE_CASE = "scenario", "fault-free"
OUTPUT_FILES = ("metrics.json", "metrics.md", "runs.json", "roc.png",
                "detection_delays.png")


class MonteCarloError(ValueError):
    """A bad Monte Carlo setting: ``str()`` is one line ``"<setting>: <problem>"``."""

    def __init__(self, setting, problem):
        self.setting, self.problem = setting, problem
        super().__init__(" ".join(f"{setting}: {problem}".split()))


@dataclass(frozen=True)
class FaultCase:
    """A named list of faults (``fdi_drake.config.scenario.Fault``) replacing the scenario's."""

    name: str
    faults: tuple = ()
    duration: float | None = None  # s; None: the scenario's

    def as_yaml(self) -> str:
        """The faults as YAML text (plain data for a task)."""
        return yaml.safe_dump([dataclasses.asdict(f) for f in self.faults])


# --------------------------------------------------------------------------- settings


def check_seeds(seeds) -> int:
    """The number of evaluation seeds: an integer in 1 .. CALIBRATION_SEED_START - 1."""
    try:
        n = int(str(seeds))
    except ValueError:
        raise MonteCarloError("seeds", f"expected an integer, got {seeds!r}") from None
    if not 1 <= n < CALIBRATION_SEED_START:
        raise MonteCarloError("seeds", f"must be between 1 and {CALIBRATION_SEED_START - 1} "
                                       f"(seeds >= {CALIBRATION_SEED_START} are kept for "
                                       f"calibration), got {n}")
    return n


def finite_numbers(values, setting, error=None, required=True):
    """`values` as distinct finite floats in order, or `error` (MonteCarloError by
    default: any class taking (setting, problem)) naming `setting`; none given is an
    error unless not `required`."""
    error = MonteCarloError if error is None else error
    out = []
    for v in values:
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise error(setting, f"expected a number, got {v!r}") from None
        if not math.isfinite(x):
            raise error(setting, f"must be finite, got {v!r}")
        out.append(x)
    if required and not out:
        raise error(setting, "no values given")
    return tuple(dict.fromkeys(out))



def check_noise_levels(scenario: Scenario, levels) -> tuple[float, ...]:
    """Factors >= 0 on the scenario's ``sensors.noise_std``, deduplicated in order."""
    levels = finite_numbers(levels, "noise_levels")
    for x in levels:
        if x < 0:
            raise MonteCarloError("noise_levels", f"must be >= 0, got {x:g}")
    std = scenario.sensors.noise_std
    if any(x != 0 for x in levels) and not any((*std.q, *std.v)):
        raise MonteCarloError("noise_levels", "the scenario's sensors.noise_std is all zero, "
                                              "so a noise level has nothing to scale")
    return levels


def check_current_speeds(speeds) -> tuple[float, ...]:
    """World-frame x current speeds (m/s), deduplicated in order."""
    return finite_numbers(speeds, "current_speeds")


def check_estimators(estimators=None) -> tuple[str, ...]:
    """Estimator methods, deduplicated in order. None: all of them."""
    if estimators is None:
        return ESTIMATOR_METHODS
    estimators = tuple(dict.fromkeys(estimators))
    if not estimators:
        raise MonteCarloError("estimators", "no estimators given")
    for m in estimators:
        if m not in ESTIMATOR_METHODS:
            raise MonteCarloError("estimators", f"unknown estimator {m!r} (one of "
                                                f"{', '.join(ESTIMATOR_METHODS)})")
    return estimators


def check_detection_window(window) -> float:
    (x,) = finite_numbers([window], "detection_window")
    if x <= 0:
        raise MonteCarloError("detection_window", f"must be > 0, got {x:g}")
    return x


def default_fault_cases(scenario: Scenario, fault_free=False,
                        fault_free_duration=None) -> list[FaultCase]:
    """The scenario's own faults, and with `fault_free` (or when it has none) no faults,
    for `fault_free_duration` s (None: the scenario's duration)."""
    cases = []
    if scenario.faults:
        cases.append(FaultCase(SCENARIO_CASE, tuple(scenario.faults)))
    if fault_free or not scenario.faults:
        cases.append(FaultCase(FAULT_FREE_CASE, (), fault_free_duration))
    return cases


def check_duration(scenario: Scenario, duration) -> float:
    """A run's duration: a number of s after the scenario's arm time."""
    try:
        x = float(duration)
    except (TypeError, ValueError):
        raise MonteCarloError("fault_free_duration", f"expected a number of s, got "
                                                     f"{duration!r}") from None
    arm = scenario.detection.arm_time
    if not math.isfinite(x) or x <= arm:
        raise MonteCarloError("fault_free_duration", f"must be a finite number of s after "
                                                     f"the arm time ({arm:g} s), got {x:g}")
    return x


def read_case_list(path, kind, keys, reserved=None):
    """The items of a YAML case file (a non-empty list of mappings with some of `keys`,
    "name" first) as (where, name, item) triples: ``cases[i]``, the item's name (default
    ``case i+1``), the mapping. `kind` names the file in messages ("fault-case"); a name
    may not repeat, nor be `reserved` (a name the caller always adds itself). Mistakes
    raise ScenarioError naming the file and the case."""
    source = str(path)
    try:
        document = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScenarioError(f"no such {kind} file", source=source) from None
    except (OSError, UnicodeDecodeError) as e:
        raise ScenarioError(f"cannot read {kind} file: {e}", source=source) from None
    except yaml.YAMLError as e:
        raise ScenarioError(f"invalid YAML: {' '.join(str(e).split())}",
                            source=source) from None
    if not isinstance(document, list) or not document:
        raise ScenarioError(f"expected a non-empty list of {{{', '.join(keys)}}} cases",
                            source=source)
    listed = ", ".join(keys[:-1]) + " and " + keys[-1]
    items, names = [], set()
    for i, item in enumerate(document):
        where = f"cases[{i}]"
        if not isinstance(item, dict) or set(item) - set(keys):
            raise ScenarioError(f"expected a mapping with keys {listed}", source=source,
                                field=where)
        name = str(item.get("name", f"case {i + 1}"))
        if name in names or name == reserved:
            raise ScenarioError(f"duplicate case name {name!r}" + (
                f" (the {reserved} run is always made)" if name == reserved else ""),
                source=source, field=f"{where}.name")
        names.add(name)
        items.append((where, name, item))
    return items


def load_fault_cases(path, scenario: Scenario) -> list[FaultCase]:
    """Fault cases from a YAML file: a list of ``{name: ..., faults: [...], duration: s}``,
    each fault as in a scenario's ``faults`` (``faults: []`` is a fault-free case; the
    duration optional, default the scenario's). Mistakes raise ScenarioError naming the
    file and the case."""
    source = str(path)
    cases = []
    for where, name, item in read_case_list(path, "fault-case",
                                            ("name", "faults", "duration")):
        duration = item.get("duration")
        if duration is not None:
            try:
                duration = check_duration(scenario, duration)
            except MonteCarloError as e:
                raise ScenarioError(e.problem, source=source,
                                    field=f"{where}.duration") from None
        end = scenario.duration if duration is None else duration
        text = yaml.safe_dump({"duration": end, "faults": item.get("faults") or []})
        faults = load_scenario_text(text, f"{source}: {where}").faults
        for j, fault in enumerate(faults):
            if fault.time >= end:
                raise ScenarioError(f"{fault.time:g} s is not before the end of the "
                                    f"run ({end:g} s)", source=source,
                                    field=f"{where}.faults[{j}].time")
        cases.append(FaultCase(name, tuple(faults), duration))
    return cases


# --------------------------------------------------------------------------- runs


def run_scenario(base: Scenario, seed, estimator, noise_level, current_speed,
                 faults, duration=None) -> Scenario:
    """The scenario of one run (module docstring). `noise_level`, `current_speed`,
    `duration`: None keeps the base's."""
    base = with_seed(base, seed)
    sensors = base.sensors
    if noise_level is not None:
        std = base.sensors.noise_std
        sensors = dataclasses.replace(sensors, noise_std=dataclasses.replace(
            std, q=[noise_level * x for x in std.q], v=[noise_level * x for x in std.v]))
    current = base.current
    if current_speed is not None:
        rest = [0.0] * (len(base.current.velocity) - 1)  # the model's other components
        current = dataclasses.replace(current, velocity=[float(current_speed), *rest])
    return dataclasses.replace(
        base, sensors=sensors, current=current, faults=list(faults),
        duration=base.duration if duration is None else float(duration),
        estimator=dataclasses.replace(base.estimator, method=estimator))


def _run_task(scenario_yaml, seed, estimator, noise_level, current_speed, case_name,
              faults_yaml, methods, detection_window, duration=None):
    """Worker: simulate one run and return its metrics (plain data)."""
    from .run import simulate  # Drake's systems: built here, in the worker

    base = load_scenario_text(scenario_yaml, "<monte carlo scenario>")
    faults = [Fault(**f) for f in yaml.safe_load(faults_yaml)]
    scenario = run_scenario(base, seed, estimator, noise_level, current_speed, faults,
                            duration)
    start = time.perf_counter()
    result = simulate(scenario)
    wall = time.perf_counter() - start
    run = mx.run_metrics(scenario, result.logs, methods, detection_window=detection_window,
                         error=result.error, wall_time_s=wall)
    return {"seed": int(seed), "estimator": estimator, "noise_level": noise_level,
            "current_speed": current_speed, "fault_case": case_name, **run}


#: One run of a Monte Carlo task (the worker), for campaigns that batch the runs of
#: several scenarios on one engine (``mismatch_sweep``).
run_task = _run_task


def montecarlo_tasks(scenario: Scenario, *, seeds, estimators, methods, noise_levels=None,
                     current_speeds=None, fault_cases=None,
                     detection_window=mx.DEFAULT_DETECTION_WINDOW) -> list[tuple]:
    """The engine tasks, estimator-major, then noise level, current speed, fault case,
    seed (the order of the runs returned)."""
    text = scenario_to_yaml(scenario)
    cases = fault_cases if fault_cases is not None else default_fault_cases(scenario)
    seeds = range(1, check_seeds(seeds) + 1)
    return [(text, seed, estimator, noise, speed, case.name, case.as_yaml(), tuple(methods),
             float(detection_window), case.duration)
            for estimator in estimators
            for noise in (noise_levels if noise_levels is not None else (None,))
            for speed in (current_speeds if current_speeds is not None else (None,))
            for case in cases
            for seed in seeds]


def run_montecarlo(scenario: Scenario, *, seeds, estimators=("nsaid",),
                   methods=DEFAULT_METHODS, noise_levels=None, current_speeds=None,
                   fault_cases=None, detection_window=mx.DEFAULT_DETECTION_WINDOW,
                   workers=None, scheduler=None, progress=True) -> list[dict]:
    """Simulate every run on the campaign engine and return the per-run metrics, in the
    order of :func:`montecarlo_tasks`."""
    from .engine import run_tasks

    tasks = montecarlo_tasks(scenario, seeds=seeds, estimators=estimators,
                             methods=check_methods(methods), noise_levels=noise_levels,
                             current_speeds=current_speeds, fault_cases=fault_cases,
                             detection_window=detection_window)
    return run_tasks(_run_task, tasks, workers=workers, scheduler=scheduler,
                     description="montecarlo", progress=progress)


# --------------------------------------------------------------------------- summary


def _values(runs, key):
    return list(dict.fromkeys(r[key] for r in runs))


def summarize(runs, scenario: Scenario | None = None, settings=None) -> dict:
    """The metrics.json document: ``results[estimator][method]`` over all runs of the
    estimator, ``conditions`` (one entry per estimator, method, noise level and current
    speed) and ``fault_cases`` (per case), each entry with ``metrics.METRIC_KEYS``; and
    ``counts[estimator]`` (runs, diverged runs, faults, armed fault-free hours)."""
    methods = list(runs[0]["isolation"]) if runs else []
    estimators = _values(runs, "estimator")
    document = {"settings": dict(settings or {}), "results": {}, "conditions": [],
                "fault_cases": {}, "counts": {}}
    if scenario is not None:
        document["settings"].setdefault("scenario_yaml", scenario_to_yaml(scenario))
    for e in estimators:
        mine = [r for r in runs if r["estimator"] == e]
        document["results"][e] = {m: mx.aggregate(mine, m) for m in methods}
        document["counts"][e] = {"runs": len(mine),
                               "diverged": sum(1 for r in mine if r["error"]),
                               "faults": sum(len(r["detection"]) for r in mine),
                               "armed_fault_free_hours": sum(r["armed_fault_free_hours"]
                                                             for r in mine)}
        for noise in _values(mine, "noise_level"):
            for speed in _values(mine, "current_speed"):
                here = [r for r in mine if r["noise_level"] == noise
                        and r["current_speed"] == speed]
                for m in methods:
                    document["conditions"].append({
                        "estimator": e, "method": m, "noise_level": noise,
                        "current_speed": speed, "runs": len(here),
                        **mx.aggregate(here, m)})
        for case in _values(mine, "fault_case"):
            here = [r for r in mine if r["fault_case"] == case]
            document["fault_cases"].setdefault(case, {})[e] = {
                m: mx.aggregate(here, m) for m in methods}
    return document


# The report, re-exported: callers write the outputs through this module.
from .montecarlo_report import (  # noqa: E402
    figure_detection_delays, figure_roc, figure_sweep, markdown, write_montecarlo)

__all__ = [
    "CALIBRATION_SEED_START",
    "DEFAULT_METHODS",
    "FAULT_FREE_CASE",
    "FaultCase",
    "MonteCarloError",
    "OUTPUT_FILES",
    "SCENARIO_CASE",
    "check_current_speeds",
    "check_detection_window",
    "check_duration",
    "check_estimators",
    "check_noise_levels",
    "check_seeds",
    "default_fault_cases",
    "figure_detection_delays",
    "figure_roc",
    "figure_sweep",
    "load_fault_cases",
    "markdown",
    "montecarlo_tasks",
    "run_montecarlo",
    "run_scenario",
    "run_task",
    "summarize",
    "write_montecarlo",
]
