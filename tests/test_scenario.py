"""Tests of fdi_drake.config.scenario: defaults, the shipped scenario files, and user errors."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.models.uuv3dof import parameters
from fdi_drake.config.scenario import (
    ISOLATION_METHODS,
    Fault,
    Scenario,
    ScenarioError,
    load_scenario,
    load_scenario_text,
    scenario_to_yaml,
    scenario_warnings,
    validate,
)

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"

PAPER_FAULTS = [
    Fault(time=1200.0, scale={"a11": 0.5, "a21": 0.5, "a31": 0.5}),
    Fault(time=2400.0, scale={f"d2_{e}": 1.5 for e in ("11", "12", "13", "22", "23", "33")}),
]


def write(tmp_path, text, name="bad.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


# ----------------------------------------------------------------------------- valid input


@pytest.mark.parametrize("text", ["", "{}", "# only a comment\n", "~\n"])
def test_empty_is_paper_defaults(tmp_path, text):
    scenario = load_scenario(write(tmp_path, text, "empty.yaml"))
    assert scenario == Scenario()
    np.testing.assert_array_equal(scenario.theta_true(), parameters.PAPER_TRUE)
    np.testing.assert_array_equal(
        scenario.theta_initial_estimate(), parameters.PAPER_INITIAL_ESTIMATE
    )
    np.testing.assert_array_equal(scenario.theta_nominal(), parameters.PAPER_TRUE)
    assert scenario.duration == 3600.0
    assert scenario.faults == []
    assert scenario.gains.gamma_a == 50.0
    assert scenario.inputs.phase == [0.0, -math.pi / 4, -math.pi / 3]
    assert scenario.isolation.method == "exhaustive"
    assert scenario.isolation.method in ISOLATION_METHODS
    assert scenario.isolation.scales == "one"
    assert scenario.integrator.scheme == "runge_kutta3"


def test_paper_3dof_file():
    scenario = load_scenario(SCENARIOS / "paper_3dof.yaml")
    assert len(scenario.faults) == 2
    assert scenario.faults == PAPER_FAULTS
    # Everything else is the default.
    assert scenario == dataclasses.replace(Scenario(), faults=PAPER_FAULTS, name="paper_3dof")
    assert scenario.isolation.eps == 0.05
    assert scenario.isolation.k_max == 5
    assert scenario.isolation.period == 10.0


def test_no_fault_file():
    scenario = load_scenario(SCENARIOS / "no_fault.yaml")
    assert scenario == dataclasses.replace(Scenario(), name="no_fault")


def test_overrides():
    scenario = load_scenario_text(
        """
        duration: 100
        true_parameters: {m11: 2.0, a33: 4}
        initial_estimate: {d1_11: 3.0}
        nominal: {m22: 1.5}
        isolation: {method: relative, k_max: 3.0, nominal: latched}
        integrator: {scheme: radau3}
        faults:
          - {time: 10, offset: {buoy_x: 0.1}, ramp: 5}
        """
    )
    assert scenario.duration == 100.0
    assert isinstance(scenario.isolation.k_max, int) and scenario.isolation.k_max == 3
    assert scenario.isolation.method == "relative"
    assert scenario.integrator.scheme == "radau3"
    assert scenario.faults == [Fault(time=10.0, offset={"buoy_x": 0.1}, ramp=5.0)]

    theta = scenario.theta_true()
    assert theta[parameters.INDEX["m11"]] == 2.0
    assert theta[parameters.INDEX["a33"]] == 4.0
    others = [i for n, i in parameters.INDEX.items() if n not in ("m11", "a33")]
    np.testing.assert_array_equal(theta[others], parameters.PAPER_TRUE[others])

    est = scenario.theta_initial_estimate()
    assert est[parameters.INDEX["d1_11"]] == 3.0
    assert est[parameters.INDEX["m11"]] == parameters.PAPER_INITIAL_ESTIMATE[0]

    nominal = scenario.theta_nominal()
    assert nominal[parameters.INDEX["m22"]] == 1.5
    assert nominal[parameters.INDEX["m11"]] == 2.0  # inherits the true overrides


def test_yaml_anchors_and_private_keys():
    scenario = load_scenario_text(
        """
        _abrupt: &abrupt {time: 100, scale: {a11: 0.5}}
        faults:
          - *abrupt
          - {<<: *abrupt, ramp: 20}
        """
    )
    assert scenario.faults[0] == Fault(time=100.0, scale={"a11": 0.5})
    assert scenario.faults[1] == Fault(time=100.0, scale={"a11": 0.5}, ramp=20.0)


@pytest.mark.parametrize("name", ["paper_3dof.yaml", "no_fault.yaml", "remus100.yaml", None])
def test_round_trip(tmp_path, name):
    if name is None:
        scenario = Scenario(
            duration=12.5,
            true_parameters={"m11": 1.25},
            faults=[Fault(time=3.0, scale={"a11": 0.5}, offset={"d1_11": -0.1}, ramp=1.0)],
            seed=7,
            name="custom",
        )
    else:
        scenario = load_scenario(SCENARIOS / name)
    text = scenario_to_yaml(scenario)
    assert load_scenario_text(text) == scenario
    path = write(tmp_path, text, "resolved.yaml")
    assert load_scenario(path) == scenario


def test_validate_python_built():
    scenario = Scenario(faults=PAPER_FAULTS)
    assert validate(scenario) is scenario
    with pytest.raises(ScenarioError, match=r"^<scenario>: duration: must be > 0"):
        validate(Scenario(duration=-1.0))
    with pytest.raises(ScenarioError, match=r"^x\.py: faults\[0\]\.scale: unknown parameter 'a44'"):
        validate(Scenario(faults=[Fault(scale={"a44": 1.0})]), source="x.py")
    with pytest.raises(ScenarioError, match=r"gains: expected a Gains"):
        validate(Scenario(gains={"alpha": 1.0}))
    with pytest.raises(ScenarioError, match=r"log_period: must be a finite number"):
        validate(Scenario(log_period=math.inf))


# ----------------------------------------------------------------------------- errors

# (id, YAML text, substrings the one-line message must contain)
ERROR_CASES = [
    ("syntax_error", "duration: [1, 2\n", ["line 2", "invalid YAML"]),
    ("syntax_error_colon", "isolation:\n  eps: a: b\n", ["line 2", "invalid YAML"]),
    ("duplicate_key", "duration: 1\nduration: 2\n", ["line 2", "duplicate key 'duration'"]),
    ("unknown_tag", "gains: !Foo {alpha: 1}\n", ["line 1", "invalid YAML", "!Foo"]),
    ("top_level_list", "- duration: 1\n", ["top level", "expected a mapping", "a list"]),
    ("top_level_scalar", "hello\n", ["top level", "expected a mapping"]),
    ("unknown_top_key", "dration: 10\n", ["dration", "unknown field", "did you mean 'duration'"]),
    ("unknown_top_key_no_match", "zzz: 10\n", ["zzz", "unknown field", "expected one of"]),
    ("unknown_nested_key", "isolation:\n  k_mx: 3\n",
     ["isolation.k_mx", "unknown field", "did you mean 'k_max'", "line 2"]),
    ("unknown_fault_key", "faults:\n  - time: 1\n    scael: {a11: 0.5}\n",
     ["faults[0].scael", "did you mean 'scale'", "line 3"]),
    ("duration_not_number", "duration: abc\n", ["duration", "expected a number", "'abc'"]),
    ("duration_bool", "duration: true\n", ["duration", "expected a number"]),
    ("duration_null", "duration:\n", ["duration", "null"]),
    ("faults_not_list", "faults: 3\n", ["faults", "expected a list", "3"]),
    ("fault_not_mapping", "faults: [3]\n", ["faults[0]", "expected a mapping"]),
    ("section_not_mapping", "gains: 5\n", ["gains", "expected a mapping"]),
    ("k_max_fraction", "isolation: {k_max: 2.5}\n", ["isolation.k_max", "expected an integer", "2.5"]),
    ("bool_as_int", "isolation: {gate: 1}\n", ["isolation.gate", "expected true or false"]),
    ("str_as_number", "isolation: {method: 3}\n", ["isolation.method", "expected a string"]),
    ("list_not_list", "inputs: {amplitude: 1.0}\n", ["inputs.amplitude", "expected a list"]),
    ("list_item_type", "inputs: {amplitude: [1, x, 1]}\n", ["inputs.amplitude[1]", "expected a number"]),
    ("scale_not_mapping", "faults: [{scale: [1, 2]}]\n", ["faults[0].scale", "expected a mapping"]),
    ("unknown_param_fault_scale", "faults:\n  - time: 1\n    scale: {a44: 2}\n",
     ["faults[0].scale", "unknown parameter 'a44'", "line 3"]),
    ("unknown_param_fault_offset", "faults:\n  - {}\n  - offset: {a1l: 2}\n",
     ["faults[1].offset", "unknown parameter 'a1l'", "did you mean 'a11'"]),
    ("unknown_param_true", "true_parameters: {m1l: 2}\n",
     ["true_parameters", "unknown parameter 'm1l'", "did you mean 'm11'"]),
    ("unknown_param_initial", "initial_estimate: {buoy_y: 2}\n",
     ["initial_estimate", "unknown parameter 'buoy_y'", "did you mean"]),
    ("unknown_param_nominal", "nominal: {foo: 2}\n", ["nominal", "unknown parameter 'foo'", "valid names"]),
    ("param_value_type", "true_parameters: {m11: big}\n", ["true_parameters.m11", "expected a number"]),
    ("param_non_string_key", "nominal: {1: 2}\n", ["nominal", "expected parameter names"]),
    ("duration_zero", "duration: 0\n", ["duration", "must be > 0"]),
    ("duration_negative", "duration: -5\n", ["duration", "must be > 0"]),
    ("fault_time_negative", "faults: [{time: -1}]\n", ["faults[0].time", "must be >= 0"]),
    ("fault_ramp_negative", "faults: [{time: 1, ramp: -2}]\n", ["faults[0].ramp", "must be >= 0"]),
    ("nan_duration", "duration: .nan\n", ["duration", "finite"]),
    ("inf_gain", "gains: {gamma_a: .inf}\n", ["gains.gamma_a", "finite"]),
    ("inf_in_list", "inputs: {phase: [0, -.inf, 0]}\n", ["inputs.phase[1]", "finite"]),
    ("nan_in_param", "faults: [{scale: {a11: .nan}}]\n", ["faults[0].scale.a11", "finite"]),
    ("nan_string", "detection: {arm_time: nan}\n", ["detection.arm_time", "finite"]),
    ("method_unknown", "isolation: {method: fsat}\n",
     ["isolation.method", "exhaustive, fast, relative", "did you mean 'fast'"]),
    ("nominal_unknown", "isolation: {nominal: latch}\n", ["isolation.nominal", "given, latched"]),
    ("scales_unknown", "isolation: {method: relative, scales: per_blok}\n",
     ["isolation.scales", "one, per_block, per_dof", "did you mean 'per_block'"]),
    ("scales_per_block_qsfi", "isolation: {method: fast, scales: per_block}\n",
     ["isolation.scales", "per_block is for method: relative", "'fast'"]),
    ("scales_per_dof_qsfi", "isolation: {method: exhaustive, scales: per_dof}\n",
     ["isolation.scales", "per_dof is for method: relative", "'exhaustive'"]),
    ("noise_std_length", "gains: {velocity_noise_std: [0.01, 0.01]}\n",
     ["gains.velocity_noise_std", "expected exactly 3 entries", "surge, heave, pitch_rate"]),
    ("noise_std_negative", "gains: {velocity_noise_std: [0.01, -0.01, 0.0]}\n",
     ["gains.velocity_noise_std[1]", "must be >= 0"]),
    ("period_zero", "isolation: {period: 0}\n", ["isolation.period", "must be > 0"]),
    ("eps_negative", "isolation: {eps: -0.1}\n", ["isolation.eps", "must be > 0"]),
    ("thruster_min_zero", "isolation: {thruster_min_parameters: 0}\n",
     ["isolation.thruster_min_parameters", "must be > 0"]),
    ("component_min_zero", "isolation: {component_min_parameters: {drag: 0}}\n",
     ["isolation.component_min_parameters.drag", "must be > 0"]),
    ("component_min_unknown", "isolation: {component_min_parameters: {hull: 2}}\n",
     ["isolation.component_min_parameters.hull", "'hull' is not a component"]),
    ("naming_max_negative", "isolation: {naming_max_tolerance: -0.1}\n",
     ["isolation.naming_max_tolerance", "must be >= 0"]),
    ("k_max_negative", "isolation: {k_max: -1}\n", ["isolation.k_max", "must be >= 0"]),
    ("settle_time_negative", "isolation: {settle_time: -1}\n",
     ["isolation.settle_time", "must be >= 0"]),
    ("velocity_threshold", "detection: {velocity_error_threshold: 0}\n",
     ["detection.velocity_error_threshold", "must be > 0"]),
    ("nominal_threshold", "detection: {nominal_error_threshold: -1}\n",
     ["detection.nominal_error_threshold", "must be > 0"]),
    ("arm_time_negative", "detection: {arm_time: -1}\n", ["detection.arm_time", "must be >= 0"]),
    ("log_period_zero", "log_period: 0\n", ["log_period", "must be > 0"]),
    ("accuracy_zero", "integrator: {accuracy: 0}\n", ["integrator.accuracy", "must be > 0"]),
    ("max_step_negative", "integrator: {max_step_size: -0.1}\n", ["integrator.max_step_size", "must be > 0"]),
    ("inputs_too_short", "inputs: {amplitude: [1, 2]}\n", ["inputs.amplitude", "exactly 3", "got 2"]),
    ("inputs_too_long", "inputs: {frequency: [1, 2, 3, 4]}\n", ["inputs.frequency", "exactly 3", "got 4"]),
    ("inputs_empty", "inputs: {phase: []}\n", ["inputs.phase", "exactly 3", "got 0"]),
    ("scheme_unknown", "integrator: {scheme: rk4}\n", ["integrator.scheme", "runge_kutta3", "'rk4'"]),
    ("scheme_typo", "integrator: {scheme: runge_kuta3}\n", ["integrator.scheme", "did you mean 'runge_kutta3'"]),
    ("gain_alpha_zero", "gains: {alpha: 0}\n", ["gains.alpha", "must be > 0"]),
    ("seed_negative", "seed: -1\n", ["seed", "must be >= 0"]),
    # Issue 7, "also found": settings that would hang or silently do nothing.
    ("k_max_above_n_minus_1", "isolation: {k_max: 40, method: fast}\n",
     ["isolation.k_max", "must be <= 33", "got 40"]),
    ("k_max_exhaustive_hangs", "isolation: {k_max: 8}\n",
     ["isolation.k_max", "2.52e+07 subsets", "method: fast"]),
    ("log_period_above_duration", "duration: 100\nlog_period: 1000\n",
     ["log_period", "must be <= duration (100 s)", "got 1000"]),
    ("rel_tols_unknown", "isolation: {rel_tols: {a44: 0.1}}\n",
     ["isolation.rel_tols", "unknown parameter 'a44'"]),
    ("rel_tols_zero", "isolation: {rel_tols: {a11: 0}}\n", ["isolation.rel_tols.a11", "> 0"]),
    ("rel_tols_of_zero_nominal", "isolation: {rel_tols: {m12: 0.1}}\n",
     ["isolation.rel_tols.m12", "nominal is zero", "isolation.zero_floors"]),
    ("zero_floors_of_nonzero_nominal", "isolation: {zero_floors: {a11: 0.1}}\n",
     ["isolation.zero_floors.a11", "nominal is non-zero", "isolation.rel_tols"]),
    ("zero_floors_negative", "isolation: {zero_floors: {m12: -0.1}}\n",
     ["isolation.zero_floors.m12", ">= 0"]),
    ("average_window_negative", "isolation: {average_window: -1}\n",
     ["isolation.average_window", ">= 0"]),
    # Issue 18: a duration far beyond memory; a fault that changes nothing.
    ("duration_unreasonable", "duration: 1.0e12\n",
     ["duration: 1e+12 s at log_period 0.1 s is 1e+13 log samples", "1.7e+06 GB",
      "at most 1e+08", "lengthen log_period", "line 1"]),
    ("log_samples_unreasonable", "duration: 1.0e6\nlog_period: 0.001\n",
     ["duration", "1e+09 log samples", "170 GB"]),
    ("fault_scales_a_zero", "faults:\n  - time: 10\n    scale: {a13: 2.0}\n",
     ["faults[0].scale", "a13 is 0 in the plant at 10 s", "use offset: {a13: ...}", "line 3"]),
    ("fault_scales_zeros", "faults: [{time: 10, scale: {a13: 2.0, m12: 3.0, a11: 1.0}}]\n",
     ["faults[0].scale", "a13, m12 are 0 in the plant"]),
    ("fault_scales_a_zeroed_true_value", "true_parameters: {a11: 0}\n"
                                         "faults: [{time: 10, scale: {a11: 0.5}}]\n",
     ["faults[0].scale", "a11 is 0 in the plant at 10 s"]),
    ("fault_scales_what_an_earlier_fault_zeroed",
     "faults:\n  - {time: 20, scale: {a11: 0.5}}\n  - {time: 5, scale: {a11: 0}}\n",
     ["faults[0].scale", "a11 is 0 in the plant at 20 s"]),
]


def test_long_runs_and_faults_on_zeros_that_are_allowed():
    # 1e8 log samples: the limit itself (1e7 s at 0.1 s, 1e8 s at 1 s).
    assert load_scenario_text("duration: 1.0e7\n").duration == 1e7
    assert load_scenario_text("duration: 1.0e8\nlog_period: 1\n").duration == 1e8
    # A column of A scaled whole (a21 = 0 in the paper's plant): its non-zero entries change.
    assert load_scenario_text("faults: [{time: 10, scale: {a11: 0.5, a21: 0.5}}]\n")
    # An offset first makes a zero parameter something a later fault can scale; a scale
    # of 1 is no change asked for.
    text = "faults: [{time: 30, scale: {a13: 2.0}}, {time: 20, offset: {a13: 0.1}}]\n"
    assert load_scenario_text(text).faults[0].scale == {"a13": 2.0}
    assert load_scenario_text("faults: [{time: 10, scale: {a13: 1.0}}]\n")


def test_largest_searches_that_are_allowed():
    # The fast search is polynomial: any k_max up to n - 1. Exhaustive up to k_max 7.
    assert load_scenario_text("isolation: {k_max: 33, method: fast}\n").isolation.k_max == 33
    assert load_scenario_text("isolation: {k_max: 7}\n").isolation.k_max == 7
    assert load_scenario_text("duration: 100\nlog_period: 100\n").log_period == 100
    # Per-parameter tolerances where they belong; a latched nominal keeps the given one's
    # zeros, so there too a zero parameter takes a zero_floor.
    iso = load_scenario_text("isolation: {rel_tols: {a11: 0.1}, zero_floors: {m12: 0.05},"
                             " average_window: 50}\n").isolation
    assert (iso.rel_tols, iso.zero_floors, iso.average_window) == (
        {"a11": 0.1}, {"m12": 0.05}, 50.0)
    assert load_scenario_text("isolation: {nominal: latched, zero_floors: {m12: 0.1}}\n")
    with pytest.raises(ScenarioError, match="m12's nominal is zero"):
        load_scenario_text("isolation: {nominal: latched, rel_tols: {m12: 0.1}}\n")


def test_fault_at_or_after_the_end_is_a_warning_not_an_error():
    scenario = load_scenario_text("duration: 100\nfaults: [{time: 50}, {time: 100}, "
                                  "{time: 1200}]\n", source="s.yaml")
    notes = scenario_warnings(scenario, "s.yaml")
    assert [n.split(":")[1].strip() for n in notes] == ["faults[1].time", "faults[2].time"]
    assert all("\n" not in n and "never takes effect" in n for n in notes)
    assert scenario_warnings(load_scenario_text("")) == []


def assert_one_line(error, expected, source):
    message = str(error)
    assert "\n" not in message and "\r" not in message, message
    assert message.startswith(f"{source}: "), message
    for piece in expected:
        assert piece in message, f"{piece!r} not in {message!r}"
    assert "Traceback" not in message


@pytest.mark.parametrize(
    "text, expected", [c[1:] for c in ERROR_CASES], ids=[c[0] for c in ERROR_CASES]
)
def test_error_from_file(tmp_path, text, expected):
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert_one_line(info.value, expected, str(path))
    # Raised cleanly: no chained exception for the CLI to print.
    assert info.value.__cause__ is None
    assert info.value.__context__ is None or info.value.__suppress_context__


@pytest.mark.parametrize(
    "text, expected", [c[1:] for c in ERROR_CASES], ids=[c[0] for c in ERROR_CASES]
)
def test_error_from_text(text, expected):
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, source="bad.yaml")
    assert_one_line(info.value, expected, "bad.yaml")


def test_error_example_from_brief():
    text = "faults:\n  - time: 1\n  - time: 2\n    scale: {a44: 2}\n"
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, source="bad.yaml")
    assert str(info.value).startswith("bad.yaml: faults[1].scale: unknown parameter 'a44'")
    assert info.value.source == "bad.yaml"
    assert info.value.field == "faults[1].scale"
    assert info.value.line == 4
    assert isinstance(info.value, ValueError)


def test_missing_file(tmp_path):
    path = tmp_path / "nope.yaml"
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert_one_line(info.value, ["no such scenario file"], str(path))


def test_directory_instead_of_file(tmp_path):
    with pytest.raises(ScenarioError) as info:
        load_scenario(tmp_path)
    assert_one_line(info.value, ["directory"], str(tmp_path))


def test_not_utf8(tmp_path):
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"duration: \xff\xfe\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert_one_line(info.value, ["UTF-8"], str(path))


def test_holding_the_scale_needs_non_zero_held_estimates():
    assert load_scenario_text("gains: {hold_scale: true}\n").nsaid_gains().held == (
        parameters.INDEX["m11"], parameters.INDEX["m33"])
    assert load_scenario_text("{}\n").nsaid_gains().held == ()
    with pytest.raises(ScenarioError) as info:
        load_scenario_text("gains: {hold_scale: true}\ninitial_estimate: {m33: 0.0}\n",
                           source="bad.yaml")
    assert_one_line(info.value, ["estimator.pitch_fixed_parameter", "'m33' is 0"], "bad.yaml")
    # without holding, an NS-AID start at 0 stays allowed
    load_scenario_text("initial_estimate: {m33: 0.0}\n")
