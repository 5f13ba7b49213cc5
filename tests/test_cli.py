"""The command line: runs, outputs, and one-line errors for a user's mistakes."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.cli import main
from fdi_drake.figures import FIGURES
from fdi_drake.parameters import PARAMETER_NAMES

ROOT = Path(__file__).resolve().parents[1]


def cli(*args, cwd=None):
    """Run the console entry point in a fresh interpreter, as a user would."""
    return subprocess.run([sys.executable, "-m", "fdi_drake.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd or ROOT)


def write(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_short_run_writes_every_output(tmp_path):
    scenario = write(tmp_path, "duration: 30\nisolation: {period: 10}\n"
                               "faults: [{time: 12.5, scale: {a11: 0.5}}]\n")
    out = tmp_path / "out"
    result = cli("run", scenario, "--out", out)
    assert result.returncode == 0, result.stderr
    assert "t =" in result.stderr  # progress
    summary = json.loads((out / "summary.json").read_text())
    assert summary["parameter_names"] == list(PARAMETER_NAMES)
    assert len(summary["nominal"]) == len(summary["final_estimate"]) == 34
    assert [r["time"] for r in summary["isolations"]] == [10.0, 20.0]
    assert all(set(r) == {"time", "k", "faulty", "status"} for r in summary["isolations"])
    # Still converging at 10 s: undecided, written as JSON null (issue 3).
    assert summary["isolations"][0] == {"time": 10.0, "k": None, "faulty": [],
                                        "status": "undecided"}
    assert '"k": null' in (out / "summary.json").read_text()
    assert summary["wall_time_s"] > 0
    logs = np.load(out / "logs.npz")
    for name in ("q", "v", "vhat", "theta_hat", "theta_pa", "dv", "dv_nominal",
                 "fault_signals", "detection", "isolation"):
        assert logs[name].shape[0] == logs[name + "_t"].shape[0] > 250
    a11 = PARAMETER_NAMES.index("a11")
    t, theta = logs["theta_pa_t"], logs["theta_pa"]
    assert np.all(theta[t < 12.5, a11] == 5.0) and np.all(theta[t > 12.5, a11] == 2.5)
    for figure in FIGURES:
        assert (out / figure).stat().st_size > 10_000
    assert "digraph" in (out / "diagram.dot").read_text()
    assert (out / "scenario.yaml").exists()


def test_quiet_run_prints_nothing(tmp_path):
    result = cli("run", write(tmp_path, "duration: 2\n"), "--out", tmp_path / "o", "--quiet")
    assert result.returncode == 0 and result.stderr == ""


BAD_SCENARIOS = [
    ("faults: [{time: 5, scale: {a44: 0.5}}]\n", "faults[0].scale", "a44"),
    ("durration: 5\n", "durration", "duration"),
    ("duration: -5\n", "duration", ">"),
    ("faults: [{time: -1, scale: {a11: 0.5}}]\n", "faults[0].time", ">= 0"),
    ("gains: {alpha: .nan}\n", "gains.alpha", "finite"),
    ("duration: abc\n", "duration", "number"),
    ("duration: [1, 2\n", "invalid YAML", ""),
]


@pytest.mark.parametrize("text, field, detail", BAD_SCENARIOS)
def test_bad_scenario_is_one_line_exit_2_nothing_written(tmp_path, text, field, detail):
    out = tmp_path / "out"
    result = cli("run", write(tmp_path, text), "--out", out)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert field in lines[0] and detail in lines[0]
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_missing_file_and_bad_out(tmp_path):
    result = cli("run", tmp_path / "nope.yaml", "--out", tmp_path / "o")
    assert result.returncode == 2 and "nope.yaml" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    blocker = write(tmp_path, "x", name="file")
    result = cli("run", write(tmp_path, "duration: 1\n"), "--out", blocker)
    assert result.returncode == 2 and "--out" in result.stderr
    assert blocker.read_text() == "x"


def test_diverging_run_stops_with_a_clear_error_and_keeps_its_logs(tmp_path):
    # Mass estimates far too small: NS-AID blows up after about 40 s.
    scenario = write(tmp_path, "duration: 60\n"
                               "initial_estimate: {m11: 0.2, m22: 0.2, m33: 0.2}\n")
    out = tmp_path / "out"
    result = cli("run", scenario, "--out", out, "--quiet")
    assert result.returncode == 1
    assert "Traceback" not in result.stderr
    assert "simulation stopped at t =" in result.stderr.strip().splitlines()[-1]
    summary = json.loads((out / "summary.json").read_text())
    assert "simulation stopped" in summary["error"]
    assert 0 < summary["final_time"] < 60
    assert np.load(out / "logs.npz")["theta_hat_t"][-1] == summary["final_time"]


def test_singular_initial_mass_estimate_is_reported(tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["run", str(write(tmp_path, "duration: 5\ninitial_estimate: {m12: 1.0}\n")),
                 "--out", str(out), "--quiet"])
    assert code == 1
    assert "mass matrix is singular" in capsys.readouterr().err
    assert (out / "summary.json").exists()


def test_diagram_command_writes_dot_and_svg(tmp_path):
    result = cli("diagram", "--out", tmp_path, "--name", "d")
    assert result.returncode == 0, result.stderr
    assert "estimator" in (tmp_path / "d.dot").read_text()
    if os.environ.get("CI") or (tmp_path / "d.svg").exists():
        assert (tmp_path / "d.svg").read_text().lstrip().startswith("<?xml")
