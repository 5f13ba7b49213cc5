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

Size: the settings checks, the runs, the summary, its table and figures in one file; to
be split as campaign.py was (issue 18, item 5).
"""

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from ..fdi import metrics as mx
from .campaign import check_methods
from .output import json_text, staged_folder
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


def _fmt(value, digits=3, unit=""):
    if value is None:
        return "-"
    if isinstance(value, float) and not math.isfinite(value):
        return "-"
    return f"{value:.{digits}g}{unit}"


def _pct(value):
    return "-" if value is None else f"{100 * value:.0f} %"


_HEADER = ("false alarms / h | detection delay median / mean / max | missed | "
           "correct at end | wrong reports | isolation delay (median) | "
           "components correct at end | wrong component reports | "
           "parameter error (median) | wall s per simulated h")
_COLUMNS = 10


def _cells(a):
    d = a["detection_delay_s"]
    return [_fmt(a["false_alarms_per_hour"]),
            f"{_fmt(d['median'], unit=' s')} / {_fmt(d['mean'], unit=' s')} / "
            f"{_fmt(d['max'], unit=' s')}",
            _pct(a["missed_detection_rate"]), _pct(a["isolation_correct_at_end_rate"]),
            _pct(a["wrong_report_rate"]), _fmt(a["isolation_delay_s"], unit=" s"),
            _pct(a["component_correct_at_end_rate"]),
            _pct(a["component_wrong_report_rate"]),
            _fmt(a["parameter_error_at_end"]["median"]),
            _fmt(a["wall_time_per_simulated_hour_s"])]


def _axis_label(value, unit, own):
    return own if value is None else f"{value:g}{unit}"


#: Threshold multiples shown in metrics.md (all are points of metrics.ROC_MULTIPLIERS).
_ROC_TABLE = (0.5, 1.0, 2.0, 5.0)


def markdown(document, title="Monte Carlo FDI evaluation") -> str:
    """metrics.md: estimator x method; the sweep over noise levels and current speeds
    when there is one; per fault case; and the confusion of each estimator x method."""
    s = document["settings"]
    lines = [f"# {title}", ""]
    if s:
        def shown(v):
            if v is None:
                return "as in the scenario"
            if isinstance(v, dict):
                return ", ".join(f"{k} {x:g}" for k, x in v.items())
            return ", ".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v) \
                if isinstance(v, list) else v

        facts = [f"{k.replace('_', ' ')}: {shown(v)}" for k, v in s.items()
                 if k != "scenario_yaml"]
        lines += ["; ".join(facts) + ".", ""]
    lines += [
        "False alarms: detection onsets (either signal) after arming and before the first "
        "fault, per armed fault-free hour. Delays and misses: first onset after each fault, "
        "within the detection window. Wrong reports: decided isolator reports naming a wrong "
        "set, per report after arming. Isolation delay: to the start of the unbroken run of "
        "correct reports that lasts to the next fault or the end. Components: the same, "
        "with each report read as the vehicle's parts it names (a thruster, the mass, the "
        "drag) against the parts the true changes belong to.", "",
        "| estimator | method | " + _HEADER + " |",
        "|---|---|" + "---:|" * _COLUMNS]
    for e, by_method in document["results"].items():
        for m, a in by_method.items():
            lines.append(f"| {e} | {m} | " + " | ".join(_cells(a)) + " |")
    conditions = document["conditions"]
    if len({(c["noise_level"], c["current_speed"]) for c in conditions}) > 1:
        lines += ["", "## Versus noise level and current speed", "",
                  "Noise level: factor on the scenario's sensor noise (0: exact). Current: "
                  "world-frame x speed.", "",
                  "| estimator | method | noise level | current (m/s) | runs | " + _HEADER
                  + " |", "|---|---|---:|---:|---:|" + "---:|" * _COLUMNS]
        for c in conditions:
            lines.append(f"| {c['estimator']} | {c['method']} | "
                         f"{_axis_label(c['noise_level'], '', 'scenario')} | "
                         f"{_axis_label(c['current_speed'], '', 'scenario')} | {c['runs']} | "
                         + " | ".join(_cells(c)) + " |")
    if len(document["fault_cases"]) > 1:
        lines += ["", "## Per fault case", "",
                  "| fault case | estimator | method | " + _HEADER + " |",
                  "|---|---|---|" + "---:|" * _COLUMNS]
        for case, by_estimator in document["fault_cases"].items():
            for e, by_method in by_estimator.items():
                for m, a in by_method.items():
                    lines.append(f"| {case} | {e} | {m} | " + " | ".join(_cells(a)) + " |")
    lines += ["", "## Detection ROC at a few thresholds", "",
              "False alarms per armed fault-free hour / share of faults detected, with the "
              "alarm logic replayed on the logged fault signals at multiples of the "
              "scenario's thresholds (the nearest points of the grid).", "",
              "| estimator | signal | " + " | ".join(f"{m:g}x" for m in _ROC_TABLE) + " |",
              "|---|---|" + "---:|" * len(_ROC_TABLE)]
    for e, by_method in document["results"].items():
        roc = next(iter(by_method.values()))["roc"]
        for signal in mx.SIGNALS:
            r = roc[signal]
            cells = []
            for m in _ROC_TABLE:
                i = int(np.argmin(np.abs(np.log(np.asarray(r["multipliers"]) / m))))
                fa = None if r["false_alarms_per_hour"] is None else r["false_alarms_per_hour"][i]
                rate = None if r["detection_rate"] is None else r["detection_rate"][i]
                cells.append(f"{_fmt(fa)} / {_pct(rate)}")
            lines.append(f"| {e} | {signal.replace('_', ' ')} | " + " | ".join(cells) + " |")
    lines += ["", "## Isolation: true fault against the last report of each stretch", ""]
    for key, what in (("confusion", "set"), ("component_confusion", "components")):
        for e, by_method in document["results"].items():
            for m, a in by_method.items():
                c = a[key]
                if not c["true"]:
                    continue
                lines += [f"**{e}, {m}**, {'by parameter' if what == 'set' else 'by component'}"
                          f" (rows: true {what}; columns: reported {what})", "",
                          "| true \\ reported | " + " | ".join(c["reported"]) + " |",
                          "|---|" + "---:|" * len(c["reported"])]
                for label, row in zip(c["true"], c["counts"]):
                    lines.append(f"| {label} | " + " | ".join(str(n) for n in row) + " |")
                lines.append("")
    return "\n".join(lines).rstrip() + "\n"


# --------------------------------------------------------------------------- figures


def figure_roc(document):
    """Per detection signal: detection rate against false alarms per armed fault-free
    hour over the threshold grid, a curve per estimator (and per noise level and current
    speed when swept), the scenario's threshold marked by a square."""
    import matplotlib.pyplot as plt

    method = document["conditions"][0]["method"] if document["conditions"] else None
    conditions = [c for c in document["conditions"] if c["method"] == method]
    swept = len({(c["noise_level"], c["current_speed"]) for c in conditions}) > 1
    estimators = list(document["results"])
    if swept:
        curves = []
        for c in conditions:
            parts = [c["estimator"]]
            if c["noise_level"] is not None:
                parts.append(f"noise x{c['noise_level']:g}")
            if c["current_speed"] is not None:
                parts.append(f"current {c['current_speed']:g} m/s")
            curves.append((", ".join(parts), c["estimator"], c["roc"]))
    else:
        curves = [(e, e, document["results"][e][method]["roc"]) for e in estimators]
    # Without faults there is no detection rate: false alarms against the threshold.
    with_faults = any(roc[signal]["detection_rate"] is not None
                      for _, _, roc in curves for signal in mx.SIGNALS)
    fig, axes = plt.subplots(1, len(mx.SIGNALS), figsize=(10, 4.2), constrained_layout=True)
    titles = {"velocity_error": r"velocity error $\|\Delta v\|$",
              "nominal_error": r"nominal-model error $\|\Delta v_{\theta^*}\|$"}
    styles = ("-", "--", "-.", ":")
    for ax, signal in zip(axes, mx.SIGNALS):
        seen = dict.fromkeys(estimators, 0)
        for label, estimator, roc in curves:
            roc = roc[signal]
            fa, rate = roc["false_alarms_per_hour"], roc["detection_rate"]
            colour = f"C{estimators.index(estimator)}"
            style = styles[seen[estimator] % len(styles)]
            seen[estimator] += 1
            if fa is None or (with_faults and rate is None):
                continue
            x, y = (fa, rate) if with_faults else (roc["multipliers"], fa)
            ax.plot(x, y, ls=style, marker="o", ms=2.2, lw=1.1, color=colour, label=label)
            one = int(np.argmin(np.abs(np.log(roc["multipliers"]))))
            ax.plot(x[one], y[one], "s", ms=7, mfc="none", mec=colour)
        if with_faults:
            ax.set_xscale("symlog", linthresh=0.1)
            ax.set_xlim(left=0)
            ax.set_ylim(-0.03, 1.03)
            ax.set_xlabel("false alarms per armed fault-free hour")
        else:
            ax.set_xscale("log")
            ax.set_yscale("symlog", linthresh=0.1)
            ax.set_ylim(bottom=0)
            ax.set_xlabel("threshold (x the scenario's)")
        ax.set_title(titles[signal], fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("faults detected within the window" if with_faults
                       else "false alarms per armed hour")
    if any(ax.get_legend_handles_labels()[0] for ax in axes):
        axes[-1].legend(fontsize=7, loc="lower right" if with_faults else "upper right")
    fig.suptitle("Detection ROC over thresholds 0.1x-10x the scenario's (square: 1x)\n"
                 "a detection is a fresh onset after the fault: an alarm held on since "
                 "before it is none" if with_faults else
                 "False alarms against the threshold, 0.1x-10x the scenario's (square: 1x)\n"
                 "no faults, so no detection rate", fontsize=9)
    return fig


def figure_detection_delays(runs):
    """Detection delays of the detected faults per estimator and fault case (and noise
    level and current speed when they vary), misses counted under the boxes."""
    import matplotlib.pyplot as plt

    keys = ["estimator", "fault_case"] + [k for k in ("noise_level", "current_speed")
                                          if len({r[k] for r in runs}) > 1]
    names = {"noise_level": "noise x{:g}", "current_speed": "current {:g} m/s"}
    groups = list(dict.fromkeys(tuple(r[k] for k in keys) for r in runs if r["detection"]))
    fig, ax = plt.subplots(figsize=(max(4.5, 1.1 * len(groups) + 2), 4.0),
                           constrained_layout=True)
    data, missed = [], []
    for group in groups:
        faults = [f for r in runs if tuple(r[k] for k in keys) == group
                  for f in r["detection"]]
        data.append([f["delay_s"] for f in faults if f["detected"]] or [np.nan])
        missed.append(sum(not f["detected"] for f in faults))
    if groups:
        ax.boxplot(data, showfliers=False, widths=0.5)
        rng = np.random.default_rng(0)  # fixed jitter: the figure is reproducible
        for i, values in enumerate(data, 1):
            ax.plot(i + rng.uniform(-0.15, 0.15, len(values)), values, ".", ms=3,
                    color="C0", alpha=0.6)
        labels = ["\n".join([*(names[k].format(v) if k in names else str(v)
                               for k, v in zip(keys, group)), f"({n} missed)"])
                  for group, n in zip(groups, missed)]
        ax.set_xticks(range(1, len(groups) + 1), labels, fontsize=7)
        ax.set_yscale("log")
    ax.set_ylabel("detection delay after the fault (s)")
    ax.set_title("Detection delays of every fault", fontsize=11, loc="left")
    ax.grid(alpha=0.3, axis="y")
    return fig


_SWEEP_PANELS = (("false_alarms_per_hour", "false alarms / h", None),
                 ("detection_delay_s", "median detection delay (s)", "median"),
                 ("missed_detection_rate", "missed detections", None),
                 ("isolation_correct_at_end_rate", "correct isolation at the end", None))


def figure_sweep(document, axis):
    """The metrics against `axis` ("noise_level" or "current_speed") at the first value
    of the other axis: a line per estimator (per estimator x method for isolation)."""
    import matplotlib.pyplot as plt

    other = "current_speed" if axis == "noise_level" else "noise_level"
    conditions = document["conditions"]
    fixed = conditions[0][other]
    rows = [c for c in conditions if c[other] == fixed]
    fig, axes = plt.subplots(1, len(_SWEEP_PANELS), figsize=(13, 3.4),
                             constrained_layout=True)
    estimators = list(document["results"])
    methods = list(dict.fromkeys(c["method"] for c in rows))
    for ax, (key, label, part) in zip(axes, _SWEEP_PANELS):
        per_method = key == "isolation_correct_at_end_rate"
        for i, e in enumerate(estimators):
            for j, m in enumerate(methods if per_method else methods[:1]):
                mine = [c for c in rows if c["estimator"] == e and c["method"] == m]
                x = [c[axis] for c in mine]
                y = [(c[key][part] if part else c[key]) for c in mine]
                y = [np.nan if v is None else v for v in y]
                ax.plot(x, y, marker="o", ms=3.5, color=f"C{i}", ls=("-", "--", ":")[j % 3],
                        label=f"{e}, {m}" if per_method else e)
        ax.set_xlabel("noise level (x scenario noise)" if axis == "noise_level"
                      else "current speed (m/s)")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
        if key.endswith("rate"):
            ax.set_ylim(-0.03, 1.03)
        ax.legend(fontsize=7)
    what = "noise level" if axis == "noise_level" else "current speed"
    at = ("" if fixed is None else
          f" (at {other.replace('_', ' ')} {fixed:g}{' m/s' if other == 'current_speed' else ''})")
    fig.suptitle(f"FDI metrics against {what}{at}", fontsize=11)
    return fig


def _swept(document, axis):
    return len({c[axis] for c in document["conditions"]}) > 1


def write_montecarlo(document, runs, out_dir, title="Monte Carlo FDI evaluation") -> Path:
    """Write metrics.json, metrics.md, runs.json (the per-run metrics without the ROC
    grids), roc.png, detection_delays.png and, when swept, metrics_vs_noise.png and
    metrics_vs_current.png; all at once (``output.staged_folder``)."""
    import matplotlib.pyplot as plt

    figures = [("roc.png", lambda: figure_roc(document)),
               ("detection_delays.png", lambda: figure_detection_delays(runs))]
    if _swept(document, "noise_level"):
        figures.append(("metrics_vs_noise.png", lambda: figure_sweep(document, "noise_level")))
    if _swept(document, "current_speed"):
        figures.append(("metrics_vs_current.png",
                        lambda: figure_sweep(document, "current_speed")))
    compact = [{k: v for k, v in r.items() if k != "roc"} for r in runs]
    with staged_folder(out_dir) as folder:
        (folder / "metrics.json").write_text(json_text(document))
        (folder / "metrics.md").write_text(markdown(document, title=title))
        (folder / "runs.json").write_text(json_text(compact))
        for name, make in figures:
            fig = make()
            fig.savefig(folder / name, dpi=200)
            plt.close(fig)
    return Path(out_dir)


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
