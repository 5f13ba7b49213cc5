"""tools/tune_bluerov2_baselines.py: the tuning runs and how a value is chosen."""

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))  # the tool imports its sibling tools
_spec = importlib.util.spec_from_file_location("tune_bluerov2_baselines",
                                               ROOT / "tools" / "tune_bluerov2_baselines.py")
tune = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tune)


def test_tuning_runs_have_t6_not_the_comparisons_t5_and_calibration_seeds():
    base = tune.load_scenario(tune.BASELINES)
    assert {n for f in base.faults for n in f.scale} == {f"a{i}5" for i in range(1, 7)}
    s = tune.tuning_scenario(base, "rls", 0.999, 1002)
    assert len(s.faults) == 1 and s.faults[0].time == 2000.0
    assert s.faults[0].scale == {f"a{i}6": 0.5 for i in range(1, 7)}
    assert s.estimator.method == "rls" and s.estimator.forgetting_factor == 0.999
    assert s.sensors.seed == 1002 and s.current.seed == 1002
    e = tune.tuning_scenario(base, "ekf", 1e-4, 1001).estimator
    assert e.method == "ekf" and e.process_noise_theta_relative == 1e-4
    assert e.forgetting_factor == base.estimator.forgetting_factor


def test_lowest_criterion_wins_and_near_ties_go_to_the_better_tracked_t6():
    assert tune.chosen({1: 0.30, 2: 0.10, 3: 0.20}, {1: 0.0, 2: 0.4, 3: 0.0}) == 2
    # the EKF's numbers: 1e-4 and 3e-4 within 0.001, 3e-4 follows T6 closer; 1e-3 follows
    # it closest but its criterion is 0.003 worse
    criterion = {3e-5: 0.0585, 1e-4: 0.0475, 3e-4: 0.0476, 1e-3: 0.0510}
    ratio_off = {3e-5: 0.30, 1e-4: 0.14, 3e-4: 0.03, 1e-3: 0.01}
    assert tune.chosen(criterion, ratio_off) == 3e-4


def test_evaluation_seeds_are_refused_in_one_line(capsys):
    assert tune.main(["rls", "--seeds", "1001", "3"]) == 2
    err = capsys.readouterr().err.strip()
    assert "calibration seeds only" in err and "\n" not in err
