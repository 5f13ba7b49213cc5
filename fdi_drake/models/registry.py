"""Where a scenario's ``model:`` name leads: a built-in model, a model of an installed
package (a Python entry point), or a module path.

- **built-in**: a name in `MODELS` (``uuv3dof``, ``bluerov2_heavy``, ``remus100``);
- **entry point**: a name an installed distribution declares in the group
  ``fdi_drake.models`` (pyproject.toml: ``[project.entry-points."fdi_drake.models"]``,
  ``my_rov = "my_package.rov:MODEL"``);
- **module path**: ``package.module:NAME`` itself, for a module on ``sys.path`` (installed,
  or on ``PYTHONPATH``) that no distribution declares.

Each leads to a ``"module:attribute"`` target whose object must be a `VehicleModel`
instance. A built-in name always means the built-in model: an entry point of the same name
is ignored (``fdi-drake models`` shows it so), because a committed scenario saying
``model: uuv3dof`` must mean the same vehicle whatever else is installed on the machine.
Two distributions declaring one name is ambiguous: that name is an error until the
scenario names the model by its module path.

Every failure is a `ModelError` whose ``str()`` is one line. Campaign workers rebuild each
diagram from the scenario's YAML text, so they resolve the same name again: a worker needs
the same package installed (or the same ``PYTHONPATH``); a local cluster's workers, being
spawned from this process, also get its ``sys.path``.
"""

import functools
import importlib
import importlib.metadata
import re
from dataclasses import dataclass

from .base import VehicleModel

#: The group of the entry points that name a model of an installed package.
ENTRY_POINT_GROUP = "fdi_drake.models"

#: The built-in models: name -> "module:attribute" of its VehicleModel instance (imported
#: on first use).
MODELS = {
    "uuv3dof": "fdi_drake.models.uuv3dof:MODEL",
    "bluerov2_heavy": "fdi_drake.models.bluerov2_heavy:MODEL",
    "remus100": "fdi_drake.models.remus100:MODEL",
}
DEFAULT_MODEL = "uuv3dof"

BUILT_IN = "built-in"
MODULE_PATH = "module path"
_DOTTED = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*")


class ModelError(LookupError):
    """A model name that leads to no VehicleModel; ``str()`` is one line, `problem` the
    part of it after the model's name."""

    def __init__(self, message, problem=None):
        super().__init__(message)
        self.problem = message if problem is None else problem


class UnknownModel(ModelError):
    """A name that is neither built-in, an entry point, nor a module path."""

    def __init__(self, name, choices, hint=""):
        self.name, self.choices = name, tuple(choices)
        super().__init__(f"unknown model {name!r}{hint} (choose from "
                         f"{', '.join(self.choices)}; or name one as package.module:NAME)")


@dataclass(frozen=True)
class ModelSource:
    """Where the model a scenario names comes from."""

    name: str    # what the scenario's ``model:`` says
    target: str  # "package.module:ATTRIBUTE" of the VehicleModel instance
    origin: str  # BUILT_IN, "entry point of DIST VERSION", or MODULE_PATH

    def describe(self) -> str:
        """ "built-in (module:attr)", for listings and error messages."""
        return self.origin if self.origin == MODULE_PATH else f"{self.origin} ({self.target})"


@functools.cache
def _declared():
    """{name: [ModelSource, ...]} of every entry point in ENTRY_POINT_GROUP (one scan of
    the installed distributions per process; `forget_entry_points` scans again)."""
    declared = {}
    for entry in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        dist = entry.dist
        origin = ("entry point" if dist is None
                  else f"entry point of {dist.metadata['Name']} {dist.version}")
        sources = declared.setdefault(entry.name, [])
        # The same distribution found twice on sys.path is one declaration.
        if all(s.target != entry.value for s in sources):
            sources.append(ModelSource(entry.name, entry.value, origin))
    return {name: tuple(sources) for name, sources in sorted(declared.items())}


def forget_entry_points():
    """Scan the installed distributions again on the next look-up (after installing one
    into a running process)."""
    _declared.cache_clear()
    importlib.invalidate_caches()


def entry_point_sources() -> dict:
    """{name: (ModelSource, ...)} of every entry point, including those a built-in name
    shadows (`find_model` ignores them) and ambiguous ones (two or more sources)."""
    return dict(_declared())


def model_names() -> tuple[str, ...]:
    """The names a scenario may give without a module path: the built-ins, then the
    entry points (a built-in name once)."""
    return tuple(MODELS) + tuple(n for n in _declared() if n not in MODELS)


def find_model(name) -> ModelSource:
    """The ModelSource of the scenario's ``model:`` `name` (built-in first, then entry
    points, then ``module:attribute``); ModelError otherwise."""
    if isinstance(name, str) and ":" in name:
        module, _, attribute = name.partition(":")
        if not (_DOTTED.fullmatch(module) and _DOTTED.fullmatch(attribute)):
            raise ModelError(f"model {name!r}: expected package.module:NAME (a module "
                             "importable from sys.path, and the name of its VehicleModel)")
        return ModelSource(name, name, MODULE_PATH)
    if isinstance(name, str) and name in MODELS:
        return ModelSource(name, MODELS[name], BUILT_IN)
    sources = _declared().get(name, ()) if isinstance(name, str) else ()
    if len(sources) > 1:
        listed = "; ".join(s.describe() for s in sources)
        raise ModelError(f"model {name!r} is declared by {len(sources)} installed packages "
                         f"({listed}): name it by its module path, package.module:NAME")
    if not sources:
        raise UnknownModel(name, model_names())
    return sources[0]


def load_model(source: ModelSource) -> VehicleModel:
    """The VehicleModel instance at `source.target`; ModelError (one line) naming what is
    wrong: a module that does not import, a missing attribute, an object of another kind."""
    where = (repr(source.name) if source.origin == MODULE_PATH
             else f"{source.name!r} ({source.origin}, {source.target})")
    module_name, _, attribute = source.target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as e:
        hint = (" (install its package, or put its folder on PYTHONPATH)"
                if isinstance(e, ModuleNotFoundError) and e.name is not None
                and f"{module_name}.".startswith(f"{e.name}.") else "")
        raise _failure(where, f"cannot import {module_name}: {_one_line(e)}{hint}") from None
    except Exception as e:  # noqa: BLE001 - the user's module failed: say how, in one line
        raise _failure(where, f"cannot import {module_name}: "
                              f"{type(e).__name__}: {_one_line(e)}") from None
    model = module
    for part in attribute.split("."):
        if not hasattr(model, part):
            found = [n for n, v in vars(module).items() if isinstance(v, VehicleModel)]
            hint = f" (its VehicleModel instances: {', '.join(found)})" if found else ""
            raise _failure(where, f"{module_name} has no attribute {attribute!r}{hint}")
        model = getattr(model, part)
    if isinstance(model, type) and issubclass(model, VehicleModel):
        raise _failure(where, f"{attribute} is a VehicleModel class, not an instance (name "
                              f"an instance, e.g. MODEL = {model.__name__}())")
    if not isinstance(model, VehicleModel):
        raise _failure(where, f"{attribute} is not a VehicleModel instance (it is of type "
                              f"{type(model).__name__})")
    return model


def _failure(where, problem):
    return ModelError(f"model {where}: {problem}", problem)


def get_model(name: str = DEFAULT_MODEL) -> VehicleModel:
    """The VehicleModel a scenario's ``model:`` `name` leads to (`find_model`); ModelError
    (one line) otherwise."""
    return load_model(find_model(name))


def installed_models():
    """[(ModelSource, VehicleModel or None, problem or None)] for every built-in and entry
    point, in `model_names` order: the problem (one line) when it does not load, is
    shadowed by a built-in name, or is ambiguous."""
    rows = []
    for name in MODELS:
        rows.append(_loaded(ModelSource(name, MODELS[name], BUILT_IN)))
    for name, sources in _declared().items():
        for source in sources:
            if name in MODELS:
                rows.append((source, None, "ignored: the built-in model of this name wins"))
            elif len(sources) > 1:
                rows.append((source, None, f"ambiguous: {len(sources)} packages declare "
                                           "this name (use package.module:NAME)"))
            else:
                rows.append(_loaded(source))
    return rows


def _loaded(source):
    try:
        return source, load_model(source), None
    except ModelError as e:
        return source, None, f"cannot load: {e.problem}"


def _one_line(error):
    return " ".join(str(error).split()) or type(error).__name__


__all__ = ["BUILT_IN", "DEFAULT_MODEL", "ENTRY_POINT_GROUP", "MODELS", "MODULE_PATH",
           "ModelError", "ModelSource", "UnknownModel", "entry_point_sources", "find_model",
           "forget_entry_points", "get_model", "installed_models", "load_model",
           "model_names"]
