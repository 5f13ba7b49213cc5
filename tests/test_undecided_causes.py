"""fdi_drake.fdi.undecided_causes and `fdi-drake explain`: every evaluation of a run gets
one cause, and the decided ones are the run's own decided reports."""

import json
import math

import numpy as np
import pytest

from fdi_drake.app.cli import main as cli
from fdi_drake.app.logstore import read_npz
from fdi_drake.config.scenario import Isolation, load_scenario
from fdi_drake.fdi import isolation
from fdi_drake.fdi.detection import DETECTION_FIELDS, INITIAL_DETECTION
from fdi_drake.fdi.undecided_causes import CAUSES, LOOK_AT, cause, cause_counts

SCENARIO = """\
duration: 1800.0
faults:
  - {time: 1200.0, scale: {a11: 0.5, a31: 0.5}}
detection: {arm_time: 600.0}
isolation: {method: relative, period: 10.0, gate: true, persistence: 3}
"""

N = 3
THETA = np.array([1.0, 2.0, 3.0])
QUIET = np.array(INITIAL_DETECTION)  # never unsettled, no alarm
FAULT = isolation.IsolationResult(np.array([1, 0, 0]), 1)


def detection_unsettled_at(t):
    d = QUIET.copy()
    d[DETECTION_FIELDS.index("last_velocity_exceed_time")] = t
    return d


def history(rows=5, first=THETA):
    """Five evaluations back (gate_window 50 s / period 10 s), the oldest `first`."""
    return np.array([first] + [THETA] * (rows - 1))


GATED = Isolation(method="relative", gate=True, gate_window=50.0, persistence=3)
UNGATED = Isolation(method="relative", persistence=3)
WAITING = Isolation(method="relative", gate=True, gate_window=50.0, from_arming=True)


@pytest.mark.parametrize("settings, theta_nominal, detection, past, result, raw, expected", [
    # three agreeing results: reported, whatever the gate
    (GATED, THETA, detection_unsettled_at(990.0), history(), isolation.no_fault(N),
     [isolation.no_fault(N)] * 2, "decided"),
    # the detector was unsettled 10 s ago, under the 50 s window
    (GATED, THETA, detection_unsettled_at(990.0), history(), isolation.undecided(N), [],
     "gate: detector"),
    # quiet, but the direction a window ago was another one
    (GATED, THETA, QUIET, history(first=np.array([3.0, 2.0, 1.0])),
     isolation.undecided(N), [], "gate: rate"),
    (UNGATED, np.full(N, math.nan), QUIET, history(), isolation.undecided(N), [],
     "no nominal yet"),
    (UNGATED, THETA, QUIET, history(), isolation.undecided(N), [], "over k_max"),
    # from_arming: not armed yet (QUIET's armed flag is 0) comes before the gate
    (WAITING, THETA, detection_unsettled_at(990.0), history(), isolation.undecided(N), [],
     "not armed"),
    # its own result is healthy, the one before named a fault
    (UNGATED, THETA, QUIET, history(), isolation.no_fault(N),
     [isolation.no_fault(N), FAULT], "persistence"),
])
def test_each_evaluation_gets_the_first_cause_that_held_it_back(
        settings, theta_nominal, detection, past, result, raw, expected):
    assert cause(settings, 1000.0, THETA, theta_nominal, past, detection, result,
                 raw) == expected


def test_counts_per_bin_from_a_start_time():
    # evaluations every 10 s to 100 s; the nominal known (latched) from 50 s; the estimate
    # at it, so each evaluation is healthy once the nominal is there
    ts = np.arange(0.0, 101.0, 10.0)
    nominal = np.where((ts < 50.0)[:, None], math.nan, THETA)
    logs = {"theta_hat": (ts, np.tile(THETA, (len(ts), 1))),
            "theta_nominal": (ts, nominal),
            "detection": (ts, np.tile(QUIET, (len(ts), 1))),
            "isolation": (ts[1:], np.column_stack([ts[1:], np.zeros((len(ts) - 1, N))]))}
    settings = Isolation(method="relative")
    counts = cause_counts(settings, None, logs, bin_width=30.0, start=20.0)

    def row(**n):
        return {c: n.get(c.replace(" ", "_"), 0) for c in CAUSES}

    # 20 | 30 40 50 | 60 70 80 | 90 100; nominal NaN at 20, 30, 40
    assert counts == [(0.0, row(no_nominal_yet=1)), (30.0, row(no_nominal_yet=2, decided=1)),
                      (60.0, row(decided=3)), (90.0, row(decided=2))]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("explain")
    scenario = folder / "s.yaml"
    scenario.write_text(SCENARIO)
    out = folder / "run"
    assert cli(["run", str(scenario), "--out", str(out), "--quiet"]) == 0
    return out


def explain(capsys, *args):
    capsys.readouterr()
    assert cli(["explain", *map(str, args)]) == 0
    return capsys.readouterr().out


def test_causes_add_up_to_the_runs_reports(run, capsys):
    reports = json.loads((run / "summary.json").read_text())["isolations"]
    written = sorted(p.name for p in run.iterdir())
    out = explain(capsys, run, "--bin", "300")
    table, advice = out.split("\n\n")
    lines = table.splitlines()
    assert lines[0] == "from (s) | " + " | ".join(CAUSES)
    rows = [[int(x) for x in line.split("|")] for line in lines[1:]]
    assert [r[0] for r in rows] == [0, 300, 600, 900, 1200, 1500]
    assert sum(sum(r[1:]) for r in rows) == len(reports)
    assert sum(r[1] for r in rows) == sum(x["status"] != "undecided" for x in reports)
    column = {c: 1 + i for i, c in enumerate(CAUSES)}
    # NS-AID converging, then the fault: the gate waits for the detector (27 of 30
    # evaluations from 1200 s, as measured); persistence holds back the first results
    # once it opens
    assert rows[0][column["gate: detector"]] == 29
    assert rows[4][column["gate: detector"]] >= 20
    assert sum(r[column["persistence"]] for r in rows) > 0
    # below the table: each undecided cause that occurs, its count and what to look at
    totals = {c: sum(r[column[c]] for r in rows) for c in CAUSES[1:]}
    assert advice.splitlines() == [f"{c} ({n}): look at {LOOK_AT[c]}"
                                   for c, n in totals.items() if n]
    assert sorted(p.name for p in run.iterdir()) == written  # it writes nothing

    # --from: the bins from then on, counted as before; --json: the library's counts
    later = explain(capsys, run, "--bin", "300", "--from", "1200").split("\n\n")[0]
    assert later.splitlines() == [lines[0]] + lines[-2:]
    document = json.loads(explain(capsys, run, "--bin", "300", "--json"))
    scenario = load_scenario(run / "scenario.yaml")
    with read_npz(run / "logs.npz") as logs:
        counts = cause_counts(scenario.isolation, scenario.vehicle().index, logs, 300.0)
    assert document == {"bin_s": 300.0, "from_s": 0.0, "causes": list(CAUSES),
                        "bins": [{"from_s": b, "counts": c} for b, c in counts]}
    assert [[b["from_s"], *b["counts"].values()] for b in document["bins"]] == rows


def one_line_error(capsys, args, expected):
    capsys.readouterr()
    assert cli(["explain", *map(str, args)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and expected in captured.err, captured.err


def test_a_folder_that_is_not_a_run_is_one_line(tmp_path, capsys):
    one_line_error(capsys, [tmp_path], "logs.npz: not found")
    (tmp_path / "logs.npz").write_text("not a zip")
    one_line_error(capsys, [tmp_path], "scenario.yaml: not found")
    (tmp_path / "scenario.yaml").write_text("duration: 10.0\n")
    one_line_error(capsys, [tmp_path], "logs.npz: not a readable logs.npz")
    np.savez(tmp_path / "logs.npz", q=np.zeros((2, 3)), q_t=np.zeros(2))
    one_line_error(capsys, [tmp_path], "missing signal(s) theta_hat, theta_nominal, "
                                       "detection, isolation")


@pytest.mark.parametrize("args, expected", [
    (["--bin", "0"], "--bin: expected a number of seconds > 0, got '0'"),
    (["--bin", "-300"], "--bin: expected a number of seconds > 0, got '-300'"),
    (["--bin", "inf"], "--bin: expected a number of seconds > 0"),
    (["--bin", "wide"], "--bin: expected a number, got 'wide'"),
    (["--from", "x"], "--from: expected a number, got 'x'"),
    (["--from", "nan"], "--from: expected a finite number of seconds, got 'nan'"),
])
def test_bad_bin_or_start_is_one_line(tmp_path, capsys, args, expected):
    one_line_error(capsys, [tmp_path, *args], expected)


def test_from_arming_keeps_every_report_undecided_until_the_detector_arms():
    from fdi_drake.fdi.isolation_report import evaluate_with_history

    wrong = THETA * np.array([2.0, 1.0, 1.0])  # m doubled: a fault set for the method
    armed = QUIET.copy()
    armed[DETECTION_FIELDS.index("armed")] = 1.0
    settings = Isolation(method="relative", k_max=2, from_arming=True)
    before = evaluate_with_history(settings, 100.0, wrong, THETA, history(), QUIET)
    after = evaluate_with_history(settings, 100.0, wrong, THETA, history(), armed)
    assert before.k is None and after.k == 1 and list(after.flags) == [1, 0, 0]
    plain = Isolation(method="relative", k_max=2)  # off: the paper's behaviour
    assert evaluate_with_history(plain, 100.0, wrong, THETA, history(), QUIET).k == 1
