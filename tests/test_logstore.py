"""Logs streamed to disk (fdi_drake.app.logstore): the same logs as held in memory, bit for
bit; temporary files gone on success and on an interrupt; logs.npz written and read back
block by block; decimation for figures keeps the extremes."""

import os
import pickle
import tempfile
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app import logstore
from fdi_drake.app.logstore import LogStore, decimated, distinct_rows, read_npz, write_npz
from fdi_drake.app.run import simulate
from fdi_drake.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]


def short_study(duration=40.0):
    scenario = load_scenario(ROOT / "scenarios" / "paper_3dof.yaml")
    scenario.duration = duration
    scenario.isolation.period = 5.0
    return scenario


def open_files_in(folder):
    """Paths of this process's open files in `folder` (deleted or anonymous ones too)."""
    fd_dir = Path("/proc/self/fd")
    found = []
    for fd in os.listdir(fd_dir):
        try:
            target = os.readlink(fd_dir / fd)
        except OSError:
            continue
        if target.startswith(str(folder)):
            found.append(target)
    return found


def test_streamed_logs_equal_logs_kept_in_the_sinks_bit_for_bit():
    # A tiny chunk (not a multiple of the log period): the sinks are emptied 108 times.
    scenario = short_study()
    streamed = simulate(scenario, chunk=0.37, stream_logs=True)
    kept = simulate(scenario, chunk=0.37, stream_logs=False)
    assert streamed.error is None and sorted(streamed.logs) == sorted(kept.logs)
    for name in kept.logs:
        (t1, v1), (t0, v0) = streamed.logs[name], kept.logs[name]
        assert v1.shape == v0.shape and v0.shape[0] == 401  # 0, 0.1, ..., 40 s
        assert t1.tobytes() == t0.tobytes() and v1.tobytes() == v0.tobytes(), name
    assert streamed.summary["isolations"] == kept.summary["isolations"]
    # One per evaluation, 5 s ... 35 s: the sample at 40 s precedes that evaluation.
    assert [r["time"] for r in streamed.summary["isolations"]] == [5.0 * k for k in range(1, 8)]


@pytest.mark.skipif(not Path("/proc/self/fd").exists(), reason="needs /proc")
def test_temporary_files_are_removed_on_success_and_on_interrupt(tmp_path, monkeypatch):
    folder = tmp_path / "logs_tmp"
    folder.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(folder))
    seen_during_run = []

    def progress(t):
        seen_during_run.append(len(open_files_in(folder)))

    result = simulate(short_study(20.0), progress=progress)
    assert seen_during_run and min(seen_during_run) == 2 * len(result.logs)  # in use
    assert os.listdir(folder) == []  # never a name in the folder
    result.logs.close()
    assert open_files_in(folder) == []

    def interrupt(t):
        if t > 5.0:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        simulate(short_study(20.0), progress=interrupt)
    assert open_files_in(folder) == [] and os.listdir(folder) == []


def synthetic_store(rows=1000):
    rng = np.random.default_rng(3)
    store = LogStore({"a": 3, "b": 1})
    expected = {"a": (np.arange(rows) * 0.1, rng.normal(size=(rows, 3))),
                "b": (np.arange(rows) * 0.1, rng.normal(size=(rows, 1)))}
    expected["a"][1][5] = np.nan
    for name, (t, v) in expected.items():
        for start in range(0, rows, 77):  # appended in uneven pieces, as chunks are
            store.append(name, t[start:start + 77], v[start:start + 77])
    return store, expected


def test_npz_written_in_blocks_holds_what_savez_writes(tmp_path, monkeypatch):
    monkeypatch.setattr(logstore, "BLOCK_ROWS", 64)  # many blocks, one partial
    store, expected = synthetic_store()
    write_npz(tmp_path / "logs.npz", store)
    np.savez_compressed(tmp_path / "reference.npz",
                        **{k: a for name, (t, v) in expected.items()
                           for k, a in ((f"{name}_t", t), (name, v))})
    ours, reference = np.load(tmp_path / "logs.npz"), np.load(tmp_path / "reference.npz")
    assert sorted(ours.files) == sorted(reference.files) == ["a", "a_t", "b", "b_t"]
    for key in reference.files:
        assert ours[key].shape == reference[key].shape
        assert ours[key].tobytes() == reference[key].tobytes(), key
    # Read back (from either) into a store: the same arrays.
    for path in (tmp_path / "logs.npz", tmp_path / "reference.npz"):
        with read_npz(path) as back:
            for name, (t, v) in expected.items():
                assert back[name][0].tobytes() == t.tobytes()
                assert back[name][1].tobytes() == v.tobytes()


def test_a_store_pickles_as_plain_arrays():
    store, expected = synthetic_store(10)
    plain = pickle.loads(pickle.dumps(store))
    assert type(plain) is dict and type(plain["a"][1]) is np.ndarray
    assert plain["a"][1].tobytes() == expected["a"][1].tobytes()


def test_empty_signals_map_to_empty_arrays():
    store = LogStore({"a": 4})
    t, v = store["a"]
    assert t.shape == (0,) and v.shape == (0, 4)
    assert distinct_rows(store, "a")[1].shape == (0, 4)


def test_decimated_lines_keep_every_extreme_within_the_point_budget(monkeypatch):
    monkeypatch.setattr(logstore, "BLOCK_ROWS", 1000)  # buckets spread over blocks
    rng = np.random.default_rng(0)
    n = 100_003  # not a multiple of the bucket size: a partial last bucket
    t = np.arange(n) * 0.1
    values = np.cumsum(rng.normal(size=(n, 2)), axis=0)
    values[54_321, 1] = 1e3  # a spike a stride would miss
    store = LogStore({"x": 2})
    store.append("x", t, values)
    dt, dv = decimated(store, "x", max_points=2000)
    assert len(dt) == len(dv) <= 2002 and np.all(np.diff(dt) >= 0)
    assert dt[0] == t[0] and dt[-1] == t[-1]
    np.testing.assert_array_equal(dv.max(axis=0), values.max(axis=0))
    np.testing.assert_array_equal(dv.min(axis=0), values.min(axis=0))
    # Every point is a sample of the line inside its bucket's time span.
    size = -(-n // 1000)
    for j in (0, 7, len(dt) - 1):
        bucket = slice((j // 2) * size, (j // 2 + 1) * size)
        assert np.isin(dv[j], values[bucket]).all()
    # In-memory logs decimate the same way; short logs are returned whole.
    same = decimated({"x": (t, values)}, "x", max_points=2000)
    assert same[0].tobytes() == dt.tobytes() and same[1].tobytes() == dv.tobytes()
    short_t, short_v = decimated(store, "x", max_points=n)
    assert short_v.tobytes() == values.tobytes()


def test_distinct_rows_keep_the_first_row_of_each_new_time_stamp(monkeypatch):
    monkeypatch.setattr(logstore, "BLOCK_ROWS", 4)  # a run of one stamp crosses blocks
    stamps = np.array([np.nan, np.nan, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0])
    report = np.column_stack([stamps, np.arange(len(stamps))])
    t, rows = distinct_rows({"isolation": (np.arange(len(stamps)) * 0.5, report)},
                            "isolation")
    np.testing.assert_array_equal(rows[:, 0], [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(rows[:, 1], [2, 7, 9])
    np.testing.assert_array_equal(t, [1.0, 3.5, 4.5])
