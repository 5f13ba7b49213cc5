"""What an isolability campaign writes (`write_campaign`): isolability.csv,
isolability.md (`markdown_table`, with `method_summary` and `kind_summaries` per
method), isolability.png (`figure_isolability`) and campaign.json.
"""

import csv
import io
import statistics
from pathlib import Path

import numpy as np

from ..config.scenario import scenario_to_yaml
from .campaign_cases import _ROUND, _unique
from .output import json_text, staged_folder

#: Columns of isolability.csv, in order (the rows hold these and `wall_time_s`).
CSV_FIELDS = ("parameter", "factor", "method", "detected_delay_s", "isolated",
              "isolation_delay_s", "final_correct", "wrong_reports", "first_wrong_s",
              "healthy_reports_after_fault", "unexplained_reports", "error")
#: The columns of an offset case, after `factor` (only in a campaign that has such cases).
OFFSET_FIELDS = ("offset_units", "offset")
OUTPUT_FILES = ("isolability.csv", "isolability.md", "isolability.png", "campaign.json")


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
