"""A scenario as YAML: `load_scenario` (a file) and `load_scenario_text` parse it, walk
the raw document against the model's schema (precise field paths and line numbers),
load it with Drake's ``yaml_load_typed`` and `validate` it; `scenario_to_yaml` writes a
(resolved) scenario back as text they read.
"""

import re
from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from ..models import DEFAULT_MODEL, get_model
from .schema import Scenario, fdi_model, scenario_schema
from .sections import INPUT_FIELDS, _is_rows
from .validation import ScenarioError, _check_model_name, _walker, validate
from .yamlcheck import Failure, parse_yaml


def load_scenario_text(text, source="<string>") -> Scenario:
    """Parses and validates a scenario from YAML text; every problem -> ScenarioError."""
    source = str(source)
    document, marks = parse_yaml(text, source, ScenarioError)
    if document is None:  # empty file, only comments, or `null`
        return validate(Scenario(), source)  # the default model's
    if isinstance(document, dict):
        # Like yaml_load_typed: top-level keys starting with '_' are private (anchors).
        public = {k: v for k, v in document.items()
                  if not (isinstance(k, str) and k.startswith("_"))}
        marks[id(public)] = marks.get(id(document), {})
        document = public
    name = document.get("model", DEFAULT_MODEL) if isinstance(document, dict) else DEFAULT_MODEL
    line = marks.get(id(document), {}).get("model")

    def model_error(field, problem):
        return ScenarioError(problem, source=source, field=field,
                             line=None if line is None else line.line + 1)

    _check_model_name(name, model_error)
    raw_inputs = document.get("inputs") if isinstance(document, dict) else None
    summed = isinstance(raw_inputs, dict) and any(
        _is_rows(raw_inputs.get(k)) for k in INPUT_FIELDS)
    if summed:  # every field given must then be rows (a clear message, not the walker's)
        for k in INPUT_FIELDS:
            values = raw_inputs.get(k)
            if isinstance(values, list) and not all(isinstance(v, list) for v in values):
                mark = marks.get(id(raw_inputs), {}).get(k)
                raise ScenarioError(
                    "mixes rows and numbers: give one list of numbers (one sinusoid per "
                    "command) or only rows (a sum of sinusoids)" if _is_rows(values) else
                    "expected rows of numbers as the other inputs fields (a sum of "
                    "sinusoids), got one list", source=source, field=f"inputs.{k}",
                    line=None if mark is None else mark.line + 1)
    schema = scenario_schema(name, summed)
    actuator = document.get("actuator") if isinstance(document, dict) else None
    wrapped = isinstance(actuator, dict) and actuator.get("asymmetric") is True
    walker = _walker(fdi_model(get_model(name), wrapped), marks=marks, raw=True)
    try:
        walker.walk(document, schema, "")
    except Failure as f:
        raise ScenarioError(f.problem, source=source, field=f.field,
                            line=walker.lines.get(f.where or f.field)) from None
    try:
        scenario = yaml_load_typed(schema=schema, data=text)
    except Exception as e:  # noqa: BLE001 - anything left is still the user's file
        raise ScenarioError(f"cannot load scenario: {e}", source=source) from None
    return validate(scenario, source, _lines=walker.lines)


def load_scenario(path) -> Scenario:
    """Reads, parses and validates a scenario file; every problem -> ScenarioError."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise ScenarioError("no such scenario file", source=source) from None
    except IsADirectoryError:
        raise ScenarioError("is a directory, not a scenario file", source=source) from None
    except UnicodeDecodeError as e:
        raise ScenarioError(f"not a UTF-8 text file ({e.reason} at byte {e.start})",
                            source=source) from None
    except OSError as e:
        raise ScenarioError(f"cannot read scenario file: {e.strerror or e}",
                            source=source) from None
    return load_scenario_text(text, source)


def scenario_to_yaml(scenario) -> str:
    """The (resolved) scenario as YAML text that load_scenario_text() reads back. A word
    in a number-or-word field (``detection.arm_time: auto``) is written as the word:
    Drake's writer tags a variant's second alternative (``!!str 'auto'``)."""
    return re.sub(r"^(\s*arm_time: )!!str '([A-Za-z_]+)'$", r"\1\2",
                  yaml_dump_typed(scenario, schema=type(scenario)), flags=re.MULTILINE)
