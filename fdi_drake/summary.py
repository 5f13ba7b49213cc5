"""What a run found, read off its logs: detection onsets and isolation reports."""

import math

import numpy as np

from .detection import DETECTION_FIELDS
from .isolation import UNEXPLAINED
from .logstore import distinct_rows
from .parameters import PARAMETER_NAMES

_SIGNALS = (("velocity_onset_time", "velocity_error"), ("nominal_onset_time", "nominal_error"))


def detections(detection_log):
    """Onsets [{"time", "signal"}] in time order from the logged ``detection`` output."""
    _, values = detection_log
    onsets = []
    for field, signal in _SIGNALS:
        column = values[:, DETECTION_FIELDS.index(field)]
        for t in np.unique(column[np.isfinite(column)]):
            onsets.append({"time": float(t), "signal": signal})
    return sorted(onsets, key=lambda d: (d["time"], d["signal"]))


def _status(k):
    if k == UNEXPLAINED:
        return "unexplained"
    return "undecided" if k < 0 else "healthy" if k == 0 else "fault"


def isolations(isolation_log):
    """Every isolator evaluation [{"time", "k", "faulty", "status"}] from the logged
    ``report`` ([evaluation time, k, flags]); status is healthy, fault, undecided or
    unexplained (a detected fault that no fault set explains); k is None for the last two."""
    _, values = isolation_log
    reports = []
    last_time = None
    for row in values:
        t = row[0]
        if math.isnan(t) or t == last_time:
            continue
        last_time = t
        k = int(row[1])
        flags = row[2:]
        reports.append({
            "time": float(t),
            "k": None if k < 0 else k,
            "faulty": [PARAMETER_NAMES[i] for i in np.flatnonzero(flags > 0)],
            "status": _status(k),
        })
    return reports


def summarize(scenario, logs, wall_time_s, error=None):
    """The content of summary.json."""
    _, theta_hat = logs["theta_hat"]
    summary = {
        "scenario": scenario.name,
        "parameter_names": list(PARAMETER_NAMES),
        "nominal": logs["theta_nominal"][1][-1].tolist() if len(theta_hat) else [],
        "final_estimate": theta_hat[-1].tolist() if len(theta_hat) else [],
        "final_time": float(logs["theta_hat"][0][-1]) if len(theta_hat) else 0.0,
        "detections": detections(logs["detection"]),
        "isolations": isolations(distinct_rows(logs, "isolation")),  # one row per evaluation
        "wall_time_s": round(float(wall_time_s), 3),
    }
    if error is not None:
        summary["error"] = error
    return summary
