"""Isolation tolerances and settle time from runs with other faults: the math
(fdi_drake.fdi.other_fault_calibration: which evaluations count, the symmetric thrusters'
shared tolerances, the held-out choice of settle time) and the cases
(fdi_drake.app.calibrate_isolation), without simulations."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app import calibrate_isolation as iso
from fdi_drake.config.scenario import Fault, ScenarioError, load_scenario
from fdi_drake.fdi import other_fault_calibration as ofc
from fdi_drake.fdi.other_fault_calibration import EvaluationTable, HeldOut

ROOT = Path(__file__).resolve().parents[1]
STUDY = load_scenario(ROOT / "scenarios" / "bluerov2_heavy.yaml")
MODEL = STUDY.vehicle()
NAMES = MODEL.parameter_names
N = len(NAMES)
PAPER = load_scenario(ROOT / "scenarios" / "paper_3dof_gated.yaml")


def names_of(groups):
    return sorted(sorted(NAMES[i] for i in g) for g in groups)


def old_thruster_classes(names, nominal):
    """The rule tools/calibrate_bluerov2_isolation.py had, written out for the BlueROV2:
    one row of A, one thruster group (T1-T4 horizontal, T5-T8 vertical), all zero or
    all non-zero in the nominal."""
    groups = {}
    for i, name in enumerate(names):
        if name[0] == "a" and len(name) == 3 and name[1:].isdigit():
            key = (name[1], int(name[2]) > 4, nominal[i] == 0.0)
            groups.setdefault(key, []).append(i)
    return list(groups.values())


def test_symmetric_thrusters_of_the_bluerov2_are_the_horizontal_and_the_vertical_four():
    nominal = STUDY.theta_nominal()
    assert ofc.thruster_classes(MODEL, nominal) == [["t1", "t2", "t3", "t4"],
                                                    ["t5", "t6", "t7", "t8"]]
    groups = ofc.pooled_groups(MODEL, nominal)
    # exactly the old script's groups: 6 rows x 2 thruster groups, each of 4 entries
    assert names_of(groups) == names_of(old_thruster_classes(NAMES, nominal))
    assert len(groups) == 12 and all(len(g) == 4 for g in groups)
    assert ["a35", "a36", "a37", "a38"] in names_of(groups)     # Z of the verticals
    assert ["a15", "a16", "a17", "a18"] in names_of(groups)     # X of the verticals: 0
    for g in groups:
        assert len({nominal[i] == 0.0 for i in g}) == 1


def test_thruster_classes_follow_the_nominal_columns_not_the_names():
    nominal = PAPER.theta_nominal()   # A = [[5, 5, 0], [0, 0, 5], [5, -5, 5]]
    model = PAPER.vehicle()
    assert list(ofc.thruster_components(model)) == ["t1", "t2", "t3"]
    assert ofc.thruster_classes(model, nominal) == [["t1", "t2"], ["t3"]]
    names = model.parameter_names
    pooled = sorted(sorted(names[i] for i in g) for g in ofc.pooled_groups(model, nominal))
    assert pooled == [["a11", "a12"], ["a21", "a22"], ["a31", "a32"]]   # t3 alone: none
    # t2's X entry 1 % off: no longer symmetric; within SYMMETRY_RTOL (0.1 %) it still is
    index = model.index
    off = nominal.copy()
    off[index["a12"]] *= 1.01
    assert ofc.thruster_classes(model, off) == [["t1"], ["t2"], ["t3"]]
    off[index["a12"]] = 5.0 * (1 + 0.5 * ofc.SYMMETRY_RTOL)
    assert ofc.thruster_classes(model, off) == [["t1", "t2"], ["t3"]]
    # an entry that is zero in one column and 1e-4 x the largest in the other: one class,
    # but the zero and the non-zero entry do not share a tolerance
    near = nominal.copy()
    near[index["a21"]] = 5e-4
    assert ofc.thruster_classes(model, near) == [["t1", "t2"], ["t3"]]
    pooled = sorted(sorted(names[i] for i in g) for g in ofc.pooled_groups(model, near))
    assert pooled == [["a11", "a12"], ["a31", "a32"]]


def test_gate_open_needs_the_longer_quiet_time_and_a_slow_direction():
    settings = dataclasses.replace(STUDY.isolation, gate_window=50.0, gate_rate_tol=1e-3)
    rates = np.array([1e-4, 1e-4, 1e-4, 2e-3])
    quiet = np.array([40.0, 60.0, 950.0, 950.0])
    np.testing.assert_array_equal(ofc.gate_open(settings, rates, quiet, 0.0),
                                  [False, True, True, False])
    np.testing.assert_array_equal(ofc.gate_open(settings, rates, quiet, 900.0),
                                  [False, False, True, False])


def _table(rows, quiet):
    m = len(rows)
    return EvaluationTable(np.arange(m) * 10.0, np.zeros(m), np.asarray(quiet, float),
                           np.asarray(rows, float))


def test_fragment_takes_the_largest_open_deviation_shared_in_a_thruster_class():
    a35, a37, m11 = NAMES.index("a35"), NAMES.index("a37"), NAMES.index("m11")
    base = np.full(N, 0.01)
    early, late, changed = base.copy(), base.copy(), base.copy()
    early[m11] = 0.5                      # 100 s after an onset: shut by a 900 s settle time
    late[a37] = 0.1                       # open: a35..a38 all get 1.5 x 0.1
    changed[m11] = np.nan                 # a changed parameter does not count
    tables = {"run": _table([early, late, changed], [100.0, 1000.0, 1000.0])}
    fragment, per_case = ofc.tolerance_fragment(STUDY, tables, 900.0)
    assert fragment["settle_time"] == 900.0
    tols = fragment["rel_tols"]
    assert tols["a35"] == tols["a36"] == tols["a37"] == tols["a38"] == 0.151  # rounded up
    assert tols["m11"] == 0.0151
    assert per_case["run"][a35] == 0.01 and per_case["run"][a37] == 0.1
    zero = STUDY.theta_nominal() == 0.0
    assert set(tols) == {n for i, n in enumerate(NAMES) if not zero[i]}
    assert set(fragment["zero_floors"]) == {n for i, n in enumerate(NAMES) if zero[i]}
    loose, _ = ofc.tolerance_fragment(STUDY, tables, 0.0)   # now the early row counts
    assert loose["rel_tols"]["m11"] == 0.751
    alone, _ = ofc.tolerance_fragment(STUDY, tables, 900.0, pooled=False)
    assert alone["rel_tols"]["a37"] == 0.151 and alone["rel_tols"]["a35"] == 0.0151
    # a 0.001 deviation gives the floor, not 0.0015
    tiny = {"run": _table([np.full(N, 0.001)], [1000.0])}
    assert ofc.tolerance_fragment(STUDY, tiny, 0.0)[0]["rel_tols"]["m11"] == ofc.MIN_TOLERANCE


def test_fragment_pools_the_runs_and_names_a_parameter_never_seen_unchanged():
    m11, m22 = NAMES.index("m11"), NAMES.index("m22")
    one, other = np.full(N, 0.01), np.full(N, 0.01)
    one[m11], other[m11] = 0.1234, np.nan   # m11 changed in the other run
    other[m22] = 0.3111
    tables = {"a": _table([one], [1000.0]), "b": _table([other], [1000.0])}
    fragment, per_case = ofc.tolerance_fragment(STUDY, tables, 0.0)
    # 1.5 x 0.1234 = 0.1851 and 1.5 x 0.3111 = 0.46665, rounded up to 3 digits
    assert fragment["rel_tols"]["m11"] == 0.186 and fragment["rel_tols"]["m22"] == 0.467
    assert np.isnan(per_case["b"][m11])
    only_a, per_case = ofc.tolerance_fragment(STUDY, tables, 0.0, labels=["a"])
    assert list(per_case) == ["a"] and only_a["rel_tols"]["m22"] == 0.0151
    with pytest.raises(ValueError, match="while unchanged.*for m11"):
        ofc.tolerance_fragment(STUDY, {"b": tables["b"]}, 0.0)
    # a run whose gate never opens adds nothing (and is no error while another saw all)
    shut = {"a": tables["a"], "c": _table([np.full(N, 9.0)], [10.0])}
    fragment, per_case = ofc.tolerance_fragment(STUDY, shut, 0.0)
    assert fragment["rel_tols"]["m11"] == 0.186 and np.isnan(per_case["c"]).all()


def test_settle_time_is_the_smallest_with_no_wrong_held_out_report(monkeypatch):
    cases = {"fault-free": dataclasses.replace(STUDY, faults=[]), "T6": STUDY, "T7": STUDY}
    wrong = {("T6", 0.0): 5, ("T7", 0.0): 0, ("T6", 100.0): 0, ("T7", 100.0): 2}
    decided = {("T6", 200.0): 0}          # no decided report: no evidence, not a pass
    monkeypatch.setattr(ofc, "tolerance_fragment",
                        lambda scenario, tables, t, labels, pooled: ({"settle_time": t},
                                                                     labels))
    held = {}

    def reports(scenario, case, logs, fragment, components):
        held.setdefault(fragment["settle_time"], []).append(logs)
        t = fragment["settle_time"]
        return HeldOut(wrong.get((logs, t), 0), decided.get((logs, t), 10), 1.0)

    monkeypatch.setattr(ofc, "held_out_reports", reports)
    logs = {label: label for label in cases}
    rows = []
    chosen, table = ofc.choose_settle_time(STUDY, cases, logs, None,
                                           (0.0, 100.0, 200.0, 300.0),
                                           progress=lambda t, row: rows.append(t))
    assert chosen == 300.0
    assert held[0.0] == ["T6", "T7"]        # only the faulted runs are held out
    assert rows == [0.0, 100.0, 200.0, 300.0]
    assert table[100.0]["T7"] == (2, 10, 1.0) and set(table) == {0.0, 100.0, 200.0, 300.0}
    wrong[("T6", 300.0)] = 1
    assert ofc.choose_settle_time(STUDY, cases, logs, None, (0.0, 100.0, 200.0, 300.0))[0] \
        is None


def test_held_out_fragments_leave_the_held_out_run_out(monkeypatch):
    cases = {"fault-free": dataclasses.replace(STUDY, faults=[]), "T6": STUDY, "T7": STUDY}
    seen = []
    monkeypatch.setattr(ofc, "tolerance_fragment",
                        lambda scenario, tables, t, labels, pooled: (seen.append(labels)
                                                                     or {}, None))
    monkeypatch.setattr(ofc, "held_out_reports", lambda *a: HeldOut(0, 1, 1.0))
    ofc.choose_settle_time(STUDY, cases, {k: k for k in cases}, None, (0.0,))
    assert seen == [["fault-free", "T7"], ["fault-free", "T6"]]


def test_held_out_runs_are_isolated_with_the_widened_fragment(monkeypatch):
    # a held-out run's wrong reports come from a floor below the one the final fragment
    # takes (the healthy logs'): widened, the check sees the floor that will be used
    cases = {"fault-free": dataclasses.replace(STUDY, faults=[]), "T6": STUDY}
    monkeypatch.setattr(ofc, "tolerance_fragment",
                        lambda scenario, tables, t, labels, pooled: (
                            {"settle_time": t, "zero_floors": {"a31": 0.1}}, None))
    monkeypatch.setattr(ofc, "held_out_reports", lambda scenario, case, logs, fragment, _:
                        HeldOut(0 if fragment["zero_floors"]["a31"] >= 0.25 else 3, 5, 1.0))
    logs = {k: k for k in cases}
    assert ofc.choose_settle_time(STUDY, cases, logs, None, (0.0, 100.0))[0] is None

    def widen(fragment):
        return {**fragment, "zero_floors": {"a31": max(0.25, fragment["zero_floors"]["a31"])}}
    chosen, table = ofc.choose_settle_time(STUDY, cases, logs, None, (0.0, 100.0),
                                           widen=widen)
    assert chosen == 0.0 and table[0.0]["T6"].wrong == 0


# --------------------------------------------------------------------------- cases


def half(column, time):
    """A BlueROV2 thruster at half thrust, written out: its column of A x0.5."""
    return Fault(time=time, scale={f"a{r}{column}": 0.5 for r in range(1, 7)})


def test_the_bluerov2_case_file_is_the_old_scripts_case_list():
    cases = iso.load_cases(ROOT / "scenarios" / "cases" / "bluerov2_heavy_isolation.yaml",
                           iso.calibration_base(STUDY))
    payload = Fault(time=4000.0, scale={
        **{f"m{i}{i}": 1.1 for i in range(1, 7)},
        **{f"{d}{i}": 1.5 for d in ("dl", "dq") for i in range(1, 7)}})
    assert {k: (c.duration, c.faults) for k, c in cases.items()} == {
        "fault-free": (6000.0, []),
        "T6 half, payload +10 % / +50 %": (6000.0, [half(6, 2000.0), payload]),
        "T7 half": (4000.0, [half(7, 2000.0)]),
        "T8 half": (4000.0, [half(8, 2000.0)])}
    for case in cases.values():  # every case without the study's own tolerances
        assert case.isolation.rel_tols == {} and case.isolation.zero_floors == {}
        assert case.isolation.settle_time == STUDY.isolation.settle_time


def test_default_cases_halve_each_thruster_the_scenario_leaves_alone():
    assert iso.component_fault(STUDY, "t6", 2000.0) == half(6, 2000.0)
    cases = iso.default_cases(STUDY)     # the study faults T5 and the payload (mass, drag)
    assert list(cases) == ["fault-free"] + [f"t{j} x0.5" for j in (1, 2, 3, 4, 6, 7, 8)]
    assert cases["t7 x0.5"].faults == [half(7, 2000.0)] and cases["fault-free"].faults == []
    assert iso.default_cases(STUDY, 500.0)["t1 x0.5"].faults == [half(1, 500.0)]
    paper = iso.default_cases(PAPER)     # T1 at 1200 s, then drag
    assert list(paper) == ["fault-free", "t2 x0.5", "t3 x0.5"]
    assert paper["t3 x0.5"].faults == [Fault(1200.0, {"a13": 0.5, "a23": 0.5, "a33": 0.5})]
    with pytest.raises(ValueError, match="--fault-time"):
        iso.default_cases(dataclasses.replace(PAPER, faults=[]))
    with pytest.raises(ValueError, match="not within"):
        iso.default_cases(PAPER, 3600.0)
    every = dataclasses.replace(PAPER, faults=[Fault(100.0, {f"a{r}{c}": 0.5 for r in (1, 2, 3)
                                                             for c in (1, 2, 3)})])
    with pytest.raises(ValueError, match="give --cases"):
        iso.default_cases(every)
    with pytest.raises(ValueError, match="no component 't9'"):
        iso.component_fault(PAPER, "t9", 100.0)


@pytest.mark.parametrize("text, match", [
    ("- name: x\n  faults: []\n", r"cases\[0\]\.faults: a case needs faults"),
    ("- name: fault-free\n  faults: [{time: 100, scale: {a12: 0.5}}]\n",
     "duplicate case name 'fault-free' .the fault-free run is always made"),
    ("- {name: x, faults: [{time: 100, scale: {a12: 0.5}}]}\n"
     "- {name: x, faults: [{time: 200, scale: {a12: 0.5}}]}\n", r"cases\[1\]\.name: duplicate"),
    ("- {name: x, seed: 3, faults: [{time: 100, scale: {a12: 0.5}}]}\n",
     "keys name, faults and duration"),
    ("- {name: x, duration: 500, faults: [{time: 600, scale: {a12: 0.5}}]}\n",
     r"faults\[0\]\.time: 600 s is not before the end of the case \(500 s\)"),
    ("- {name: x, faults: [{time: 100, scale: {a99: 0.5}}]}\n", "a99"),
    ("{name: x}\n", "non-empty list"),
    ("- [\n", "invalid YAML"),
])
def test_case_file_mistakes_are_one_line_errors(tmp_path, text, match):
    path = tmp_path / "cases.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=match) as e:
        iso.load_cases(path, PAPER)
    assert "\n" not in str(e.value) and str(path) in str(e.value)
    with pytest.raises(ScenarioError, match="no such case file"):
        iso.load_cases(tmp_path / "missing.yaml", PAPER)


# --------------------------------------------------------------------------- the command

SHORT_3DOF = """\
duration: 1200.0
faults:
  - {time: 900.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}
detection: {arm_time: 600.0}
isolation: {method: relative, gate: true}
"""

# T2's column changed before arming: its entries are never unchanged in these runs
SHORT_CASES = """\
- name: t2 half
  faults: [{time: 300.0, scale: {a12: 0.5, a22: 0.5, a32: 0.5}}]
- name: t2 x0.6
  faults: [{time: 300.0, scale: {a12: 0.6, a22: 0.6, a32: 0.6}}]
"""


def test_calibrate_isolation_writes_the_fragment_from_the_other_fault_runs(tmp_path, capsys):
    import json

    import yaml

    from fdi_drake.app.calibration import merge_fragment
    from fdi_drake.app.cli import main

    source, cases = tmp_path / "short.yaml", tmp_path / "cases.yaml"
    source.write_text(SHORT_3DOF)
    cases.write_text(SHORT_CASES)
    out = tmp_path / "iso"
    assert main(["calibrate-isolation", str(source), "--cases", str(cases), "--out", str(out),
                 "--settle-times", "200", "0", "--workers", "1", "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    assert sorted(p.name for p in out.iterdir()) == sorted(iso.OUTPUT_FILES)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cases.yaml", "iso", "short.yaml"]
    text = (out / "calibration.yaml").read_text()
    assert text.startswith("# fdi-drake calibrate-isolation")
    fragment = yaml.safe_load(text)
    assert list(fragment) == ["isolation"]
    tols = fragment["isolation"]
    assert list(tols) == ["settle_time", "rel_tols", "zero_floors"]
    scenario = load_scenario(source)
    names, nominal = scenario.vehicle().parameter_names, scenario.theta_nominal()
    assert set(tols["rel_tols"]) == {n for n, x in zip(names, nominal) if x != 0.0}
    assert set(tols["zero_floors"]) == {n for n, x in zip(names, nominal) if x == 0.0}
    merged = merge_fragment(scenario, fragment)     # pastes into the scenario
    assert merged.isolation.rel_tols == tols["rel_tols"]

    numbers = json.loads((out / "isolation_tolerances.json").read_text())
    assert numbers["tolerances"] == tols and numbers["margin"] == 1.5
    assert list(numbers["held_out"]) == ["0", "200"]          # candidates, ascending
    passed = [float(t) for t, row in numbers["held_out"].items()
              if all(r["wrong"] == 0 and r["decided"] > 0 for r in row.values())]
    assert tols["settle_time"] == min(passed)
    assert set(numbers["held_out"]["0"]) == {"t2 half", "t2 x0.6"}  # faulted runs only
    assert numbers["cases"]["t2 x0.6"]["faults"][0]["scale"]["a22"] == 0.6
    largest = numbers["largest_deviation_per_case"]
    assert list(largest) == ["fault-free", "t2 half", "t2 x0.6"]
    # T2's entries changed in both faulted runs: they count only in the fault-free one
    # (a22 is 0 in the plant: scaled, it did not change, and counts everywhere)
    for case in ("t2 half", "t2 x0.6"):
        assert [largest[case][p] for p in ("a12", "a32")] == [None] * 2
        assert largest[case]["a11"] is not None and largest[case]["a22"] is not None
    assert all(largest["fault-free"][p] is not None for p in names)
    # T1 and T2 are symmetric (A's columns [5, 0, 5], [5, 0, -5]): a11 and a12 share the
    # largest of a11 in every run and a12 in the fault-free one
    shared = max(max(largest[c]["a11"] for c in largest), largest["fault-free"]["a12"])
    assert tols["rel_tols"]["a11"] == tols["rel_tols"]["a12"] == pytest.approx(
        max(0.01, 1.5 * shared), rel=0.011, abs=2e-4)   # rounded up to 3 digits


@pytest.mark.parametrize("extra, scenario_text, message", [
    (["--fault-time", "100", "--cases", "c.yaml"], SHORT_3DOF,
     "--fault-time: only without --cases"),
    (["--settle-times", "-5"], SHORT_3DOF, "--settle-times: expected finite numbers"),
    (["--settle-times", "x"], SHORT_3DOF, "--settle-times: expected a number, got 'x'"),
    (["--fault-time", "5000"], SHORT_3DOF, "--fault-time: 5000 s is not within"),
    ([], SHORT_3DOF.replace("method: relative", "method: exhaustive"),
     "isolation.method must be relative with gate: true"),
    ([], SHORT_3DOF.replace("faults:\n  - {time: 900.0, scale: {a11: 0.5, a21: 0.5, a31: 0.5}}",
                            "faults: []"), "give --fault-time"),
    (["--cases", "missing.yaml"], SHORT_3DOF, "no such case file"),
    (["--workers", "0"], SHORT_3DOF, "--workers: must be"),
])
def test_calibrate_isolation_mistakes_are_one_line_and_write_nothing(tmp_path, capsys, extra,
                                                                    scenario_text, message):
    from fdi_drake.app.cli import main

    source = tmp_path / "short.yaml"
    source.write_text(scenario_text)
    out = tmp_path / "iso"
    extra = [str(tmp_path / a) if a.endswith(".yaml") else a for a in extra]
    assert main(["calibrate-isolation", str(source), "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fdi-drake: error: ") and message in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == [source]


# ------------------------------------------------------------ the command on recorded logs

# A digital 3-DOF (sensors.sampled: a run's log replays bit for bit, as in
# test_log_calibration), short, with T2 halved in one of its runs; the detector quiet and
# the gate's rate loose enough (the sampled velocity's error, the short convergence) for
# the gate to open on it
SAMPLED_3DOF = """\
duration: 1200.0
detection: {arm_time: 600.0, velocity_error_threshold: 1.0, nominal_error_threshold: 1.0}
sensors: {sampled: true}
isolation: {method: relative, gate: true, gate_rate_tol: 0.002}
integrator: {use_error_control: false, max_step_size: 0.05}
"""
T2_HALF = "- name: t2_half\n  faults: [{time: 300.0, scale: {a12: 0.5, a22: 0.5, a32: 0.5}}]\n"
T2_CASES = T2_HALF + SHORT_CASES.split("\n", 2)[2]   # and "t2 x0.6"


def test_calibrate_isolation_on_the_runs_logs_equals_it_on_the_runs(tmp_path, capsys):
    """The fault-free run and T2's two, simulated by calibrate-isolation, and the same
    runs as recorded logs (a CSV, logs.npz files: named by file and folder) with --logs:
    the same fragment and the same held-out table."""
    import json

    import yaml

    from fdi_drake.app.analyze import export_csv
    from fdi_drake.app.cli import main
    from fdi_drake.app.logstore import write_npz
    from fdi_drake.app.run import simulate

    source, cases = tmp_path / "sampled.yaml", tmp_path / "cases.yaml"
    source.write_text(SAMPLED_3DOF)
    cases.write_text(T2_CASES)
    scenario = load_scenario(source)
    base = iso.calibration_base(scenario)
    faulted = iso.load_cases(cases, base)
    for label, run in (("healthy", base), ("t2_half", faulted["t2_half"]),
                       ("t2 x0.6", faulted["t2 x0.6"])):
        result = simulate(run)
        assert result.error is None
        (tmp_path / label).mkdir()
        write_npz(tmp_path / label / "logs.npz", result.logs)
        result.logs.close()
    export_csv(tmp_path / "healthy" / "logs.npz", scenario, tmp_path / "healthy.csv")

    common = ["--cases", str(cases), "--settle-times", "0", "200", "--workers", "1", "--quiet"]
    assert main(["calibrate-isolation", str(source), "--out", str(tmp_path / "runs"),
                 *common]) == 0
    assert main(["calibrate-isolation", str(source), "--out", str(tmp_path / "logs"),
                 "--logs", str(tmp_path / "healthy.csv"), str(tmp_path / "t2_half" / "logs.npz"),
                 str(tmp_path / "t2 x0.6" / "logs.npz"), *common]) == 0
    assert capsys.readouterr().err == ""
    fragments = [yaml.safe_load((tmp_path / d / "calibration.yaml").read_text())
                 for d in ("runs", "logs")]
    assert fragments[0] == fragments[1]
    numbers = [json.loads((tmp_path / d / "isolation_tolerances.json").read_text())
               for d in ("runs", "logs")]
    assert numbers[0]["held_out"] == numbers[1]["held_out"]
    assert list(numbers[1]["cases"]) == ["healthy", "t2_half", "t2 x0.6"]
    assert numbers[1]["cases"]["t2_half"]["faults"][0]["scale"]["a12"] == 0.5
    largest = [n["largest_deviation_per_case"] for n in numbers]
    assert largest[1] == {"healthy": largest[0]["fault-free"], "t2_half": largest[0]["t2_half"],
                          "t2 x0.6": largest[0]["t2 x0.6"]}
    assert "# logs: healthy, t2_half, t2 x0.6 " in \
        (tmp_path / "logs" / "calibration.yaml").read_text()
    assert numbers[1]["judge"] == "parameters" and not numbers[1]["settle_time_given"]

    # a settle time given, held-out reports judged by component: written for the record
    given = tmp_path / "given"
    assert main(["calibrate-isolation", str(source), "--out", str(given), "--logs",
                 str(tmp_path / "healthy.csv"), str(tmp_path / "t2_half" / "logs.npz"),
                 str(tmp_path / "t2 x0.6" / "logs.npz"), "--cases", str(cases),
                 "--settle-time", "300", "--judge", "components", "--workers", "1",
                 "--quiet"]) == 0
    text = (given / "calibration.yaml").read_text()
    assert "# settle_time: given (--settle-time)" in text
    assert yaml.safe_load(text)["isolation"]["settle_time"] == 300.0
    record = json.loads((given / "isolation_tolerances.json").read_text())
    assert record["judge"] == "components" and record["settle_time_given"]
    assert list(record["held_out"]) == ["300"]
    assert set(record["held_out"]["300"]) == {"t2_half", "t2 x0.6"}


def test_log_cases_name_their_logs_and_the_others_are_fault_free(tmp_path):
    from fdi_drake.app.recorded_log import RecordedLog

    model = PAPER.vehicle()
    n = 2001
    log = RecordedLog(np.arange(n) * 0.5, np.zeros((n, model.nq)), np.zeros((n, model.nv)),
                      np.zeros((n, model.nu)))
    cases = tmp_path / "cases.yaml"
    cases.write_text(T2_HALF)
    got = iso.load_log_cases(cases, PAPER, {"a": log, "t2_half": log})
    assert list(got) == ["a", "t2_half"]
    assert got["a"].faults == [] and got["a"].duration == 1000.0
    assert got["t2_half"].faults[0].scale["a12"] == 0.5 and got["t2_half"].duration == 1000.0
    for text, match in [
            (T2_HALF.replace("t2_half", "t3"), r"cases\[0\]\.name: no log 't3' among"),
            (T2_HALF.replace("300.0", "1000.0"),
             r"faults\[0\]\.time: 1000 s is not before the end of its log \(1000 s\)"),
            ("- {name: t2_half, duration: 100, faults: []}\n", "keys name and faults"),
            ("- {name: t2_half, faults: []}\n", "a case needs faults")]:
        cases.write_text(text)
        with pytest.raises(ScenarioError, match=match):
            iso.load_log_cases(cases, PAPER, {"a": log, "t2_half": log})
    assert [iso.log_label(p) for p in ("x/run_1.csv.gz", "x/run_2.csv", "x/r3/logs.npz",
                                       "x/other.npz")] == ["run_1", "run_2", "r3", "other"]


@pytest.mark.parametrize("extra, message", [
    (["--twin"], "--twin: not with --logs"),
    (["--fault-time", "100"], "--fault-time: not with --logs"),
    (["--no-cases"], "--logs: give --cases"),
    (["--same-name"], "--logs: two logs named 'log'"),
    (["--short"], "short.csv: 500 s long, it does not reach detection.arm_time = 600 s"),
    (["--jitter"], "t2_half.csv: sample 5 is"),
    (["--judge", "thrusters"], "--judge: must be one of parameters, components, got"),
    (["--settle-time", "-1"], "--settle-time: expected a finite number of seconds >= 0"),
    (["--settle-time", "100", "--settle-times", "0", "100"],
     "--settle-time: not with --settle-times"),
])
def test_calibrate_isolation_log_mistakes_are_one_line_and_write_nothing(tmp_path, capsys,
                                                                        extra, message):
    from fdi_drake.app.cli import main
    from fdi_drake.app.recorded_log import RecordedLog, write_csv

    source, cases = tmp_path / "sampled.yaml", tmp_path / "cases.yaml"
    source.write_text(SAMPLED_3DOF)
    cases.write_text(T2_HALF)
    model = PAPER.vehicle()

    def log(name, duration):
        n = int(round(duration / 0.1)) + 1
        (tmp_path / name).parent.mkdir(exist_ok=True)
        write_csv(tmp_path / name, model, RecordedLog(np.arange(n) * 0.1, np.zeros((n, 3)),
                                                      np.zeros((n, 3)), np.zeros((n, 3))))
        return str(tmp_path / name)

    logs = [log("t2_half.csv", 1000.0)]
    args = ["--cases", str(cases)]
    if extra == ["--no-cases"]:
        args, extra = [], []
    elif extra == ["--same-name"]:
        logs, extra = [log("log.csv", 1000.0), log("b/log.csv.gz", 1000.0)], []
    elif extra == ["--short"]:
        logs, extra = [log("short.csv", 500.0)], []
    elif extra == ["--jitter"]:
        text = (tmp_path / "t2_half.csv").read_text().splitlines()
        row = text[6].split(",")
        row[0] = f"{float(row[0]) + 0.03:.6f}"
        (tmp_path / "t2_half.csv").write_text("\n".join(text[:6] + [",".join(row)] + text[7:]))
        extra = []
    before = sorted(tmp_path.rglob("*"))
    assert main(["calibrate-isolation", str(source), "--out", str(tmp_path / "iso"),
                 "--logs", *logs, *args, *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fdi-drake: error: ") and message in err and err.count("\n") == 1
    assert sorted(tmp_path.rglob("*")) == before
