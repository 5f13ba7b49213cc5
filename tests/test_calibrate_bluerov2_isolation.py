"""tools/calibrate_bluerov2_isolation.py: which evaluations count, the thruster classes'
shared tolerances and how the settle time is chosen (without its simulations)."""

import dataclasses
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
_spec = importlib.util.spec_from_file_location(
    "calibrate_bluerov2_isolation", ROOT / "tools" / "calibrate_bluerov2_isolation.py")
tool = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tool)

STUDY = tool.load_scenario(ROOT / "scenarios" / "bluerov2_heavy.yaml")
NAMES = STUDY.vehicle().parameter_names
N = len(NAMES)


def group_of(name, groups):
    (group,) = [g for g in groups if NAMES.index(name) in g]
    return {NAMES[i] for i in group}


def test_thruster_classes_are_one_row_of_one_thruster_group_alike_in_zeros():
    nominal = STUDY.theta_nominal()
    groups = tool.thruster_classes(NAMES, nominal)
    members = sorted(i for g in groups for i in g)
    assert [NAMES[i] for i in members] == [n for n in NAMES if n.startswith("a")]  # A only, once
    assert group_of("a35", groups) == {"a35", "a36", "a37", "a38"}     # Z of the verticals
    assert group_of("a17", groups) == {"a15", "a16", "a17", "a18"}     # X of the verticals: 0
    assert group_of("a41", groups) == {"a41", "a42", "a43", "a44"}     # K of the horizontals
    for g in groups:
        assert len({nominal[i] == 0.0 for i in g}) == 1


def test_gate_open_needs_the_longer_quiet_time_and_a_slow_direction():
    settings = dataclasses.replace(STUDY.isolation, gate_window=50.0, gate_rate_tol=1e-3)
    rates = np.array([1e-4, 1e-4, 1e-4, 2e-3])
    quiet = np.array([40.0, 60.0, 950.0, 950.0])
    np.testing.assert_array_equal(tool.gate_open(settings, rates, quiet, 0.0),
                                  [False, True, True, False])
    np.testing.assert_array_equal(tool.gate_open(settings, rates, quiet, 900.0),
                                  [False, False, True, False])


def _table(rows, quiet):
    m = len(rows)
    return (np.arange(m) * 10.0, np.zeros(m), np.asarray(quiet, float), np.asarray(rows, float))


def test_fragment_takes_the_largest_open_deviation_shared_in_a_thruster_class():
    a35, a37, m11 = NAMES.index("a35"), NAMES.index("a37"), NAMES.index("m11")
    base = np.full(N, 0.01)
    early, late, changed = base.copy(), base.copy(), base.copy()
    early[m11] = 0.5                      # 100 s after an onset: shut by a 900 s settle time
    late[a37] = 0.1                       # open: a35..a38 all get 1.5 x 0.1
    changed[m11] = np.nan                 # a changed parameter does not count
    tables = {"run": _table([early, late, changed], [100.0, 1000.0, 1000.0])}
    fragment, per_case = tool.calibrated_fragment(STUDY, tables, 900.0)
    assert fragment["settle_time"] == 900.0
    tols = fragment["rel_tols"]
    assert tols["a35"] == tols["a36"] == tols["a37"] == tols["a38"] == pytest.approx(0.15, rel=0.01)  # rounded up
    assert tols["m11"] == pytest.approx(0.015, rel=0.01)
    assert per_case["run"][a35] == 0.01 and per_case["run"][a37] == 0.1
    loose, _ = tool.calibrated_fragment(STUDY, tables, 0.0)   # now the early row counts
    assert loose["rel_tols"]["m11"] == pytest.approx(0.75, rel=0.01)


def test_settle_time_is_the_smallest_with_no_wrong_held_out_report(monkeypatch):
    cases = {"fault-free": dataclasses.replace(STUDY, faults=[]), "T6": STUDY, "T7": STUDY}
    wrong = {("T6", 0.0): 5, ("T7", 0.0): 0, ("T6", 100.0): 0, ("T7", 100.0): 2}
    monkeypatch.setattr(tool, "SETTLE_TIMES", (0.0, 100.0, 200.0, 300.0))
    monkeypatch.setattr(tool, "calibrated_fragment",
                        lambda study, tables, t, labels, pooled: ({"settle_time": t}, labels))
    held = {}

    def reports(study, case, logs, fragment):
        held.setdefault(fragment["settle_time"], []).append(logs)
        return wrong.get((logs, fragment["settle_time"]), 0), 10, 1.0

    monkeypatch.setattr(tool, "held_out_reports", reports)
    logs = {label: label for label in cases}
    chosen, table = tool.choose_settle_time(STUDY, cases, logs, None)
    assert chosen == 200.0
    assert held[0.0] == ["T6", "T7"]        # only the faulted runs are held out
    assert table[100.0]["T7"] == (2, 10, 1.0) and set(table) == {0.0, 100.0, 200.0, 300.0}
    wrong.update({("T6", t): 1 for t in (200.0, 300.0)})
    with pytest.raises(SystemExit, match="no settle time"):
        tool.choose_settle_time(STUDY, cases, logs, None)
