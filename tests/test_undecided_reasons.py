"""tools/undecided_reasons.py: every evaluation of a run gets one cause, and the decided
ones are the run's own decided reports."""

import importlib.util
import sys
from pathlib import Path

import pytest

from fdi_drake.app.cli import main as cli

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("undecided_reasons",
                                               ROOT / "tools" / "undecided_reasons.py")
tool = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tool)

SCENARIO = """\
duration: 1800.0
faults:
  - {time: 1200.0, scale: {a11: 0.5, a31: 0.5}}
detection: {arm_time: 600.0}
isolation: {method: relative, period: 10.0, gate: true, persistence: 3}
"""


def test_causes_add_up_to_the_runs_reports(tmp_path, capsys):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO)
    out = tmp_path / "run"
    assert cli(["run", str(scenario), "--out", str(out), "--quiet"]) == 0
    import json
    reports = json.loads((out / "summary.json").read_text())["isolations"]
    capsys.readouterr()
    tool.main([str(out), "--bin", "300"])
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "from (s) | " + " | ".join(tool.CAUSES)
    rows = [[int(x) for x in line.split("|")] for line in lines[1:]]
    assert [r[0] for r in rows] == [0, 300, 600, 900, 1200, 1500]
    assert sum(sum(r[1:]) for r in rows) == len(reports)
    assert sum(r[1] for r in rows) == sum(x["status"] != "undecided" for x in reports)
    column = {c: 1 + i for i, c in enumerate(tool.CAUSES)}
    # NS-AID converging, then the fault: the gate waits for the detector (27 of 30
    # evaluations from 1200 s, as measured); persistence holds back the first results
    # once it opens
    assert rows[0][column["gate: detector"]] == 29
    assert rows[4][column["gate: detector"]] >= 20
    assert sum(r[column["persistence"]] for r in rows) > 0


def test_a_missing_run_folder_is_one_line(tmp_path):
    with pytest.raises(SystemExit, match="logs.npz not found"):
        tool.main([str(tmp_path)])
