"""The Monte Carlo's report (``fdi-drake montecarlo``'s outputs): metrics.md, the
figures, and :func:`write_montecarlo` writing them with metrics.json and runs.json, from
the document of ``montecarlo.summarize`` and the per-run metrics."""

import math
from pathlib import Path

import numpy as np

from ..fdi import metrics as mx
from .output import json_text, staged_folder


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


__all__ = ["figure_detection_delays", "figure_roc", "figure_sweep", "markdown",
           "write_montecarlo"]
