"""What a run found, read off its logs: detection onsets and isolation reports."""

import math

import numpy as np

from ..fdi.detection import detections
from ..fdi.isolation import UNEXPLAINED
from .logstore import distinct_rows

def _status(k):
    if k == UNEXPLAINED:
        return "unexplained"
    return "undecided" if k < 0 else "healthy" if k == 0 else "fault"


def isolations(isolation_log, parameter_names, component_log=None, component_names=None):
    """Every isolator evaluation [{"time", "k", "faulty", "status"}] from the logged
    ``report`` ([evaluation time, k, flags]), faulty named by `parameter_names`; status
    is healthy, fault, undecided or unexplained (a detected fault that no fault set
    explains); k is None for the last two. With the logged ``component_report`` (same
    layout over the model's components, `component_names`), each entry also has
    "components" (the parts named) and "component_status"."""
    parts = {} if component_log is None else {
        float(row[0]): row for row in component_log[1] if not math.isnan(row[0])}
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
        report = {
            "time": float(t),
            "k": None if k < 0 else k,
            "faulty": [parameter_names[i] for i in np.flatnonzero(flags > 0)],
            "status": _status(k),
        }
        part = parts.get(float(t))
        if part is not None:
            report["components"] = [component_names[i] for i in np.flatnonzero(part[2:] > 0)]
            report["component_status"] = _status(int(part[1]))
        reports.append(report)
    return reports


def summarize(scenario, logs, wall_time_s, error=None):
    """The content of summary.json."""
    _, theta_hat = logs["theta_hat"]
    names = scenario.vehicle().parameter_names
    summary = {
        "scenario": scenario.name,
        "model": scenario.model,
        "parameter_names": list(names),
        "nominal": logs["theta_nominal"][1][-1].tolist() if len(theta_hat) else [],
        "final_estimate": theta_hat[-1].tolist() if len(theta_hat) else [],
        "final_time": float(logs["theta_hat"][0][-1]) if len(theta_hat) else 0.0,
        "detections": detections(logs["detection"]),
        # one row per evaluation
        "isolations": isolations(distinct_rows(logs, "isolation"), names,
                                 distinct_rows(logs, "components") if "components" in logs
                                 else None, scenario.vehicle().component_names),
        "wall_time_s": round(float(wall_time_s), 3),
    }
    if error is not None:
        summary["error"] = error
    return summary
