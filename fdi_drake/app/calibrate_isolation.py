"""``fdi-drake calibrate-isolation SCENARIO --out DIR``: isolation tolerances and settle
time from runs with OTHER faults than the scenario's (``fdi.other_fault_calibration``).

The calibration runs (the *cases*) are the scenario without faults and, by default, one
run per thruster component of the model (``VehicleModel.components`` made of the
actuator block's entries) that the scenario's own faults do not touch, that thruster at
half thrust from the scenario's first fault time. A YAML file can list the faulted cases
instead (``--cases``: ``{name, faults, duration}`` each, `duration` optional). The
scenario's own faults are never run.

Every case runs with the scenario's per-parameter tolerances (``isolation.rel_tols``,
``zero_floors``) emptied: the relative method's scale fit weights by them, and the result
should not depend on the last calibration's. The runs go to the campaign engine
(``engine.run_tasks``) and come back thinned (``thin_for_replay``); the held-out replays
run here.

With ``--logs`` the cases are recorded logs instead of runs (`load_log_cases`): a vehicle
known only from its logs, with logs of known faults (a fault trial, or the identified
twin under its own autopilot: the REMUS 100's ``tools/remus100_twin_logs.py``). A case
of the file names a log by its file name (`log_label`) and gives its faults; every other
log is a fault-free case. Each log is replayed as ``analyze`` replays it.

Writes DIR/calibration.yaml (the fragment: ``isolation: {settle_time, rel_tols,
zero_floors}``, to paste into the scenario) and DIR/isolation_tolerances.json (the
margin, the fragment, the held-out table per settle-time candidate, each case's faults
and largest deviations).
"""

import dataclasses
import math
import time
from pathlib import Path

import numpy as np
import yaml

from ..config.scenario import Fault, ScenarioError, load_scenario_text, scenario_to_yaml
from ..fdi.components import changed_components
from ..fdi.isolation_calibration import DEFAULT_MARGIN
from ..fdi.isolation_report import thin_for_replay
from ..fdi.metrics import changed_parameters
from ..fdi.other_fault_calibration import evaluation_deviations, thruster_components
from .engine import run_tasks
from .montecarlo import read_case_list
from .output import json_text, staged_folder

FAULT_FREE = "fault-free"
#: The default cases' thrust factor.
HALF = 0.5
OUTPUT_FILES = ("calibration.yaml", "isolation_tolerances.json")


def calibration_base(scenario):
    """The scenario every case is made from: its per-parameter tolerances emptied."""
    return dataclasses.replace(scenario, isolation=dataclasses.replace(
        scenario.isolation, rel_tols={}, zero_floors={}))


def component_fault(scenario, component, time, factor=HALF) -> Fault:
    """A fault scaling every plant parameter of the model's `component` by `factor` at
    `time` (e.g. a thruster at half thrust: its column of A x0.5)."""
    parts = dict(scenario.vehicle().component_list)
    if component not in parts:
        raise ValueError(f"{scenario.model} has no component {component!r} (it has "
                         f"{', '.join(parts)})")
    plant = set(scenario.plant_model().parameter_names)
    return Fault(time=float(time), scale={p: float(factor) for p in parts[component]
                                          if p in plant})


def default_cases(scenario, fault_time=None) -> dict:
    """{label: scenario}: the fault-free run, then per thruster component the scenario's
    faults do not touch, that thruster at half thrust at `fault_time` (default: the
    scenario's first fault's time). ValueError when there is no time or no thruster."""
    if fault_time is None:
        if not scenario.faults:
            raise ValueError("the scenario has no faults to take a fault time from: give "
                             "--fault-time")
        fault_time = min(f.time for f in scenario.faults)
    if not 0.0 <= fault_time < scenario.duration:
        raise ValueError(f"{fault_time:g} s is not within the scenario's "
                         f"{scenario.duration:g} s")
    model = scenario.vehicle()
    touched = changed_components(changed_parameters(scenario, math.inf), model.component_list)
    thrusters = [name for name in thruster_components(model) if name not in touched]
    if not thrusters:
        raise ValueError(f"{scenario.model} has no thruster component that the scenario's "
                         "faults leave unchanged: give --cases")
    cases = {FAULT_FREE: dataclasses.replace(scenario, faults=[])}
    for name in thrusters:
        cases[f"{name} x{HALF:g}"] = dataclasses.replace(
            scenario, faults=[component_fault(scenario, name, fault_time)])
    return cases


def load_cases(path, scenario) -> dict:
    """{label: scenario}: the fault-free run, then the cases of the YAML file `path`, a
    list of ``{name, faults, duration}`` (faults as in a scenario, at least one;
    duration: s, default the scenario's). Mistakes raise ScenarioError naming the file
    and the case."""
    source = str(path)
    base = yaml.safe_load(scenario_to_yaml(scenario))
    cases = {FAULT_FREE: dataclasses.replace(scenario, faults=[])}
    for where, name, item in read_case_list(path, "case", ("name", "faults", "duration"),
                                            reserved=FAULT_FREE):
        if not item.get("faults"):
            raise ScenarioError("a case needs faults (the fault-free run is always made)",
                                source=source, field=f"{where}.faults")
        text = yaml.safe_dump({**base, "faults": item["faults"],
                               "duration": item.get("duration", scenario.duration)},
                              sort_keys=False)
        case = load_scenario_text(text, f"{source}: {where}")
        for j, fault in enumerate(case.faults):
            if fault.time >= case.duration:
                raise ScenarioError(f"{fault.time:g} s is not before the end of the case "
                                    f"({case.duration:g} s)", source=source,
                                    field=f"{where}.faults[{j}].time")
        cases[name] = case
    return cases


#: What a log's file name ends with, cut off for its case name (`log_label`).
LOG_SUFFIXES = (".csv.gz", ".csv", ".npz")


def log_label(path) -> str:
    """A log's case name: its file name without `LOG_SUFFIXES` (an analyze folder's
    logs.npz: the folder's name)."""
    path = Path(path)
    name = path.name
    for suffix in LOG_SUFFIXES:
        if name.endswith(suffix):
            name = name[: -len(suffix)]
            break
    return path.parent.resolve().name if name == "logs" and path.name.endswith(".npz") \
        else name


def load_log_cases(path, scenario, logs) -> dict:
    """{label: scenario} for the recorded `logs` ({label: RecordedLog}, in order): a log
    named by a case of the YAML file `path` (``{name, faults}``, faults as in a scenario,
    at least one, before the log's end) runs with that case's faults, every other log is
    fault-free; each lasts its log's duration. ScenarioError naming the file and the case
    for a mistake, a case with no log among `logs`, or none with faults."""
    source = str(path)
    base = yaml.safe_load(scenario_to_yaml(scenario))
    listed = {}
    for where, name, item in read_case_list(path, "case", ("name", "faults")):
        if not item.get("faults"):
            raise ScenarioError("a case needs faults (a log no case names is fault-free)",
                                source=source, field=f"{where}.faults")
        if name not in logs:
            raise ScenarioError(f"no log {name!r} among the --logs given (a case names its "
                                f"log by file name: {', '.join(logs)})", source=source,
                                field=f"{where}.name")
        listed[name] = (where, item)
    cases = {}
    for label, log in logs.items():
        if label not in listed:
            cases[label] = dataclasses.replace(scenario, faults=[], duration=log.duration)
            continue
        where, item = listed[label]
        text = yaml.safe_dump({**base, "faults": item["faults"], "duration": log.duration},
                              sort_keys=False)
        case = load_scenario_text(text, f"{source}: {where}")
        for j, fault in enumerate(case.faults):
            if fault.time >= log.duration:
                raise ScenarioError(f"{fault.time:g} s is not before the end of its log "
                                    f"({log.duration:g} s)", source=source,
                                    field=f"{where}.faults[{j}].time")
        cases[label] = case
    return cases


def _case_run(scenario_yaml, log=None):
    """Worker: one calibration run, or with `log` that recorded log replayed as
    ``analyze`` replays it; its logs thinned for replay, its stop message."""
    from .analyze import analyze  # Drake's systems: built here, in the worker
    from .run import simulate

    start = time.perf_counter()
    scenario = load_scenario_text(scenario_yaml, "<calibration case>")
    result = simulate(scenario) if log is None else analyze(scenario, log)
    try:
        return {"logs": thin_for_replay(result.logs), "error": result.error,
                "wall_time_s": round(time.perf_counter() - start, 2)}
    finally:
        result.logs.close()


def run_cases(cases, *, logs=None, workers=None, scheduler=None, progress=True) -> dict:
    """{label: _case_run's result} of every case, on the campaign engine; with `logs`
    ({label: RecordedLog}), each case's log replayed through its FDI instead (its faults
    unused there: the log is the vehicle)."""
    labels = list(cases)
    tasks = [(scenario_to_yaml(cases[k]),) + (() if logs is None else (logs[k],))
             for k in labels]
    results = run_tasks(_case_run, tasks, workers=workers, scheduler=scheduler,
                        description="isolation calibration "
                                    + ("runs" if logs is None else "replays"),
                        progress=progress)
    return dict(zip(labels, results))


def tables_of(cases, runs) -> dict:
    """{label: EvaluationTable} of the runs' thinned logs."""
    return {label: evaluation_deviations(cases[label], runs[label]["logs"])
            for label in cases}


def case_summary(scenario) -> dict:
    """A case as the JSON shows it: its duration and faults."""
    return {"duration": scenario.duration,
            "faults": [dataclasses.asdict(f) for f in scenario.faults]}


def write_isolation_calibration(out_dir, fragment, *, scenario_source, scenario, cases,
                                held_out, per_case, wall_time_s=None,
                                kept_from_scenario=None, from_logs=False,
                                judge="parameters", settle_time_given=False):
    """DIR/calibration.yaml and DIR/isolation_tolerances.json (module docstring).
    `kept_from_scenario`: with ``--twin`` or ``--logs``, the parameters whose tolerance
    is the scenario's (its healthy logs'), wider than the runs'. `from_logs`: the cases
    are recorded logs (``--logs``). `judge`: what made a held-out report wrong
    (``--judge``); `settle_time_given`: the settle time was given (``--settle-time``),
    not chosen."""
    names = scenario.vehicle().parameter_names
    header = [f"fdi-drake calibrate-isolation: isolation tolerances for {scenario_source}"
              + (f" ({scenario.name})" if scenario.name else ""),
              (f"logs: {', '.join(cases)} (the faults their cases give)" if from_logs else
               f"runs: {', '.join(cases)} (the scenario's own faults never run)"),
              f"each tolerance is {DEFAULT_MARGIN:g} x the largest deviation from the scaled "
              "nominal while unchanged, where the gate is open after arming; symmetric "
              "thrusters' entries pooled",
              ("settle_time: given (--settle-time); the held-out reports in "
               "isolation_tolerances.json are for the record" if settle_time_given else
               "settle_time: the smallest candidate with no wrong report in any held-out "
               "faulted run"
               + ("" if judge == "parameters" else f" (wrong: naming a {judge[:-1]} that "
                                                   "did not change)"))]
    if kept_from_scenario is not None:
        header.append("each tolerance at least the scenario's (its healthy logs'): "
                      f"{len(kept_from_scenario)} kept ("
                      + (", ".join(kept_from_scenario) or "none") + ")")
    header.append("paste into the scenario:")
    numbers = {
        "scenario_file": str(scenario_source), "margin": DEFAULT_MARGIN,
        "judge": judge, "settle_time_given": bool(settle_time_given),
        "tolerances": fragment,
        "held_out": {f"{t:g}": {label: {"wrong": r.wrong, "decided": r.decided,
                                        "named": round(r.named, 3)}
                                for label, r in row.items()}
                     for t, row in held_out.items()},
        "cases": {label: case_summary(case) for label, case in cases.items()},
        "largest_deviation_per_case": {
            label: dict(zip(names, np.round(v, 4).tolist())) for label, v in per_case.items()},
    }
    if kept_from_scenario is not None:
        numbers["kept_from_scenario"] = list(kept_from_scenario)
    if wall_time_s is not None:
        numbers["wall_time_s"] = wall_time_s
    with staged_folder(out_dir) as folder:
        (folder / "calibration.yaml").write_text(
            "".join(f"# {line}\n" for line in header)
            + yaml.safe_dump({"isolation": fragment}, sort_keys=False))
        (folder / "isolation_tolerances.json").write_text(json_text(numbers))


__all__ = ["FAULT_FREE", "HALF", "LOG_SUFFIXES", "OUTPUT_FILES", "calibration_base",
           "case_summary", "component_fault", "default_cases", "load_cases",
           "load_log_cases", "log_label", "run_cases", "tables_of",
           "write_isolation_calibration"]
