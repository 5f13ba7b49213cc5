"""``fdi-drake tune-baseline SCENARIO --estimator rls|ekf --values V... --seeds S... --out
DIR``: a baseline estimator's setting tuned on calibration runs (``fdi.baseline_tuning``).

The setting: RLS's ``forgetting_factor``; the EKF's random walk, ``process_noise_theta_
relative`` when the scenario sets it (> 0: relative to each parameter's size), else
``process_noise_theta``. Each run is the scenario with the estimator set to the value,
``sensors.seed = current.seed =`` the seed and, as its only fault, a component of the
model at half (its plant parameters x0.5): by default the first thruster component the
scenario's own faults leave unchanged, at the scenario's first fault time. The
scenario's own faults are never run: the setting is then chosen on data the evaluation
does not see. The runs go to the campaign engine (``engine.run_tasks``).

Writes DIR/tuning.json (the settings, every run's numbers, the criteria, the choice and
the fragment ``estimator: {method, setting}``) and DIR/tuning.md (the same as tables).
"""

import dataclasses
import math
import time


from ..config.scenario import load_scenario_text, scenario_to_yaml, with_seed
from ..fdi import baseline_tuning as tuning
from ..fdi.components import changed_components
from ..fdi.metrics import changed_parameters
from ..fdi.other_fault_calibration import thruster_components
from .calibrate_isolation import HALF, component_fault
from .calibration import CALIBRATION_SEED_BASE
from .engine import run_tasks
from .output import write_numbers_and_table, yaml_line

ESTIMATORS = ("rls", "ekf")
OUTPUT_FILES = ("tuning.json", "tuning.md")


def tuned_setting(scenario, method) -> str:
    """The estimator field tuned for `method` (module docstring)."""
    if method == "rls":
        return "forgetting_factor"
    return ("process_noise_theta_relative"
            if scenario.estimator.process_noise_theta_relative > 0.0
            else "process_noise_theta")


def check_values(method, values):
    """ValueError (one line) unless every value is a valid, distinct setting."""
    if len(set(values)) != len(values):
        raise ValueError("each value once")
    if method == "rls" and not all(0.0 < v <= 1.0 for v in values):
        raise ValueError("RLS forgetting factors must be in (0, 1]")
    if method == "ekf" and not all(math.isfinite(v) and v > 0.0 for v in values):
        raise ValueError("EKF random walks q must be finite and > 0")


def check_seeds(seeds):
    """ValueError (one line) unless the seeds are distinct calibration seeds."""
    if any(s <= CALIBRATION_SEED_BASE for s in seeds):
        raise ValueError(f"calibration seeds only ({CALIBRATION_SEED_BASE + 1} and up; "
                         f"1..{CALIBRATION_SEED_BASE} are the evaluation's)")
    if len(set(seeds)) != len(seeds):
        raise ValueError("each seed once")


def fault_time_of(scenario, fault_time=None) -> float:
    """`fault_time`, default the scenario's first fault's; ValueError unless within the
    run (so there is an estimate before and after it)."""
    if fault_time is None:
        if not scenario.faults:
            raise ValueError("the scenario has no faults to take a fault time from: give "
                             "--fault-time")
        fault_time = min(f.time for f in scenario.faults)
    if not 0.0 < fault_time < scenario.duration:
        raise ValueError(f"{fault_time:g} s is not within the scenario's "
                         f"{scenario.duration:g} s (after 0)")
    return float(fault_time)


def fault_component(scenario, component=None) -> str:
    """`component`, default the first thruster component the scenario's faults leave
    unchanged; ValueError for a component that is not the model's, that the scenario's
    faults change, or that has no non-zero nominal parameter (no ratio to follow)."""
    model = scenario.vehicle()
    touched = changed_components(changed_parameters(scenario, math.inf), model.component_list)
    if component is None:
        free = [name for name in thruster_components(model) if name not in touched]
        if not free:
            raise ValueError(f"{scenario.model} has no thruster component that the "
                             "scenario's faults leave unchanged: give --fault")
        return free[0]
    parts = dict(model.component_list)
    if component not in parts:
        raise ValueError(f"{scenario.model} has no component {component!r} (it has "
                         f"{', '.join(parts)})")
    if component in touched:
        raise ValueError(f"{component} is changed by the scenario's own faults: tune on "
                         "another component (the evaluation's fault stays unseen)")
    if not ratio_columns(scenario, component):
        raise ValueError(f"{component} has no parameter with a non-zero nominal")
    return component


def ratio_columns(scenario, component) -> list[int]:
    """The indices of `component`'s parameters with a non-zero nominal."""
    model, nominal = scenario.vehicle(), scenario.theta_nominal()
    return [model.index[p] for p in dict(model.component_list)[component]
            if nominal[model.index[p]] != 0.0]


def reference_time(scenario, fault_time) -> float:
    """Where the ratio's denominator is taken: the latched nominal's time when the
    isolator latches before the fault, else the fault time."""
    iso = scenario.isolation
    if iso.nominal == "latched" and iso.latch_time <= fault_time:
        return float(iso.latch_time)
    return float(fault_time)


def tuning_scenario(base, method, setting, value, seed, fault):
    """`base` with `fault` as its only fault, estimator `method` with `setting` at
    `value`, and `seed` for the sensor noise and the current."""
    return with_seed(dataclasses.replace(
        base, faults=[fault],
        estimator=dataclasses.replace(base.estimator, method=method, **{setting: value})),
        seed)


def _tuning_run(scenario_yaml, columns, ref_time, at):
    """Worker: one run's numbers (``fdi.baseline_tuning.run_numbers``), its stop message
    and wall time."""
    from .run import simulate_estimates  # Drake's systems: built here, in the worker

    start = time.perf_counter()
    *logged, error = simulate_estimates(load_scenario_text(scenario_yaml, "<tuning run>"))
    return {**tuning.run_numbers(*logged, columns, ref_time, at), "error": error,
            "wall_time_s": round(time.perf_counter() - start, 2)}


def run_tuning(base, method, values, seeds, *, component, fault_time, workers=None,
               scheduler=None, progress=True) -> dict:
    """Every (value, seed) run and the choice, as the plain data tuning.json holds."""
    setting = tuned_setting(base, method)
    fault = component_fault(base, component, fault_time, HALF)
    columns = ratio_columns(base, component)
    ref_time = reference_time(base, fault_time)
    at = tuning.error_times(fault_time, base.duration)
    cases = [(v, s) for v in values for s in seeds]
    tasks = [(scenario_to_yaml(tuning_scenario(base, method, setting, v, s, fault)),
              columns, ref_time, at) for v, s in cases]
    results = run_tasks(_tuning_run, tasks, workers=workers, scheduler=scheduler,
                        description=f"{method} {setting}", progress=progress)
    runs = [{"value": v, "seed": s, **r} for (v, s), r in zip(cases, results)]
    per_value = {v: [r for r in runs if r["value"] == v] for v in values}
    criteria = {v: tuning.criterion(rs) for v, rs in per_value.items()}
    offsets = {v: tuning.ratio_offset(rs) for v, rs in per_value.items()}
    best = tuning.chosen(criteria, offsets)
    names = base.vehicle().parameter_names
    return {
        "estimator": method, "setting": setting,
        "fault": {"component": component, "time": fault_time, "factor": HALF,
                  "scale": fault.scale},
        "seeds": list(seeds), "error_times": list(at), "ratio_reference_time": ref_time,
        "ratio_parameters": [names[i] for i in columns], "tie": tuning.TIE,
        "runs": runs,
        "values": [{"value": v, "criterion": criteria[v], "ratio_offset": offsets[v]}
                   for v in values],
        "chosen": best,
        "fragment": None if best is None else {"estimator": {"method": method,
                                                             setting: best}},
    }


def fragment_line(numbers) -> str:
    """The fragment to paste, one YAML line (``estimator: {method: ..., setting: ...}``)."""
    return yaml_line(numbers["fragment"])


def table_lines(numbers) -> list[str]:
    """tuning.md's lines: the runs, the criteria and the choice."""
    setting, at, c = numbers["setting"], numbers["error_times"], numbers["fault"]["component"]
    lines = [f"# {numbers['estimator']} {setting}", "",
             f"{c} at {numbers['fault']['factor']:g} at {at[0]:g} s (the only fault); "
             f"normalised parameter error at {', '.join(f'{t:g}' for t in at)} s; "
             f"{c}'s ratio (its {', '.join(numbers['ratio_parameters'])} over those at "
             f"{numbers['ratio_reference_time']:g} s, the truth's in brackets) at "
             f"{at[1]:g}, {at[2]:g} s.", "",
             f"| {setting} | seed | error {at[0]:g} s | {at[1]:g} s | {at[2]:g} s | "
             f"ratio {at[1]:g} s | {at[2]:g} s | wall s | stopped |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in numbers["runs"]:
        lines.append(f"| {r['value']:g} | {r['seed']} | "
                     + " | ".join(f"{x:.4f}" for x in r["errors"]) + " | "
                     + " | ".join(f"{x:.3f} ({y:.3f})"
                                  for x, y in zip(r["ratios"], r["true_ratios"]))
                     + f" | {r['wall_time_s']:.0f} | {r['error'] or ''} |")
    lines += ["", "Criterion: the mean over the seeds of the worst of the three errors; "
                  f"within {numbers['tie']:g} of the lowest, the ratio at {at[2]:g} s "
                  "nearest the truth's wins.", "",
              f"| {setting} | criterion | ratio off the truth's |", "|---:|---:|---:|"]
    lines += [f"| {v['value']:g} | {v['criterion']:.4f} | {v['ratio_offset']:.3f} |"
              for v in numbers["values"]]
    lines += ["", f"chosen: {setting} {numbers['chosen']:g}; paste into the scenario: "
                  f"`{fragment_line(numbers)}`" if numbers["chosen"] is not None
              else "chosen: none (every value's runs stopped or diverged)"]
    return lines


def write_tuning(out_dir, numbers):
    """DIR/tuning.json and DIR/tuning.md, both at once."""
    write_numbers_and_table(out_dir, "tuning.json", numbers, "tuning.md",
                            table_lines(numbers))


__all__ = ["ESTIMATORS", "OUTPUT_FILES", "check_seeds", "check_values", "fault_component",
           "fault_time_of", "fragment_line", "ratio_columns", "reference_time", "run_tuning",
           "table_lines", "tuned_setting", "tuning_scenario", "write_tuning"]
