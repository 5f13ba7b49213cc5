"""The package's layers: the Drake systems, the FDI math and the models never import the
application (fdi_drake.app); the scenario schema they read lives in fdi_drake.config."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "fdi_drake"


def imported_modules(path):
    """The absolute names of the fdi_drake modules `path` imports (relative imports
    resolved against its package)."""
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    package = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
    names = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            module = ".".join(base + ([node.module] if node.module else []))
            names.append(module)
            names += [f"{module}.{alias.name}" for alias in node.names]
    return [n for n in names if n.startswith("fdi_drake")]


def test_systems_fdi_models_and_config_never_import_the_application():
    offenders = []
    for layer in ("systems", "fdi", "models", "config"):
        for path in sorted((PACKAGE / layer).rglob("*.py")):
            offenders += [f"{path.relative_to(PACKAGE)}: {name}"
                          for name in imported_modules(path)
                          if name == "fdi_drake.app" or name.startswith("fdi_drake.app.")]
    assert offenders == []


def test_the_check_sees_relative_imports():
    # a relative import of the application, as diagram.py once had, is caught
    sample = PACKAGE / "systems" / "diagram.py"
    assert "fdi_drake.config.scenario" in imported_modules(sample)
