"""The isolator's settle time from *restarted* replays of healthy logs
(``fdi-drake calibrate SCENARIO --logs LOG... --restarts N``).

The settle time (``isolation.settle_time``: the gate stays shut that long after the
detector's last unsettled moment) is chosen on runs with faults
(``fdi.other_fault_calibration.choose_settle_time``), and the user of a real vehicle has
none: only healthy logs. What the settle time must cover is the estimator's
re-convergence after a fault: NS-AID's estimate error e = theta_hat - theta_true jumps
(a fault halving component c: theta_true -> 0.5 theta_c while theta_hat is still
theta_c, so e(0) = +0.5 theta_c on c's parameters) and decays, and while it does the
parameters that did not change drift with the ones that did. Replaying a healthy log with
NS-AID started at the identified nominal with c's parameters x ``FACTOR`` = 1.5 gives the
estimator the same e(0) = +0.5 theta_c, on the vehicle's real data (its noise, its model
error, its excitation), with the changed set known: c's parameters. The transient is the
same adaptation law driven by the same kind of error; it differs from a real fault's in
that the plant's motion is the healthy one and the estimate returns to the nominal instead
of leaving it. Reports during it that name another component than c are exactly the
wrong reports the settle time is there to suppress, and reports naming c, or no fault,
are not wrong.

How: each log is replayed whole from its start, armed from there (``RESTART_ARM_TIME``),
so the restarted estimator's velocity error makes the detector unsettled as a fault does.
(Not cut mid-log: the replay starts NS-AID's and the nominal model's velocity at the
model's v0, rest, as ``analyze`` does; a cut where the vehicle moves would add a velocity
error of its own, and with it a transient no fault has. The restart then falls in the
log's first seconds, while the excitation builds up: a slower start of the same
re-convergence.) Per component of the model with a parameter the
estimator moves (not held by ``gains.hold_scale``, non-zero in the nominal) one restarted
replay per log restarted; every log also gives an unperturbed replay (started at the
nominal): the fault-free case. Each restarted replay is a faulted case (a copy of the
scenario with a Fault at t = 0 scaling c's perturbed parameters, so
``fdi.metrics.changed_parameters`` knows the changed set), and the tables, the held-out
choice and the tolerances are those of ``fdi.other_fault_calibration``, reused as
``fdi-drake calibrate-isolation`` uses them. All replays run with the calibrated scenario
(the fragment's nominal, thresholds and gate_rate_tol), its per-parameter tolerances
emptied (``calibrate_isolation.calibration_base``).
"""

import dataclasses
import math

from ..config.scenario import Fault, Scenario, load_scenario_text, scenario_to_yaml
from ..fdi.isolation_report import thin_for_replay
from ..fdi.metrics import changed_parameters
from ..fdi.other_fault_calibration import (DEFAULT_SETTLE_TIMES, choose_settle_time,
                                           evaluation_deviations, tolerance_fragment)
from .calibrate_isolation import calibration_base
from .engine import run_tasks

#: A restart displaces the perturbed parameters by this factor: the error a fault halving
#: them gives (e(0) = +0.5 theta_c).
FACTOR = 1.5
#: The restarted replays are armed from their start.
RESTART_ARM_TIME = 0.0
#: The settle-time candidates, s.
SETTLE_TIMES = DEFAULT_SETTLE_TIMES
#: The fault-free case's label suffix.
HEALTHY = "healthy"

__all__ = ["FACTOR", "HEALTHY", "RESTART_ARM_TIME", "SETTLE_TIMES", "held_parameters",
           "perturbed_parameters", "restart_base", "restart_case", "restart_cases", "restart_estimate",
           "settle_time_from_restarts"]


def held_parameters(scenario: Scenario) -> set:
    """Names of the parameters NS-AID keeps at their initial values (gains.hold_scale)."""
    model = scenario.vehicle()
    held = scenario.nsaid_gains().held
    return {model.parameter_names[i] for i in held}


def perturbed_parameters(scenario: Scenario, component) -> list[str]:
    """The parameters of `component` a restart displaces, in the component's order: those
    the estimator moves (not held) and non-zero in the nominal (x 1.5 leaves a zero)."""
    model = scenario.vehicle()
    parts = dict(model.component_list)
    if component not in parts:
        raise ValueError(f"{scenario.model} has no component {component!r} (it has "
                         f"{', '.join(parts)})")
    nominal, held = scenario.theta_nominal(), held_parameters(scenario)
    return [p for p in parts[component] if p not in held and nominal[model.index[p]] != 0.0]


def restart_case(scenario: Scenario, component) -> Scenario | None:
    """The faulted case of a restart of `component`: `scenario` with a Fault at t = 0
    halving the plant parameters behind its perturbed parameters (so changed_parameters
    names them); None when the component has none."""
    wanted = set(perturbed_parameters(scenario, component))
    model = scenario.vehicle()
    plant = [p for p in scenario.plant_model().parameter_names
             if wanted & set(model.fault_parameters(p))]
    if not plant:
        return None
    # the fault whose error a restart x FACTOR gives: e(0) = (1 - scale) theta_c
    case = dataclasses.replace(scenario, faults=[
        Fault(time=0.0, scale={p: 2.0 - FACTOR for p in plant})])
    if not changed_parameters(case, math.inf):  # the plant has them at zero
        return None
    return case


def restart_estimate(scenario: Scenario, case: Scenario | None) -> dict:
    """The restarted replay's ``initial_estimate``: every parameter at the nominal, the
    case's changed ones that the estimator moves x FACTOR (None: the fault-free case,
    none moved)."""
    names = scenario.vehicle().parameter_names
    moved = set() if case is None else (changed_parameters(case, math.inf)
                                        - held_parameters(scenario))
    return {name: float(x) * (FACTOR if name in moved else 1.0)
            for name, x in zip(names, scenario.theta_nominal())}


def restart_base(scenario: Scenario) -> Scenario:
    """The calibrated `scenario` as the restarts run and score it: tolerances emptied,
    armed from the start, no faults."""
    base = calibration_base(scenario)
    return dataclasses.replace(base, faults=[], detection=dataclasses.replace(
        base.detection, arm_time=RESTART_ARM_TIME))


def restart_cases(scenario: Scenario, logs, restarts) -> dict:
    """{label: (case scenario, log index, component or None)}: per log a fault-free case,
    and for the first `restarts` logs one restart per component that has perturbed
    parameters. `scenario`: the calibrated one."""
    base = restart_base(scenario)
    cases = {}
    for j, log in enumerate(logs):
        cases[f"{log.source}: {HEALTHY}"] = (base, j, None)
    for j, log in enumerate(logs[:restarts]):
        for component, _ in base.vehicle().component_list:
            case = restart_case(base, component)
            if case is not None:
                cases[f"{log.source}: {component} x{FACTOR:g}"] = (case, j, component)
    return cases


def _restart_replay(scenario_yaml, log):
    """Worker: one (restarted) replay; its logs thinned for replay, its stop message."""
    from .analyze import analyze  # Drake's systems: built here, in the worker

    result = analyze(load_scenario_text(scenario_yaml, "<restart>"), log)
    try:
        return {"logs": thin_for_replay(result.logs), "error": result.error,
                "wall_time_s": round(float(result.summary["wall_time_s"]), 2)}
    finally:
        result.logs.close()


def settle_time_from_restarts(scenario: Scenario, logs, restarts, *, workers=1,
                              scheduler=None, progress=True, settle_times=None):
    """(the isolation fragment {settle_time, rel_tols, zero_floors}, or None when no
    candidate passes; the numbers for calibration.json). `scenario`: the calibrated one
    (the fragment merged in); `logs`: the healthy RecordedLogs; `restarts`: how many of
    them get restarted replays (1..len(logs)); `settle_times`: the candidates (None:
    SETTLE_TIMES, ``calibrate-isolation``'s default)."""
    settle_times = SETTLE_TIMES if settle_times is None else settle_times
    if not 1 <= restarts <= len(logs):
        raise ValueError(f"restarts must be 1..{len(logs)} (the number of logs), got "
                         f"{restarts}")
    cases = restart_cases(scenario, logs, restarts)
    base = restart_base(scenario)
    tasks = []
    for label, (case, j, component) in cases.items():
        replay = dataclasses.replace(base, initial_estimate=restart_estimate(
            base, None if component is None else case))
        tasks.append((scenario_to_yaml(replay), logs[j]))
    results = dict(zip(cases, run_tasks(_restart_replay, tasks, workers=workers,
                                        scheduler=scheduler, progress=progress,
                                        description="restarted replays")))
    stopped = {label: r["error"] for label, r in results.items() if r["error"]}
    used = {label: c for label, c in cases.items() if label not in stopped}
    scenarios = {label: c[0] for label, c in used.items()}
    replay_logs = {label: results[label]["logs"] for label in used}
    tables = {label: evaluation_deviations(scenarios[label], replay_logs[label])
              for label in used}
    numbers = {
        "restarted_logs": [log.source for log in logs[:restarts]],
        "factor": FACTOR, "arm_time_s": RESTART_ARM_TIME,
        "settle_times": list(settle_times),
        "cases": {label: {"log": logs[j].source, "component": component,
                          "perturbed": sorted(changed_parameters(case, math.inf)),
                          "evaluations": len(tables[label].times) if label in tables
                          else 0}
                  for label, (case, j, component) in cases.items()},
        "stopped": stopped,
        "wall_time_s": [r["wall_time_s"] for r in results.values()],
        "settle_time": None, "problem": None, "held_out": {}}
    if not any(case.faults for case in scenarios.values()):
        numbers["problem"] = "every restarted replay stopped early"
        return None, numbers
    try:
        chosen, held_out = choose_settle_time(base, scenarios, replay_logs, tables,
                                              settle_times)
        numbers["held_out"] = {
            f"{t:g}": {label: {"wrong": r.wrong, "decided": r.decided,
                               "named": None if math.isnan(r.named) else round(r.named, 3)}
                       for label, r in row.items()}
            for t, row in held_out.items()}
        if chosen is None:
            numbers["problem"] = (f"no settle time of {', '.join(f'{t:g}' for t in settle_times)}"
                                  " s gives the held-out restarts no wrong report")
            return None, numbers
        fragment, _ = tolerance_fragment(base, tables, chosen)
    except ValueError as e:
        numbers["problem"] = str(e)
        return None, numbers
    numbers["settle_time"] = chosen
    return fragment, numbers
