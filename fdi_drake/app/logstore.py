"""Logs on disk: a run's logged signals in bounded memory, however long the run.

A `LogStore` keeps, per signal, the sample times and the rows (float64, row-major) in
anonymous temporary files (``tempfile.TemporaryFile``: no name on Linux, so nothing is
left behind, whatever way the process ends). The simulation loop moves each
VectorLogSink's samples into it after every chunk of simulated time and clears the sink
(`drain`), so the sinks hold one chunk at most.

The store is a read-only mapping ``{signal: (times, values)}`` like the in-memory logs
(values of shape (n, width)): each lookup maps the files anew (np.memmap), so pages read
are released with the arrays. Whole-log passes (writing logs.npz, decimating for
figures) read blocks of rows instead (`row_blocks`), through ordinary reads, which keeps
their resident memory to one block.
"""

import tempfile
import zipfile
from collections.abc import Mapping

import numpy as np

_DTYPE = np.dtype("<f8")
#: Rows per block of the whole-log passes: a few MB for the widest signals.
BLOCK_ROWS = 1 << 14


class _Signal:
    """One signal's two files: times (n,) and values (n, width)."""

    def __init__(self, width, directory):
        self.width = int(width)
        self.rows = 0
        self.times = tempfile.TemporaryFile(dir=directory)
        self.values = tempfile.TemporaryFile(dir=directory)

    def append(self, times, values):
        times = np.asarray(times, dtype=_DTYPE)
        values = np.asarray(values, dtype=_DTYPE).reshape(len(times), self.width)
        times.tofile(self.times)
        values.tofile(self.values)  # tofile writes C order whatever the strides
        self.rows += len(times)

    def mapped(self):
        if self.rows == 0:  # mmap cannot map an empty file
            return np.empty(0, _DTYPE), np.empty((0, self.width), _DTYPE)
        self.times.flush()
        self.values.flush()
        return (np.memmap(self.times, dtype=_DTYPE, mode="r", shape=(self.rows,)),
                np.memmap(self.values, dtype=_DTYPE, mode="r", shape=(self.rows, self.width)))

    def read(self, start, stop):
        """Rows start:stop as fresh in-memory arrays."""
        self.times.flush()
        self.values.flush()
        count = stop - start
        self.times.seek(start * _DTYPE.itemsize)
        times = np.fromfile(self.times, dtype=_DTYPE, count=count)
        self.values.seek(start * self.width * _DTYPE.itemsize)
        values = np.fromfile(self.values, dtype=_DTYPE, count=count * self.width)
        self.times.seek(0, 2)  # back to the end, where `append` writes
        self.values.seek(0, 2)
        return times, values.reshape(count, self.width)

    def close(self):
        self.times.close()
        self.values.close()


class LogStore(Mapping):
    """``{signal: (times, values)}`` kept in temporary files; see the module docstring.

    `widths` names the signals and their widths; `directory` is where the temporary
    files go (default: tempfile's, i.e. $TMPDIR or /tmp). Close it (or use it as a
    context manager) to free the disk space at once; else its files go with it.
    """

    def __init__(self, widths, directory=None):
        self._signals = {name: _Signal(width, directory) for name, width in widths.items()}

    @classmethod
    def for_loggers(cls, loggers, directory=None):
        """A store with one signal per VectorLogSink of `loggers` ({name: sink})."""
        return cls({name: logger.get_input_port().size() for name, logger in loggers.items()},
                   directory)

    def append(self, name, times, values):
        self._signals[name].append(times, values)

    def drain(self, loggers, root_context):
        """Move every sink's samples so far into the store and clear the sink."""
        for name, logger in loggers.items():
            log = logger.FindMutableLog(root_context)
            # data() is a (width, n) view on the sink's column-major matrix: written
            # out before Clear() frees it.
            self.append(name, log.sample_times(), np.asarray(log.data()).T)
            log.Clear()

    def __getitem__(self, name):
        return self._signals[name].mapped()

    def __iter__(self):
        return iter(self._signals)

    def __len__(self):
        return len(self._signals)

    def rows(self, name):
        return self._signals[name].rows

    def width(self, name):
        return self._signals[name].width

    def blocks(self, name, rows=None):
        """(times, values) of `name` in blocks of `rows` rows, read from disk."""
        signal, rows = self._signals[name], rows or BLOCK_ROWS
        for start in range(0, signal.rows, rows):
            yield signal.read(start, min(start + rows, signal.rows))

    def close(self):
        for signal in self._signals.values():
            signal.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __reduce__(self):
        # Sent to another process (a campaign's result), a store becomes plain arrays.
        return dict, ({name: tuple(np.array(a) for a in self[name]) for name in self},)


def row_blocks(logs, name, rows=None):
    """(times, values) of logs[name] in blocks of `rows` rows: read from disk for a
    LogStore, slices of the arrays for in-memory logs."""
    if isinstance(logs, LogStore):
        yield from logs.blocks(name, rows)
        return
    times, values = logs[name]
    rows = rows or BLOCK_ROWS
    for start in range(0, len(times), rows):
        yield times[start:start + rows], values[start:start + rows]


def write_npz(path, logs):
    """logs.npz as np.savez_compressed(path, name_t=times, name=values, ...) writes it,
    streamed block by block so a long run's logs never sit in memory whole."""
    with zipfile.ZipFile(path, mode="w", compression=zipfile.ZIP_DEFLATED,
                         allowZip64=True) as archive:
        for name in logs:
            times, values = logs[name]  # for a LogStore: mapped, not read
            shapes = (times.shape, values.shape)
            del times, values
            for key, column in ((f"{name}_t", 0), (name, 1)):
                with archive.open(f"{key}.npy", mode="w", force_zip64=True) as member:
                    np.lib.format.write_array_header_1_0(member, {
                        "descr": _DTYPE.str, "fortran_order": False, "shape": shapes[column]})
                    for block in row_blocks(logs, name):
                        member.write(np.ascontiguousarray(block[column], _DTYPE).tobytes())


def read_npz(path, directory=None):
    """A recorded logs.npz (as `write_npz` or np.savez writes it) as a LogStore, copied
    across block by block: analysing a long recorded run stays in bounded memory."""
    with zipfile.ZipFile(path) as archive:
        members = {m[:-len(".npy")] for m in archive.namelist() if m.endswith(".npy")}
        names = sorted(m for m in members if f"{m}_t" in members)
        widths = {}
        for name in names:
            with archive.open(f"{name}.npy") as member:
                shape = _npy_header(member, name)[0]
            widths[name] = shape[1] if len(shape) == 2 else 1
        store = LogStore(widths, directory)
        try:
            for name in names:
                for t, v in zip(_npy_blocks(archive, f"{name}_t"), _npy_blocks(archive, name)):
                    store.append(name, t, v)
        except BaseException:
            store.close()
            raise
    return store


def _npy_header(member, key):
    """(shape, fortran_order, dtype) of an .npy stream, checked to be C-ordered float64."""
    version = np.lib.format.read_magic(member)
    read = (np.lib.format.read_array_header_1_0 if version == (1, 0)
            else np.lib.format.read_array_header_2_0)
    shape, fortran, dtype = read(member)
    if fortran or np.dtype(dtype) != _DTYPE or len(shape) not in (1, 2):
        raise ValueError(f"{key}: expected a C-ordered float64 log, got {dtype} {shape}")
    return shape, fortran, dtype


def _npy_blocks(archive, key, rows=None):
    """The rows of member `key`.npy, `rows` at a time, as (count, width) arrays."""
    with archive.open(f"{key}.npy") as member:
        shape = _npy_header(member, key)[0]
        width, rows = (shape[1] if len(shape) == 2 else 1), rows or BLOCK_ROWS
        for start in range(0, shape[0], rows):
            count = min(rows, shape[0] - start)
            data = member.read(count * width * _DTYPE.itemsize)
            yield np.frombuffer(data, dtype=_DTYPE).reshape(count, width)


def distinct_rows(logs, name):
    """(times, rows) of logs[name] where its first column, a time stamp held between
    updates (the isolator's report), takes a new finite value: one row per evaluation
    instead of one per log period, found block by block."""
    kept_t, kept_v, last = [], [], np.nan
    for times, values in row_blocks(logs, name):
        stamp = values[:, 0]
        previous = np.concatenate([[last], stamp[:-1]])
        new = np.isfinite(stamp) & (stamp != previous)
        kept_t.append(times[new])
        kept_v.append(values[new])
        if len(stamp):
            last = stamp[-1]
    width = logs[name][1].shape[1]
    return (np.concatenate(kept_t) if kept_t else np.empty(0),
            np.concatenate(kept_v) if kept_v else np.empty((0, width)))


def decimated(logs, name, max_points=20_000, transform=None):
    """(times, values) of logs[name] cut to at most about `max_points` rows for plotting,
    keeping each column's extremes: the rows go into buckets, and each bucket gives its
    minimum and maximum (in the order they occur) at its first and last time. A plotted
    line looks the same at any figure width below max_points / 2 pixels. `transform`
    maps a block of values (n, width) to what is plotted, before bucketing."""
    n = len(logs[name][0])
    transform = transform or (lambda values: values)
    if n <= max_points:
        times, values = logs[name]
        return np.array(times), np.array(transform(values))
    size = -(-n // (max_points // 2))                       # rows per bucket
    out_t, out_v = [], []
    block = size * max(1, BLOCK_ROWS // size)               # whole buckets per block
    for times, values in row_blocks(logs, name, rows=block):
        values = np.asarray(transform(values))
        full = size * (len(times) // size)  # whole buckets; a remainder only at the end
        for start, stop, b in ((0, full, size), (full, len(times), len(times) - full)):
            if stop == start:
                continue
            buckets = values[start:stop].reshape(-1, b, values.shape[1])
            low, high = buckets.argmin(axis=1), buckets.argmax(axis=1)
            v_low = np.take_along_axis(buckets, low[:, None, :], axis=1)[:, 0]
            v_high = np.take_along_axis(buckets, high[:, None, :], axis=1)[:, 0]
            low_first = low <= high
            out_v.append(np.stack([np.where(low_first, v_low, v_high),
                                   np.where(low_first, v_high, v_low)], axis=1)
                         .reshape(-1, values.shape[1]))
            bucket_t = times[start:stop].reshape(-1, b)
            out_t.append(np.stack([bucket_t[:, 0], bucket_t[:, -1]], axis=1).ravel())
    return np.concatenate(out_t), np.concatenate(out_v)
