"""scenarios/remus100.yaml holds what its commands made: the healthy logs' calibration
(make calibrate-remus100), then the isolation tolerances from those and the twin's fault
logs (make isolation-remus100) pasted after it."""

from pathlib import Path

import numpy as np
import yaml

from fdi_drake.app.calibration import merge_fragment
from fdi_drake.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs" / "remus100"


def test_the_pasted_calibrations_are_the_committed_ones():
    s = load_scenario(ROOT / "scenarios" / "remus100.yaml")
    healthy = yaml.safe_load((DOCS / "calibration" / "calibration.yaml").read_text())
    text = (DOCS / "isolation" / "calibration.yaml").read_text()
    isolation = yaml.safe_load(text)
    assert set(isolation) == {"isolation"} and "(on 9 logs)" in text.splitlines()[0]
    assert "settle_time: given (--settle-time)" in text
    for key in ("rel_tols", "zero_floors"):  # no tighter than the healthy logs'
        logs, final = healthy["isolation"][key], isolation["isolation"][key]
        assert set(final) == set(logs) and all(final[p] >= logs[p] for p in logs)
    merged = merge_fragment(merge_fragment(s, healthy), isolation)
    assert merged.detection == s.detection
    assert merged.isolation == s.isolation
    np.testing.assert_array_equal(merged.theta_nominal(), s.theta_nominal())
    # the shared fault logs never calibrate it
    cases = (ROOT / "scenarios" / "cases" / "remus100_isolation_logs.yaml").read_text()
    assert "stern_0.5_at_3600" not in cases and "flood_5N_at_3600" not in cases
