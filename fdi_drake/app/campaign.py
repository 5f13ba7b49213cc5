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
"""

import csv
import dataclasses
import difflib
import io
import math
import os
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..fdi import isolation
from ..fdi.isolation_report import GATED, method_settings, replay
from .output import json_text, staged_folder
from ..config.scenario import Fault, Scenario, load_scenario_text, parameter_hint, scenario_to_yaml
from .summary import detections

DEFAULT_FACTORS: tuple[float, ...] = (0.7, 1.3)
DEFAULT_FAULT_TIME = 1200.0  # s
DEFAULT_METHODS: tuple[str, ...] = ("exhaustive", "relative+gate")  # the paper's; the new

#: Columns of isolability.csv, in order (the rows hold these and `wall_time_s`).
CSV_FIELDS = ("parameter", "factor", "method", "detected_delay_s", "isolated",
              "isolation_delay_s", "final_correct", "wrong_reports", "first_wrong_s",
              "healthy_reports_after_fault", "unexplained_reports", "error")
#: The columns of an offset case, after `factor` (only in a campaign that has such cases).
OFFSET_FIELDS = ("offset_units", "offset")
OUTPUT_FILES = ("isolability.csv", "isolability.md", "isolability.png", "campaign.json")

_ROUND = 6  # decimals kept for times (s): 100.10000000000001 - 100 -> 0.1


class CampaignError(ValueError):
    """A bad campaign setting. ``str()`` is one line, ``"<setting>: <problem>"``; the
    setting (``parameters``, ``factors``, ``fault_time``, ``methods``, ``workers``) is
    also kept as ``setting``."""

    def __init__(self, setting, problem):
        self.setting, self.problem = setting, problem
        super().__init__(" ".join(f"{setting}: {problem}".split()))


@dataclass(frozen=True)
class Case:
    """One campaign case: `parameter` multiplied by `factor` at `fault_time`, or (factor
    None) `offset` added to it, `offset_units` (D) times its natural scale."""

    parameter: str
    factor: float | None
    fault_time: float
    offset: float | None = None
    offset_units: float | None = None

    @property
    def label(self):
        if self.factor is not None:
            return f"{self.parameter} x{self.factor:g}"
        return f"{self.parameter} {self.offset:+.3g} ({self.offset_units:+g} scale)"


# --------------------------------------------------------------------------- settings


def _suggestion(word, choices):
    close = difflib.get_close_matches(str(word), list(choices), n=3, cutoff=0.6)
    return f" (did you mean {' or '.join(repr(c) for c in close)}?)" if close else ""


def _number(value, setting):
    if isinstance(value, bool):
        raise CampaignError(setting, f"expected a number, got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise CampaignError(setting, f"expected a number, got {value!r}") from None


def _unique(values):
    return tuple(dict.fromkeys(values))


def default_parameters(scenario: Scenario) -> tuple[str, ...]:
    """The parameters whose nominal value is non-zero (21 of 34 for the paper)."""
    nominal = scenario.theta_nominal()
    names = scenario.vehicle().parameter_names
    return tuple(name for name, value in zip(names, nominal) if value != 0.0)


def check_parameters(scenario: Scenario, names, allow_zero=False) -> tuple[str, ...]:
    """Known parameter names, deduplicated in order. A parameter whose true value is 0 is
    refused unless `allow_zero` (the campaign has offsets): scaling it changes nothing, so
    there would be no fault to isolate."""
    names = [names] if isinstance(names, str) else list(names)
    if not names:
        raise CampaignError("parameters", "no parameters given")
    theta, model = scenario.theta_true(), scenario.vehicle()
    for name in names:
        if name not in model.index:
            raise CampaignError("parameters", f"unknown parameter {name!r}"
                                + (_suggestion(name, model.parameter_names)
                                   or f" ({parameter_hint(model)})"))
        if theta[model.index[name]] == 0.0 and not allow_zero:
            raise CampaignError("parameters", f"{name} is 0 in the plant, so scaling it is "
                                              "no fault (offsets can move it)")
    return _unique(names)


def check_factors(factors) -> tuple[float, ...]:
    """Finite factors > 0 and != 1 (1 is no fault), deduplicated in order."""
    factors = [_number(f, "factors") for f in ([factors] if np.isscalar(factors) else factors)]
    if not factors:
        raise CampaignError("factors", "no factors given")
    for f in factors:
        if not math.isfinite(f) or f <= 0.0:
            raise CampaignError("factors", f"{f:g} is not a valid factor (must be finite "
                                           "and > 0)")
        if f == 1.0:
            raise CampaignError("factors", "1 is not a fault (the parameter is unchanged)")
    return _unique(factors)


def check_offsets(offsets) -> tuple[float, ...]:
    """Finite non-zero offsets D (in natural-scale units, either sign), deduplicated in
    order; None or empty: no offsets."""
    if offsets is None:
        return ()
    offsets = [_number(d, "offsets") for d in ([offsets] if np.isscalar(offsets) else offsets)]
    for d in offsets:
        if not math.isfinite(d):
            raise CampaignError("offsets", f"{d:g} is not a valid offset (must be finite)")
        if d == 0.0:
            raise CampaignError("offsets", "0 is not a fault (the parameter is unchanged)")
    return _unique(offsets)


def check_fault_time(scenario: Scenario, fault_time) -> float:
    """A fault time in [0, duration)."""
    t = _number(fault_time, "fault_time")
    if not math.isfinite(t) or t < 0.0:
        raise CampaignError("fault_time", f"must be finite and >= 0, got {t:g}")
    if t >= scenario.duration:
        raise CampaignError("fault_time", f"{t:g} s is not before the end of the scenario "
                                          f"(duration {scenario.duration:g} s)")
    return t


def check_methods(methods) -> tuple[str, ...]:
    """Method labels (``isolation.METHODS``, each optionally with ``+gate``), deduplicated
    in order."""
    methods = [methods] if isinstance(methods, str) else list(methods)
    if not methods:
        raise CampaignError("methods", "no methods given")
    for m in methods:
        method, gated, rest = m.partition(GATED)
        if method not in isolation.METHODS or rest:
            hint = _suggestion(method, isolation.METHODS)
            raise CampaignError("methods", f"unknown method {m!r}{hint} (one of "
                                           f"{', '.join(isolation.METHODS)}, each optionally "
                                           f"with {GATED})")
    return _unique(methods)


def check_workers(workers) -> int:
    """An integer >= 1; None means os.cpu_count()."""
    if workers is None:
        return os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)):
        try:
            as_int = int(str(workers))
        except ValueError:
            raise CampaignError("workers", f"expected an integer, got {workers!r}") from None
        workers = as_int
    if workers < 1:
        raise CampaignError("workers", f"must be >= 1, got {workers}")
    return int(workers)


def campaign_cases(scenario: Scenario, parameters=None, factors=DEFAULT_FACTORS,
                   fault_time=DEFAULT_FAULT_TIME, offsets=None) -> list[Case]:
    """The cases, parameter-major: for each parameter (default: `default_parameters`, or
    every parameter when there are `offsets`), each factor if its plant value is non-zero,
    else each offset D (the parameter + D x its `VehicleModel.natural_scales` entry). Raises
    CampaignError on a bad setting."""
    if scenario.actuator.asymmetric:  # its cases would fault the FDI's reverse copies alone
        raise CampaignError("scenario", "isolability campaigns of a scenario with "
                                        "actuator.asymmetric are not supported yet")
    offsets = check_offsets(offsets)
    model = scenario.vehicle()
    if parameters is not None:
        names = check_parameters(scenario, parameters, allow_zero=bool(offsets))
    else:
        names = model.parameter_names if offsets else default_parameters(scenario)
    factors = check_factors(factors)
    t = check_fault_time(scenario, fault_time)
    theta = scenario.theta_true()
    scales = model.natural_scales(theta)
    cases = []
    for name in names:
        i = model.index[name]
        if theta[i] != 0.0:
            cases += [Case(name, f, t) for f in factors]
            continue
        if not math.isfinite(scales[i]):
            raise CampaignError("offsets", f"{name}: no non-zero parameter in its block to "
                                           "size an offset from")
        cases += [Case(name, None, t, offset=round(d * float(scales[i]), _ROUND),
                       offset_units=d) for d in offsets]
    return cases


def case_scenario(scenario: Scenario, case: Case) -> Scenario:
    """The scenario with its faults replaced by the case's single abrupt fault."""
    if case.factor is None:
        fault = Fault(time=float(case.fault_time), offset={case.parameter: float(case.offset)})
    else:
        fault = Fault(time=float(case.fault_time), scale={case.parameter: float(case.factor)})
    name = f"{scenario.name or 'scenario'}: {case.label} at {case.fault_time:g} s"
    return dataclasses.replace(scenario, faults=[fault], name=name)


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
        reports = replay(method_settings(scenario, method), logs, model.index)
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


# --------------------------------------------------------------------------- outputs


def _has_offsets(rows):
    return any(row.get("offset_units") is not None for row in rows)


def _csv_fields(rows):
    """CSV_FIELDS, with OFFSET_FIELDS after `factor` if some case is an offset."""
    if not _has_offsets(rows):
        return CSV_FIELDS
    after = CSV_FIELDS.index("factor") + 1
    return CSV_FIELDS[:after] + OFFSET_FIELDS + CSV_FIELDS[after:]


def _csv_text(rows):
    fields = _csv_fields(rows)
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fields, extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: "" if row.get(k) is None else row[k] for k in fields})
    return buffer.getvalue()


def _methods_of(rows):
    return _unique(row["method"] for row in rows)


def _magnitude(row):
    """A case's fault size: ("x", factor) or ("+", D)."""
    return ("x", row["factor"]) if row.get("offset_units") is None else (
        "+", row["offset_units"])


def _magnitude_label(magnitude):
    kind, value = magnitude
    return f"\u00d7{value:g}" if kind == "x" else f"{value:+g} scale"


def _cases_of(rows):
    """[(parameter, magnitude)] in row order."""
    return list(_unique((row["parameter"], _magnitude(row)) for row in rows))


def _by_key(rows):
    return {(row["parameter"], _magnitude(row), row["method"]): row for row in rows}


def _fault_cell(row):
    if row.get("offset_units") is None:
        return f"{row['factor']:g}"
    return f"{row['offset']:+.3g} ({row['offset_units']:+g} scale)"


def _fmt_s(value):
    return f"{value:.4g} s"


def method_summary(rows, method) -> dict:
    """{"cases", "isolated", "median_isolation_delay_s", "with_wrong_reports",
    "final_correct", "diverged"} over the rows of one method."""
    mine = [r for r in rows if r["method"] == method]
    delays = [r["isolation_delay_s"] for r in mine if r["isolated"]]
    return {
        "cases": len(mine),
        "isolated": sum(1 for r in mine if r["isolated"]),
        "median_isolation_delay_s": statistics.median(delays) if delays else None,
        "with_wrong_reports": sum(1 for r in mine if r["wrong_reports"] > 0),
        "final_correct": sum(1 for r in mine if r["final_correct"]),
        "diverged": sum(1 for r in mine if r["error"]),
    }


def markdown_table(rows, title="Isolability", fault_time=None) -> str:
    """isolability.md: a row per parameter x factor, then a summary line per method."""
    methods = _methods_of(rows)
    table = _by_key(rows)
    any_error = any(r["error"] for r in rows)
    offsets = _has_offsets(rows)
    header = ["parameter", "fault" if offsets else "factor", "detected after"]
    for m in methods:
        header += [m, f"{m} wrong reports"]
    if any_error:
        header.append("note")
    lines = [f"# {title}", ""]
    if fault_time is not None:
        lines += [(f"Single abrupt fault at t = {fault_time:g} s: the parameter is multiplied "
                   "by the factor" + (" (a number), or, if it is 0 in the plant, the offset is "
                                      "added to it (D times its natural scale, in brackets)"
                                      if offsets else "")
                   + ". Delays are counted from the fault. Wrong reports: decided "
                   "isolator reports after arming that name a wrong fault (any before the "
                   "fault, another set than exactly the parameter after it); reports of "
                   "\"no fault\" after the fault are misses, and \"unexplained\" reports (a "
                   "detected fault that no set explains) are counted apart, neither wrong."), ""]
    lines += ["| " + " | ".join(header) + " |",
              "|" + "|".join(["---"] * 2 + ["---:"] + ["---", "---:"] * len(methods)
                             + (["---"] if any_error else [])) + "|"]
    for parameter, magnitude in _cases_of(rows):
        first = table[(parameter, magnitude, methods[0])]
        delay = first["detected_delay_s"]
        cells = [f"`{parameter}`", _fault_cell(first),
                 "not detected" if delay is None else _fmt_s(delay)]
        for m in methods:
            row = table[(parameter, magnitude, m)]
            cells.append(f"isolated after {_fmt_s(row['isolation_delay_s'])}"
                         if row["isolated"] else "missed")
            cells.append(str(row["wrong_reports"]))
        if any_error:
            cells.append(first["error"].replace("|", "/") if first["error"] else "")
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for m in methods:
        lines.append(_summary_line(f"**{m}**", method_summary(rows, m)))
        kinds = kind_summaries(rows, m)
        if len(kinds) > 1:
            for kind, summary in kinds.items():
                lines.append("  " + _summary_line(KINDS[kind], summary))
    return "\n".join(lines) + "\n"


def _summary_line(name, s):
    median = ("-" if s["median_isolation_delay_s"] is None
              else _fmt_s(s["median_isolation_delay_s"]))
    wrong = s["with_wrong_reports"]
    line = (f"- {name}: {s['isolated']}/{s['cases']} isolated, median isolation delay "
            f"{median}, {wrong} case{'' if wrong == 1 else 's'} with wrong reports, "
            f"{s['final_correct']}/{s['cases']} correct at the end")
    if s["diverged"]:
        line += f", {s['diverged']} diverged"
    return line


#: The two kinds of case in a campaign with offsets, for the summaries.
KINDS = {"scaled": "scaled (non-zero in the plant)", "offset": "offset (zero in the plant)"}


def kind_summaries(rows, method) -> dict:
    """{"scaled": method_summary of the factor cases, "offset": of the offset cases}, each
    only if there are such cases."""
    kinds = {"scaled": [r for r in rows if r.get("offset_units") is None],
             "offset": [r for r in rows if r.get("offset_units") is not None]}
    return {kind: method_summary(mine, method) for kind, mine in kinds.items()
            if any(r["method"] == method for r in mine)}


#: The most parameters in one row of the isolability figure.
_FIGURE_COLUMNS = 36


def _draw_isolability_row(ax, parameters, lines_, slots, methods, delay, state, wrong, cmap,
                          norm):
    """One row of `figure_isolability`: these parameters' columns."""
    background = np.where(state == 2, 0.86, np.where(state == 3, 0.0, 1.0))
    ax.imshow(np.dstack([background] * 3), aspect="auto", interpolation="nearest")
    if norm is not None:
        ax.imshow(np.ma.masked_invalid(delay), aspect="auto", interpolation="nearest",
                  cmap=cmap, norm=norm)
    for i, j in zip(*np.nonzero(state == 1)):
        shade = cmap(norm(delay[i, j]))
        light = 0.299 * shade[0] + 0.587 * shade[1] + 0.114 * shade[2] > 0.5
        ax.text(j, i, f"{delay[i, j]:.0f}", ha="center", va="center", fontsize=6.5,
                color="black" if light else "white")
    ii, jj = np.nonzero(wrong > 0)
    ax.scatter(jj + 0.3, ii - 0.28, marker="v", s=22, c="#d62728", edgecolors="white",
               linewidths=0.5, zorder=3)
    ax.set_xticks(range(len(parameters)), parameters, rotation=60, ha="right", fontsize=8)
    ax.set_yticks(range(len(lines_)), [" / ".join(map(_magnitude_label, slot)) + f"  {m}"
                                       for slot, m in lines_], fontsize=8)
    ax.set_xticks(np.arange(len(parameters) + 1) - 0.5, minor=True)
    ax.set_yticks(np.arange(len(lines_) + 1) - 0.5, minor=True)
    ax.grid(which="minor", color="white", lw=1.0)
    ax.tick_params(which="minor", length=0)
    for k in range(1, len(slots)):
        ax.axhline(k * len(methods) - 0.5, color="k", lw=1.2)


def figure_isolability(rows, title="Isolability of single-parameter faults"):
    """Parameters across, factor x method down; colour = isolation delay (log scale),
    grey = missed, black = the simulation diverged; a marker where wrong reports were made.
    More than _FIGURE_COLUMNS parameters wrap onto rows. With as many offsets as factors,
    the i-th factor and the i-th offset share a line (a parameter has cases of one kind
    only), so no line is half empty."""
    import matplotlib.pyplot as plt  # imported here: the workers never need it
    from matplotlib.colors import LogNorm
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    methods = _methods_of(rows)
    cases = _cases_of(rows)
    table = _by_key(rows)
    parameters = list(_unique(p for p, _ in cases))
    magnitudes = list(_unique(f for _, f in cases))
    factors = [f for f in magnitudes if f[0] == "x"]
    offsets = [f for f in magnitudes if f[0] != "x"]
    slots = (list(zip(factors, offsets)) if factors and len(factors) == len(offsets)
             else [(f,) for f in factors + offsets])
    lines_ = [(slot, m) for slot in slots for m in methods]
    delay = np.full((len(lines_), len(parameters)), np.nan)
    state = np.zeros_like(delay)  # 0 no case, 1 isolated, 2 missed, 3 diverged
    wrong = np.zeros_like(delay)
    for i, (slot, m) in enumerate(lines_):
        for j, p in enumerate(parameters):
            row = next((table[(p, f, m)] for f in slot if (p, f, m) in table), None)
            if row is None:
                continue
            wrong[i, j] = row["wrong_reports"]
            if row["error"]:
                state[i, j] = 3
            elif row["isolated"]:
                state[i, j], delay[i, j] = 1, max(row["isolation_delay_s"], 1e-3)
            else:
                state[i, j] = 2

    # At most _FIGURE_COLUMNS parameters a row, so a model with many (the BlueROV2's 85)
    # wraps onto rows of equal length sharing one colour scale, instead of one long strip.
    n_rows = -(-len(parameters) // _FIGURE_COLUMNS)
    per_row = -(-len(parameters) // n_rows)
    width = max(6.0, 0.42 * per_row + 2.8)
    height = max(3.6, 0.42 * len(lines_) + 1.9)  # room for the y label and colour bar
    fig, axes = plt.subplots(n_rows, 1, figsize=(width, height * n_rows),
                             constrained_layout=True, squeeze=False)
    axes = axes[:, 0]
    finite = delay[np.isfinite(delay)]
    cmap = plt.get_cmap("viridis")
    norm = None
    if finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        if hi <= lo * 1.5:
            lo, hi = lo / 1.5, hi * 1.5
        norm = LogNorm(vmin=lo, vmax=hi)
    for r, ax in enumerate(axes):
        columns = slice(r * per_row, min((r + 1) * per_row, len(parameters)))
        _draw_isolability_row(ax, parameters[columns], lines_, slots, methods,
                              delay[:, columns], state[:, columns], wrong[:, columns],
                              cmap, norm)
    xlabel = "faulty parameter"
    ylabel = ("fault factor" + (" or offset" if _has_offsets(rows) else "")
              + ", isolation method")
    if n_rows == 1:
        axes[0].set_xlabel(xlabel)
        axes[0].set_ylabel(ylabel)
    else:  # once for all rows
        fig.supxlabel(xlabel, fontsize=10)
        fig.supylabel(ylabel, fontsize=10)
    if norm is not None:
        bar = fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=list(axes),
                           fraction=0.04 / n_rows, pad=0.01)
        bar.set_label("isolation delay after the fault (s)")
    axes[0].set_title(title, fontsize=11, loc="left")
    handles = [Patch(facecolor="0.86", edgecolor="0.6", label="missed"),
               Line2D([], [], marker="v", ls="", color="#d62728", markeredgecolor="white",
                      label="wrong reports")]
    if (state == 3).any():
        handles.insert(1, Patch(facecolor="black", label="diverged"))
    axes[0].legend(handles=handles, loc="lower right", bbox_to_anchor=(1.0, 1.0),
                   ncol=len(handles), fontsize=8, frameon=False, borderaxespad=0.2)
    return fig


def write_campaign(rows, out_dir, *, scenario=None, cases=None, methods=None, settings=None,
                   title=None) -> Path:
    """Write isolability.csv, isolability.md, isolability.png and campaign.json.

    `settings` (a JSON-able dict) goes into campaign.json beside what is known from the
    other arguments (the scenario as YAML, the cases, the methods) and the summaries.
    """
    rows = [dict(r) for r in rows]
    if not rows:
        raise ValueError("no rows to write")
    methods = tuple(methods) if methods is not None else _methods_of(rows)
    fault_times = _unique(c.fault_time for c in cases) if cases else ()
    fault_time = fault_times[0] if len(fault_times) == 1 else None
    name = scenario.name if scenario is not None and scenario.name else None
    title = title or "Isolability of single-parameter faults" + (f" ({name})" if name else "")
    everything = dict(settings or {})
    if scenario is not None:
        everything.setdefault("scenario_name", scenario.name)
        everything.setdefault("scenario_yaml", scenario_to_yaml(scenario))
    if cases is not None:
        everything.setdefault("parameters", list(_unique(c.parameter for c in cases)))
        everything.setdefault("factors", list(_unique(c.factor for c in cases
                                                      if c.factor is not None)))
        offset_cases = [c for c in cases if c.factor is None]
        if offset_cases:
            everything.setdefault("offsets", list(_unique(c.offset_units for c in offset_cases)))
            everything.setdefault("offset_scales", {
                c.parameter: round(c.offset / c.offset_units, _ROUND) for c in offset_cases})
        everything.setdefault("fault_time", fault_time)
    everything.setdefault("methods", list(methods))
    document = {"settings": everything,
                "summary": {m: method_summary(rows, m) for m in methods},
                "rows": rows}
    if _has_offsets(rows):
        document["summary_by_kind"] = {m: kind_summaries(rows, m) for m in methods}

    import matplotlib.pyplot as plt

    with staged_folder(out_dir) as folder:
        (folder / "isolability.csv").write_text(_csv_text(rows))
        (folder / "isolability.md").write_text(
            markdown_table(rows, title=title, fault_time=fault_time))
        fig = figure_isolability(rows, title=title)
        fig.savefig(folder / "isolability.png", dpi=200)
        plt.close(fig)
        (folder / "campaign.json").write_text(json_text(document))
    return Path(out_dir)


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
    "offset_scales",
    "progress_printer",
    "run_campaign",
    "write_campaign",
]
