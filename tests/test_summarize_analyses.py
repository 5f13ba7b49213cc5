"""tools/summarize_analyses.py: the table of what analyze found in several logs."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def analysis(folder, detections, reports, arm_time=100.0):
    folder.mkdir()
    (folder / "scenario.yaml").write_text(f"detection: {{arm_time: {arm_time}}}\n")
    (folder / "summary.json").write_text(json.dumps({
        "log": "/logs/some.csv.gz",
        "detections": [{"time": t, "signal": "nominal_error"} for t in detections],
        "isolations": [{"time": t, "components": parts,
                        "component_status": status} for t, status, parts in reports]}))
    return folder


def test_onsets_after_arming_reports_split_at_the_fault_and_the_last(tmp_path):
    folder = analysis(tmp_path / "run", [50.0, 150.0, 410.0], [
        (90.0, "fault", ["drag"]),                 # before arming: not counted
        (200.0, "healthy", []), (300.0, "undecided", []),
        (410.0, "fault", ["stern_planes"]), (420.0, "fault", ["restoring", "stern_planes"]),
        (430.0, "fault", ["stern_planes"])])
    out = subprocess.run([sys.executable, str(ROOT / "tools/summarize_analyses.py"),
                          "--fault-time", "400", str(folder)],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    assert len(out) == 3
    assert out[2] == ("| run | some.csv.gz | 150, 410 | 410 s | 1 healthy; 1 undecided | "
                      "2 {stern_planes}; 1 {restoring, stern_planes} | {stern_planes} |")


def test_a_title_makes_a_page_and_folders_of_one_name_are_told_apart(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first = analysis(tmp_path / "a" / "healthy_1", [], [(200.0, "healthy", [])])
    second = analysis(tmp_path / "b" / "healthy_1", [], [(200.0, "healthy", [])])
    out = subprocess.run([sys.executable, str(ROOT / "tools/summarize_analyses.py"),
                          "--title", "Held out", str(first), str(second)],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    assert out[0] == "# Held out"
    rows = [line for line in out if line.startswith("| a/") or line.startswith("| b/")]
    assert [r.split(" | ")[0] for r in rows] == ["| a/healthy_1", "| b/healthy_1"]
