"""The isolability campaign: metrics on synthetic logs, a real two-case campaign in worker
processes, and ``fdi-drake isolability`` end to end (outputs, one-line errors)."""

import csv
import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.fdi import isolation
from fdi_drake.app.campaign import (
    CSV_FIELDS,
    OUTPUT_FILES,
    CampaignError,
    Case,
    campaign_cases,
    case_metrics,
    case_scenario,
    check_methods,
    check_workers,
    default_parameters,
    figure_isolability,
    markdown_table,
    run_campaign,
    write_campaign,
)
from fdi_drake.app.cli import main
from fdi_drake.fdi.detection import DETECTION_FIELDS
from fdi_drake.systems.diagram import LOGGED_SIGNALS
from fdi_drake.models.uuv3dof.parameters import INDEX, NUM_PARAMETERS, PAPER_TRUE, PARAMETER_NAMES
from fdi_drake.config.scenario import Detection, Fault, Isolation, Scenario, load_scenario

from _helpers import NOMINAL, scaled

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper_3dof.yaml"
CONVERGED = {name: float(value) for name, value in zip(PARAMETER_NAMES, PAPER_TRUE)}


def converged_scenario(duration, arm_time, **changes):
    """The paper's study with the estimator starting at the true parameters."""
    return Scenario(duration=duration, initial_estimate=dict(CONVERGED),
                    detection=Detection(arm_time=arm_time), name="converged", **changes)


# ----------------------------------------------------------------------- synthetic logs

LOG_PERIOD = 0.1


#: Estimates that the exhaustive QS-FI isolates as:
RIGHT = 3.0 * scaled(a11=0.5)                   # {a11} (at another scale: QS-FI is projective)
WRONG_ONE = scaled(a12=0.5)                     # {a12}
WRONG_TWO = scaled(a11=0.5, d1_11=1.5)          # {a11, d1_11}
UNDECIDED = scaled(m11=1.5, d1_22=0.5, d2_33=1.6, d3_11=0.4, a12=1.7, a23=0.3, a33=1.5)


def test_the_synthetic_estimates_isolate_as_intended():
    def faulty(theta):
        r = isolation.isolate(NOMINAL, theta, "exhaustive")
        return r.k, [PARAMETER_NAMES[i] for i in r.faulty]

    assert faulty(NOMINAL) == (0, [])
    assert faulty(RIGHT) == (1, ["a11"])
    assert faulty(WRONG_ONE) == (1, ["a12"])
    assert faulty(WRONG_TWO) == (2, ["d1_11", "a11"])
    assert faulty(UNDECIDED) == (None, [])


def fake_logs(duration, estimate, onsets, period=10.0):
    """Logs shaped like FdiDiagram.logs: estimate(t) -> theta_hat; onsets = {field: [t]}
    (velocity_onset_time / nominal_onset_time); isolator evaluations every `period` s."""
    t = np.round(np.arange(0.0, duration + LOG_PERIOD / 2, LOG_PERIOD), 9)
    theta_hat = np.array([estimate(ti) for ti in t])
    detection = np.tile(np.array([1.0, 0.0, 0.0, math.nan, math.nan, -math.inf, -math.inf]),
                        (len(t), 1))
    for field, times in onsets.items():
        column = DETECTION_FIELDS.index(field)
        for onset in sorted(times):
            detection[t >= onset, column] = onset
    report = np.full((len(t), 2 + NUM_PARAMETERS), -1.0)
    report[:, 0] = np.where(t >= period, np.floor(t / period + 1e-9) * period, math.nan)
    logs = {"theta_hat": (t, theta_hat),
            "theta_nominal": (t, np.tile(NOMINAL, (len(t), 1))),
            "detection": (t, detection),
            "isolation": (t, report)}
    # Only these are read; the rest are there so the dict looks like a real run's logs.
    for name in LOGGED_SIGNALS:
        logs.setdefault(name, (t, np.zeros((len(t), 3))))
    return logs


def piecewise(*pieces, default=NOMINAL):
    """estimate(t) = the theta of the first (start, end, theta) with start < t < end."""
    def estimate(t):
        for start, end, theta in pieces:
            if start < t < end:
                return theta
        return default
    return estimate


SYNTHETIC = Scenario(duration=200.0, detection=Detection(arm_time=20.0),
                     faults=[Fault(time=100.0, scale={"a11": 0.5})])


def test_case_metrics_on_synthetic_logs():
    logs = fake_logs(200.0, piecewise(
        (5, 15, WRONG_ONE),      # t = 10: wrong, but before arming: not counted
        (25, 35, WRONG_ONE),     # t = 30: a false isolation before the fault: wrong
        (45, 55, UNDECIDED),     # t = 50: undecided: never wrong
        (100, 135, WRONG_TWO),   # t = 110, 120, 130: {a11, d1_11}: wrong
        (135, 145, RIGHT),       # t = 140: first right report
        (145, 155, UNDECIDED),   # t = 150: undecided again
        (155, 1e9, RIGHT),       # t = 160..200: right (at t = 100 still the nominal: right)
    ), {"nominal_onset_time": [50.0, 100.3], "velocity_onset_time": [101.0]})
    rows = case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive", "fast"))
    assert [r["method"] for r in rows] == ["exhaustive", "fast"]
    expected = {"parameter": "a11", "factor": 0.5, "detected_delay_s": 0.3,
                "isolated": True, "isolation_delay_s": 40.0, "final_correct": True,
                "wrong_reports": 4, "first_wrong_s": 30.0, "error": None}
    for row in rows:
        assert {k: row[k] for k in expected} == expected, row["method"]


def test_case_metrics_misses_and_diverged_runs():
    # Never exactly {a11}: always the pair after the fault; no onset after the fault.
    logs = fake_logs(200.0, piecewise((100, 1e9, WRONG_TWO)), {"nominal_onset_time": [60.0]})
    (row,) = case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive",))
    assert row["detected_delay_s"] is None
    assert not row["isolated"] and row["isolation_delay_s"] is None
    assert not row["final_correct"]
    assert row["wrong_reports"] == 10 and row["first_wrong_s"] == 110.0  # t = 110..200

    # Right at the end, but not at the last report.
    logs = fake_logs(200.0, piecewise((100, 195, RIGHT), (195, 1e9, WRONG_ONE)), {})
    (row,) = case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive",))
    assert row["isolated"] and row["isolation_delay_s"] == 10.0
    assert not row["final_correct"] and row["wrong_reports"] == 1
    assert row["first_wrong_s"] == 200.0

    # A run that stopped early counts as not isolated, whatever it logged.
    logs = fake_logs(150.0, piecewise((100, 1e9, RIGHT)), {"velocity_onset_time": [100.1]})
    (row,) = case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive",),
                          error="simulation stopped at t = 150 s: boom")
    assert row["error"] == "simulation stopped at t = 150 s: boom"
    assert not row["isolated"] and row["isolation_delay_s"] is None
    assert not row["final_correct"]
    assert row["detected_delay_s"] == pytest.approx(0.1) and row["wrong_reports"] == 0


def test_no_fault_after_the_fault_is_a_miss_not_a_wrong_report():
    # The estimate stays nominal until t = 150: "no fault" at t = 110..140 is late, not wrong.
    logs = fake_logs(200.0, piecewise((145, 1e9, RIGHT)), {})
    (row,) = case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive",))
    assert row["healthy_reports_after_fault"] == 4 and row["wrong_reports"] == 0
    assert row["isolated"] and row["isolation_delay_s"] == 50.0


def test_no_fault_under_an_alarm_is_unexplained_counted_apart():
    # Detected at 100.1 s (the nominal alarm stays on), but the estimate only moves at
    # 145 s: the "no fault" reports at 110..140 s are unexplained, neither miss nor wrong.
    logs = fake_logs(200.0, piecewise((145, 1e9, RIGHT)), {"nominal_onset_time": [100.1]})
    t, detection = logs["detection"]
    detection[t >= 100.1, DETECTION_FIELDS.index("nominal_alarm")] = 1.0
    (row,) = case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive",))
    assert row["unexplained_reports"] == 4 and row["healthy_reports_after_fault"] == 0
    assert row["wrong_reports"] == 0
    assert row["isolated"] and row["isolation_delay_s"] == 50.0 and row["final_correct"]


def test_case_metrics_uses_the_scenarios_isolator_settings():
    # With k_max = 1 the pair {a11, d1_11} is undecided, hence not wrong.
    logs = fake_logs(200.0, piecewise((100, 135, WRONG_TWO), (135, 1e9, RIGHT)), {})
    narrow = dataclasses.replace(SYNTHETIC, isolation=Isolation(k_max=1))
    (wide,) = case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive",))
    (row,) = case_metrics(narrow, logs, "a11", 100.0, ("exhaustive",))
    assert wide["wrong_reports"] == 3
    assert row["wrong_reports"] == 0 and row["isolation_delay_s"] == 40.0


def test_markdown_and_files_from_rows(tmp_path):
    logs = fake_logs(200.0, piecewise((100, 135, WRONG_TWO), (135, 1e9, RIGHT)), {
        "velocity_onset_time": [100.2]})
    rows = (case_metrics(SYNTHETIC, logs, "a11", 100.0, ("exhaustive", "relative"))
            + case_metrics(SYNTHETIC, fake_logs(200.0, piecewise(), {}), "a12", 100.0,
                           ("exhaustive", "relative"), factor=0.5))
    text = markdown_table(rows)
    assert "| `a11` | 0.5 | 0.2 s | isolated after 40 s | 3 |" in text
    # The estimate stays nominal: "no fault" at each of the 10 evaluations after it, a
    # miss rather than a wrong report.
    assert "| `a12` | 0.5 | not detected | missed | 0 |" in text
    assert rows[-1]["healthy_reports_after_fault"] == 10
    assert "- **exhaustive**: 1/2 isolated, median isolation delay 40 s, 1 case with wrong" \
           in text
    out = write_campaign(rows, tmp_path / "out", scenario=SYNTHETIC)
    assert sorted(p.name for p in out.iterdir()) == sorted(OUTPUT_FILES)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging left


# ----------------------------------------------------------------------- settings


def test_default_cases_of_the_paper():
    scenario = load_scenario(PAPER)
    names = default_parameters(scenario)
    assert len(names) == 21
    assert names == tuple(n for n, v in zip(PARAMETER_NAMES, scenario.theta_nominal()) if v)
    cases = campaign_cases(scenario)
    assert len(cases) == 42
    assert cases[:2] == [Case("m11", 0.7, 1200.0), Case("m11", 1.3, 1200.0)]
    one = case_scenario(scenario, cases[1])
    assert one.faults == [Fault(time=1200.0, scale={"m11": 1.3})]
    assert scenario.faults != one.faults  # the base is left alone


@pytest.mark.parametrize("kwargs, setting, detail", [
    ({"parameters": ["a44"]}, "parameters", "unknown parameter 'a44'"),
    ({"parameters": ["m12"]}, "parameters", "m12 is 0"),
    ({"parameters": []}, "parameters", "no parameters"),
    ({"factors": [0.0]}, "factors", "0 is not a valid factor"),
    ({"factors": [-0.5]}, "factors", "-0.5 is not a valid factor"),
    ({"factors": [math.nan]}, "factors", "nan is not a valid factor"),
    ({"factors": [math.inf]}, "factors", "inf is not a valid factor"),
    ({"factors": [1.0]}, "factors", "not a fault"),
    ({"fault_time": 3600.0}, "fault_time", "not before the end"),
    ({"fault_time": -1.0}, "fault_time", ">= 0"),
])
def test_bad_campaign_settings(kwargs, setting, detail):
    with pytest.raises(CampaignError) as e:
        campaign_cases(load_scenario(PAPER), **kwargs)
    assert e.value.setting == setting and detail in str(e.value)
    assert "\n" not in str(e.value)


def test_bad_methods_and_workers():
    with pytest.raises(CampaignError, match="unknown method 'exhaustiv'.*did you mean"):
        check_methods(["exhaustiv"])
    with pytest.raises(CampaignError, match="must be >= 1"):
        check_workers(0)
    assert check_methods(["fast", "exhaustive", "fast"]) == ("fast", "exhaustive")
    assert check_workers(None) >= 1


# ----------------------------------------------------------------------- offsets


def fake_scenario(**changes):
    """The 1-DOF fake model's scenario with its linear drag d1 = 0 in the plant."""
    return Scenario(model="mass_damper", duration=200.0, true_parameters={"d1": 0.0},
                    **changes)


def test_natural_scales_are_the_blocks_size_in_each_entrys_dimension(mass_damper):
    theta = np.array([2.0, 0.0, 0.3, 4.0])
    # Without weights: the RMS of the block's non-zero entries (D: d2 alone).
    np.testing.assert_allclose(mass_damper.natural_scales(theta), [2.0, 0.3, 0.3, 4.0])
    # With weights (a size squared per entry): d2 is twice d1's size, so d1's scale is half
    # of d2's value.
    weighted = type("Weighted", (type(mass_damper),),
                    {"gain_weights": np.array([1.0, 1.0, 4.0, 1.0])})()
    np.testing.assert_allclose(weighted.natural_scales(theta), [2.0, 0.15, 0.3, 4.0])
    # A block with no non-zero entry has no scale.
    assert np.isnan(mass_damper.natural_scales(np.array([2.0, 0.0, 0.0, 4.0]))[1:3]).all()


def test_bluerov2_natural_scales_have_each_entrys_dimension():
    from fdi_drake.models.bluerov2_heavy import parameters as P
    scenario = load_scenario(ROOT / "scenarios" / "bluerov2_heavy.yaml")
    model, theta = scenario.vehicle(), scenario.theta_true()
    scale = dict(zip(model.parameter_names, model.natural_scales(theta)))
    mass = np.diag(P.RIGID_BODY_MASS + P.ADDED_MASS)
    # m12 (a mass coupling) is mass-sized, m45 (a product of inertia) inertia-sized, m14
    # (a mass times an arm) in between.
    assert mass[:3].min() <= scale["m12"] <= mass[:3].max()
    assert mass[3:].min() <= scale["m45"] <= mass[3:].max()
    assert scale["m45"] < scale["m14"] < scale["m12"]
    # a15 (T5's X force per unit thrust) sized like A's force rows (0.71-1), a65 (its yaw
    # moment) like the moment rows (arms of 0.1-0.2 m).
    a = P.actuator_matrix(P.THRUSTER_POSITIONS, P.THRUSTER_DIRECTIONS)
    assert 0.7 <= scale["a15"] <= 1.0
    assert np.abs(a[3:][a[3:] != 0]).min() <= scale["a65"] <= np.abs(a[3:]).max()


def test_offset_cases_for_the_zero_parameters(mass_damper):
    scenario = fake_scenario()
    # Without offsets d1 is skipped (a factor cannot move it) and refused when named.
    assert [c.parameter for c in campaign_cases(scenario, factors=[0.5], fault_time=100.0)] \
        == ["m", "d2", "a"]
    with pytest.raises(CampaignError, match="d1 is 0 in the plant"):
        campaign_cases(scenario, ["d1"], [0.5], 100.0)
    cases = campaign_cases(scenario, factors=[0.5, 1.5], fault_time=100.0, offsets=[0.2, -0.2])
    assert [c.label for c in cases] == [
        "m x0.5", "m x1.5", "d1 +0.06 (+0.2 scale)", "d1 -0.06 (-0.2 scale)",
        "d2 x0.5", "d2 x1.5", "a x0.5", "a x1.5"]
    assert cases[2] == Case("d1", None, 100.0, offset=0.06, offset_units=0.2)
    assert case_scenario(scenario, cases[3]).faults == [Fault(time=100.0, offset={"d1": -0.06})]
    assert [c.parameter for c in campaign_cases(scenario, ["d1"], [0.5], 100.0, [1.0])] == ["d1"]
    # No non-zero entry in d1's block: nothing to size the offset from.
    with pytest.raises(CampaignError, match="d1: no non-zero parameter in its block"):
        campaign_cases(Scenario(model="mass_damper", true_parameters={"d1": 0.0, "d2": 0.0}),
                       ["d1"], [0.5], 1.0, [0.2])


@pytest.mark.parametrize("offsets, detail", [
    ([0.0], "0 is not a fault"), ([math.nan], "nan is not a valid offset"),
    ([math.inf], "inf is not a valid offset"), (["half"], "expected a number"),
])
def test_bad_offsets(offsets, detail):
    with pytest.raises(CampaignError) as e:
        campaign_cases(load_scenario(PAPER), offsets=offsets)
    assert e.value.setting == "offsets" and detail in str(e.value)


def test_offset_rows_in_the_table_csv_and_summaries(tmp_path):
    logs = fake_logs(200.0, piecewise((135, 1e9, RIGHT)), {"velocity_onset_time": [100.2]})
    rows = (case_metrics(SYNTHETIC, logs, "a11", 100.0, ("relative",), factor=0.5)
            + case_metrics(SYNTHETIC, fake_logs(200.0, piecewise(), {}), "a11", 100.0,
                           ("relative",), offset=-0.123, offset_units=-0.2))
    assert rows[1]["factor"] is None and rows[1]["offset"] == -0.123
    assert "offset" not in rows[0]
    text = markdown_table(rows)
    assert "| parameter | fault | detected after | relative |" in text
    assert "| `a11` | 0.5 | 0.2 s | isolated after 40 s | 0 |" in text
    assert "| `a11` | -0.123 (-0.2 scale) | not detected | missed | 0 |" in text
    assert "  - scaled (non-zero in the plant): 1/1 isolated" in text
    assert "  - offset (zero in the plant): 0/1 isolated" in text
    case = Case("a11", None, 100.0, offset=-0.123, offset_units=-0.2)
    out = write_campaign(rows, tmp_path / "out", scenario=SYNTHETIC,
                         cases=[Case("a11", 0.5, 100.0), case])
    with open(out / "isolability.csv", newline="") as f:
        written = list(csv.DictReader(f))
    assert [(r["factor"], r["offset_units"], r["offset"]) for r in written] == [
        ("0.5", "", ""), ("", "-0.2", "-0.123")]
    document = json.loads((out / "campaign.json").read_text())
    assert document["settings"]["factors"] == [0.5]
    assert document["settings"]["offsets"] == [-0.2]
    assert document["settings"]["offset_scales"] == {"a11": 0.615}
    assert document["summary_by_kind"]["relative"]["offset"]["isolated"] == 0
    # Offsets alone: no summary of a kind with no case.
    only = markdown_table(rows[1:])
    assert "- **relative**: 0/1 isolated" in only and "  - " not in only


# ----------------------------------------------------------------------- a real campaign


def test_real_campaign_in_two_workers():
    scenario = converged_scenario(300.0, 20.0)
    cases = campaign_cases(scenario, ["a11", "d2_22"], [0.5], 100.0)
    seen = []
    rows = run_campaign(scenario, cases, ("exhaustive", "fast", "relative"), workers=2,
                        progress=lambda *a: seen.append(a))
    assert sorted(done for done, *_ in seen) == [1, 2]
    assert {case for _, _, case, _, _ in seen} == set(cases)
    assert [(r["parameter"], r["method"]) for r in rows] == [
        (p, m) for p in ("a11", "d2_22") for m in ("exhaustive", "fast", "relative")]
    table = {(r["parameter"], r["method"]): r for r in rows}
    for row in rows:
        assert row["error"] is None and row["factor"] == 0.5
        # The fault shows in both signals at the first detector sample after it.
        assert 0 < row["detected_delay_s"] <= 0.5
        # The estimator starts converged: nothing is reported before the fault.
        assert row["first_wrong_s"] is None or row["first_wrong_s"] > 100.0
    for parameter in ("a11", "d2_22"):
        exhaustive = table[(parameter, "exhaustive")]
        # QS-FI reports larger sets while NS-AID re-converges, then exactly the parameter
        # from t = 170 s on (a11: k = 3, 2, 2 at 140-160 s; d2_22: 4-5 parameters).
        assert exhaustive["isolated"], exhaustive
        assert 30.0 <= exhaustive["isolation_delay_s"] <= 100.0
        assert exhaustive["final_correct"]
        assert exhaustive["wrong_reports"] >= 1
        # `fast` is exact: the same flags, so the same metrics.
        fast = table[(parameter, "fast")]
        assert {**fast, "method": "exhaustive"} == exhaustive


#: Every CAMPAIGN_STRIDE-th case of the committed paper campaign is re-simulated by the
#: test below (6 of 42: both factors, every block); `make isolability` re-makes them all.
CAMPAIGN_STRIDE = 7


@pytest.mark.slow
def test_paper_campaign_every_single_fault_is_isolated_and_docs_are_current():
    # Issue 3, item 3: each of the 21 non-zero parameters x 0.7 and x 1.3 at 1200 s of the
    # 3600 s paper run. In the table committed in docs/isolability/ (and quoted in the
    # docs) relative+gate isolates every one by the end of the run and never reports a
    # wrong set; a sixth of its cases, re-simulated, give their committed rows exactly
    # (wall times aside). The whole campaign takes 42 runs of 3600 s: too long for the
    # test suite (about 5 min on 2 free cores), so the rows of the other cases rest on
    # the same code re-made by `make isolability`.
    committed = json.loads((ROOT / "docs" / "isolability" / "campaign.json").read_text())
    settings = committed["settings"]
    scenario = load_scenario(ROOT / settings["scenario_file"])
    cases = campaign_cases(scenario, settings["parameters"], settings["factors"],
                           settings["fault_time"])
    assert len(cases) == 42 and set(settings["parameters"]) == set(default_parameters(scenario))
    methods = settings["methods"]
    assert [(r["parameter"], r["factor"], r["method"]) for r in committed["rows"]] == [
        (c.parameter, c.factor, m) for c in cases for m in methods]
    for row in committed["rows"]:
        if row["method"] == "relative+gate":
            assert row["isolated"] and row["final_correct"], row
            assert row["wrong_reports"] == 0, row
    checked = cases[::CAMPAIGN_STRIDE]
    assert {c.factor for c in checked} == set(settings["factors"])
    rows = run_campaign(scenario, checked, methods, workers=2)

    def decisive(row):
        return {k: v for k, v in row.items() if k != "wall_time_s"}

    expected = [r for i, c in enumerate(cases) if i % CAMPAIGN_STRIDE == 0
                for r in committed["rows"][i * len(methods):(i + 1) * len(methods)]]
    assert [decisive(r) for r in rows] == [decisive(r) for r in expected]


# ----------------------------------------------------------------------- command line


def cli(*args):
    return subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, check=False)


TINY = ("duration: 60\ndetection: {arm_time: 10}\n"
        "initial_estimate: {" + ", ".join(f"{k}: {v!r}" for k, v in CONVERGED.items()) + "}\n"
        "faults: [{time: 5, scale: {d1_11: 2.0}}]\n")  # replaced by the campaign's fault


def test_cli_tiny_campaign_writes_every_output(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    out = tmp_path / "iso"
    result = cli("isolability", path, "--out", out, "--parameters", "a11", "--factors", "0.5",
                 "--fault-time", "30", "--workers", "1")
    assert result.returncode == 0, result.stderr
    assert "[1/1] a11 x0.5 done in" in result.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(OUTPUT_FILES)
    with open(out / "isolability.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == CSV_FIELDS
    assert [(r["parameter"], r["factor"], r["method"]) for r in rows] == [
        ("a11", "0.5", "exhaustive"), ("a11", "0.5", "relative+gate")]
    assert all(float(r["detected_delay_s"]) <= 0.5 for r in rows)
    md = (out / "isolability.md").read_text()
    assert "| parameter | factor | detected after | exhaustive | exhaustive wrong reports |" in md
    assert md.count("\n| `a11` | 0.5 |") == 1
    assert "- **exhaustive**: " in md and "- **relative+gate**: " in md
    assert (out / "isolability.png").stat().st_size > 10_000
    document = json.loads((out / "campaign.json").read_text())
    assert document["settings"]["fault_time"] == 30.0
    assert document["settings"]["parameters"] == ["a11"]
    assert "faults: []" in document["settings"]["scenario_yaml"]
    assert len(document["rows"]) == 2


def test_cli_offset_campaign_on_the_fake_model(mass_damper, tmp_path, capsys):
    # d1 = 0 in the plant: the campaign adds +-0.5 x its scale (d2's 0.3) at 100 s. In
    # process (one worker), where the fake model is registered.
    path = tmp_path / "fake.yaml"
    path.write_text("model: mass_damper\nduration: 200\ntrue_parameters: {d1: 0.0}\n"
                    "initial_estimate: {m: 2.0, d1: 0.0, d2: 0.3, a: 4.0}\n"
                    "detection: {arm_time: 10}\n")
    out = tmp_path / "iso"
    assert main(["isolability", str(path), "--out", str(out), "--parameters", "d1", "a",
                 "--factors", "0.5", "--offsets", "0.5", "-0.5", "--fault-time", "100",
                 "--methods", "relative", "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert "3 cases (1 parameters x 1 factors, 1 zero parameters x 2 offsets" in err
    assert "d1 +0.15 (+0.5 scale) done in" in err
    document = json.loads((out / "campaign.json").read_text())
    rows = document["rows"]
    assert [(r["parameter"], r["factor"], r.get("offset")) for r in rows] == [
        ("d1", None, 0.15), ("d1", None, -0.15), ("a", 0.5, None)]
    for row in rows:  # every fault reaches the plant: detected, without a diverged run
        assert row["error"] is None and row["detected_delay_s"] is not None, row
    assert document["settings"]["offset_scales"] == {"d1": 0.3}


def test_cli_quiet_campaign_prints_nothing(tmp_path, capsys):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY.replace("duration: 60", "duration: 15"))
    code = main(["isolability", str(path), "--out", str(tmp_path / "o"), "--parameters",
                 "a11", "--factors", "0.5", "--fault-time", "12", "--methods", "fast",
                 "--quiet"])
    assert code == 0
    assert capsys.readouterr().err == ""
    assert (tmp_path / "o" / "isolability.md").exists()


BAD_ARGUMENTS = [
    (["--parameters", "a44"], "--parameters: unknown parameter 'a44'"),
    (["--factors", "0"], "--factors: 0 is not a valid factor"),
    (["--fault-time", "60"], "--fault-time: 60 s is not before the end"),
]
MORE_BAD_ARGUMENTS = [
    (["--offsets", "0"], "--offsets: 0 is not a fault"),
    (["--offsets", "0.2", "inf"], "--offsets: inf is not a valid offset"),
    (["--offsets", "big"], "--offsets: expected a number"),
    (["--factors", "0.5", "-2"], "--factors: -2 is not a valid factor"),
    (["--factors", "nan"], "--factors: nan"),
    (["--factors", "half"], "--factors: expected a number"),
    (["--fault-time", "-1"], "--fault-time: must be finite and >= 0"),
    (["--methods", "relatve"], "--methods: unknown method 'relatve'"),
    (["--workers", "0"], "--workers: must be >= 1"),
    (["--workers", "two"], "--workers: expected an integer"),
]


@pytest.mark.parametrize("extra, message", BAD_ARGUMENTS)
def test_cli_bad_input_is_one_line_exit_2_nothing_written(tmp_path, extra, message):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    out = tmp_path / "iso"
    fault_time = [] if "--fault-time" in extra else ["--fault-time", "30"]
    result = cli("isolability", path, "--out", out, *fault_time, *extra)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["tiny.yaml"]


@pytest.mark.parametrize("extra, message", MORE_BAD_ARGUMENTS + [
    (["--parameters", "a11", "a4"], "--parameters: unknown parameter 'a4'"),
])
def test_more_bad_input_in_process(tmp_path, capsys, extra, message):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    out = tmp_path / "iso"
    fault_time = [] if "--fault-time" in extra else ["--fault-time", "30"]
    assert main(["isolability", str(path), "--out", str(out), *fault_time, *extra]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], lines
    assert not out.exists()


def test_cli_bad_scenario_is_one_line(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("duration: -3\n")
    assert main(["isolability", str(path), "--out", str(tmp_path / "o")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "duration" in lines[0]
    assert not (tmp_path / "o").exists()


def test_gated_method_label_turns_the_gate_on():
    from fdi_drake.app.campaign import method_settings
    scenario = Scenario()
    assert method_settings(scenario, "relative").gate is False
    gated = method_settings(scenario, "relative+gate")
    assert gated.gate is True and gated.method == "relative"
    with pytest.raises(CampaignError, match="relative\\+gat"):
        check_methods(["relative+gat"])


def test_figure_wraps_many_parameters_onto_rows_of_equal_length():
    """85 parameters (the BlueROV2's) wrap onto 3 rows of at most 29 columns, one colour
    scale for all; 34 (the 3-DOF's) stay on one row."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def rows_for(n):
        return [dict(parameter=f"p{j}", factor=0.5, method="relative+gate", isolated=j % 3 != 0,
                     isolation_delay_s=60.0 + j, wrong_reports=int(j == 4), error=None)
                for j in range(n)]

    fig = figure_isolability(rows_for(85))
    heatmaps = [ax for ax in fig.axes if ax.get_xticklabels()]
    columns = [len(ax.get_xticklabels()) for ax in heatmaps if ax.get_label() != "<colorbar>"]
    assert columns == [29, 29, 27]
    assert heatmaps[0].get_xticklabels()[0].get_text() == "p0"
    assert heatmaps[2].get_xticklabels()[-1].get_text() == "p84"
    assert len(fig.axes) == 4  # the three rows and one colour bar
    plt.close(fig)
    fig = figure_isolability(rows_for(34))
    assert len(fig.axes) == 2
    plt.close(fig)
