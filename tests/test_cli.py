"""The command line: runs, outputs, and one-line errors for a user's mistakes."""

import dataclasses
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app.cli import main
from fdi_drake.app.figures import FIGURES
from fdi_drake.models.uuv3dof.parameters import PAPER_TRUE, PARAMETER_NAMES

ROOT = Path(__file__).resolve().parents[1]


def cli(*args, cwd=None):
    """Run the console entry point in a fresh interpreter, as a user would."""
    return subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", *map(str, args)],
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
    assert "30/30 s" in result.stderr  # the progress bar reached the end
    summary = json.loads((out / "summary.json").read_text())
    assert summary["parameter_names"] == list(PARAMETER_NAMES)
    assert len(summary["nominal"]) == len(summary["final_estimate"]) == 34
    assert [r["time"] for r in summary["isolations"]] == [10.0, 20.0]
    assert all(set(r) == {"time", "k", "faulty", "status", "components", "component_status"}
               for r in summary["isolations"])
    # Still converging at 10 s: undecided, written as JSON null (issue 3).
    assert summary["isolations"][0] == {"time": 10.0, "k": None, "faulty": [],
                                        "status": "undecided", "components": [],
                                        "component_status": "undecided"}
    assert '"k": null' in (out / "summary.json").read_text()
    assert summary["wall_time_s"] > 0
    logs = np.load(out / "logs.npz")
    for name in ("q", "v", "vhat", "theta_hat", "theta_pa", "dv", "dv_nominal",
                 "fault_signals", "detection", "isolation", "components"):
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


def test_trial_run_with_its_own_seed_and_without_faults(tmp_path):
    # A healthy trial log (calibrate --logs): the faults removed, the noise of seed 1003.
    from fdi_drake.app.run import simulate
    from fdi_drake.config.scenario import load_scenario, with_seed

    text = ("duration: 4\nsensors: {noise_std: {v: [0.01, 0.01, 0.01]}}\n"
            "faults: [{time: 1, scale: {a11: 0.5}}]\n")
    scenario = write(tmp_path, text)
    out = tmp_path / "trial"
    result = cli("run", scenario, "--out", out, "--quiet", "--seed", "1003", "--without-faults")
    assert result.returncode == 0, result.stderr
    trial = np.load(out / "logs.npz")
    a11 = PARAMETER_NAMES.index("a11")
    assert np.all(trial["theta_pa"][:, a11] == 5.0)  # no fault
    written = (out / "scenario.yaml").read_text()
    assert "seed: 1003" in written and "faults: []" in written
    healthy = dataclasses.replace(load_scenario(scenario), faults=[])
    expected = simulate(with_seed(healthy, 1003)).logs["v_measured"][1]
    np.testing.assert_array_equal(trial["v_measured"], expected)  # seed 1003's noise
    assert not np.array_equal(expected, simulate(healthy).logs["v_measured"][1])  # not 1's
    for bad in ("-1", "x"):
        result = cli("run", scenario, "--out", tmp_path / "bad", "--seed", bad)
        assert result.returncode == 2 and "--seed" in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1 and not (tmp_path / "bad").exists()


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


def test_diverging_bluerov2_ekf_stops_with_a_one_line_error(tmp_path):
    # A relative P(0) of 100 x each parameter's size: the estimate blows up in ~2 s.
    from fdi_drake.config.scenario import load_scenario, scenario_to_yaml

    s = load_scenario(ROOT / "scenarios" / "bluerov2_heavy.yaml")
    s.duration, s.faults = 10.0, []
    s.estimator.method, s.estimator.parameter_std_relative = "ekf", 100.0
    result = cli("run", write(tmp_path, scenario_to_yaml(s)), "--out", tmp_path / "out",
                 "--quiet")
    assert result.returncode == 1
    assert "Traceback" not in result.stderr
    # the update's check or the derivative's, whichever meets the blown-up estimate first
    assert re.search(r"EKF (estimate|state) is not finite at t =",
                     result.stderr.strip().splitlines()[-1])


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


def test_diagram_is_named_after_the_scenario_and_written_only_into_out(tmp_path, capsys,
                                                                      monkeypatch):
    # Issue 18: a default stem (paper_3dof) overwrote the paper's committed diagram.
    monkeypatch.chdir(tmp_path)
    named = write(tmp_path, "name: my study\nduration: 10\n", "named.yaml")
    unnamed = write(tmp_path, "duration: 10\n", "unnamed.yaml")
    before = sorted(tmp_path.iterdir())
    out = tmp_path / "out"
    assert main(["diagram", str(named), "--out", str(out)]) == 0
    assert main(["diagram", str(unnamed), "--out", str(out)]) == 0
    assert main(["diagram", str(unnamed), "--out", str(out), "--name", "chosen"]) == 0
    assert main(["diagram", "--out", str(out)]) == 0  # the default scenario: its model
    assert sorted(tmp_path.iterdir()) == sorted(before + [out])
    assert {p.stem for p in out.iterdir()} == {"my_study", "unnamed", "chosen", "uuv3dof"}
    assert all(p.suffix in (".dot", ".svg") for p in out.iterdir())
    assert "digraph" in (out / "my_study.dot").read_text()
    capsys.readouterr()
    assert main(["diagram", str(unnamed), "--out", str(out), "--name", "../up"]) == 2
    assert capsys.readouterr().err == ("fdi-drake: error: --name: '../up' is not a plain "
                                       "file stem\n")
    assert not (tmp_path / "up.dot").exists()


def test_diagram_of_the_paper_study_is_the_committed_one_with_sorted_edges(tmp_path):
    # `make diagram`: diagrams/paper_3dof.* from the scenario's name; Drake's edge order
    # changes between processes, so the edges are written sorted (re-renders: no diff).
    # In a fresh process, as make runs it (Drake numbers the diagram per process).
    result = cli("diagram", ROOT / "scenarios" / "paper_3dof.yaml", "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    lines = (tmp_path / "paper_3dof.dot").read_text().splitlines()
    committed = (ROOT / "diagrams" / "paper_3dof.dot").read_text().splitlines()
    assert sorted(lines) == sorted(committed)
    edges = [line for line in lines if " -> " in line]
    assert len(edges) > 20 and edges == sorted(edges)


def test_diagram_needs_out(tmp_path):
    result = cli("diagram", cwd=tmp_path)
    assert result.returncode == 2 and "--out" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_version_is_the_package_version():
    import tomllib

    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    result = cli("--version")
    assert result.returncode == 0 and result.stdout == f"fdi-drake {version}\n"


# Issue 7, "also found": caught before simulating, one line, exit 2, nothing written.
@pytest.mark.parametrize("text, detail", [
    ("isolation: {k_max: 40}\n", "isolation.k_max: must be <= 33"),
    ("isolation: {k_max: 9}\n", "use method: fast"),
    ("duration: 100\nlog_period: 1000\n", "log_period: must be <= duration"),
])
def test_settings_that_would_hang_or_do_nothing_are_refused(tmp_path, capsys, text, detail):
    out = tmp_path / "out"
    assert main(["run", str(write(tmp_path, text)), "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fdi-drake: error: ") and detail in lines[0]
    assert not out.exists()


@pytest.mark.parametrize("out", ["/proc/nope", "/proc/nope/deeper"])
def test_unwritable_out_is_refused_before_simulating(tmp_path, capsys, out):
    # A whole paper study: were it simulated first, this test would take many seconds.
    scenario = write(tmp_path, "duration: 3600\n")
    assert main(["run", str(scenario), "--out", out, "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [f"fdi-drake: error: --out: cannot write in /proc: "
                     f"{lines[0].rsplit(': ', 1)[-1]}"]
    assert not Path(out).exists()


def test_fault_after_the_end_is_a_warning(tmp_path, capsys):
    scenario = write(tmp_path, "duration: 2\nfaults: [{time: 2, scale: {a11: 0.5}}]\n")
    out = tmp_path / "out"
    assert main(["run", str(scenario), "--out", str(out), "--quiet"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"fdi-drake: warning: {scenario}: faults[0].time: 2 s is not before the "
                   f"end of the run (duration 2 s): this fault never takes effect"]
    assert (out / "summary.json").exists()


def test_last_isolation_line_says_unexplained(tmp_path, capsys):
    # Converged from the start and armed at once: a33 x 0.85 is detected at 1.1 s, but
    # a tolerance of 50 % on a33 hides it from the relative method: "unexplained".
    converged = ", ".join(f"{n}: {float(v)!r}" for n, v in zip(PARAMETER_NAMES, PAPER_TRUE))
    scenario = write(tmp_path, f"duration: 21\ninitial_estimate: {{{converged}}}\n"
                               "detection: {arm_time: 0}\n"
                               "isolation: {method: relative, rel_tols: {a33: 0.5}}\n"
                               "faults: [{time: 1, scale: {a33: 0.85}}]\n")
    out = tmp_path / "out"
    assert main(["run", str(scenario), "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "fdi-drake: last isolation at 20 s: unexplained" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["isolations"][-1] == {"time": 20.0, "k": None, "faulty": [],
                                         "status": "unexplained", "components": [],
                                         "component_status": "unexplained"}
    assert np.load(out / "logs.npz")["isolation"][-1, 1] == -2


def test_isolability_refuses_an_exhaustive_search_too_large_for_its_k_max(tmp_path, capsys):
    scenario = write(tmp_path, "duration: 60\nisolation: {method: fast, k_max: 9}\n")
    out = tmp_path / "out"
    code = main(["isolability", str(scenario), "--out", str(out), "--methods", "fast",
                 "exhaustive", "--parameters", "a11", "--fault-time", "30", "--quiet"])
    assert code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fdi-drake: error: --methods exhaustive: ")
    assert "isolation.k_max" in lines[0] and "method: fast" in lines[0]
    assert not out.exists()


def test_a_closed_stdout_ends_quietly(monkeypatch, tmp_path):
    """`fdi-drake ... | head`: a reader that went away is exit status 1, no traceback."""
    import sys

    sink = open(tmp_path / "stdout", "w")

    class ClosedPipe:
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

        def flush(self):
            pass

        def fileno(self):
            return sink.fileno()

    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    try:
        assert main(["models"]) == 1
    finally:
        sink.close()
