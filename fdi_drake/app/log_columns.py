"""A vehicle's own CSV log read through a scenario's ``log:`` section (``LogColumns``).

A logger names its columns its own way (``t, x, y, z, phi, theta, psi, u, v, w, ...``),
in its own order and units, with the attitude as ZYX Euler angles, often gzip-compressed.
The section names the columns of the model's q (or of a position and Euler angles, which
the model turns into its q: ``VehicleModel.configuration_from_pose``), v, an optional
water track, xi and time, and each column's unit (``LOG_UNITS``: degrees and deg/s to
rad, rev/s to rpm, ms to s). Euler angles are unwrapped (a yaw of 179 deg then -179 deg
is 181 deg), so the playback's spline never sweeps through the circle between two
samples. Sample times need not be regular: between samples the playback's cubic Hermite
spline interpolates (``systems.log_playback``); only ``sensors.sampled`` asks for a fixed
period. Every problem is a one-line ``LogError`` naming the file and the column.
"""

import numpy as np

from ..config.sections import LOG_UNITS
from .recorded_log import LogError, RecordedLog, _check, load_columns, read_header


def wanted_columns(columns) -> list[tuple[str, list[str]]]:
    """The section's (field, column names) in the order they are read."""
    fields = [("time", [columns.time])]
    fields += [("q", columns.q)] if columns.q else [("position", columns.position),
                                                   ("euler", columns.euler)]
    fields += [("v", columns.v), ("xi", columns.xi)]
    if columns.water_track:
        fields.append(("water_track", columns.water_track))
    return fields


def read_mapped_csv(path, model, columns) -> RecordedLog:
    """The RecordedLog of a CSV (``.csv`` or ``.csv.gz``) whose columns `columns` maps."""
    src = str(path)
    header = read_header(path)
    if not header:
        raise LogError(f"{src}: empty file (expected a header with the columns log: names)")
    fields = wanted_columns(columns)
    for field, names in fields:
        missing = [name for name in names if name not in header]
        if missing:
            raise LogError(f"{src}: no column {', '.join(missing)} (log.{field}); the file "
                           f"has {', '.join(header)}")
    names = [name for _, group in fields for name in group]
    repeated = sorted({h for h in header if header.count(h) > 1} & set(names))
    if repeated:
        raise LogError(f"{src}: repeated column(s) {', '.join(repeated)}")
    data = load_columns(path, header, [header.index(name) for name in names])
    scale = np.array([LOG_UNITS[columns.units.get(name, "")] for name in names])
    data = data * scale
    groups, start = {}, 0
    for field, group in fields:
        groups[field] = data[:, start:start + len(group)]
        start += len(group)
    if columns.q:
        q = groups["q"]
    else:
        euler = np.unwrap(groups["euler"], axis=0) if len(data) else groups["euler"]
        q = model.configuration_from_pose(groups["position"], euler)
        if q is None:
            raise LogError(f"{src}: model {model.name} does not say how a position and "
                           "Euler angles make its q: name its q columns in log.q")
    v, v_water = groups["v"], groups.get("water_track")
    if v_water is not None and v_water.shape[1] < model.nv:  # a 6-DOF's linear part
        v_water = np.column_stack([v_water, v[:, v_water.shape[1]:]])
    return _check(RecordedLog(groups["time"][:, 0], np.asarray(q, float), v, groups["xi"],
                              src, v_water), model)
