"""tools/without_tolerances.py: the scenario a calibration runs on (its per-parameter
tolerances emptied, fragments such as an identified lag merged first)."""

import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
TOOL = ROOT / "tools" / "without_tolerances.py"
SCENARIO = ROOT / "scenarios" / "paper_3dof_real.yaml"


def _run(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)],
                          capture_output=True, text=True)


def test_tolerances_emptied_and_fragments_merged_in_order(tmp_path):
    first, second = tmp_path / "a.yaml", tmp_path / "b.yaml"
    first.write_text("actuator: {time_constant: [0.1]}\ndetection: {arm_time: 700.0}\n")
    second.write_text("actuator: {time_constant: [0.147]}\n")
    done = _run(SCENARIO, first, second)
    assert done.returncode == 0, done.stderr
    out = yaml.safe_load(done.stdout)
    assert out["isolation"]["rel_tols"] == {} and out["isolation"]["zero_floors"] == {}
    assert out["actuator"]["time_constant"] == [0.147]   # the later fragment wins
    assert out["actuator"]["asymmetric"] is True         # the section's other keys stay
    assert out["detection"]["arm_time"] == 700.0
    original = yaml.safe_load(SCENARIO.read_text())
    assert original["isolation"]["rel_tols"]             # the scenario itself had some


def test_a_bad_fragment_is_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("actuator: {time_constant: [-1.0]}\n")
    done = _run(SCENARIO, bad)
    assert done.returncode == 1 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("without_tolerances: ")
    assert "time_constant" in lines[0]
