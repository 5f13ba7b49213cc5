"""Isolability campaign: which single-parameter faults does each isolation method isolate?

For every parameter (by default those with a non-zero nominal) and every factor, one
case: the scenario with its own faults replaced by a single abrupt fault
``Fault(time=fault_time, scale={parameter: factor})``. A factor cannot move a parameter
whose plant value is 0 (an off-diagonal mass, a thruster's misalignment): given `offsets`
(D, in units of the parameter's natural scale, `VehicleModel.natural_scales`), each such parameter gets
instead, per D, ``Fault(time=fault_time, offset={parameter: D * scale})``, and the default
parameters are all of them. Each case is simulated once, in a
worker process; the isolator is then replayed on its logs with each method
(``isolation_report.replay``), so one simulation serves all methods.

Per case and method, :func:`case_metrics` records

``detected_delay_s``   first detection onset (either signal) at or after the fault, minus
                       the fault time (None: not detected);
``isolated``           some evaluation after the fault reported exactly the right set
                       (k == 1, flags > 0 exactly at the parameter);
``isolation_delay_s``  time of the first such report minus the fault time (None if not);
``final_correct``      the last report is exactly the right set;
``wrong_reports``      decided reports from ``detection.arm_time`` on (the time the detector
                       arms) that name a wrong fault: any fault before the fault time, a
                       fault set other than exactly {parameter} after it. Undecided reports
                       are never wrong, and neither is "no fault" after the fault (counted
                       apart, below). A report made at the fault time itself reads the
                       estimate from before the fault, so its truth is the empty set;
``first_wrong_s``      time of the first wrong report (None if none);
``healthy_reports_after_fault``  reports of "no fault" (k == 0) after the fault: the
                       fault not seen yet, or missed altogether;
``unexplained_reports``  reports from ``detection.arm_time`` on of a detected fault that
                       no fault set explains (neither right nor wrong);
``error``              why the simulation stopped early (the case then counts as not
                       isolated, and not finally correct), else None.

An offset case's rows have ``factor`` None and two more entries, ``offset_units`` (D) and
``offset`` (the absolute offset added); a factor case's rows have neither.

Used by ``fdi-drake isolability`` (``fdi_drake.app.cli``), and from Python::

    cases = campaign_cases(scenario, factors=(0.5,), fault_time=1200.0)
    rows = run_campaign(scenario, cases, methods=("exhaustive",), workers=4)
    write_campaign(rows, "results/isolability", scenario=scenario, cases=cases)

The cases run on the campaign engine (``fdi_drake.app.engine``: a local Dask cluster of
worker processes, an existing Dask scheduler, or serially in-process). Drake's Python
systems cannot be pickled: each task receives the base scenario as YAML text and the
case's parameter and factor, builds and simulates its own diagram, and sends back plain
data (the metrics, not the logs).

This module is the campaign (`case_metrics`, `run_campaign`) and where its names are
imported from; the cases and the checks of the settings are
``fdi_drake.app.campaign_cases``, the files written ``fdi_drake.app.campaign_outputs``.
"""

import sys
import time

import numpy as np

from ..config.scenario import Scenario, load_scenario_text, scenario_to_yaml
from ..fdi.isolation_report import method_settings, replay, scale_blocks
from .campaign_cases import (DEFAULT_FACTORS, DEFAULT_FAULT_TIME, _ROUND, CampaignError, Case,
                             campaign_cases, case_scenario, check_factors, check_fault_time,
                             check_methods, check_offsets, check_parameters, check_workers,
                             default_parameters)
from .campaign_outputs import (CSV_FIELDS, KINDS, OFFSET_FIELDS, OUTPUT_FILES,
                               figure_isolability, kind_summaries, markdown_table,
                               method_summary, write_campaign)
from .summary import detections

DEFAULT_METHODS: tuple[str, ...] = ("exhaustive", "relative+gate")  # the paper's; the new


# --------------------------------------------------------------------------- metrics


def _seconds(value):
    return None if value is None else round(float(value), _ROUND)


def case_metrics(scenario: Scenario, logs, parameter, fault_time, methods=DEFAULT_METHODS,
                 *, factor=None, offset=None, offset_units=None, error=None) -> list[dict]:
    """The metrics of one case (see the module docstring), one row per method, from the
    case's logs (``{signal: (times, values)}`` as in ``RunResult.logs``; only
    ``detection``, ``isolation``, ``theta_hat`` and ``theta_nominal`` are read).

    `scenario` supplies the isolator settings and ``detection.arm_time``; `factor` (only
    copied into the rows) defaults to the scale of `parameter` in the scenario's faults;
    `offset` and `offset_units` (D), given for an offset case, are copied into its rows.
    `error`: why the run stopped early, if it did (the case is then not isolated).
    """
    if factor is None and offset is None:
        factor = next((float(f.scale[parameter]) for f in scenario.faults
                       if parameter in f.scale), None)
    model = scenario.vehicle()
    index = model.index[parameter]
    truth_after = np.zeros(model.num_parameters, dtype=bool)
    truth_after[index] = True
    fault_time = float(fault_time)
    arm_time = float(scenario.detection.arm_time)

    onsets = [d["time"] for d in detections(logs["detection"]) if d["time"] >= fault_time]
    detected_delay = _seconds(onsets[0] - fault_time) if onsets else None

    rows = []
    for method in methods:
        settings = method_settings(scenario, method)
        reports = replay(settings, logs, model.index, scale_blocks(settings, model))
        first_right = first_wrong = None
        wrong = healthy_after = unexplained = 0
        last_right = False
        for t, result in reports:
            after = t > fault_time
            right = (result.k == 1 and after
                     and np.array_equal(result.flags > 0, truth_after))
            if right and first_right is None:
                first_right = t
            if result.status == "unexplained" and t >= arm_time:
                unexplained += 1
            elif result.k is not None and t >= arm_time:
                if after and result.k == 0:
                    healthy_after += 1      # the fault not seen (yet): a miss, not wrong
                elif not (right if after else result.k == 0):
                    wrong += 1
                    if first_wrong is None:
                        first_wrong = t
            last_right = right
        isolated = first_right is not None and error is None
        magnitude = {"factor": None if factor is None else float(factor)}
        if offset is not None:
            magnitude.update(offset_units=float(offset_units), offset=float(offset))
        rows.append({
            "parameter": parameter,
            **magnitude,
            "method": method,
            "detected_delay_s": detected_delay,
            "isolated": isolated,
            "isolation_delay_s": _seconds(first_right - fault_time) if isolated else None,
            "final_correct": bool(last_right) and error is None,
            "wrong_reports": wrong,
            "first_wrong_s": _seconds(first_wrong),
            "healthy_reports_after_fault": healthy_after,
            "unexplained_reports": unexplained,
            "error": error,
        })
    return rows



# --------------------------------------------------------------------------- running


def _run_case(scenario_yaml, parameter, factor, fault_time, methods, offset=None,
              offset_units=None):
    """Worker: simulate one case and return its metrics (plain data, picklable)."""
    from .run import simulate  # Drake's systems: built here, in the worker

    base = load_scenario_text(scenario_yaml, "<campaign scenario>")
    case = Case(parameter, None if factor is None else float(factor), float(fault_time),
                offset=offset, offset_units=offset_units)
    scenario = case_scenario(base, case)
    start = time.perf_counter()
    result = simulate(scenario)
    rows = case_metrics(scenario, result.logs, parameter, fault_time, methods,
                        factor=factor, offset=offset, offset_units=offset_units,
                        error=result.error)
    wall = round(time.perf_counter() - start, 3)
    for row in rows:
        row["wall_time_s"] = wall
    return {"rows": rows, "wall_time_s": wall, "error": result.error}


def progress_printer(stream=None):
    """A `progress` callback for run_campaign writing ``[ 5/42] a11 x0.7 done in 14.2 s``."""

    def progress(done, total, case, wall_time_s, error):
        from tqdm import tqdm

        out = stream if stream is not None else sys.stderr
        width = len(str(total))
        line = f"[{done:{width}d}/{total}] {case.label} done in {wall_time_s:.1f} s"
        if error:
            line += f" ({error})"
        tqdm.write(line, file=out)  # above a progress bar on the same stream, if any
        out.flush()

    return progress


def run_campaign(scenario: Scenario, cases, methods=DEFAULT_METHODS, workers=None,
                 progress=None, *, scheduler=None, progress_bar=False) -> list[dict]:
    """Simulate every case on the campaign engine (``fdi_drake.app.engine.run_tasks``) and
    return the metric rows, one per case and method, in the order of `cases` then
    `methods`.

    workers: number of worker processes of a local Dask cluster (default os.cpu_count();
    never more than the cases; 1 runs the cases one after another in this process).
    scheduler: the address of an existing Dask scheduler to run on instead.
    progress(done, total, case, wall_time_s, error) is called as each case finishes;
    progress_bar: a tqdm bar on stderr.
    """
    from .engine import run_tasks

    methods = check_methods(methods)
    workers = check_workers(workers)
    cases = list(cases)
    if not cases:
        return []
    text = scenario_to_yaml(scenario)
    tasks = [(text, c.parameter, c.factor, c.fault_time, methods, c.offset, c.offset_units)
             for c in cases]
    done = 0

    def on_result(i, result):
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, len(cases), cases[i], result["wall_time_s"], result["error"])

    results = run_tasks(_run_case, tasks, workers=min(workers, len(cases)),
                        scheduler=scheduler, description="isolability",
                        progress=progress_bar, on_result=on_result)
    return [row for result in results for row in result["rows"]]


__all__ = [
    "CSV_FIELDS",
    "DEFAULT_FACTORS",
    "DEFAULT_FAULT_TIME",
    "DEFAULT_METHODS",
    "OUTPUT_FILES",
    "KINDS",
    "OFFSET_FIELDS",
    "CampaignError",
    "Case",
    "campaign_cases",
    "case_metrics",
    "case_scenario",
    "check_factors",
    "check_fault_time",
    "check_methods",
    "check_offsets",
    "check_parameters",
    "check_workers",
    "default_parameters",
    "figure_isolability",
    "kind_summaries",
    "markdown_table",
    "method_summary",
    "progress_printer",
    "run_campaign",
    "write_campaign",
]
