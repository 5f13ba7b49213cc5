"""tools/estimator_comparison.py: each estimator with its own calibration, one table."""

import importlib.util
import json
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("estimator_comparison",
                                               ROOT / "tools" / "estimator_comparison.py")
comparison = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(comparison)


def test_scenario_takes_the_method_and_the_calibration_fragment(tmp_path):
    fragment = {"detection": {"statistic": "cusum", "velocity_error_threshold": 12.5,
                              "velocity_error_scale": [0.01, 0.02, 0.03]},
                "isolation": {"gate_rate_tol": 0.004, "rel_tols": {"a11": 0.3}}}
    (tmp_path / "calibration.yaml").write_text("# a comment\n" + yaml.safe_dump(fragment))
    base = ROOT / "scenarios" / "paper_3dof_noisy.yaml"
    s = comparison.calibrated_scenario(base, "ekf", tmp_path)
    assert s.estimator.method == "ekf"
    assert s.detection.velocity_error_threshold == 12.5
    assert s.detection.velocity_error_scale == [0.01, 0.02, 0.03]
    assert s.isolation.gate_rate_tol == 0.004 and s.isolation.rel_tols == {"a11": 0.3}
    untouched = comparison.calibrated_scenario(base, "rls")
    assert untouched.detection.nominal_error_threshold == s.detection.nominal_error_threshold
    assert untouched.detection.velocity_error_threshold != 12.5


def test_table_has_a_row_per_estimator_and_method():
    folder = ROOT / "docs" / "noisy" / "baselines"
    doc = json.loads((folder / "metrics.json").read_text())
    rows = comparison.table([folder]).splitlines()[2:]
    assert len(rows) == 6  # nsaid, rls, ekf x relative+gate, exhaustive
    ekf = next(r for r in rows if r.startswith("| ekf | relative+gate |"))
    a = doc["results"]["ekf"]["relative+gate"]
    assert f"| {a['isolation_delay_s']:.4g} s |" in ekf
    assert "(5 h)" in ekf and "| 100 % |" in ekf


def test_bad_input_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("estimator: {parameter_std_relative: -1}\n")
    assert comparison.main(["scenario", str(bad), "--method", "ekf",
                            "--out", str(tmp_path / "x.yaml")]) == 1
    err = capsys.readouterr().err.strip()
    assert "parameter_std_relative: must be >= 0" in err and "\n" not in err
    assert not (tmp_path / "x.yaml").exists()
