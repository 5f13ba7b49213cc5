"""Generic checking of YAML files against dataclass schemas, with one-line errors.

A file is parsed by `parse_yaml` (a SafeLoader that rejects duplicate keys and remembers
each key's line), walked against the schema by `Walker` (field paths, types, finiteness,
"did you mean" suggestions from `suggest`), and every problem is a `CheckError` (or a
subclass, e.g. ``fdi_drake.config.scenario.ScenarioError``) whose ``str()`` is one line:
``<file>: <field path>: <problem> (line N)``. The meaning of the fields (ranges, names
of parameters) is the caller's: see ``fdi_drake.config.scenario``.
"""

import dataclasses
import difflib
import math
import numbers
import types
import typing

import numpy as np
import yaml


class CheckError(ValueError):
    """A user's mistake in a checked YAML file: a one-line message naming the file and the field.

    ``str(error)`` is ``"<source>: <field>: <problem>"`` (the field part is left
    out for file-level problems). The pieces are kept as attributes ``source``,
    ``field``, ``problem`` and ``line`` (1-based, or None).
    """

    def __init__(self, problem, *, source=None, field=None, line=None):
        self.source = source
        self.field = field
        self.problem = problem
        self.line = line
        parts = [p for p in (source, field) if p]
        text = str(problem)
        if line is not None:
            text += f" (line {line})"
        message = ": ".join([*parts, text])
        super().__init__(" ".join(message.split()))  # always exactly one line


class Failure(Exception):
    """A problem found while walking, converted to the caller's CheckError."""

    def __init__(self, field, problem, where=None):
        super().__init__(problem)
        self.field = field
        self.problem = problem
        self.where = where  # the path whose line to show, if different from field




class _Loader(yaml.SafeLoader):
    """SafeLoader that rejects duplicate keys and remembers where each key/item is."""

    def __init__(self, stream):
        super().__init__(stream)
        self.container_marks = {}  # id(container) -> {key or index: yaml Mark}


def _construct_map(loader, node):
    data = {}
    yield data
    marks = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            continue  # construct_mapping reports unhashable keys
        if key in marks:
            raise yaml.constructor.ConstructorError(
                None, None,
                f"duplicate key {key!r} (first at line {marks[key].line + 1})",
                key_node.start_mark,
            )
        marks[key] = key_node.start_mark
    data.update(loader.construct_mapping(node, deep=True))
    loader.container_marks[id(data)] = marks


def _construct_seq(loader, node):
    data = []
    yield data
    data.extend(loader.construct_sequence(node, deep=True))
    loader.container_marks[id(data)] = dict(enumerate(item.start_mark for item in node.value))


_Loader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)


def parse_yaml(text, source, error=CheckError):
    """Returns (raw document, marks) or raises `error` (a CheckError class) for invalid YAML."""
    loader = _Loader(text)
    try:
        document = loader.get_single_data()
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        problem = e.problem or e.context or "invalid YAML"
        if e.context and e.problem:
            problem = f"{e.problem} ({e.context})"
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else None
        raise error(f"invalid YAML: {problem}", source=source, field=where) from None
    except yaml.YAMLError as e:
        raise error(f"invalid YAML: {e}", source=source) from None
    finally:
        loader.dispose()
    return document, loader.container_marks


# --------------------------------------------------------------------------- schema walk


def _optional_inner(schema):
    """X for Optional[X], else None."""
    if typing.get_origin(schema) in (typing.Union, types.UnionType):
        args = typing.get_args(schema)
        if len(args) == 2 and args[1] is type(None):
            return args[0]
    return None


def _union_arms(schema):
    """(X, Y, ...) for a Union of them without None (e.g. ``float | str``), else ()."""
    if typing.get_origin(schema) in (typing.Union, types.UnionType):
        args = typing.get_args(schema)
        if type(None) not in args:
            return args
    return ()


def describe(value):
    """A short, one-line rendering of a YAML value for messages."""
    if value is None:
        return "null (an empty value)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _schema_name(schema):
    if schema is float:
        return "a number"
    if schema is int:
        return "an integer"
    if schema is bool:
        return "true or false"
    if schema is str:
        return "a string"
    origin = typing.get_origin(schema)
    if origin is list:
        return "a list"
    if origin is dict or dataclasses.is_dataclass(schema):
        return "a mapping"
    return str(schema)


def _edit_distance(a, b):
    """Levenshtein distance."""
    previous = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        current = [i]
        for j, cb in enumerate(b, 1):
            current.append(min(previous[j] + 1, current[j - 1] + 1,
                               previous[j - 1] + (ca != cb)))
        previous = current
    return previous[-1]


def suggest(word, choices):
    """ " (did you mean 'x'?)", " (did you mean 'x' or 'y'?)" or ""."""
    choices = list(choices)
    word = str(word)
    close = difflib.get_close_matches(word, choices, n=5, cutoff=0.6)
    if not close:
        return ""
    best = min(_edit_distance(word, c) for c in close)
    close = [c for c in choices if c in close and _edit_distance(word, c) == best][:3]
    names = [repr(c) for c in close]
    listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
    return f" (did you mean {listed}?)"


class Walker:
    """Checks a raw YAML tree (or a typed object) against a dataclass schema.

    `key_problem(schema, field_name, key)`, when given, says what is wrong with a key of
    the dict field `field_name` of the dataclass `schema` (None: nothing), e.g. a name
    that must be one of a list; `unknown_field(schema, key)` words an unknown field.
    """

    def __init__(self, marks=None, raw=True, key_problem=None, unknown_field=None):
        self.marks = marks if marks is not None else {}
        self.raw = raw  # raw YAML: strings are accepted as numbers, like yaml_load_typed
        self.lines = {}  # field path -> 1-based line
        self.key_problem = key_problem
        self.unknown_field = unknown_field

    def _note(self, path, container, key):
        mark = self.marks.get(id(container), {}).get(key)
        if mark is not None:
            self.lines.setdefault(path, mark.line + 1)

    def walk(self, value, schema, path, owner=None):
        inner = _optional_inner(schema)
        if inner is not None:
            if value is None:
                return
            schema = inner
        arms = _union_arms(schema)
        if arms:  # the first arm the value fits (a number before a word, as Drake's loader)
            for arm in arms:
                try:
                    self.walk(value, arm, path, owner)
                    return
                except Failure as f:
                    if not f.problem.startswith("expected"):
                        raise  # of this arm's type, but wrong (e.g. a number not finite)
                    continue
            raise Failure(path, f"expected {' or '.join(map(_schema_name, arms))}, "
                                f"got {describe(value)}")

        if dataclasses.is_dataclass(schema):
            self._walk_dataclass(value, schema, path)
            return
        origin = typing.get_origin(schema)
        if origin is list:
            (item_schema,) = typing.get_args(schema)
            if not isinstance(value, list):
                raise Failure(path, f"expected a list, got {describe(value)}")
            for i, item in enumerate(value):
                item_path = f"{path}[{i}]"
                self._note(item_path, value, i)
                self.walk(item, item_schema, item_path)
            return
        if origin is dict:
            _, item_schema = typing.get_args(schema)
            if not isinstance(value, dict):
                raise Failure(path, f"expected a mapping, got {describe(value)}")
            for key, item in value.items():
                item_path = f"{path}.{key}"
                self._note(item_path, value, key)
                problem = (None if owner is None or self.key_problem is None
                           else self.key_problem(*owner, key))
                if not isinstance(key, str):
                    what = "parameter names" if problem is not None else "string keys"
                    raise Failure(path, f"expected {what}, got key {describe(key)}",
                                   where=item_path)
                if problem:
                    raise Failure(path, problem, where=item_path)
                self.walk(item, item_schema, item_path)
            return
        self._check_primitive(value, schema, path)

    def _walk_dataclass(self, value, schema, path):
        fields = {f.name: f for f in dataclasses.fields(schema)}
        if isinstance(value, schema):
            for name in fields:
                field_path = f"{path}.{name}" if path else name
                self.walk(getattr(value, name), fields[name].type, field_path,
                          owner=(schema, name))
            return
        if not self.raw:
            raise Failure(path or "(top level)",
                           f"expected a {schema.__name__}, got {type(value).__name__}")
        if not isinstance(value, dict):
            expected = f"a mapping of {schema.__name__} fields"
            raise Failure(path or "(top level)", f"expected {expected}, got {describe(value)}")
        for key in value:
            key_path = f"{path}.{key}" if path else str(key)
            if key not in fields:
                self._note(key_path, value, key)
                hint = suggest(key, fields) or f" (expected one of: {', '.join(fields)})"
                what = (self.unknown_field(schema, key) if self.unknown_field else None)
                raise Failure(key_path, f"{what or 'unknown field'}{hint}")
        for key, item in value.items():
            key_path = f"{path}.{key}" if path else key
            self._note(key_path, value, key)
            self.walk(item, fields[key].type, key_path, owner=(schema, key))

    def _check_primitive(self, value, schema, path):
        def fail():
            hint = " (quote it)" if schema is str and value is not None else ""
            raise Failure(path, f"expected {_schema_name(schema)}, got {describe(value)}{hint}")

        if schema is bool:
            if isinstance(value, (bool, np.bool_)):
                return
            if self.raw and value in ("true", "false"):
                return
            fail()
        if schema is str:
            if not isinstance(value, str):
                fail()
            return
        if schema is int:
            if isinstance(value, bool):
                fail()
            if isinstance(value, numbers.Integral):
                return
            if isinstance(value, float) and self.raw:
                if value.is_integer():
                    return
                fail()
            if isinstance(value, str) and self.raw:
                try:
                    int(value)
                    return
                except ValueError:
                    pass
            fail()
        if schema is float:
            if isinstance(value, (bool, np.bool_)):
                fail()
            if isinstance(value, str) and self.raw:
                try:
                    number = float(value)
                except ValueError:
                    fail()
            elif isinstance(value, numbers.Real):
                number = float(value)
            else:
                fail()
            if not math.isfinite(number):
                raise Failure(path, f"must be a finite number, got {describe(value)}")
            return
        raise Failure(path, f"unsupported schema type {schema}")  # a bug in the caller's schema
