"""fdi_drake.fdi.convergence (how the estimate converges, up to scale) against hand values,
and `fdi-drake convergence` on a short run."""

import json
import math

import numpy as np
import pytest

from fdi_drake.app.cli import main as cli
from fdi_drake.fdi.convergence import (block_errors, convergence, first_time_below,
                                       latched_deviations, scaled_error, worst_parameters)
from fdi_drake.models import ParameterBlock

BLOCKS = (ParameterBlock("M", 0, 2, "mass"), ParameterBlock("a", 2, 4, "thrust"))
NAMES = ("m1", "m2", "a1", "a2")
THETA = np.array([3.0, 4.0, 0.0, 12.0])             # norm 13; blocks' norms 5 and 12


def test_errors_are_up_to_scale():
    assert scaled_error(2.0 * THETA, THETA) == (0.0, 2.0)
    off = THETA + np.array([0.0, 0.0, 1.3, 0.0])    # orthogonal to theta: the scale stays 1
    error, s = scaled_error(2.0 * off, THETA)
    assert s == pytest.approx(2.0) and error == pytest.approx(0.1)
    blocks = block_errors(2.0 * off, THETA, BLOCKS)
    assert blocks == pytest.approx({"M": 0.0, "a": 1.3 / 12.0})
    assert worst_parameters(BLOCKS, NAMES, 2.0 * off, THETA, count=1) == [
        ("a1", pytest.approx(1.3), 0.0)]
    assert "a" not in block_errors(THETA, np.array([3.0, 4.0, 0.0, 0.0]), BLOCKS)


def test_first_time_below_is_where_the_error_stays_below():
    t = np.arange(6.0)
    assert first_time_below(t, [0.5, 0.1, 0.3, 0.1, 0.05, 0.01], 0.2) == 3.0
    assert first_time_below(t, [0.1] * 6, 0.2) == 0.0
    assert math.isnan(first_time_below(t, [0.1] * 5 + [0.3], 0.2))


def test_stretches_between_faults_and_the_fault_response():
    """theta_hat = 2 (theta(t) + e^(-t / 10) d), d orthogonal to theta, |d| = 1.3: the
    error is 0.1 e^(-t / 10), below 0.05 from 10 ln 2 s; at 50 s a2 halves, and the
    estimate follows it at once (its error to the new truth stays below the old one)."""
    t = np.arange(0.0, 100.0, 0.5)
    truth = np.tile(THETA, (t.size, 1))
    truth[t > 50.0, 3] = 6.0                         # logged after the fault's own sample
    d = np.array([0.0, 0.0, 1.3, 0.0])
    theta_hat = 2.0 * (truth + np.exp(-t / 10.0)[:, None] * d)
    report = convergence(BLOCKS, NAMES, t, theta_hat, truth, [50.0])["stretches"]
    assert [(s["start_s"], s["end_s"]) for s in report] == [(0.0, 50.0), (50.0, 99.5)]
    first = report[0]
    assert first["below_s"]["0.05"] == pytest.approx(10 * math.log(2), abs=0.5)
    assert first["end_error"] == pytest.approx(0.1 * math.exp(-49.5 / 10), rel=1e-6)
    assert first["end_scale"] == pytest.approx(2.0) and "after_fault" not in first
    after = report[1]["after_fault"]
    assert [row["delay_s"] for row in after] == [0.0, 100.0, 200.0, 400.0, 800.0, 1600.0]
    name, estimate, old, new = after[1]["changed"][0]
    assert (name, old, new) == ("a2", 12.0, 6.0) and estimate == pytest.approx(6.0, rel=1e-3)
    assert after[1]["error_new"] < after[1]["error_old"]
    # against a fixed reference (a nominal) nothing changes at the fault: no response part
    fixed = convergence(BLOCKS, NAMES, t, theta_hat, np.tile(THETA, (t.size, 1)), [50.0])
    assert "after_fault" not in fixed["stretches"][1]


def test_latched_deviations_at_the_median_scale():
    t = np.array([0.0, 1.0, 2.0])
    theta_hat = np.array([THETA, 2.0 * THETA, 2.0 * THETA * np.array([1, 1, 1, 1.1])])
    times, deviation = latched_deviations(t, theta_hat, 1.0)
    np.testing.assert_array_equal(times, [1.0, 2.0])
    assert np.isnan(deviation[:, 2]).all()          # a zero entry has no relative deviation
    np.testing.assert_allclose(deviation[1, [0, 1, 3]], [0.0, 0.0, 0.1], atol=1e-12)


SCENARIO = """duration: 400.0
faults:
  - {time: 200.0, scale: {a11: 0.5, a31: 0.5}}
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("convergence")
    (folder / "s.yaml").write_text(SCENARIO)
    assert cli(["run", str(folder / "s.yaml"), "--out", str(folder / "run"), "--quiet"]) == 0
    return folder / "run"


def report(capsys, *args):
    capsys.readouterr()
    assert cli(["convergence", *map(str, args)]) == 0
    return capsys.readouterr().out


def test_the_command_on_a_run(run, capsys):
    document = json.loads(report(capsys, run, "--json", "--latch", "100"))
    stretches = document["stretches"]
    assert [s["start_s"] for s in stretches] == [0.0, 200.0]
    changed = {name: (old, new) for name, _, old, new in
               stretches[1]["after_fault"][0]["changed"]}
    assert changed == {"a11": (5.0, 2.5), "a31": (5.0, 2.5)}
    assert set(document["motion"]) == {"q_x", "q_z", "q_pitch", "v_surge", "v_heave",
                                       "v_pitch_rate"}
    assert document["latched"]["latch_s"] == 100.0
    text = report(capsys, run)
    assert text.startswith("against the truth") and "fault +100 s" in text
    nominal = report(capsys, run, "--against", "nominal")
    assert "against the nominal" in nominal and "fault +" not in nominal


def one_line_error(capsys, args, expected):
    capsys.readouterr()
    assert cli(["convergence", *map(str, args)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert expected in captured.err, captured.err


def test_bad_input_is_one_line(run, tmp_path, capsys):
    one_line_error(capsys, [tmp_path], "logs.npz: not found")
    one_line_error(capsys, [run, "--latch", "-1"], "--latch: expected a time in seconds >= 0")
    (tmp_path / "scenario.yaml").write_text("duration: 10.0\n")
    arrays = {f"{name}{suffix}": np.zeros((2, 3)) if not suffix else np.zeros(2)
              for name in ("theta_hat", "q", "v") for suffix in ("", "_t")}
    np.savez(tmp_path / "logs.npz", **arrays)        # a recorded log's run: no truth
    one_line_error(capsys, [tmp_path], "no theta_pa log (a recorded log's run has no truth)")


def test_a_quaternion_is_read_as_roll_pitch_yaw():
    from types import SimpleNamespace

    from fdi_drake.app.convergence_report import motion_ranges

    model = SimpleNamespace(q_labels=("z", "qw", "qx", "qy", "qz"), v_labels=("w",))
    half = math.radians(15.0)
    q = np.array([[1.0, 1.0, 0.0, 0.0, 0.0],                              # level
                  [2.0, math.cos(half), math.sin(half), 0.0, 0.0],       # roll 30 deg
                  [3.0, math.cos(half), 0.0, -math.sin(half), 0.0]])     # pitch -30 deg
    ranges = motion_ranges(model, q, np.array([[0.1], [-0.2], [0.0]]))
    assert ranges["roll_deg"] == pytest.approx([0.0, 30.0])
    assert ranges["pitch_deg"] == pytest.approx([-30.0, 0.0])
    assert ranges["yaw_deg"] == pytest.approx([0.0, 0.0])
    assert ranges["q_z"] == [1.0, 3.0] and ranges["v_w"] == [-0.2, 0.1]
    assert not any(key.startswith("q_q") for key in ranges)
