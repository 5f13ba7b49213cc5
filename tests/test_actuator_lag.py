"""The thrusters' lag identified from the velocity error of healthy logs (the numpy module;
`fdi-drake identify-lag` on a simulated healthy log, slow)."""

from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app.cli import main as cli
from fdi_drake.fdi.actuator_lag import identified_lag, lag_scores, velocity_error_power


def test_velocity_error_power_is_the_armed_mean_square_per_channel():
    times = [0.0, 1.0, 2.0, 3.0]
    dv = [[1.0, 2.0], [3.0, 4.0], [5.0, -6.0], [7.0, 8.0]]
    # from t = 2: surge (25 + 49) / 2, heave (36 + 64) / 2
    np.testing.assert_allclose(velocity_error_power(times, dv, 2.0), [37.0, 50.0])


def test_velocity_error_power_rejects_bad_shapes_and_empty_windows():
    with pytest.raises(ValueError, match="one row per time"):
        velocity_error_power([0.0, 1.0], [[1.0], [2.0], [3.0]], 0.0)
    with pytest.raises(ValueError, match="no sample at or after start_time 5 s"):
        velocity_error_power([0.0, 1.0], [[1.0], [2.0]], 5.0)


def test_scores_are_unit_free_sums_over_channels():
    powers = [[2.0, 30.0], [1.0, 10.0], [4.0, 20.0]]
    # each channel divided by its least: [2, 1, 4] + [3, 1, 2]
    np.testing.assert_allclose(lag_scores(powers), [5.0, 2.0, 6.0])
    np.testing.assert_allclose(lag_scores(np.array(powers) * [1e-6, 1e3]), [5.0, 2.0, 6.0])


def test_lag_is_the_vertex_of_the_parabola_through_the_least_score():
    # parabola through (0, 3), (1, 1), (2, 2): 1.5 t^2 - 3.5 t + 3, vertex 7/6
    assert identified_lag([0.0, 1.0, 2.0], [[3.0], [1.0], [2.0]]) == pytest.approx(7.0 / 6.0)
    # a fourth candidate further out does not enter
    assert identified_lag([0.0, 1.0, 2.0, 3.0], [[3.0], [1.0], [2.0], [50.0]]) \
        == pytest.approx(7.0 / 6.0)


def test_noise_plus_lag_error_gives_back_the_plant_lag():
    # each channel sigma^2 + k^2 (tau - 0.15)^2, on uneven candidates
    lags = np.array([0.10, 0.13, 0.18, 0.22])
    sigma2, k2 = np.array([1e-4, 4e-4, 2.5e-5]), np.array([0.5, 2.0, 0.1])
    powers = sigma2 + k2 * (lags[:, None] - 0.15) ** 2
    assert identified_lag(lags, powers) == pytest.approx(0.15, abs=1e-12)


def test_a_minimum_at_the_edge_of_the_scan_is_refused():
    with pytest.raises(ValueError, match=r"at the smallest lag scanned \(0.1 s\): scan beyond"):
        identified_lag([0.1, 0.2, 0.3], [[1.0], [2.0], [3.0]])
    with pytest.raises(ValueError, match=r"at the largest lag scanned \(0.3 s\)"):
        identified_lag([0.1, 0.2, 0.3], [[3.0], [2.0], [1.0]])


def test_bad_candidates_and_powers_are_refused():
    with pytest.raises(ValueError, match="at least 3 finite candidates in increasing order"):
        identified_lag([0.1, 0.2], [[2.0], [1.0]])
    with pytest.raises(ValueError, match="in increasing order"):
        identified_lag([0.1, 0.3, 0.2], [[2.0], [1.0], [3.0]])
    with pytest.raises(ValueError, match="powers has 2 rows for 3 lags"):
        identified_lag([0.1, 0.2, 0.3], [[2.0], [1.0]])
    with pytest.raises(ValueError, match="finite positive mean squares"):
        identified_lag([0.1, 0.2, 0.3], [[2.0], [0.0], [3.0]])


ROOT = Path(__file__).resolve().parents[1]
SCENARIO = str(ROOT / "scenarios" / "paper_3dof_real.yaml")


@pytest.mark.parametrize("lags", [["0.1", "0.2"], ["0.2", "0.1", "0.3"], ["-0.1", "0.1", "0.2"],
                                  ["0.1", "nan", "0.3"]])
def test_command_refuses_bad_candidate_lags_with_exit_2(lags, capsys):
    assert cli(["identify-lag", SCENARIO, "--logs", "x.csv", "--lags", *lags]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["fdi-drake: error: --lags: at least 3 finite lags >= 0 s in increasing "
                   "order"]


def test_command_names_a_missing_log_with_exit_2(tmp_path, capsys):
    missing = tmp_path / "none.csv"
    assert cli(["identify-lag", SCENARIO, "--logs", str(missing),
                "--lags", "0.1", "0.15", "0.2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].endswith(f"{missing}: no such file")


def test_command_refuses_a_fragment_in_a_missing_folder_before_reading_logs(tmp_path, capsys):
    fragment = tmp_path / "no" / "lag.yaml"
    assert cli(["identify-lag", SCENARIO, "--logs", "x.csv", "--lags", "0.1", "0.15",
                "0.2", "--fragment", str(fragment)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"fdi-drake: error: --fragment {fragment}: its folder does not exist"]
    assert not (tmp_path / "no").exists()


def test_fragment_tells_the_scenario_the_lag_and_keeps_the_scan(tmp_path):
    import yaml

    from fdi_drake.app.calibration import merge_fragment
    from fdi_drake.app.lag_identification import write_fragment
    from fdi_drake.config.scenario import load_scenario

    lags = [0.10, 0.14, 0.18]
    powers = [[4e-4, 9e-4], [1e-4, 1e-4], [2e-4, 3e-4]]
    path = tmp_path / "lag.yaml"
    write_fragment(path, 0.14666, lags, powers, ["a.csv", "b.csv"])
    text = path.read_text()
    assert yaml.safe_load(text) == {"actuator": {"time_constant": [0.147]}}
    # scores: [4 + 9, 1 + 1, 2 + 3]; the rms per channel: sqrt of the mean squares
    assert "#   0.100: 0.02000 0.03000 | 13.000" in text
    assert "#   0.140: 0.01000 0.01000 | 2.000" in text
    assert "from 2 healthy log(s): a.csv, b.csv" in text
    merged = merge_fragment(load_scenario(SCENARIO), yaml.safe_load(text), str(path))
    assert merged.actuator.time_constant == [0.147]
    assert merged.actuator.asymmetric            # the section's other keys stay
    assert [p.name for p in tmp_path.iterdir()] == ["lag.yaml"]   # no staging file left


@pytest.mark.slow
def test_command_finds_the_plant_lag_in_a_healthy_log(tmp_path, capsys):
    # A healthy log of the real 3-DOF (plant lag 0.15 s, the FDI told 0.18 s), exported
    # as a vehicle's logger would give it, then scanned. It must be long enough for NS-AID
    # to converge: armed from 100 s of a 400 s log, the pitch channel's least error is
    # at 0.10 s and the tool says 0.114 s; armed from 600 s of 1200 s it says 0.142 s
    # (of 1800 s: 0.144 s).
    import dataclasses

    from fdi_drake.config.scenario import load_scenario, scenario_to_yaml

    study = load_scenario(SCENARIO)
    healthy = dataclasses.replace(study, duration=1200.0)   # armed from 600 s
    scenario = tmp_path / "healthy.yaml"
    scenario.write_text(scenario_to_yaml(healthy))
    run, log = tmp_path / "run", tmp_path / "healthy.csv"
    assert cli(["run", str(scenario), "--seed", "1001", "--without-faults", "--quiet",
                "--out", str(run)]) == 0
    assert cli(["export", str(run / "logs.npz"), "--scenario", str(scenario),
                "--out", str(log)]) == 0
    capsys.readouterr()
    fragment = tmp_path / "lag.yaml"
    assert cli(["identify-lag", str(scenario), "--logs", str(log), "--lags", "0.10", "0.15",
                "0.20", "--quiet", "--fragment", str(fragment)]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    lines = captured.out.strip().splitlines()
    assert lines[0] == "lag (s) | velocity error rms per channel | score"
    assert lines[2].endswith("| 3.000")         # 0.15 s: every channel's least error
    lag = float(lines[-1].removeprefix("identified lag: ").removesuffix(" s"))
    assert abs(lag - 0.15) < 0.03
    import yaml
    assert yaml.safe_load(fragment.read_text()) == {"actuator": {"time_constant": [lag]}}
