"""``fdi-drake merge``: a scenario with calibration fragments pasted in, in order, as a
scenario file that loads to the same scenario as merge_fragment gives; one-line errors,
nothing written."""

from pathlib import Path

import pytest

from fdi_drake.app.calibration import merge_fragment
from fdi_drake.app.cli import main
from fdi_drake.config.scenario import load_scenario

LAG = "actuator: {time_constant: [0.14]}\n"
CALIBRATION = ("nominal: {m22: 0.98}\ndetection: {arm_time: 700.0}\n"
               "isolation: {rel_tols: {a11: 0.1}}\nactuator: {time_constant: [0.12]}\n")


def test_merged_file_is_the_fragments_pasted_in_order(tmp_path, capsys):
    import yaml

    scenario = tmp_path / "s.yaml"
    scenario.write_text("duration: 1200.0\nactuator: {asymmetric: true}\n")
    lag, calibration = tmp_path / "lag.yaml", tmp_path / "cal.yaml"
    lag.write_text(LAG)
    calibration.write_text(CALIBRATION)
    out = tmp_path / "merged.yaml"
    assert main(["merge", str(scenario), str(lag), str(calibration), "--out", str(out)]) == 0
    assert capsys.readouterr().err.strip() == f"fdi-drake: wrote {out}"
    merged = load_scenario(out)
    expected = merge_fragment(merge_fragment(load_scenario(scenario), yaml.safe_load(LAG)),
                              yaml.safe_load(CALIBRATION))
    assert merged == expected
    assert merged.actuator.time_constant == [0.12] and merged.actuator.asymmetric
    assert merged.detection.arm_time == 700.0 and merged.duration == 1200.0
    assert out.read_text().startswith("# fdi-drake merge: ")


@pytest.mark.parametrize("fragment, message", [
    ("missing.yaml", "missing.yaml: no such file"),
    ("bad_yaml", "invalid YAML"),
    ("bad_field", "detection.bogus: unknown field"),
])
def test_bad_fragments_are_one_line_and_nothing_is_written(tmp_path, capsys, fragment,
                                                            message):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("duration: 1200.0\n")
    (tmp_path / "bad_yaml").write_text("detection: {arm_time: [\n")
    (tmp_path / "bad_field").write_text("detection: {bogus: 1}\n")
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(["merge", str(scenario), str(tmp_path / fragment), "--out",
                 str(tmp_path / "merged.yaml")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and lines[0].startswith("fdi-drake: error:")
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_merge_refuses_to_write_over_its_inputs(tmp_path, capsys):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("duration: 1200.0\n")
    fragment = tmp_path / "lag.yaml"
    fragment.write_text(LAG)
    assert main(["merge", str(scenario), str(fragment), "--out", str(scenario)]) == 2
    assert "is one of the inputs" in capsys.readouterr().err
    assert scenario.read_text() == "duration: 1200.0\n"
    assert main(["merge", str(scenario), str(fragment), "--out", str(tmp_path)]) == 2
    assert "must be a file in an existing folder" in capsys.readouterr().err
