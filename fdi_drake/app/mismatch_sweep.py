"""A model-mismatch sweep: ``fdi-drake sweep SCENARIO --out DIR`` (issue 16, item 6).

One mismatch at a time, each row calibrated from its own healthy runs. The rows are the
scenario as given (the *base* row), then each axis varied alone from the base, per value:

- ``lag``: ``plant.thruster_time_constant = [value]`` (s, every thruster; 0: none);
- ``reverse_ratio``: ``plant.reverse_thrust_ratio = [value]`` (1: as forward);
- ``current_speed``: ``current.velocity = [value, 0, ...]`` (m/s) and ``noise_level``: a
  factor on ``sensors.noise_std``, both as ``montecarlo.run_scenario`` sets them.

A value the base already has (a base without a lag on the lag axis at 0, ...) is the
base row, not a row of its own. **Told lag**: a row whose plant has a lag is run with the
FDI told it (``actuator.time_constant`` = the row's lag x (1 + the base's relative error
of what it tells: a base telling 0.18 s of a 0.15 s plant keeps that 20 %; 0 when the base
tells nothing or has no lag), "yes") or not (``actuator.time_constant`` empty, "no"),
or both variants (``both``); a row without a plant lag has nothing to tell (its
``actuator.time_constant`` is empty).

Each row then goes through what a user with that vehicle would do:

1. K healthy trial runs (``fdi-drake run --seed S --without-faults``: the row without its
   faults, calibration seeds S = 1001..1000+K), their measured q, v and xi kept as the
   exported log (``recorded_log.run_log``: what ``fdi-drake export`` writes). Rows that
   differ only in what the FDI is told (told lag yes / no) are one vehicle and share its
   logs, recorded with the first variant's FDI (which changes them only through the
   integrator's steps). A trial run
   that stopped early (its estimator diverged) is recorded and its log left out: a real
   vehicle's log would not stop with it, and a shortened one is not what it logs;
2. ``log_calibration.calibrate_from_logs`` on those logs (identified nominal), the
   fragment merged into the row (``calibration.merge_fragment``); a calibration that
   fails is recorded, and the row evaluated with its settings as given;
3. the row's Monte Carlo (``montecarlo``: the same runs, metrics and aggregation as
   ``fdi-drake montecarlo``) on evaluation seeds 1..N with its faults and without, for the
   scenario's estimator and isolation method.

Each step is one batch of tasks on the campaign engine (``engine.run_tasks``) over all
rows, under one progress bar counting every run and log replay. With a ``cache``
(``task_cache.TaskCache``: ``fdi-drake sweep`` keeps one in ``OUT/.sweep-tasks`` until
its outputs are written) every finished task is kept on disk, and a sweep run again with
the same settings after an interruption runs only the tasks not yet finished.
``mismatch_sweep_report.write_sweep`` writes rows.json, sweep.md and sweep.png.

The table, figure and rows.json are written by ``mismatch_sweep_report``.
"""

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from . import montecarlo
from .calibration import (CALIBRATION_SEED_BASE, MIN_BLOCKS, blocks_per_run,
                          calibration_seeds, merge_fragment)
from ..config.scenario import Scenario, ScenarioError, load_scenario_text, scenario_to_yaml, validate

AXES = ("lag", "reverse_ratio", "current_speed", "noise_level")
DEFAULT_VALUES = {"lag": (0.0, 0.1, 0.2, 0.3), "reverse_ratio": (1.0, 0.9, 0.8, 0.7),
                  "current_speed": (0.0, 0.1, 0.2, 0.5), "noise_level": (0.5, 1.0, 2.0)}
TOLD_LAG_CHOICES = ("both", "yes", "no")
DEFAULT_CALIBRATION_SEEDS = 4
DEFAULT_SEEDS = 3
DEFAULT_FALSE_ALARMS_PER_HOUR = 0.01
OUTPUT_FILES = ("rows.json", "sweep.md", "sweep.png")
TASKS_FOLDER = ".sweep-tasks"  # in OUT: the finished tasks of an unfinished sweep
_LABELS = {"lag": "plant lag {:g} s", "reverse_ratio": "reverse ratio {:g}",
           "current_speed": "current {:g} m/s", "noise_level": "noise {:g} x"}
_DIGITS = 12  # significant digits of a told lag: 0.1 x 1.2 is 0.12, not 0.12000000000000001


class SweepError(ValueError):
    """A bad sweep setting: ``str()`` is one line ``"<setting>: <problem>"``."""

    def __init__(self, setting, problem):
        self.setting, self.problem = setting, problem
        super().__init__(" ".join(f"{setting}: {problem}".split()))


# --------------------------------------------------------------------------- settings


def _numbers(values, setting):
    """Distinct finite floats; an axis given no values is left out (not an error)."""
    return montecarlo.finite_numbers(values, setting, error=SweepError, required=False)


def check_axes(scenario: Scenario, lags=DEFAULT_VALUES["lag"],
               reverse_ratios=DEFAULT_VALUES["reverse_ratio"],
               current_speeds=DEFAULT_VALUES["current_speed"],
               noise_levels=DEFAULT_VALUES["noise_level"]) -> dict:
    """{axis: values}, each deduplicated in order; an empty list leaves the axis out.
    SweepError (setting: lags, reverse_ratios, current_speeds, noise_levels) for a
    value that is not a number, a negative lag or noise level, a ratio <= 0, or noise
    levels on a scenario without noise."""
    axes = {"lag": _numbers(lags, "lags"),
            "reverse_ratio": _numbers(reverse_ratios, "reverse_ratios"),
            "current_speed": _numbers(current_speeds, "current_speeds"),
            "noise_level": _numbers(noise_levels, "noise_levels")}
    for x in axes["lag"]:
        if x < 0:
            raise SweepError("lags", f"a thruster lag is >= 0 s, got {x:g}")
    for x in axes["reverse_ratio"]:
        if x <= 0:
            raise SweepError("reverse_ratios", f"a reverse thrust ratio is > 0, got {x:g}")
    for x in axes["noise_level"]:
        if x < 0:
            raise SweepError("noise_levels", f"a noise level is >= 0, got {x:g}")
    std = scenario.sensors.noise_std
    if any(x != 1.0 for x in axes["noise_level"]) and not any((*std.q, *std.v)):
        raise SweepError("noise_levels", "the scenario's sensors.noise_std is all zero, so a "
                                         "noise level has nothing to scale (give "
                                         "--noise-levels without values to leave it out)")
    return axes


def check_told_lag(told_lag) -> str:
    if told_lag not in TOLD_LAG_CHOICES:
        raise SweepError("told_lag", f"must be one of {', '.join(TOLD_LAG_CHOICES)}, got "
                                     f"{told_lag!r}")
    return told_lag


def check_calibration_seeds(scenario: Scenario, runs) -> int:
    """K, the healthy trial runs per row: enough armed time for the calibration's fit."""
    try:
        k = int(str(runs))
    except ValueError:
        raise SweepError("calibration_seeds", f"expected an integer, got {runs!r}") from None
    if k < 1:
        raise SweepError("calibration_seeds", f"must be >= 1, got {k}")
    blocks = k * blocks_per_run(scenario)
    if blocks < MIN_BLOCKS:
        armed = scenario.duration - scenario.detection.arm_time
        raise SweepError("calibration_seeds", f"{k} run(s) of {max(armed, 0):g} s armed give "
                                              f"{blocks} block(s) of 300 s, fewer than "
                                              f"{MIN_BLOCKS} for the calibration's fit")
    return k


def check_false_alarms_per_hour(rate) -> float:
    try:
        x = float(rate)
    except (TypeError, ValueError):
        raise SweepError("false_alarms_per_hour", f"expected a number, got {rate!r}") from None
    if not 0.0 < x < 1.0:
        raise SweepError("false_alarms_per_hour", f"must be in (0, 1), got {rate}")
    return x


# --------------------------------------------------------------------------- rows


@dataclass(frozen=True)
class Row:
    """One row: its scenario before calibration, and what it varies."""

    name: str
    axis: str | None     # None: the base row
    value: float | None  # the axis value (None for the base row)
    told: str            # "yes", "no", or "-" (the plant has no lag: nothing to tell)
    scenario: Scenario

    def settings(self) -> dict:
        """What the row is, as plain data (rows.json)."""
        s = self.scenario
        return {"name": self.name, "axis": self.axis, "value": self.value,
                "told_lag": self.told,
                "fdi_time_constant": list(s.actuator.time_constant),
                "plant": dataclasses.asdict(s.plant),
                "current_velocity": list(s.current.velocity),
                "noise_std": dataclasses.asdict(s.sensors.noise_std)}


def _uniform(values, empty):
    """The one value of a one-or-per-input list (`empty` for an empty one), None when
    its entries differ."""
    if not values:
        return empty
    return float(values[0]) if all(x == values[0] for x in values) else None


def base_values(scenario: Scenario) -> dict:
    """{axis: the base's value on it}, None where the base has none (per-input values
    that differ, a current not along the first component)."""
    velocity = list(scenario.current.velocity)
    return {"lag": _uniform(scenario.plant.thruster_time_constant, 0.0),
            "reverse_ratio": _uniform(scenario.plant.reverse_thrust_ratio, 1.0),
            "current_speed": (float(velocity[0]) if velocity and not any(velocity[1:])
                              else None),
            "noise_level": 1.0}


def told_lag_ratio(scenario: Scenario) -> np.ndarray:
    """Per input, what the base tells of its plant's lag relative to that lag (1 + its
    relative error): 1 where it has no lag or tells none."""
    nu = scenario.vehicle().nu
    plant, told = scenario.plant.time_constants(nu), scenario.actuator.time_constants(nu)
    if plant is None or told is None:
        return np.ones(nu)
    return np.where(plant > 0, told / np.where(plant > 0, plant, 1.0), 1.0)


def varied(scenario: Scenario, axis, value) -> Scenario:
    """The scenario with one axis set to `value` (module docstring), the rest kept."""
    plant = scenario.plant
    if axis == "lag":
        return dataclasses.replace(scenario, plant=dataclasses.replace(
            plant, thruster_time_constant=[float(value)] if value else []))
    if axis == "reverse_ratio":
        return dataclasses.replace(scenario, plant=dataclasses.replace(
            plant, reverse_thrust_ratio=[] if value == 1.0 else [float(value)]))
    if axis in ("current_speed", "noise_level"):
        out = montecarlo.run_scenario(
            scenario, scenario.sensors.seed, scenario.estimator.method,
            value if axis == "noise_level" else None,
            value if axis == "current_speed" else None, scenario.faults)
        return dataclasses.replace(out, current=dataclasses.replace(  # the base's seeds
            out.current, seed=scenario.current.seed))
    raise SweepError("axis", f"unknown axis {axis!r} (one of {', '.join(AXES)})")


def _told(scenario: Scenario, ratio, tell: bool) -> Scenario:
    """The FDI told the plant's lag x `ratio` (per input), or nothing."""
    lag = scenario.plant.time_constants(scenario.vehicle().nu)
    told = [] if lag is None or not tell else [float(f"{x:.{_DIGITS}g}") for x in lag * ratio]
    if told and all(x == told[0] for x in told):
        told = told[:1]
    return dataclasses.replace(scenario, actuator=dataclasses.replace(
        scenario.actuator, time_constant=told))


def sweep_rows(scenario: Scenario, axes: dict, told_lag="both") -> list[Row]:
    """The rows (module docstring): the base's, then per axis of `axes` ({axis: values},
    e.g. from :func:`check_axes`) and value; each as its told-lag variants."""
    told_lag = check_told_lag(told_lag)
    ratio = told_lag_ratio(scenario)
    own = base_values(scenario)
    variants = {"both": (True, False), "yes": (True,), "no": (False,)}[told_lag]
    rows = []

    def add(name, axis, value, row_scenario):
        has_lag = row_scenario.plant.time_constants(row_scenario.vehicle().nu) is not None
        for tell in variants if has_lag else (False,):
            told = ("yes" if tell else "no") if has_lag else "-"
            full = f"{name}, {'told' if tell else 'not told'} the lag" if has_lag and len(
                variants) > 1 else name
            rows.append(Row(full, axis, value, told,
                            validate(_told(row_scenario, ratio, tell), f"<sweep row {full}>")))

    add("base", None, None, scenario)
    for axis in AXES:
        for value in axes.get(axis, ()):
            if own[axis] is not None and value == own[axis]:
                continue  # the base row is this one
            add(_LABELS[axis].format(value), axis, value, varied(scenario, axis, value))
    return rows


def own_method(scenario: Scenario) -> str:
    """The method label (``campaign.check_methods``) of the scenario's isolation section."""
    return scenario.isolation.method + ("+gate" if scenario.isolation.gate else "")


# --------------------------------------------------------------------------- workers


def _trial_run(scenario_yaml, seed):
    """Worker: one healthy trial run of a row (its faults removed, `seed` for its noise
    and current); its measured log as the exported form, or why it stopped."""
    from .recorded_log import LogError, run_log
    from .run import simulate  # Drake's systems: built here, in the worker
    from ..config.scenario import with_seed

    scenario = load_scenario_text(scenario_yaml, "<sweep trial run>")
    scenario = with_seed(dataclasses.replace(scenario, faults=[]), seed)
    start = time.perf_counter()
    result = simulate(scenario)
    try:
        log = run_log(result.logs, scenario.vehicle(), f"seed {seed}")
    except LogError:
        if result.error is None:
            raise
        log = None  # stopped before it logged two samples: nothing to keep
    finally:
        result.logs.close()
    return {"seed": int(seed), "error": result.error, "log": log,
            "duration_s": 0.0 if log is None else log.duration,
            "wall_time_s": round(time.perf_counter() - start, 2)}


def _row_calibration(scenario_yaml, logs, false_alarms_per_hour):
    """Worker: `calibrate_from_logs` of a row on its trial logs, serially in the worker;
    {"fragment", "numbers"}, or {"error"} (one line) when the logs give no calibration."""
    from .log_calibration import calibrate_from_logs

    scenario = load_scenario_text(scenario_yaml, "<sweep calibration>")
    start = time.perf_counter()
    if not logs:
        return {"error": "no healthy trial log: every trial run stopped early",
                "wall_time_s": 0.0}
    try:
        fragment, numbers = calibrate_from_logs(scenario, logs, false_alarms_per_hour,
                                                "identified", workers=1, progress=False)
    except ValueError as e:  # CalibrationError, LogError: the logs cannot give one
        return {"error": str(e), "wall_time_s": round(time.perf_counter() - start, 2)}
    numbers["wall_time_s"] = round(time.perf_counter() - start, 2)
    return {"fragment": fragment, "numbers": numbers}


# --------------------------------------------------------------------------- the sweep


class _Bar:
    """One tqdm bar over the runs of every step."""

    def __init__(self, total, progress):
        import sys

        from tqdm import tqdm

        self.bar = tqdm(total=total, desc="sweep", file=sys.stderr, disable=not progress,
                        unit="run", dynamic_ncols=True)

    def step(self, weight):
        return lambda index, result: self.bar.update(weight)

    def close(self):
        self.bar.close()


def _calibration_summary(result):
    """The numbers of a row's calibration that rows.json and the table show."""
    if "error" in result:
        return {"error": result["error"]}
    fragment, n = result["fragment"], result["numbers"]
    return {"error": None, "fragment": fragment,
            "velocity_error_threshold": fragment["detection"]["velocity_error_threshold"],
            "nominal_error_threshold": fragment["detection"]["nominal_error_threshold"],
            "gate_rate_tol": fragment.get("isolation", {}).get("gate_rate_tol"),
            "identified_nominal": fragment.get("nominal"),
            "watched_hours": n["watched_hours"],
            "supported_false_alarms_per_hour": n["supported_false_alarms_per_hour"],
            "target_supported": n["target_supported"], "logs": n.get("logs"),
            "stopped_early": n.get("stopped_early"), "numbers": n}


def plant_rows(rows) -> list[int]:
    """Per row, the first row with its plant (the same axis and value: rows that differ
    only in what the FDI is told), whose trial logs it shares."""
    first = {}
    return [first.setdefault((row.axis, row.value), i) for i, row in enumerate(rows)]


def run_sweep(rows, *, calibration_runs=DEFAULT_CALIBRATION_SEEDS, seeds=DEFAULT_SEEDS,
              false_alarms_per_hour=DEFAULT_FALSE_ALARMS_PER_HOUR, methods=None,
              workers=None, scheduler=None, progress=True, cache=None) -> list[dict]:
    """Every row through its trial runs, calibration and Monte Carlo (module docstring);
    per row a dict with ``settings``, ``trial_runs``, ``calibration``, ``scenario_yaml``
    (the calibrated row), ``metrics`` (``montecarlo.summarize``) and ``divergences``.
    `methods`: isolation method labels (default: the base row's own)."""
    from .engine import run_tasks

    n = montecarlo.check_seeds(seeds)
    k = int(calibration_runs)
    methods = tuple(methods or (own_method(rows[0].scenario),))
    trial_seeds = calibration_seeds(k)
    cases = [montecarlo.default_fault_cases(r.scenario, fault_free=True) for r in rows]
    plant_of = plant_rows(rows)
    plants = sorted(set(plant_of))
    total = (len(plants) + 2 * len(rows)) * k + n * sum(len(c) for c in cases)
    bar = _Bar(total, progress)
    engine = dict(workers=workers, scheduler=scheduler, progress=False, cache=cache)
    try:
        texts = [scenario_to_yaml(r.scenario) for r in rows]
        trials = run_tasks(_trial_run, [(texts[i], s) for i in plants for s in trial_seeds],
                           on_result=bar.step(1), **engine)
        logs_of = {i: trials[j * k:(j + 1) * k] for j, i in enumerate(plants)}
        per_row = [logs_of[plant_of[i]] for i in range(len(rows))]
        calibrations = run_tasks(
            _row_calibration,
            [(t, [r["log"] for r in runs if r["error"] is None], false_alarms_per_hour)
             for t, runs in zip(texts, per_row)], on_result=bar.step(2 * k), **engine)
        for run in trials:  # the logs are the calibrations' now: free them
            del run["log"]
        calibrated = []
        for row, result in zip(rows, calibrations):
            if "error" not in result:
                try:
                    calibrated.append(merge_fragment(row.scenario, result["fragment"],
                                                     f"<sweep row {row.name}: fragment>"))
                    continue
                except ScenarioError as e:
                    result.clear()
                    result["error"] = f"the fragment does not merge: {e}"
            calibrated.append(row.scenario)
        tasks, owner = [], []
        for i, (scenario, row_cases) in enumerate(zip(calibrated, cases)):
            mine = montecarlo.montecarlo_tasks(
                scenario, seeds=n, estimators=(scenario.estimator.method,), methods=methods,
                fault_cases=row_cases)
            tasks += mine
            owner += [i] * len(mine)
        runs = run_tasks(montecarlo.run_task, tasks, on_result=bar.step(1), **engine)
    finally:
        bar.close()
    out = []
    for i, (row, scenario) in enumerate(zip(rows, calibrated)):
        mine = [r for r, j in zip(runs, owner) if j == i]
        document = montecarlo.summarize(mine, scenario)
        document["settings"].pop("scenario_yaml", None)
        document.pop("conditions", None)  # one condition: the same as `results`
        out.append({
            "settings": row.settings(),
            "trial_runs": [{"seed": r["seed"], "error": r["error"],
                            "duration_s": r["duration_s"], "wall_time_s": r["wall_time_s"]}
                           for r in per_row[i]],
            "calibration": _calibration_summary(calibrations[i]),
            "scenario_yaml": scenario_to_yaml(scenario),
            "metrics": document,
            "divergences": {
                "trial_runs": [{"seed": r["seed"], "error": r["error"]}
                               for r in per_row[i] if r["error"]],
                "evaluation_runs": [{"seed": r["seed"], "fault_case": r["fault_case"],
                                     "error": r["error"]} for r in mine if r["error"]],
                "evaluation_total": len(mine)},
        })
    return out


__all__ = [
    "AXES",
    "DEFAULT_CALIBRATION_SEEDS",
    "DEFAULT_FALSE_ALARMS_PER_HOUR",
    "DEFAULT_SEEDS",
    "DEFAULT_VALUES",
    "OUTPUT_FILES",
    "Row",
    "SweepError",
    "TASKS_FOLDER",
    "TOLD_LAG_CHOICES",
    "base_values",
    "check_axes",
    "check_calibration_seeds",
    "check_false_alarms_per_hour",
    "check_told_lag",
    "merge_fragment",
    "own_method",
    "plant_rows",
    "run_sweep",
    "sweep_rows",
    "told_lag_ratio",
    "varied",
]
