"""Recorded logs for ``fdi-drake analyze``: measured q, v and commands xi over time.

Two formats, both named after the model's labels (``VehicleModel.q_labels`` etc.):

- CSV with a header ``t, q_<label>..., v_<label>..., xi_<label>...`` (any column order,
  extra columns ignored), one row per sample; optionally a water-track velocity (a DVL's
  velocity relative to the water) in ``vw_<v label>...``: all of them or none;
- the ``logs.npz`` of a run (``fdi-drake run``): its ``q``, ``v`` and ``xi`` signals (the
  measured ``q_measured``/``v_measured`` when the run had sensors), on their own times,
  and ``v_water`` (``v_water_measured``) when it had ``sensors.water_track``.

Every problem is a :class:`LogError` whose message is one line naming the file and what is
wrong (missing columns, times not strictly increasing, NaN, too few samples, a log of
another model), so the command can print it and exit 2 before writing anything.
"""

import csv
import gzip
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class LogError(ValueError):
    """A recorded log that cannot be analysed (one line: file, what is wrong)."""


@dataclass
class RecordedLog:
    """Samples of the measured signals: `t` (n,), `q` (n, nq), `v` (n, nv), `xi` (n, nu),
    and `v_water` (n, nv) or None: the velocity relative to the water, when measured."""
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    xi: np.ndarray
    source: str = "<log>"
    v_water: np.ndarray | None = None

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])


def column_names(model) -> list[str]:
    """The CSV header for `model`: t, then q_*, v_*, xi_* after its labels."""
    return (["t"] + [f"q_{s}" for s in model.q_labels] + [f"v_{s}" for s in model.v_labels]
            + [f"xi_{s}" for s in model.xi_labels])


def water_column_names(model) -> list[str]:
    """The optional water-track columns: vw_<v label>."""
    return [f"vw_{s}" for s in model.v_labels]


def require_water_track(log: RecordedLog, model) -> RecordedLog:
    """`log` if it has a water-track velocity (``sensors.water_track`` plays it), else a
    LogError naming the columns it lacks."""
    if log.v_water is None:
        raise LogError(f"{log.source}: sensors.water_track needs a water-track velocity, "
                       f"and the log has none (columns {', '.join(water_column_names(model))})")
    return log


def write_csv(path, model, log: RecordedLog):
    """Write `log` as CSV (``repr`` of each float64, which reads back exactly), through a
    temporary file beside `path`, so an interrupted write leaves no half-written log."""
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial")
    columns, header = [log.t, log.q, log.v, log.xi], column_names(model)
    if log.v_water is not None:
        columns.append(log.v_water)
        header = header + water_column_names(model)
    data = np.column_stack(columns)
    try:
        with open(partial, "w", newline="") as f:
            f.write(", ".join(header) + "\n")
            for row in data:
                f.write(",".join(repr(float(x)) for x in row) + "\n")
        partial.replace(path)
    finally:
        partial.unlink(missing_ok=True)


def _check(log: RecordedLog, model) -> RecordedLog:
    src = log.source
    t = log.t
    signals = [("q", log.q, model.nq), ("v", log.v, model.nv), ("xi", log.xi, model.nu)]
    if log.v_water is not None:
        signals.append(("v_water", log.v_water, model.nv))
    for name, values, width in signals:
        if values.ndim != 2 or values.shape != (len(t), width):
            raise LogError(f"{src}: {name} has shape {values.shape}, expected ({len(t)}, {width}) "
                           f"for model {model.name}")
    if len(t) < 2:
        raise LogError(f"{src}: {len(t)} sample(s); at least 2 are needed")
    for name, values in [("t", t)] + [(name, values) for name, values, _ in signals]:
        bad = ~np.isfinite(values.reshape(len(t), -1)).all(axis=1)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            when = "" if name == "t" else f" (t = {t[row]:.6g} s)"
            raise LogError(f"{src}: {name} is not finite (NaN or inf) at sample {row}{when}")
    steps = np.diff(t)
    if (steps <= 0).any():
        i = int(np.flatnonzero(steps <= 0)[0])
        what = "repeated" if steps[i] == 0 else "goes backwards"
        raise LogError(f"{src}: time {what} at sample {i + 1} (t = {t[i]:.6g} s, then "
                       f"{t[i + 1]:.6g} s); times must be strictly increasing")
    return log


def check_sampled(log: RecordedLog, period) -> RecordedLog:
    """`log` if its samples are every `period` s from its first (to 0.1 % of a period: a
    clock's rounding, not a logger's jitter), as a scenario with ``sensors.sampled``
    plays them; LogError naming the first sample that is not."""
    offsets = (log.t - log.t[0]) / period - np.arange(len(log.t))
    off = np.flatnonzero(np.abs(offsets) > 1e-3)
    if len(off):
        i = int(off[0])
        raise LogError(f"{log.source}: sample {i} is {log.t[i] - log.t[0]:.9g} s after the "
                       f"first, not {i * period:.9g} s: with sensors.sampled the log must have "
                       f"a sample every sensors.period = {period:g} s")
    return log


def open_text(path):
    """A CSV file for reading as text, gzip-compressed (``.gz``) or not."""
    path = Path(path)
    if path.suffix.lower() == ".gz":
        return gzip.open(path, "rt", newline="")
    return open(path, newline="")


def read_header(path) -> list[str]:
    """The stripped names of a CSV file's first line; LogError if it cannot be read."""
    try:
        with open_text(path) as f:
            return [h.strip() for h in next(csv.reader(f), [])]
    except (OSError, UnicodeDecodeError, EOFError) as e:
        raise LogError(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from None


def load_columns(path, header, columns) -> np.ndarray:
    """The numbers of the CSV columns at indices `columns` ((n, len(columns)) floats),
    or the one-line LogError of its first malformed line."""
    try:  # numpy's C parser: a day-long log (10^6 rows) in bounded memory
        with warnings.catch_warnings():  # no rows: _check says so, in one line
            warnings.filterwarnings("ignore", "loadtxt: input contained no data")
            data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=columns, ndmin=2,
                              dtype=float)
        widths_ok = True
    except (ValueError, EOFError, OSError):
        data, widths_ok = None, False
    if not widths_ok or not _rows_have_width(path, len(header)):
        _raise_first_bad_row(path, str(path), header, columns)
    return data


def read_csv(path, model) -> RecordedLog:
    path = Path(path)
    src = str(path)
    header = read_header(path)
    if not header:
        raise LogError(f"{src}: empty file (expected a header: {', '.join(column_names(model))})")
    duplicates = sorted({h for h in header if header.count(h) > 1})
    if duplicates:
        raise LogError(f"{src}: repeated column(s) {', '.join(duplicates)}")
    wanted = column_names(model)
    missing = [c for c in wanted if c not in header]
    if missing:
        other = _other_model(header, model)
        hint = f" (it looks like a log of model {other})" if other else ""
        shown = ", ".join(missing[:6]) + (" ..." if len(missing) > 6 else "")
        raise LogError(f"{src}: missing column(s) {shown} for model {model.name}{hint}")
    water = water_column_names(model)
    present = [c for c in water if c in header]
    if present and len(present) < len(water):
        absent = [c for c in water if c not in header]
        raise LogError(f"{src}: missing water-track column(s) {', '.join(absent)} (it has "
                       f"{', '.join(present)}: all of {', '.join(water)} or none)")
    if present:
        wanted = wanted + water
    data = load_columns(path, header, [header.index(c) for c in wanted])
    nq, nv, nu = model.nq, model.nv, model.nu
    xi_end = 1 + nq + nv + nu
    return _check(RecordedLog(data[:, 0], data[:, 1:1 + nq], data[:, 1 + nq:1 + nq + nv],
                              data[:, 1 + nq + nv:xi_end], src,
                              data[:, xi_end:] if present else None), model)


def _rows_have_width(path, width):
    """Every data line has `width` fields (np.loadtxt with usecols would not notice an
    extra one)."""
    with open_text(path) as f:
        next(f, None)
        return all(line.count(",") == width - 1 for line in f if line.strip())


def _raise_first_bad_row(path, src, header, columns):
    """The precise one-line error for the first malformed data line (slow path)."""
    with open_text(path) as f:
        reader = csv.reader(f)
        next(reader, None)
        for r, row in enumerate(reader):
            if not row:
                continue
            if len(row) != len(header):
                raise LogError(f"{src}: line {r + 2} has {len(row)} fields, the header "
                               f"{len(header)}")
            for c in columns:
                if not _is_float(row[c]):
                    raise LogError(f"{src}: line {r + 2}, column {header[c]}: "
                                   f"{row[c].strip()!r} is not a number")
    raise LogError(f"{src}: not a CSV log of numbers")


def _is_float(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def _other_model(header, model):
    """The name of an installed model (built-in or entry point) whose columns `header`
    has, if not `model`."""
    from fdi_drake.models import ModelError, get_model, model_names
    for name in model_names():
        try:
            other = get_model(name)
        except ModelError:  # a model that fails to import is no hint
            continue
        if other is not model and all(c in header for c in column_names(other)):
            return name
    return None


def read_npz(path, model) -> RecordedLog:
    """The measured signals of a run's logs.npz (the sensors' outputs when it had any)."""
    src = str(path)
    try:
        with np.load(path) as npz:
            keys = set(npz.files)
            q_key = "q_measured" if "q_measured" in keys else "q"
            v_key = "v_measured" if "v_measured" in keys else "v"
            missing = [k for k in (q_key, v_key, "xi") if k not in keys or f"{k}_t" not in keys]
            if missing:
                raise LogError(f"{src}: missing signal(s) {', '.join(missing)} "
                               "(a logs.npz written by fdi-drake run has q, v and xi)")
            t = np.array(npz["xi_t"], dtype=float)
            for k in (q_key, v_key):
                if npz[f"{k}_t"].shape != t.shape or not np.array_equal(npz[f"{k}_t"], t):
                    raise LogError(f"{src}: {k} and xi are not sampled at the same times")
            q, v, xi = (np.array(npz[k], dtype=float) for k in (q_key, v_key, "xi"))
            w_key = "v_water_measured" if "v_water_measured" in keys else "v_water"
            v_water = None
            if w_key in keys:  # a run with sensors.water_track
                if f"{w_key}_t" not in keys or not np.array_equal(npz[f"{w_key}_t"], t):
                    raise LogError(f"{src}: {w_key} and xi are not sampled at the same times")
                v_water = np.array(npz[w_key], dtype=float)
    except (OSError, ValueError) as e:
        if isinstance(e, LogError):
            raise
        raise LogError(f"{src}: not a readable .npz file ({e})") from None
    signals = [("q", q, model.nq), ("v", v, model.nv), ("xi", xi, model.nu)]
    if v_water is not None:
        signals.append(("v_water", v_water, model.nv))
    for name, values, width in signals:
        if values.ndim != 2 or values.shape[1] != width:
            raise LogError(f"{src}: {name} has {values.shape[-1] if values.ndim else 0} "
                           f"columns, model {model.name} has {width}")
    return _check(RecordedLog(t, q, v, xi, src, v_water), model)


def run_log(logs, model, source="<run>") -> RecordedLog:
    """The measured signals of a run's logs (``RunResult.logs``: ``{signal: (times,
    values)}``) as `read_npz` reads them from the run's logs.npz, copied into memory:
    what ``fdi-drake export`` would write, without the files (a campaign's trial logs)."""
    q_key = "q_measured" if "q_measured" in logs else "q"
    v_key = "v_measured" if "v_measured" in logs else "v"
    missing = [k for k in (q_key, v_key, "xi") if k not in logs]
    if missing:
        raise LogError(f"{source}: missing signal(s) {', '.join(missing)}")
    t = np.array(logs["xi"][0], dtype=float)
    for k in (q_key, v_key):
        if not np.array_equal(logs[k][0], t):
            raise LogError(f"{source}: {k} and xi are not sampled at the same times")
    q, v, xi = (np.array(logs[k][1], dtype=float) for k in (q_key, v_key, "xi"))
    w_key = "v_water_measured" if "v_water_measured" in logs else "v_water"
    v_water = None
    if w_key in logs:  # a run with sensors.water_track: its log has the water track too
        if not np.array_equal(logs[w_key][0], t):
            raise LogError(f"{source}: {w_key} and xi are not sampled at the same times")
        v_water = np.array(logs[w_key][1], dtype=float)
    return _check(RecordedLog(t, q, v, xi, source, v_water), model)


def read_log(path, model, columns=None) -> RecordedLog:
    """A CSV (gzip or not) or logs.npz log, checked against `model` (LogError otherwise);
    a CSV with its own column names read through `columns` (a scenario's ``log:``
    section, ``app.log_columns``) when it maps them."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: no such file")
    suffixes = [x.lower() for x in path.suffixes[-2:]]
    if suffixes[-1:] == [".npz"]:
        return read_npz(path, model)
    if suffixes[-1:] in ([".csv"], [".txt"]) or suffixes in ([".csv", ".gz"], [".txt", ".gz"]):
        if columns is not None and columns.mapped:
            from .log_columns import read_mapped_csv
            return read_mapped_csv(path, model, columns)
        return read_csv(path, model)
    raise LogError(f"{path}: unknown log format {''.join(path.suffixes) or path.name!r} "
                   "(expected .csv, .csv.gz or .npz)")
