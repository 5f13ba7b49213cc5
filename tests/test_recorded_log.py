"""Recorded logs: CSV/npz reading, the one-line errors, and the playback interpolation."""

import warnings

import numpy as np
import pytest

from fdi_drake.app.recorded_log import (
    LogError,
    RecordedLog,
    column_names,
    read_log,
    write_csv,
)
from fdi_drake.fdi.interpolation import HermiteSpline, node_slopes
from fdi_drake.models import get_model

MODEL = get_model("uuv3dof")


def sample_log(n=50, dt=0.1, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    return RecordedLog(t, rng.normal(size=(n, MODEL.nq)), rng.normal(size=(n, MODEL.nv)),
                       rng.normal(size=(n, MODEL.nu)))


def test_header_follows_the_model_labels():
    names = column_names(MODEL)
    assert names[0] == "t"
    assert len(names) == 1 + MODEL.nq + MODEL.nv + MODEL.nu
    assert names[1] == f"q_{MODEL.q_labels[0]}" and names[-1] == f"xi_{MODEL.xi_labels[-1]}"


def test_csv_round_trip_is_exact(tmp_path):
    log = sample_log()
    write_csv(tmp_path / "log.csv", MODEL, log)
    back = read_log(tmp_path / "log.csv", MODEL)
    for name in ("t", "q", "v", "xi"):
        np.testing.assert_array_equal(getattr(back, name), getattr(log, name))


def test_csv_columns_in_any_order_and_extra_columns_ignored(tmp_path):
    log = sample_log(n=5)
    names = column_names(MODEL)
    data = np.column_stack([log.t, log.q, log.v, log.xi])
    order = list(reversed(range(len(names))))
    lines = [", ".join([names[i] for i in order] + ["depth_sonar"])]
    lines += [",".join([repr(float(row[i])) for i in order] + ["7"]) for row in data]
    (tmp_path / "log.csv").write_text("\n".join(lines) + "\n")
    back = read_log(tmp_path / "log.csv", MODEL)
    np.testing.assert_array_equal(back.v, log.v)


def _csv_with(tmp_path, edit):
    log = sample_log(n=6)
    write_csv(tmp_path / "log.csv", MODEL, log)
    lines = (tmp_path / "log.csv").read_text().splitlines()
    (tmp_path / "bad.csv").write_text("\n".join(edit(lines)) + "\n")
    return tmp_path / "bad.csv"


@pytest.mark.parametrize("edit, message", [
    (lambda ls: [ls[0].replace("v_", "w_", 1)] + ls[1:], "missing column(s) v_"),
    (lambda ls: ls[:3] + [ls[2]] + ls[4:], "time repeated at sample 2"),
    (lambda ls: ls[:2] + [ls[3], ls[2]] + ls[4:], "time goes backwards at sample 2"),
    (lambda ls: ls[:2] + [ls[2].rsplit(",", 1)[0] + ",nan"] + ls[3:],
     "xi is not finite (NaN or inf) at sample 1"),
    (lambda ls: ls[:2] + [ls[2] + ",1"] + ls[3:], "line 3 has"),
    (lambda ls: ls[:2] + [ls[2].replace(",", ",abc,", 1).rsplit(",", 1)[0]] + ls[3:],
     "'abc' is not a number"),
    (lambda ls: ls[:2], "1 sample(s)"),
    (lambda ls: [], "empty file"),
])
def test_bad_csv_is_one_line_naming_the_problem(tmp_path, edit, message):
    path = _csv_with(tmp_path, edit)
    with pytest.raises(LogError) as info:
        read_log(path, MODEL)
    text = str(info.value)
    assert message in text and "\n" not in text and str(path) in text


@pytest.mark.parametrize("rows", ["", "\n\n"])
def test_header_only_csv_is_the_one_line_error_without_a_warning(tmp_path, rows):
    path = tmp_path / "header.csv"
    path.write_text(", ".join(column_names(MODEL)) + "\n" + rows)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's "input contained no data" would raise
        with pytest.raises(LogError) as info:
            read_log(path, MODEL)
    assert str(info.value) == f"{path}: 0 sample(s); at least 2 are needed"


def test_log_of_another_model_is_named(tmp_path):
    rov = get_model("bluerov2_heavy")
    n = 4
    log = RecordedLog(np.arange(n) * 0.1, np.zeros((n, rov.nq)), np.zeros((n, rov.nv)),
                      np.zeros((n, rov.nu)))
    write_csv(tmp_path / "rov.csv", rov, log)
    with pytest.raises(LogError, match="looks like a log of model bluerov2_heavy"):
        read_log(tmp_path / "rov.csv", MODEL)


def test_npz_round_trip_and_missing_signal(tmp_path):
    log = sample_log()
    np.savez(tmp_path / "logs.npz", q=log.q, q_t=log.t, v=log.v, v_t=log.t, xi=log.xi,
             xi_t=log.t)
    back = read_log(tmp_path / "logs.npz", MODEL)
    np.testing.assert_array_equal(back.q, log.q)
    np.savez(tmp_path / "partial.npz", q=log.q, q_t=log.t, xi=log.xi, xi_t=log.t)
    with pytest.raises(LogError, match="missing signal"):
        read_log(tmp_path / "partial.npz", MODEL)
    with pytest.raises(LogError, match="no such file"):
        read_log(tmp_path / "nothing.csv", MODEL)
    (tmp_path / "log.parquet").write_text("x")
    with pytest.raises(LogError, match="unknown log format"):
        read_log(tmp_path / "log.parquet", MODEL)


def test_hermite_spline_interpolates_a_sine_to_order_dt4():
    """Halving dt cuts the error about 16-fold (a linear hold would cut it 4-fold)."""
    errors = []
    for dt in (0.1, 0.05):
        ts = np.arange(0.0, 20.0 + dt / 2, dt)
        values = np.column_stack([np.sin(2.0 * ts), np.cos(0.7 * ts)])
        spline = HermiteSpline(ts, values)
        probe = np.linspace(1.0, 19.0, 777)
        approx = np.array([spline(t) for t in probe])
        exact = np.column_stack([np.sin(2.0 * probe), np.cos(0.7 * probe)])
        errors.append(np.max(np.abs(approx - exact)))
        np.testing.assert_array_equal(spline(ts[37]), values[37])  # exact at the samples
    assert errors[0] < 6e-6  # a linear hold: (omega dt)^2 / 8 = 5e-3
    assert 12.0 < errors[0] / errors[1] < 20.0


def test_vectorised_slopes_equal_the_lagrange_derivative_on_uneven_times():
    rng = np.random.default_rng(3)
    ts = np.cumsum(rng.uniform(0.05, 0.15, size=40))
    values = np.column_stack([np.sin(ts), ts ** 4])  # a quartic: 5-point slopes exact
    spline = HermiteSpline(ts, values)
    np.testing.assert_allclose(spline.slopes, node_slopes(ts, values), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(spline.slopes[:, 1], 4 * ts ** 3, rtol=1e-8)
