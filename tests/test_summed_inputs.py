"""Sums of sinusoids in a scenario's `inputs`: rows of nu entries, summed per command."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from pydrake.systems.primitives import MatrixGain, Sine

from fdi_drake.config.scenario import (
    Scenario,
    ScenarioError,
    load_scenario,
    load_scenario_text,
    scenario_to_yaml,
)
from fdi_drake.systems.diagram import build_fdi_diagram

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"

TWO_ROWS = """
inputs:
  amplitude: [[1.0, 0.5, 0.2], [0.3, 0.0, 0.1]]
  frequency: [[0.7, 1.1, 2.0], [3.1, 0.2, 0.9]]
  phase: [[0.0, 0.4, 0.0], [1.0, 0.0, 2.0]]
duration: 10.0
"""


def xi_at(fdi, t):
    context = fdi.diagram.CreateDefaultContext()
    context.SetTime(t)
    port = fdi.control_input.get_output_port(0)
    return port.Eval(fdi.control_input.GetMyContextFromRoot(context))


def test_rows_load_round_trip_and_sum_in_the_diagram():
    scenario = load_scenario_text(TWO_ROWS)
    amplitude, frequency, phase = scenario.inputs.rows()
    assert amplitude.shape == frequency.shape == phase.shape == (2, 3)
    assert load_scenario_text(scenario_to_yaml(scenario)) == scenario
    fdi = build_fdi_diagram(scenario)
    assert isinstance(fdi.control_input, MatrixGain)
    assert fdi.input_sinusoids.get_output_port(0).size() == 6
    for t in (0.0, 1.3, 7.9):
        expected = [1.0 * np.sin(0.7 * t) + 0.3 * np.sin(3.1 * t + 1.0),
                    0.5 * np.sin(1.1 * t + 0.4) + 0.0,
                    0.2 * np.sin(2.0 * t) + 0.1 * np.sin(0.9 * t + 2.0)]
        np.testing.assert_allclose(xi_at(fdi, t), expected, atol=1e-12)


def test_one_sinusoid_per_command_is_unchanged():
    """The 1-D format: the plain Scenario schema (its resolved YAML as before: one list per
    field), a single Sine as the control input."""
    scenario = load_scenario(SCENARIOS / "paper_3dof.yaml")
    assert type(scenario) is Scenario
    assert all(isinstance(x, float) for x in scenario.inputs.amplitude)
    resolved = yaml.safe_load(scenario_to_yaml(scenario))["inputs"]
    assert resolved == {"amplitude": [1.0, 1.0, 1.0], "frequency": scenario.inputs.frequency,
                        "phase": scenario.inputs.phase}
    fdi = build_fdi_diagram(scenario)
    assert isinstance(fdi.control_input, Sine) and fdi.input_sinusoids is None
    a, w, p = (np.array(getattr(scenario.inputs, n)) for n in ("amplitude", "frequency", "phase"))
    np.testing.assert_allclose(xi_at(fdi, 2.5), a * np.sin(w * 2.5 + p), atol=1e-12)


def test_a_single_row_is_one_sine():
    scenario = load_scenario_text("inputs: {amplitude: [[1, 2, 3]], frequency: [[1, 1, 1]], "
                                  "phase: [[0, 0, 0]]}\n")
    assert isinstance(build_fdi_diagram(scenario).control_input, Sine)


@pytest.mark.parametrize("text, expected", [
    ("inputs: {amplitude: [[1, 2, 3], [1, 2]], frequency: [[1, 1, 1], [1, 1, 1]], "
     "phase: [[0, 0, 0], [0, 0, 0]]}", ["inputs.amplitude[1]", "exactly 3", "got 2"]),
    ("inputs: {amplitude: [[1, 2, 3], 4], frequency: [[1, 1, 1], [1, 1, 1]]}",
     ["inputs.amplitude", "mixes rows and numbers"]),
    ("inputs: {amplitude: [[1, 2, 3], [1, 2, 3]], frequency: [1, 1, 1]}",
     ["inputs.frequency", "expected rows"]),
    ("inputs: {amplitude: [[1, 2, 3], [1, 2, 3]], frequency: [[1, 1, 1]], "
     "phase: [[0, 0, 0], [0, 0, 0]]}", ["inputs.frequency", "expected 2 rows", "got 1 rows"]),
    ("inputs: {amplitude: [[1, 2, 3], [1, 2, 3]], frequency: [[1, 1, 1], [1, 1, 1]]}",
     ["inputs.phase", "expected 2 rows", "got 1 rows"]),  # the default phase: one row
    ("inputs: {amplitude: [[1, x, 3]], frequency: [[1, 1, 1]], phase: [[0, 0, 0]]}",
     ["inputs.amplitude[0][1]", "expected a number"]),
    ("inputs: {amplitude: [[]], frequency: [[1, 1, 1]], phase: [[0, 0, 0]]}",
     ["inputs.amplitude[0]", "exactly 3", "got 0"]),
])
def test_bad_rows_are_one_line_errors(text, expected):
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text + "\n", "bad.yaml")
    message = str(info.value)
    assert "\n" not in message and message.startswith("bad.yaml: ")
    for piece in expected:
        assert piece in message, message


def test_python_built_rows_are_validated():
    from fdi_drake.config.scenario import new_scenario, scenario_schema, validate

    inputs = scenario_schema("uuv3dof", summed_inputs=True).__dataclass_fields__["inputs"].type
    good = new_scenario(summed_inputs=True, inputs=inputs(
        amplitude=[[1.0, 1.0, 1.0], [0.5, 0.5, 0.5]], frequency=[[1.0, 2.0, 3.0]] * 2,
        phase=[[0.0, 0.0, 0.0]] * 2))
    assert validate(good) is good
    bad = new_scenario(summed_inputs=True, inputs=inputs(
        amplitude=[[1.0, 1.0, 1.0], [0.5, 0.5, 0.5]], frequency=[[1.0, 2.0, 3.0]],
        phase=[[0.0, 0.0, 0.0]] * 2))
    with pytest.raises(ScenarioError, match=r"inputs.frequency: expected 2 rows"):
        validate(bad)
