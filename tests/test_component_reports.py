"""tools/component_reports.py: how component reports are classified (no simulation)."""

import importlib.util
from pathlib import Path

from fdi_drake.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("component_reports",
                                               ROOT / "tools" / "component_reports.py")
tool = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tool)

STUDY = load_scenario(ROOT / "scenarios" / "bluerov2_heavy_noisy.yaml")  # T5 2000, payload 4000


def report(t, parts, status="fault"):
    return {"time": t, "components": parts, "component_status": status}


def test_reports_are_classified_per_stretch_against_the_changed_parts():
    summary = {"isolations": [
        report(1000.0, ["t5"]),                     # before arming (1500 s): not counted
        report(1800.0, [], "healthy"),              # not a fault report
        report(1900.0, ["drag"]),                   # armed, fault-free: extra
        report(2500.0, ["t5"]),
        report(2600.0, ["drag", "t5", "t8"]),
        report(3000.0, [], "undecided"),
        report(4000.0, ["t5"]),                     # reads the estimate before the payload
        report(4100.0, ["mass", "t5"]),
        report(4200.0, ["mass", "drag", "t5"]),
        report(4300.0, ["mass", "t5", "t8"]),
    ]}
    assert tool.classify(STUDY, summary) == {
        ("fault-free", "extra drag"): 1,
        ("after 2000 s", "exact"): 2,
        ("after 2000 s", "extra drag, t8"): 1,
        ("after 4000 s", "missing drag"): 1,
        ("after 4000 s", "exact"): 1,
        ("after 4000 s", "extra t8; missing drag"): 1,
    }
