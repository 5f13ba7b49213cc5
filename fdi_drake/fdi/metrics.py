"""FDI metrics of a run, from its logs, and their aggregation over Monte Carlo runs.

Plain numpy (no Drake): :func:`run_metrics` reads one run's logs (``{signal: (times,
values)}`` as in ``RunResult.logs``; ``detection``, ``fault_signals``, ``isolation``,
``theta_hat``, ``theta_nominal``, ``theta_pa``) and its scenario, and returns plain data;
:func:`aggregate` turns a list of those into the numbers of ``metrics.json``.

Definitions (``T_f`` the fault times of the scenario that fall within the run, in order):

detection onsets     ``fdi_drake.fdi.detection.detections`` (either signal).
false alarms         distinct onset times (either signal; both signals raising their
                     alarms at one sample is one false alarm) from ``detection.arm_time``
                     up to the first fault (or the end); per *armed fault-free hour*, the
                     time from arming to the first fault (or the end).
detection delay      per fault: the first onset (either signal) at or after the fault and
                     before the next one, minus the fault time; *missed* when there is
                     none within `detection_window` s.
truth of a report    the parameters whose value differs from the healthy one after the
                     faults *before* the report's time (a report made at a fault's time
                     reads the estimate from before it); several faults: the union.
correct report       decided, k = number of true parameters and the flagged set is exactly
                     the truth ("no fault" before any fault).
wrong report         a decided report from arming on that is not correct, except "no fault"
                     after a fault (a miss, as in ``fdi_drake.app.campaign``). The *wrong report
                     rate* is wrong reports per report from arming on (undecided included).
correct at the end   the last report is correct (and the run did not stop early).
isolation delay      per fault: from the fault to the first of the unbroken run of correct
                     reports that lasts to the next fault (its report at that time
                     included) or to the end; none (not isolated) if the last report there
                     is not correct.
parameter error      ``|| theta_hat/|theta_hat| - theta/|theta| ||`` at the end, with theta
                     the plant's true parameters then.
confusion            per stretch of the run (from arming to the first fault, then from each
                     fault to the next or the end): the truth against the set named by the
                     stretch's last report ("undecided" when k is None).
components           the same isolation metrics for the reports read as the model's
                     components (``fdi_drake.fdi.components``: "t5", "mass", "drag"),
                     the truth being the components the changed parameters belong to.
ROC                  per detection signal, the alarm logic of ``fdi_drake.fdi.detection``
                     (arming, hold time) replayed on the logged ``fault_signals`` for each
                     threshold of a grid (`multipliers` x the scenario's threshold): false
                     alarms (that signal's onsets) and detected yes/no per fault, as above.
                     With sensor noise the logged signal at a sample carries the noise drawn
                     at that sample while the detector compared the one drawn before it, so
                     only without noise does the 1x point reproduce the detector's onsets
                     exactly.
"""

import math
import statistics

import numpy as np

from .components import changed_components
from .detection import detections
from .faults import FaultSchedule, ParameterFault
from .isolation_report import method_settings, replay_with_components

#: Detection signals, in the order of the ``fault_signals`` columns.
SIGNALS: tuple[str, ...] = ("velocity_error", "nominal_error")
#: Threshold multiples of the ROC grid: 61 log-spaced from 0.1x to 10x, 1x exactly.
ROC_MULTIPLIERS = 10.0 ** (np.arange(-30, 31) / 30.0)
DEFAULT_DETECTION_WINDOW = 60.0  # s
NO_FAULT, UNDECIDED = "no fault", "undecided"
_HOUR = 3600.0
_ROUND = 6  # decimals kept for times (s): 100.10000000000001 - 100 -> 0.1


def _seconds(value):
    return None if value is None else round(float(value), _ROUND)


def _schedule(scenario):
    faults = [ParameterFault(time=f.time, scale=dict(f.scale), offset=dict(f.offset),
                             ramp=f.ramp) for f in scenario.faults]
    return FaultSchedule(scenario.plant_model().index, scenario.plant_theta(), faults)


def fault_times(scenario, end_time=math.inf) -> list[float]:
    """The distinct fault times before `end_time`, in order (faults at one time are one
    event)."""
    return sorted({float(f.time) for f in scenario.faults if f.time < end_time})


def changed_parameters(scenario, t) -> frozenset:
    """Names of the parameters changed by the faults that started before time t."""
    schedule = _schedule(scenario)
    started = sum(1 for f in schedule.faults if f.time < t)
    theta = schedule.theta(math.inf, num_started=started)
    names, model = scenario.plant_model().parameter_names, scenario.vehicle()
    # named as the FDI's model names them (a thruster's reverse copies change with it)
    return frozenset(fdi_name for i in np.flatnonzero(theta != schedule.theta_healthy)
                     for fdi_name in model.fault_parameters(names[i]))


def set_label(names, parameter_names) -> str:
    """"no fault", or the names in `parameter_names`' order joined by ", "; None ->
    "undecided"."""
    if names is None:
        return UNDECIDED
    ordered = [n for n in parameter_names if n in set(names)]
    return ", ".join(ordered) if ordered else NO_FAULT


def end_time(logs) -> float:
    """The last logged time (a run that stopped early ends before its duration)."""
    times = logs["detection"][0]
    return float(times[-1]) if len(times) else 0.0


# --------------------------------------------------------------------------- detection


def alarm_onsets(times, signal, thresholds, arm_time, hold_time) -> list[np.ndarray]:
    """For each threshold, the sample times of the alarm onsets that
    ``fdi_drake.fdi.detection.update_detection`` gives on `signal` sampled at `times`.

    Vectorised over samples: after arming, an exceeding sample raises the alarm unless
    the previous exceeding sample was armed (so the alarm was on) and no sample between
    the two came `hold_time` after it (which would have ended the alarm)."""
    times = np.asarray(times, dtype=float)
    signal = np.asarray(signal, dtype=float)
    armed = times >= arm_time
    out = []
    for threshold in np.atleast_1d(np.asarray(thresholds, dtype=float)):
        e = np.flatnonzero(signal > threshold)
        onset = armed[e].copy()
        if len(e) > 1:
            prev, cur = e[:-1], e[1:]
            gap = cur - 1 > prev
            ended = gap & (times[np.maximum(cur - 1, 0)] - times[prev] >= hold_time)
            onset[1:] &= ~(armed[prev] & ~ended)
        out.append(times[e[onset]])
    return out


def _first_in_window(onsets, fault, next_fault, window):
    """The first onset at or after `fault`, before `next_fault` and within `window` s."""
    onsets = np.asarray(onsets, dtype=float)
    later = onsets[(onsets >= fault) & (onsets < next_fault) & (onsets - fault <= window)]
    return float(later.min()) if len(later) else None


def _fault_free_end(faults, end):
    return min(faults[0], end) if faults else end


def roc_data(scenario, logs, *, detection_window=DEFAULT_DETECTION_WINDOW,
             multipliers=ROC_MULTIPLIERS) -> dict:
    """{signal: {"thresholds", "false_alarms" (per threshold), "detected" (per fault, per
    threshold)}} from the alarm logic replayed on the logged ``fault_signals``."""
    d = scenario.detection
    end = end_time(logs)
    faults = fault_times(scenario, end)
    stop = _fault_free_end(faults, end)
    times, values = logs["fault_signals"]
    base = (d.velocity_error_threshold, d.nominal_error_threshold)
    out = {}
    for column, name in enumerate(SIGNALS):
        thresholds = base[column] * np.asarray(multipliers, dtype=float)
        onsets = alarm_onsets(times, values[:, column], thresholds, d.arm_time, d.hold_time)
        false_alarms = [int(np.count_nonzero((o >= d.arm_time) & (o < stop))) for o in onsets]
        detected = [[_first_in_window(o, f, nxt, detection_window) is not None
                     for o in onsets]
                    for f, nxt in zip(faults, faults[1:] + [math.inf])]
        out[name] = {"multipliers": np.asarray(multipliers, dtype=float).tolist(),
                     "thresholds": thresholds.tolist(), "false_alarms": false_alarms,
                     "detected": detected}
    return out


# --------------------------------------------------------------------------- isolation


def isolation_metrics(scenario, logs, method, *, error=None) -> dict:
    """The isolation metrics (module docstring) of one method label (``exhaustive``,
    ``relative+gate``, ...), with the isolator replayed on the logs; "components": the
    same for its reports read as the model's components (``fdi_drake.fdi.components``),
    judged against the components the true changes touch."""
    model = scenario.vehicle()
    reports = replay_with_components(method_settings(scenario, method), logs, model)
    metrics = _judged(scenario, logs, [(t, r) for t, r, _ in reports], model.parameter_names,
                      lambda t: changed_parameters(scenario, t), error)
    metrics["components"] = _judged(
        scenario, logs, [(t, c) for t, _, c in reports], model.component_names,
        lambda t: changed_components(changed_parameters(scenario, t), model.component_list),
        error)
    return metrics


def _judged(scenario, logs, reports, names, truth_at, error) -> dict:
    """Isolation metrics of [(t, IsolationResult)] whose flags index `names`, against
    the set of names that `truth_at(t)` says changed."""
    arm = float(scenario.detection.arm_time)
    end = end_time(logs)
    faults = fault_times(scenario, end)
    entries = []
    for t, result in reports:
        truth = truth_at(t)
        named = (None if result.k is None else
                 frozenset(names[i] for i in np.flatnonzero(result.flags > 0)))
        correct = named is not None and result.k == len(truth) and named == truth
        after = bool(faults) and t > faults[0]
        wrong = (t >= arm and named is not None and not correct
                 and not (after and result.k == 0))
        entries.append((t, truth, named, correct, wrong))

    counted = [e for e in entries if e[0] >= arm]
    correct_at_end = bool(entries) and entries[-1][3] and error is None

    # Stretches: arming .. first fault, then each fault .. the next (inclusive) or the end.
    bounds = [(-math.inf, faults[0] if faults else math.inf)]
    bounds += list(zip(faults, faults[1:] + [math.inf]))
    per_fault, confusion = [], []
    for j, (start, stop) in enumerate(bounds):
        stretch = [e for e in counted if start < e[0] <= stop]
        if stretch:
            confusion.append({"true": set_label(stretch[-1][1], names),
                              "reported": set_label(stretch[-1][2], names)})
        if j == 0:
            continue
        first_of_run = None
        for e in reversed(stretch):
            if not e[3]:
                break
            first_of_run = e[0]
        isolated = first_of_run is not None and error is None
        per_fault.append({"time": start, "truth": set_label(
            truth_at(math.nextafter(start, math.inf)), names),
            "isolation_delay_s": _seconds(first_of_run - start) if isolated else None})
    return {
        "reports": len(counted),
        "decided_reports": sum(1 for e in counted if e[2] is not None),
        "wrong_reports": sum(1 for e in counted if e[4]),
        "first_wrong_s": _seconds(next((e[0] for e in counted if e[4]), None)),
        "correct_at_end": bool(correct_at_end),
        "last_report": set_label(entries[-1][2], names) if entries else None,
        "faults": per_fault,
        "confusion": confusion,
    }


def parameter_error(theta_hat, theta) -> float:
    """|| theta_hat/|theta_hat| - theta/|theta| || (NaN if either is zero or not finite)."""
    theta_hat, theta = np.asarray(theta_hat, float), np.asarray(theta, float)
    a, b = np.linalg.norm(theta_hat), np.linalg.norm(theta)
    if not (np.isfinite(a) and np.isfinite(b)) or a == 0 or b == 0:
        return math.nan
    return float(np.linalg.norm(theta_hat / a - theta / b))


# --------------------------------------------------------------------------- one run


def run_metrics(scenario, logs, methods=(), *, detection_window=DEFAULT_DETECTION_WINDOW,
                error=None, wall_time_s=None, multipliers=ROC_MULTIPLIERS) -> dict:
    """The metrics of one run (plain data: JSON-able lists, numbers and strings)."""
    arm = float(scenario.detection.arm_time)
    end = end_time(logs)
    faults = fault_times(scenario, end)
    stop = _fault_free_end(faults, end)
    onsets = detections(logs["detection"])
    false_alarms = sorted({o["time"] for o in onsets if arm <= o["time"] < stop})
    detection = []
    for f, nxt in zip(faults, faults[1:] + [math.inf]):
        first = _first_in_window([o["time"] for o in onsets], f, nxt, detection_window)
        signals = [o["signal"] for o in onsets if o["time"] == first]
        detection.append({"time": f, "detected": first is not None,
                          "delay_s": _seconds(None if first is None else first - f),
                          "signals": signals})
    theta_hat = logs["theta_hat"][1]
    theta = scenario.vehicle().from_plant_parameters(logs["theta_pa"][1])
    error_at_end = (parameter_error(theta_hat[-1], theta[-1]) if len(theta_hat) and len(theta)
                    else math.nan)
    return {
        "end_time_s": end,
        "error": error,
        "wall_time_s": None if wall_time_s is None else float(wall_time_s),
        "armed_fault_free_hours": max(0.0, stop - arm) / _HOUR,
        "false_alarm_times": false_alarms,
        "detection": detection,
        "parameter_error_at_end": error_at_end,
        "isolation": {m: isolation_metrics(scenario, logs, m, error=error) for m in methods},
        "roc": roc_data(scenario, logs, detection_window=detection_window,
                        multipliers=multipliers),
    }


# --------------------------------------------------------------------------- aggregate


def _stats(values):
    values = [float(v) for v in values if v is not None and math.isfinite(v)]
    if not values:
        return {"median": None, "mean": None, "max": None}
    return {"median": statistics.median(values), "mean": statistics.fmean(values),
            "max": max(values)}


def _ratio(numerator, denominator):
    return numerator / denominator if denominator else None


def confusion_matrix(entries) -> dict:
    """{"true": labels, "reported": labels, "counts": [[n]]} from {"true", "reported"}
    pairs; rows follow the true labels, columns the reported ones (first seen order,
    "no fault" first and "undecided" last)."""
    def order(labels):
        labels = list(dict.fromkeys(labels))
        head = [NO_FAULT] if NO_FAULT in labels else []
        tail = [UNDECIDED] if UNDECIDED in labels else []
        return head + [x for x in labels if x not in (NO_FAULT, UNDECIDED)] + tail

    true = order(e["true"] for e in entries)
    reported = order([*true, *(e["reported"] for e in entries)])
    counts = np.zeros((len(true), len(reported)), dtype=int)
    for e in entries:
        counts[true.index(e["true"]), reported.index(e["reported"])] += 1
    return {"true": true, "reported": reported, "counts": counts.tolist()}


def aggregate_roc(runs) -> dict:
    """Per signal: the multipliers and thresholds, false alarms per armed fault-free hour
    and the detection rate, pooled over the runs."""
    hours = sum(r["armed_fault_free_hours"] for r in runs)
    out = {}
    for name in SIGNALS:
        rocs = [r["roc"][name] for r in runs]
        false_alarms = np.sum([x["false_alarms"] for x in rocs], axis=0)
        detected = [row for x in rocs for row in x["detected"]]
        out[name] = {
            "multipliers": rocs[0]["multipliers"],
            "thresholds": rocs[0]["thresholds"],
            "false_alarms_per_hour": (false_alarms / hours).tolist() if hours else None,
            "detection_rate": (np.mean(detected, axis=0).tolist() if detected else None),
        }
    return out


def aggregate(runs, method) -> dict:
    """The metrics.json entry of one estimator and isolation method over `runs` (per-run
    metrics from :func:`run_metrics`); the ``component_`` entries are the isolation
    metrics of its reports read as the model's components."""
    runs = list(runs)
    faults = [f for r in runs for f in r["detection"]]
    isolation = [r["isolation"][method] for r in runs]
    hours = sum(r["armed_fault_free_hours"] for r in runs)
    simulated_hours = sum(r["end_time_s"] for r in runs) / _HOUR
    walls = [r["wall_time_s"] for r in runs if r["wall_time_s"] is not None]
    entry = {
        "false_alarms_per_hour": _ratio(sum(len(r["false_alarm_times"]) for r in runs),
                                        hours),
        "detection_delay_s": _stats(f["delay_s"] for f in faults if f["detected"]),
        "missed_detection_rate": _ratio(sum(not f["detected"] for f in faults), len(faults)),
        **_isolation_rates(isolation),
        "parameter_error_at_end": _stats(r["parameter_error_at_end"] for r in runs),
        "wall_time_per_simulated_hour_s": (_ratio(sum(walls), simulated_hours)
                                           if len(walls) == len(runs) else None),
        "confusion": confusion_matrix([c for i in isolation for c in i["confusion"]]),
        "roc": aggregate_roc(runs) if runs else None,
    }
    parts = [i["components"] for i in isolation]
    rates = _isolation_rates(parts)
    entry.update({
        "component_correct_at_end_rate": rates["isolation_correct_at_end_rate"],
        "component_wrong_report_rate": rates["wrong_report_rate"],
        "component_isolation_delay_s": rates["isolation_delay_s"],
        "component_confusion": confusion_matrix([c for i in parts for c in i["confusion"]]),
    })
    return entry


def _isolation_rates(isolation) -> dict:
    counted = sum(i["reports"] for i in isolation)
    return {
        "isolation_correct_at_end_rate": _ratio(sum(i["correct_at_end"] for i in isolation),
                                                len(isolation)),
        "wrong_report_rate": _ratio(sum(i["wrong_reports"] for i in isolation), counted),
        "isolation_delay_s": _stats(f["isolation_delay_s"] for i in isolation
                                    for f in i["faults"])["median"],
    }


#: The keys of an `aggregate` entry, in order.
METRIC_KEYS = ("false_alarms_per_hour", "detection_delay_s", "missed_detection_rate",
               "isolation_correct_at_end_rate", "wrong_report_rate", "isolation_delay_s",
               "parameter_error_at_end", "wall_time_per_simulated_hour_s", "confusion", "roc",
               "component_correct_at_end_rate", "component_wrong_report_rate",
               "component_isolation_delay_s", "component_confusion")

__all__ = [
    "DEFAULT_DETECTION_WINDOW",
    "METRIC_KEYS",
    "ROC_MULTIPLIERS",
    "SIGNALS",
    "aggregate",
    "aggregate_roc",
    "alarm_onsets",
    "changed_parameters",
    "confusion_matrix",
    "end_time",
    "fault_times",
    "isolation_metrics",
    "parameter_error",
    "roc_data",
    "run_metrics",
    "set_label",
]
