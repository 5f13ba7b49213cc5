"""FDI on recorded logs: ``fdi-drake export`` and ``fdi-drake analyze``."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from fdi_drake.app.analyze import analyze
from fdi_drake.app.figures import FIGURES
from fdi_drake.app.recorded_log import RecordedLog, read_log, write_csv
from fdi_drake.app.run import simulate, write_outputs
from fdi_drake.config.scenario import load_scenario, load_scenario_text
from fdi_drake.models import get_model
from fdi_drake.systems.diagram import build_replay_diagram

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper_3dof.yaml"


def cli(*args):
    return subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT)


def test_replay_diagram_has_the_fdi_systems_and_no_plant():
    model = get_model("uuv3dof")
    n = 30
    log = RecordedLog(np.arange(n) * 0.1, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)))
    replay = build_replay_diagram(load_scenario_text("{}"), log)
    names = {replay.diagram.GetSystems()[i].get_name()
             for i in range(len(replay.diagram.GetSystems()))}
    assert {"log_playback", "estimator", "detector", "isolator"} <= names
    assert not {"plant", "fault_injector", "control_input"} & names
    ports = {replay.playback.get_output_port(i).get_name(): replay.playback.get_output_port(i).size()
             for i in range(replay.playback.num_output_ports())}
    assert ports == {"q": model.nq, "v": model.nv, "xi": model.nu}


@pytest.mark.parametrize("content, message", [
    ("t, q_x, q_z\n0,0,0\n", "missing column(s) q_pitch"),
    (None, "time repeated"),
    (None, "is not finite"),
])
def test_bad_log_is_one_line_exit_2_and_nothing_written(tmp_path, content, message):
    model = get_model("uuv3dof")
    log = tmp_path / "log.csv"
    if content is None:
        n = 5
        rec = RecordedLog(np.arange(n) * 0.1, np.zeros((n, 3)), np.zeros((n, 3)),
                          np.zeros((n, 3)))
        if message == "time repeated":
            rec.t[3] = rec.t[2]
        else:
            rec.v[2, 1] = np.nan
        write_csv(log, model, rec)
    else:
        log.write_text(content)
    out = tmp_path / "out"
    result = cli("analyze", log, "--scenario", PAPER, "--out", out)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in result.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == [log]


def test_log_of_the_wrong_model_is_refused(tmp_path):
    rov = get_model("bluerov2_heavy")
    n = 4
    write_csv(tmp_path / "rov.csv", rov, RecordedLog(
        np.arange(n) * 0.1, np.zeros((n, rov.nq)), np.zeros((n, rov.nv)), np.zeros((n, rov.nu))))
    result = cli("analyze", tmp_path / "rov.csv", "--scenario", PAPER, "--out", tmp_path / "o")
    assert result.returncode == 2
    assert "looks like a log of model bluerov2_heavy" in result.stderr
    assert not (tmp_path / "o").exists()


def _reports(summary):
    return [(r["time"], r["status"], tuple(r["faulty"])) for r in summary["isolations"]]


def _run_exported_and_analysed(tmp_path, source, duration):
    """The scenario of `source` to `duration` with its first fault only, run, exported to
    CSV with ``fdi-drake export`` and analysed with ``fdi-drake analyze`` (into
    tmp_path / "an"): (scenario, run, the analysis's summary)."""
    spec = yaml.safe_load(source.read_text())
    spec["duration"] = duration
    spec["faults"] = spec["faults"][:1]
    scenario_file = tmp_path / f"{source.stem}_{duration:g}.yaml"
    scenario_file.write_text(yaml.safe_dump(spec))
    scenario = load_scenario(scenario_file)
    run = simulate(scenario)
    write_outputs(run, tmp_path / "run")
    csv_file = tmp_path / "log.csv"
    exported = cli("export", tmp_path / "run" / "logs.npz", "--scenario", scenario_file,
                   "--out", csv_file)
    assert exported.returncode == 0, exported.stderr
    result = cli("analyze", csv_file, "--scenario", scenario_file, "--out", tmp_path / "an",
                 "--quiet")
    assert result.returncode == 0, result.stderr
    analysed = json.loads((tmp_path / "an" / "summary.json").read_text())
    return scenario, run, analysed


@pytest.mark.slow
def test_simulated_run_exported_and_analysed_gives_its_detections_and_reports(tmp_path):
    """The paper's study to 1500 s (its thrust fault at 1200 s), exported to CSV and
    replayed: the same detections, and the same isolation reports but for a few
    evaluations in transients (before arming, when the estimate has not converged, and
    just after the fault), where the isolator's decisions sit on its tolerance and the
    replay's 1e-6-level differences (interpolation, the integrator's other steps) flip
    them (README, "FDI on recorded logs")."""
    scenario, run, analysed = _run_exported_and_analysed(tmp_path, PAPER, 1500.0)
    for name in FIGURES + ("logs.npz", "diagram.dot", "scenario.yaml"):
        assert (tmp_path / "an" / name).exists()

    assert [round(d["time"], 6) for d in run.summary["detections"]] == [1200.1, 1200.1]
    assert analysed["detections"] == run.summary["detections"]
    ours, theirs = _reports(analysed), _reports(run.summary)
    assert [r[0] for r in ours] == [r[0] for r in theirs]
    differ = [a[0] for a, b in zip(ours, theirs) if a != b]
    # Armed and settled (after arming, and 250 s after the fault): every report the same.
    arm = scenario.detection.arm_time
    settled = [a for a in theirs if arm <= a[0] < 1200.0 or a[0] >= 1450.0]
    assert len(settled) >= 50
    assert all(t < arm or 1200.0 < t < 1450.0 for t in differ), differ
    assert len(differ) <= 15, differ
    assert theirs[-1][2] == ("a11", "a31")

    # The logs.npz itself replays the same as its CSV (repr round-trips float64).
    direct = analyze(scenario, read_log(tmp_path / "run" / "logs.npz", scenario.vehicle()))
    assert _reports(direct.summary) == ours and direct.summary["detections"] == \
        analysed["detections"]


@pytest.mark.slow
def test_sampled_run_exported_and_analysed_replays_bit_for_bit(tmp_path):
    """A digital vehicle (``sensors.sampled``: the noisy BlueROV2 study of
    scenarios/bluerov2_heavy_sampled.yaml, to 2700 s with its thruster fault at 2000 s):
    its log, exported to CSV and analysed, replays through the same SampledSignals, so the
    estimates are equal bit for bit, and the detections and isolation reports all equal."""
    _, run, analysed = _run_exported_and_analysed(
        tmp_path, ROOT / "scenarios" / "bluerov2_heavy_sampled.yaml", 2700.0)
    with np.load(tmp_path / "an" / "logs.npz") as replayed:
        np.testing.assert_array_equal(replayed["theta_hat"], run.logs["theta_hat"][1])
        np.testing.assert_array_equal(replayed["fault_signals"], run.logs["fault_signals"][1])

    onsets = [d["time"] for d in run.summary["detections"]]
    assert onsets and 2000.0 < onsets[0] < 2001.0  # T5 at half thrust, within a second
    assert analysed["detections"] == run.summary["detections"]
    assert _reports(analysed) == _reports(run.summary)
    assert ("a35", "a45", "a55") in [r[2] for r in _reports(run.summary) if r[0] > 2500.0]
