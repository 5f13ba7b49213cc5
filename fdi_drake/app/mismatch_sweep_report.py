"""The model-mismatch sweep's outputs (``fdi-drake sweep``): sweep.md (the table),
sweep.png (false alarms, detection delay and component correctness against each axis)
and rows.json, from the rows `mismatch_sweep.run_sweep` returns."""

import math

import numpy as np

from .calibration import CALIBRATION_SEED_BASE
from .mismatch_sweep import _LABELS, AXES
from .output import json_text, staged_folder

def _entry(result):
    """The row's aggregate for its (one) estimator and first method."""
    by_method = next(iter(result["metrics"]["results"].values()), {})
    return next(iter(by_method.values()), None)


def _fmt(value, digits=3, unit=""):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{value:.{digits}g}{unit}"


def _pct(value):
    return "-" if value is None else f"{100 * value:.0f} %"


def _mismatch(settings):
    if settings["axis"] is None:
        return "as the scenario"
    return _LABELS[settings["axis"]].format(settings["value"])


def _told_cell(settings):
    if settings["told_lag"] != "yes":
        return settings["told_lag"]
    return "yes (" + ", ".join(f"{x:g}" for x in settings["fdi_time_constant"]) + " s)"


def _divergence_cell(result):
    d = result["divergences"]
    return (f"{len(d['trial_runs'])} / {len(result['trial_runs'])} trial, "
            f"{len(d['evaluation_runs'])} / {d['evaluation_total']} evaluation")


def markdown(results, settings) -> str:
    """sweep.md: one line per row, then what failed or diverged, row by row."""
    s = settings
    lines = [
        "# Model-mismatch sweep", "",
        f"Scenario {s['scenario_file']}: one mismatch at a time from it; each row "
        f"calibrated (`calibrate --logs`, identified nominal, target "
        f"{s['false_alarms_per_hour']:g} false alarms per hour) on {s['calibration_seeds']} "
        f"healthy trial runs of its own (seeds {CALIBRATION_SEED_BASE + 1}.."
        f"{CALIBRATION_SEED_BASE + s['calibration_seeds']}), then evaluated on seeds "
        f"1..{s['seeds']} with its faults and without (estimator {s['estimator']}, "
        f"isolation {', '.join(s['methods'])}); told lag: {s['told_lag']}.", "",
        "Thresholds: velocity error / nominal error, as calibrated. False alarms: per armed "
        "fault-free hour, pooled over both fault cases. Components: the last report of "
        "each run names exactly the changed parts; wrong component reports per report "
        "from arming on. Divergences: runs that stopped with an error.", "",
        "| row | mismatch | told lag | thresholds | supported rate / h | false alarms / h | "
        "detection delay median / max | missed | components correct at end | "
        "wrong component reports | divergences |",
        "|---|---|---|---|---:|---:|---:|---:|---:|---:|---|"]
    notes = []
    for i, r in enumerate(results, 1):
        c, a = r["calibration"], _entry(r)
        if c["error"]:
            thresholds, supported = "not calibrated", "-"
            notes.append(f"- row {i} ({r['settings']['name']}): calibration failed, "
                         f"evaluated with the scenario's settings: {c['error']}")
        else:
            thresholds = (f"{c['velocity_error_threshold']:g} / "
                          f"{c['nominal_error_threshold']:g}")
            supported = _fmt(c["supported_false_alarms_per_hour"])
        for log, error in (c.get("stopped_early") or {}).items():
            notes.append(f"- row {i}: the calibration's replay of {log} stopped early: {error}")
        for d in r["divergences"]["trial_runs"]:
            notes.append(f"- row {i}: trial run seed {d['seed']} (left out): {d['error']}")
        for d in r["divergences"]["evaluation_runs"]:
            notes.append(f"- row {i}: evaluation seed {d['seed']} ({d['fault_case']}): "
                         f"{d['error']}")
        if a is None:
            cells = ["-"] * 5
        else:
            delay = a["detection_delay_s"]
            cells = [_fmt(a["false_alarms_per_hour"]),
                     f"{_fmt(delay['median'], unit=' s')} / {_fmt(delay['max'], unit=' s')}",
                     _pct(a["missed_detection_rate"]),
                     _pct(a["component_correct_at_end_rate"]),
                     _pct(a["component_wrong_report_rate"])]
        lines.append(f"| {i} | {_mismatch(r['settings'])} | {_told_cell(r['settings'])} | "
                     f"{thresholds} | {supported} | " + " | ".join(cells)
                     + f" | {_divergence_cell(r)} |")
    if notes:
        lines += ["", "## Failures and divergences", "", *notes]
    return "\n".join(lines) + "\n"


_PANELS = (("false_alarms_per_hour", "false alarms / armed h", None),
           ("detection_delay_s", "median detection delay (s)", "median"),
           ("component_correct_at_end_rate", "components correct at end", None))
_AXIS_TITLES = {"lag": "plant lag (s)", "reverse_ratio": "reverse thrust ratio",
                "current_speed": "current speed (m/s)", "noise_level": "noise level (x)"}


def figure(results, base):
    """Per swept axis (columns) the false alarms, median detection delay and component
    correctness (rows) against the axis value: a line per told-lag variant, the base row
    at its own value of each axis (`base`: ``base_values``)."""
    import matplotlib.pyplot as plt

    swept = [a for a in AXES if any(r["settings"]["axis"] == a for r in results)]
    columns = max(1, len(swept))
    fig, axes = plt.subplots(len(_PANELS), columns, figsize=(max(4.5, 3.4 * columns), 7.6),
                             squeeze=False, constrained_layout=True)
    for j, axis in enumerate(swept):
        points = [(r["settings"]["value"], r) for r in results if r["settings"]["axis"] == axis]
        if base[axis] is not None:
            points += [(base[axis], r) for r in results if r["settings"]["axis"] is None]
        present = {r["settings"]["told_lag"] for _, r in points}
        variants = [v for v in ("yes", "no") if v in present] or ["-"]
        for i, (key, label, part) in enumerate(_PANELS):
            ax = axes[i][j]
            for v, variant in enumerate(variants):
                mine = sorted((x, r) for x, r in points
                              if r["settings"]["told_lag"] in (variant, "-"))
                y = []
                for _, r in mine:
                    a = _entry(r)
                    value = None if a is None else (a[key][part] if part else a[key])
                    y.append(np.nan if value is None else value)
                ax.plot([x for x, _ in mine], y, marker="o", ms=3.5, color=f"C{v}",
                        label={"yes": "FDI told the lag", "no": "not told",
                               "-": None}[variant])
            ax.grid(alpha=0.3)
            if key.endswith("rate"):
                ax.set_ylim(-0.03, 1.03)
            if i == len(_PANELS) - 1:
                ax.set_xlabel(_AXIS_TITLES[axis])
            if j == 0:
                ax.set_ylabel(label, fontsize=9)
            if i == 0 and j == 0 and variants != ["-"]:
                ax.legend(fontsize=7)
    fig.suptitle("Mismatch sweep: one mismatch at a time,\neach row calibrated on its own "
                 "healthy runs", fontsize=10)
    return fig


def write_sweep(results, out_dir, settings, base):
    """rows.json (settings and every row), sweep.md and sweep.png, all at once
    (``output.staged_folder``)."""
    import matplotlib.pyplot as plt

    with staged_folder(out_dir) as folder:
        (folder / "rows.json").write_text(json_text({"settings": settings, "rows": results}))
        (folder / "sweep.md").write_text(markdown(results, settings))
        fig = figure(results, base)
        fig.savefig(folder / "sweep.png", dpi=150)
        plt.close(fig)
    return out_dir
