"""The package's layout: the Drake systems, the FDI math and the models never import the
application (fdi_drake.app); the scenario schema they read lives in fdi_drake.config; no
module is over 500 lines without a reason in its docstring."""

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


#: A module longer than this must say why in its docstring (issue 18, item 5).
MAX_MODULE_LINES = 500


def size_problem(source, name):
    """Why `source` (a module's text) is too long, or None: over MAX_MODULE_LINES lines
    with no docstring line starting "Size:" (the reason it is not split)."""
    lines = len(source.splitlines())
    if lines <= MAX_MODULE_LINES:
        return None
    docstring = ast.get_docstring(ast.parse(source)) or ""
    if any(line.strip().startswith("Size:") for line in docstring.splitlines()):
        return None
    return f"{name}: {lines} lines, over {MAX_MODULE_LINES} without a 'Size:' reason in its docstring"


def test_no_module_over_500_lines_without_a_size_reason():
    problems = [size_problem(path.read_text(), str(path.relative_to(PACKAGE)))
                for path in sorted(PACKAGE.rglob("*.py"))]
    assert [p for p in problems if p] == []


def test_the_size_check_reads_the_docstring():
    body = "x = 1\n" * MAX_MODULE_LINES
    assert size_problem('"""Short."""\n' + "x = 1\n" * (MAX_MODULE_LINES - 1), "m") is None
    assert size_problem('"""Long."""\n' + body, "m") == (
        f"m: {MAX_MODULE_LINES + 1} lines, over {MAX_MODULE_LINES} without a 'Size:' reason "
        "in its docstring")
    assert size_problem('"""Long.\n\nSize: one table, read whole.\n"""\n' + body, "m") is None
    # a "Size:" in a comment or a later string is no reason
    assert size_problem('"""Long."""\n# Size: no\n' + body, "m") is not None
