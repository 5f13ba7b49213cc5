"""``fdi-drake convergence RUN_DIR``: how NS-AID's estimate converged in a run, for any
model (``fdi_drake.fdi.convergence``): the error up to scale over time and per block, when
it settles below 0.2 / 0.05 / 0.01, the worst parameters, how the changed parameters move
after each fault, and the motion's range. What a new vehicle's inputs, gains and arm time
are chosen from. Reads a run's ``logs.npz`` and ``scenario.yaml``; writes nothing.
"""

import json
import math

import numpy as np

from ..fdi.convergence import convergence, latched_deviations
from .run_folder import RunFolderError, read_run

#: the reference a run's estimate is measured against
REFERENCES = ("truth", "nominal")
_QUATERNION = ("qw", "qx", "qy", "qz")


def convergence_of_run(run_dir, against="truth", step=1.0, latch=None):
    """The report of the run in `run_dir` (a dict: `convergence`'s, plus `motion` and,
    with `latch`, `latched`), from its logs sampled every `step` s. `against`: "truth"
    (the plant's parameters, logged by a simulated run) or "nominal" (the FDI's
    nominal, the only reference a recorded log's run has). RunFolderError otherwise."""
    if against not in REFERENCES:
        raise ValueError(f"against: expected one of {', '.join(REFERENCES)}, got {against!r}")
    scenario, logs = read_run(run_dir, ("theta_hat", "q", "v"))
    with logs:
        model = scenario.vehicle()
        t, theta_hat = _sampled(logs, "theta_hat", step)
        if against == "truth":
            if "theta_pa" not in logs:
                raise RunFolderError(f"{run_dir}: no theta_pa log (a recorded log's run has "
                                     "no truth): use --against nominal")
            reference = model.from_plant_parameters(_sampled(logs, "theta_pa", step)[1])
        else:
            reference = _sampled(logs, "theta_nominal", step)[1]
        report = convergence(model.blocks, model.parameter_names, t, theta_hat, reference,
                             [f.time for f in scenario.faults])
        report["against"] = against
        report["motion"] = motion_ranges(model, _sampled(logs, "q", step)[1],
                                         _sampled(logs, "v", step)[1])
        if latch is not None:
            times, deviation = latched_deviations(t, theta_hat, latch)
            before = times < min([f.time for f in scenario.faults] or [math.inf])
            worst = (np.abs(np.nan_to_num(deviation[before], nan=0.0)).max(axis=0)
                     if before.any() else None)   # NaN: a zero entry, no relative deviation
            report["latched"] = {"latch_s": latch, "largest_before_fault": None if worst is None
                                 else _largest(model.parameter_names, worst)}
    return report


def _sampled(logs, name, step):
    """(t, values) of a logged signal on a `step` s grid (a copy: the map is closed)."""
    if name not in logs:
        raise RunFolderError(f"logs.npz: no {name} log")
    t, values = logs[name]
    if t.size == 0:
        raise RunFolderError(f"logs.npz: the {name} log is empty")
    grid = np.arange(t[0], t[-1] + 1e-9, step)
    rows = np.unique(np.minimum(np.searchsorted(t, grid), t.size - 1))
    return np.array(t[rows]), np.array(values[rows])


def motion_ranges(model, q, v) -> dict:
    """{label: [min, max]} of every q and v entry; a unit quaternion (q labels qw..qz) as
    roll, pitch and yaw in degrees (ZYX) instead of its components."""
    ranges = {}
    labels = list(model.q_labels)
    if all(name in labels for name in _QUATERNION):
        w, x, y, z = (q[:, labels.index(name)] for name in _QUATERNION)
        angles = {"roll_deg": np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
                  "pitch_deg": np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0)),
                  "yaw_deg": np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))}
        ranges.update({k: [float(np.degrees(a).min()), float(np.degrees(a).max())]
                       for k, a in angles.items()})
        labels = [n if n not in _QUATERNION else None for n in labels]
    for i, name in enumerate(labels):
        if name is not None:
            ranges[f"q_{name}"] = [float(q[:, i].min()), float(q[:, i].max())]
    for i, name in enumerate(model.v_labels):
        ranges[f"v_{name}"] = [float(v[:, i].min()), float(v[:, i].max())]
    return ranges


def _largest(names, values, count=8):
    order = np.argsort(-np.nan_to_num(values, nan=-1.0))[:count]
    return [(names[i], float(values[i])) for i in order]


def lines(report) -> list[str]:
    """The report as text lines."""
    out = [f"against the {report['against']} (errors at the best scale)"]
    for k, stretch in enumerate(report["stretches"]):
        out.append(f"stretch {k} [{stretch['start_s']:.0f}, {stretch['end_s']:.0f}] s:")
        for t, error, blocks in stretch["errors"]:
            out.append(f"  t {t:7.0f} s: error {error:.4f}; blocks " + " ".join(
                f"{name} {value:.3f}" for name, value in blocks.items()))
        out.append("  error below " + ", ".join(
            f"{level} from {_time(t)}" for level, t in stretch["below_s"].items()))
        out.append(f"  at the end: error {stretch['end_error']:.4f} (scale "
                   f"{stretch['end_scale']:.4g}); worst (estimate / scale, reference): "
                   + ", ".join(f"{n} {h:.3g} ({r:.3g})" for n, h, r in stretch["worst"]))
        for row in stretch.get("after_fault", []):
            out.append(f"  fault +{row['delay_s']:.0f} s: error to the new reference "
                       f"{row['error_new']:.4f}, to the old {row['error_old']:.4f}; "
                       + ", ".join(f"{n} {h:.3g} ({o:.3g} -> {w:.3g})"
                                   for n, h, o, w in row["changed"]))
    out.append("motion: " + ", ".join(f"{k} [{a:.3g}, {b:.3g}]"
                                      for k, (a, b) in report["motion"].items()))
    latched = report.get("latched")
    if latched and latched["largest_before_fault"]:
        out.append(f"largest |deviation| from theta_hat({latched['latch_s']:g} s) before the "
                   "first fault: " + ", ".join(
                       f"{n} {v:.3f}" for n, v in latched["largest_before_fault"]))
    return out


def _time(t):
    return "never (above at the end)" if math.isnan(t) else f"{t:.0f} s"


def as_json(report) -> str:
    return json.dumps(report, indent=2, allow_nan=True)
