"""Scenario files: what to simulate, with which faults, estimator gains and FDI settings.

A scenario is a YAML mapping loaded into the :class:`Scenario` dataclass with
``pydrake.common.yaml.yaml_load_typed``. Every field is optional; an empty file
(or ``{}``) is the paper's study without faults. See ``scenarios/paper_3dof.yaml``
for every knob written out (but ``plant:`` and ``actuator:``, below).

``model:`` names the vehicle (default ``uuv3dof``): a built-in model, an installed
package's (entry point group ``fdi_drake.models``), or ``package.module:NAME``
(``fdi_drake.models.registry``); the rest is checked against it: parameter names
(faults, overrides, tolerances), the gains (``alpha``, ``gamma_<block>`` per parameter
block, the robust terms), and the lengths of the lists (inputs: one per command; sensor
channels: its q and v; the current's components), whose defaults also come from the
model (`scenario_schema`).

``plant:`` makes the simulated vehicle differ from its model as real ones do (a thruster
lag, saturation, weaker reverse thrust, a quadratic drag the model lacks; `Plant`), while
``actuator:`` is what the FDI knows of its actuators (a known lag; `Actuator`): both off
when absent, their lists one number for every input or one per input.

Error handling is the point of these modules: every mistake in a scenario raises
:class:`ScenarioError`, whose ``str()`` is a single line of the form
``<file>: <field path>: <what is wrong>``, for example::

    bad.yaml: faults[1].scale: unknown parameter 'a44' (did you mean 'a33'?) (line 7)

The raw YAML is first checked against the dataclass schema, which gives
precise field paths and line numbers; only then is it handed to
``yaml_load_typed``, and the resulting object is checked semantically by
:func:`validate` (which can also be used on a :class:`Scenario` built in Python).

YAML conveniences inherited from Drake's loader: top-level keys starting with an
underscore are ignored (handy for anchors, ``_base: &base {...}``), and merge keys
(``<<: *base``) work. Duplicate keys are rejected.

This module is the one place to import a scenario's names from; the code is in four
modules of one concept each: ``fdi_drake.config.sections`` (the section dataclasses),
``fdi_drake.config.schema`` (the :class:`Scenario` dataclass and its per-model schema),
``fdi_drake.config.validation`` (:class:`ScenarioError`, the schema walk and
:func:`validate`) and ``fdi_drake.config.scenario_yaml`` (loading and writing YAML).
"""

from .schema import Scenario, fdi_model, new_scenario, scenario_schema, with_seed
from .scenario_yaml import load_scenario, load_scenario_text, scenario_to_yaml
from .sections import (ARM_TIME_AUTO, DETECTION_STATISTICS, ESTIMATOR_METHODS,
                       INPUT_FIELDS,
                       ISOLATION_METHODS, ISOLATION_SCALES, NOMINAL_SOURCES, Actuator,
                       Current, Detection, Estimator, Fault, Gains, Inputs, Integrator,
                       Isolation, Plant, SensorChannels, Sensors)
from .validation import (BYTES_PER_LOG_SAMPLE, EXHAUSTIVE_MAX_SUBSETS, MAX_LOG_SAMPLES,
                         ScenarioError, parameter_hint, scenario_warnings, unknown_parameter,
                         validate)

__all__ = [
    "ARM_TIME_AUTO",
    "Actuator",
    "Current",
    "DETECTION_STATISTICS",
    "Detection",
    "ESTIMATOR_METHODS",
    "EXHAUSTIVE_MAX_SUBSETS",
    "Estimator",
    "Fault",
    "Gains",
    "INPUT_FIELDS",
    "ISOLATION_METHODS",
    "ISOLATION_SCALES",
    "Inputs",
    "Integrator",
    "Isolation",
    "NOMINAL_SOURCES",
    "Plant",
    "Scenario",
    "ScenarioError",
    "SensorChannels",
    "Sensors",
    "load_scenario",
    "load_scenario_text",
    "new_scenario",
    "scenario_schema",
    "scenario_to_yaml",
    "scenario_warnings",
    "validate",
    "with_seed",
]
