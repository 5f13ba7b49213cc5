"""``nominal: latched`` for the detector (``detection.nominal``) and the default of a model
whose values are not trusted (``VehicleModel.trusted_values``): the vehicle's own
converged estimate, not values it may not have, is what the detector compares with."""

import pytest

from fdi_drake import models
from fdi_drake.app.run import simulate
from fdi_drake.config.scenario import ScenarioError, load_scenario_text

# The mass-damper (truth m 2, d1 0.5, d2 0.3, a 4) starting at the truth, armed at 100 s,
# thrust halved at 250 s; its given nominal's linear drag 3 x the vehicle's.
RUN = """model: mass_damper
duration: 400
initial_estimate: {d1: 0.5, d2: 0.3, a: 4.0}
nominal: {d1: 1.5}
faults: [{time: 250.0, scale: {a: 0.5}}]
isolation: {k_max: 1}
"""


def _onsets(text):
    run = simulate(load_scenario_text(text))
    try:
        assert run.error is None
        return [(d["signal"], d["time"]) for d in run.summary["detections"]]
    finally:
        run.logs.close()


def test_the_given_wrong_nominal_alarms_at_arming_the_latched_one_only_at_the_fault(
        mass_damper):
    given = _onsets(RUN + "detection: {arm_time: 100.0}\n")
    assert ("nominal_error", 100.0) in [(s, round(t, 1)) for s, t in given]
    latched = _onsets(RUN + "detection: {arm_time: 100.0, nominal: latched}\n")
    assert latched and all(t >= 250.0 for _, t in latched)
    assert any(s == "nominal_error" and t < 255.0 for s, t in latched)


def test_a_model_whose_values_are_not_trusted_defaults_to_latched_nominals(monkeypatch):
    monkeypatch.setitem(models.MODELS, "natural_mass_damper", "_fake_models:NATURAL_DAMPER")
    monkeypatch.setitem(models.MODELS, "guessed_damper", "_fake_models:GUESSED_DAMPER")
    scenario = load_scenario_text("model: guessed_damper\n")
    assert scenario.detection.nominal == "latched" == scenario.isolation.nominal
    trusted = load_scenario_text("model: natural_mass_damper\n")
    assert trusted.detection.nominal == "given" == trusted.isolation.nominal
    assert load_scenario_text("{}").detection.nominal == "given"
    said = load_scenario_text("model: guessed_damper\ndetection: {nominal: given}\n")
    assert said.detection.nominal == "given" and said.isolation.nominal == "latched"


def test_a_bad_detection_nominal_is_one_line():
    with pytest.raises(ScenarioError, match=r"^bad.yaml: detection.nominal: must be one of "
                                            r"given, latched; got 'latch'"):
        load_scenario_text("detection: {nominal: latch}\n", "bad.yaml")
