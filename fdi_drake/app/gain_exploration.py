"""``fdi-drake explore-gains SCENARIO --out DIR``: NS-AID's gains by a greedy search
(``fdi.gain_search``) on runs of the scenario as it is written.

Each trial is the scenario (its inputs, faults, noise, current) with NS-AID as the
estimator and the trial's gains, run to its duration by the Drake diagram every command
runs (``app.run.simulate``), so what the search sees is what the study will. The cost
is taken at the last log before each of the scenario's faults and before the end. The
runs of a batch go to the campaign engine (``engine.run_tasks``).

Writes DIR/gains.json (the settings, every trial's gains and cost, the best gains and
the fragment ``gains: {...}``) and DIR/search.md (the trials as a table).
"""

import dataclasses
import math
import time


from ..config.scenario import load_scenario_text, scenario_to_yaml
from ..fdi import gain_search
from .engine import run_tasks
from .output import write_numbers_and_table, yaml_line

#: The steps tried on each gain (as the BlueROV2's search had them) and its rounds.
DEFAULT_FACTORS = (0.3, 3.0)
DEFAULT_ROUNDS = 3
OUTPUT_FILES = ("gains.json", "search.md")


def cost_times(scenario) -> list[float]:
    """The times the cost is taken before: each distinct fault time, then the end."""
    return sorted({f.time for f in scenario.faults if 0.0 < f.time < scenario.duration}) \
        + [float(scenario.duration)]


def check_gains(scenario, names) -> list[str]:
    """`names` (default: all of the model's gains), each one of the model's; ValueError
    (one line) otherwise."""
    known = scenario.vehicle().gain_names
    if not names:
        return list(known)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ValueError(f"{', '.join(unknown)}: not gains of {scenario.model} (its gains: "
                         f"{', '.join(known)})")
    if len(set(names)) != len(names):
        raise ValueError("each gain once")
    return list(names)


def with_gains(scenario, gains):
    """`scenario` with NS-AID as its estimator and `gains` ({name: value}) set."""
    return dataclasses.replace(
        scenario, gains=dataclasses.replace(scenario.gains, **gains),
        estimator=dataclasses.replace(scenario.estimator, method="nsaid"))


def _trial_run(scenario_yaml, ends):
    """Worker: one trial's cost, its stop message and wall time."""
    from .run import simulate_estimates  # Drake's systems: built here, in the worker

    scenario = load_scenario_text(scenario_yaml, "<gain trial>")
    start = time.perf_counter()
    *logged, error = simulate_estimates(scenario)
    return {"cost": gain_search.worst_block_error(*logged, scenario.vehicle().blocks, ends),
            "error": error, "wall_time_s": round(time.perf_counter() - start, 2)}


def explore_gains(scenario, names, *, factors=DEFAULT_FACTORS, rounds=DEFAULT_ROUNDS,
                  workers=None, scheduler=None, progress=True, report=None) -> dict:
    """The search from the scenario's gains, as the plain data gains.json holds."""
    ends = cost_times(scenario)
    trials = []

    def costs(batch):
        results = run_tasks(_trial_run, [(scenario_to_yaml(with_gains(scenario, g)), ends)
                                         for g in batch],
                            workers=None if workers is None else min(workers, len(batch)),
                            scheduler=scheduler, description="gain trials",
                            progress=progress)
        trials.extend({"gains": dict(g), **r} for g, r in zip(batch, results))
        return [r["cost"] for r in results]

    start = {name: float(getattr(scenario.gains, name))
             for name in scenario.vehicle().gain_names}
    best, best_cost, _ = gain_search.greedy_search(costs, start, names, list(factors),
                                                   rounds, report)
    found = math.isfinite(best_cost)
    return {"searched": list(names), "factors": list(factors), "rounds": rounds,
            "cost_times": ends, "start": start, "trials": trials, "best": best,
            "best_cost": best_cost,
            "fragment": {"gains": {k: float(f"{v:.6g}") for k, v in best.items()}}
            if found else None}


def fragment_line(numbers) -> str:
    """The ``gains:`` fragment as one YAML line."""
    return yaml_line(numbers["fragment"])


def table_lines(numbers) -> list[str]:
    """search.md's lines: every trial, in order, then the best."""
    names = list(numbers["start"])
    lines = ["# NS-AID gain search", "",
             "Cost: the worst per-block error after the best scale at the last log before "
             + ", ".join(f"{t:g}" for t in numbers["cost_times"]) + " s (inf: the run "
             f"stopped). Gains searched: {', '.join(numbers['searched'])}; factors "
             + ", ".join(f"{f:g}" for f in numbers["factors"]) + ".", "",
             "| trial | " + " | ".join(names) + " | cost | wall s | stopped |",
             "|---:|" + "---:|" * len(names) + "---:|---:|---|"]
    for i, t in enumerate(numbers["trials"]):
        lines.append(f"| {i} | " + " | ".join(f"{t['gains'][n]:.4g}" for n in names)
                     + f" | {t['cost']:.4g} | {t['wall_time_s']:.0f} | {t['error'] or ''} |")
    lines += ["", f"best: cost {numbers['best_cost']:.4g}; paste into the scenario: "
                  f"`{fragment_line(numbers)}`" if numbers["fragment"] else
              "best: none (every trial stopped)"]
    return lines


def write_search(out_dir, numbers):
    """DIR/gains.json and DIR/search.md, both at once."""
    write_numbers_and_table(out_dir, "gains.json", numbers, "search.md",
                            table_lines(numbers))


__all__ = ["DEFAULT_FACTORS", "DEFAULT_ROUNDS", "OUTPUT_FILES", "check_gains", "cost_times",
           "explore_gains", "fragment_line", "table_lines", "with_gains", "write_search"]
