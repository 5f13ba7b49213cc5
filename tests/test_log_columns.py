"""A vehicle's own CSV log read through a scenario's log: section (app.log_columns)."""

import gzip
import math
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.app.recorded_log import LogError, read_log
from fdi_drake.config.scenario_yaml import load_scenario_text
from fdi_drake.config.validation import ScenarioError
from fdi_drake.models import get_model

REMUS = get_model("remus100")
SECTION = """
log:
  time: time_ms
  position: [x, y, z]
  euler: [phi, theta, psi]
  v: [u, v, w, p, q, r]
  water_track: [ur, vr, wr]
  xi: [rudder, stern, rpm]
  units: {time_ms: ms, phi: deg, theta: deg, psi: deg, p: deg/s, q: deg/s, r: deg/s,
          rudder: deg, stern: deg, rpm: rev/s}
"""
HEADER = ["rpm", "psi", "x", "y", "z", "phi", "theta", "u", "v", "w", "p", "q", "r",
          "ur", "vr", "wr", "rudder", "stern", "time_ms", "battery"]


def remus_scenario(section=SECTION, model="remus100"):
    return load_scenario_text(f"model: {model}\nsensors: {{water_track: true}}\n{section}")


def write_log(path, rows, header=HEADER, compress=True):
    text = ",".join(header) + "\n" + "".join(",".join(repr(float(x)) for x in row) + "\n"
                                             for row in rows)
    if compress:
        with gzip.open(path, "wt") as f:
            f.write(text)
    else:
        path.write_text(text)


def vehicle_rows(n=5, seed=0):
    """Rows in HEADER's order, the logger's units; yaw crossing +-180 deg; uneven times."""
    rng = np.random.default_rng(seed)
    rows = rng.normal(size=(n, len(HEADER)))
    rows[:, HEADER.index("psi")] = [178.0, 179.5, -179.0, -177.5, -176.0][:n]
    rows[:, HEADER.index("time_ms")] = [0.0, 100.0, 250.0, 300.0, 420.0][:n]
    rows[:, HEADER.index("rpm")] = 20.0
    return rows


def test_columns_in_any_order_units_converted_and_the_yaw_unwrapped(tmp_path):
    scenario = remus_scenario()
    rows = vehicle_rows()
    write_log(tmp_path / "log.csv.gz", rows)
    log = read_log(tmp_path / "log.csv.gz", scenario.vehicle(), scenario.log)
    col = {name: rows[:, i] for i, name in enumerate(HEADER)}
    np.testing.assert_allclose(log.t, [0.0, 0.1, 0.25, 0.3, 0.42])  # ms; uneven: kept
    np.testing.assert_allclose(log.q[:, :3], np.column_stack([col["x"], col["y"], col["z"]]))
    np.testing.assert_allclose(log.q[:, 3], np.radians(col["phi"]))
    np.testing.assert_allclose(np.degrees(log.q[:, 5]), [178.0, 179.5, 181.0, 182.5, 184.0])
    np.testing.assert_allclose(log.v[:, 3:], np.radians(np.column_stack(
        [col["p"], col["q"], col["r"]])))
    np.testing.assert_allclose(log.xi, np.column_stack(
        [np.radians(col["rudder"]), np.radians(col["stern"]), 60 * col["rpm"]]))
    # the water track's linear part from its columns, its rates the gyros' (v's)
    np.testing.assert_allclose(log.v_water, np.column_stack(
        [col["ur"], col["vr"], col["wr"], log.v[:, 3:]]))


def test_the_bluerov2_gets_its_quaternion_from_the_euler_angles(tmp_path):
    section = SECTION.replace("[rudder, stern, rpm]", "[t1, t2, t3, t4, t5, t6, t7, t8]")
    section = section.replace("  water_track: [ur, vr, wr]\n", "").replace(
        ", rudder: deg, stern: deg, rpm: rev/s", "")
    scenario = remus_scenario(section + "isolation: {method: fast}\n", "bluerov2_heavy")
    header = HEADER[:-4] + ["t1", "t2", "t3", "t4", "t5", "t6", "t7", "t8", "time_ms"]
    rows = np.zeros((2, len(header)))
    rows[:, header.index("time_ms")] = [0.0, 100.0]
    rows[1, header.index("psi")] = 90.0      # yaw 90 deg: (cos 45, 0, 0, sin 45)
    write_log(tmp_path / "log.csv", rows, header, compress=False)
    log = read_log(tmp_path / "log.csv", scenario.vehicle(), scenario.log)
    np.testing.assert_allclose(log.q[0, 3:], [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(log.q[1, 3:], [math.sqrt(0.5), 0, 0, math.sqrt(0.5)])
    assert log.v_water is None


@pytest.mark.parametrize("edit, message", [
    (lambda h, r: (h[:9] + ["x9"] + h[10:], r), r"no column w \(log.v\); the file has rpm"),
    (lambda h, r: (h, np.vstack([r[:2], r[1:2], r[3:]])),
     r"time repeated at sample 2"),
])
def test_bad_logs_are_one_line_naming_the_column(tmp_path, edit, message):
    scenario = remus_scenario()
    header, rows = edit(list(HEADER), vehicle_rows())
    write_log(tmp_path / "bad.csv.gz", rows, header)
    with pytest.raises(LogError, match=message) as info:
        read_log(tmp_path / "bad.csv.gz", scenario.vehicle(), scenario.log)
    assert "\n" not in str(info.value) and str(tmp_path / "bad.csv.gz") in str(info.value)


def test_a_non_number_names_its_line_and_column(tmp_path):
    scenario = remus_scenario()
    write_log(tmp_path / "log.csv", vehicle_rows(), compress=False)
    text = (tmp_path / "log.csv").read_text().splitlines()
    fields = text[3].split(",")
    fields[HEADER.index("stern")] = "n/a"
    text[3] = ",".join(fields)
    (tmp_path / "log.csv").write_text("\n".join(text) + "\n")
    with pytest.raises(LogError, match=r"line 4, column stern: 'n/a' is not a number"):
        read_log(tmp_path / "log.csv", scenario.vehicle(), scenario.log)


@pytest.mark.parametrize("section, message", [
    ("log: {v: [u]}\n", r"log.v: needs log.time"),
    (SECTION.replace("[u, v, w, p, q, r]", "[u, v, w]"), r"log.v: expected 6 column name"),
    (SECTION.replace("rpm: rev/s", "rpm: rps"), r"log.units.rpm: unknown unit 'rps'"),
    (SECTION + "  q: [x, y, z, phi, theta, psi]\n", r"log.q: give log.q or log.position"),
])
def test_bad_log_sections_are_scenario_errors(section, message):
    with pytest.raises(ScenarioError, match=message):
        remus_scenario(section)


def test_without_a_section_the_own_format_is_read_as_before(tmp_path):
    """No log.time: fdi-drake's own columns; a vehicle's log is then refused by name."""
    scenario = load_scenario_text("model: remus100\n")
    write_log(tmp_path / "log.csv", vehicle_rows(), compress=False)
    with pytest.raises(LogError, match="missing column"):
        read_log(tmp_path / "log.csv", scenario.vehicle(), scenario.log)


SHARED_LOG = Path(__file__).resolve().parents[2] / "shared/logs/remus100/healthy_1.csv.gz"
SHARED_HEADER = ["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
                 "ur", "vr", "wr", "rudder", "stern", "rpm"]


def test_the_remus100_scenario_reads_its_logs_format(tmp_path):
    """scenarios/remus100.yaml's log: section against the shared logs' header."""
    from fdi_drake.config.scenario_yaml import load_scenario
    scenario = load_scenario(Path(__file__).resolve().parents[1] / "scenarios/remus100.yaml")
    rows = np.zeros((3, len(SHARED_HEADER)))
    rows[:, 0] = [0.0, 0.1, 0.2]
    rows[:, SHARED_HEADER.index("ur")] = 1.5
    rows[:, SHARED_HEADER.index("rpm")] = 1000.0
    write_log(tmp_path / "log.csv.gz", rows, SHARED_HEADER)
    log = read_log(tmp_path / "log.csv.gz", scenario.vehicle(), scenario.log)
    assert log.v_water[0, 0] == 1.5 and log.xi[0, 2] == 1000.0 and log.q.shape == (3, 6)


@pytest.mark.skipif(not SHARED_LOG.is_file(), reason="the shared REMUS 100 logs are absent")
def test_analyze_of_a_remus100_log_keeps_what_it_pins(tmp_path):
    """The first 300 s of a healthy shared log through scenarios/remus100.yaml: the
    propeller's and the stern planes' pitch coefficients, which the logs determine
    (docs/models.md), stay within 2 % of the published values."""
    from fdi_drake.app.analyze import analyze
    from fdi_drake.config.scenario_yaml import load_scenario
    scenario = load_scenario(Path(__file__).resolve().parents[1] / "scenarios/remus100.yaml")
    with gzip.open(SHARED_LOG, "rt") as f:
        lines = [next(f) for _ in range(3002)]
    with gzip.open(tmp_path / "head.csv.gz", "wt") as f:
        f.writelines(lines)
    log = read_log(tmp_path / "head.csv.gz", scenario.vehicle(), scenario.log)
    result = analyze(scenario, log)
    theta = np.asarray(result.summary["final_estimate"])
    model = scenario.vehicle()
    for name in ("prop_x1", "prop_x2", "stern_m", "hull_drag"):
        i = model.index[name]
        assert abs(theta[i] / model.theta_true[i] - 1.0) < 0.02, name
