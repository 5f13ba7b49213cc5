"""The documentation site: the README stays a front door, every page of docs/ is in the
navigation, and `mkdocs build --strict` (broken links and anchors, pages outside the
navigation, API objects that do not resolve: all failures) passes."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from _helpers import make_dry_run

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
README_MAX_LINES = 300


def nav_pages(entries):
    """The .md paths (relative to docs/) a mkdocs.yml `nav` lists, at any depth."""
    pages = []
    for entry in entries:
        value = entry if isinstance(entry, str) else next(iter(entry.values()))
        if isinstance(value, list):
            pages += nav_pages(value)
        elif value.endswith(".md"):
            pages.append(value)
    return pages


def config():
    # mkdocs.yml has no custom YAML tags, so a plain load reads it.
    return yaml.safe_load((ROOT / "mkdocs.yml").read_text())


def excluded(path, patterns):
    """Whether docs/`path` is left out of the site by an `exclude_docs` folder pattern."""
    return any(f"/{path}".startswith(pattern) for pattern in patterns)


def test_nav_pages_reads_nested_sections():
    nav = [{"Home": "index.md"}, {"A": [{"B": "a/b.md"}, "a/index.md", {"C": [{"D": "d.md"}]}]},
           {"Link": "https://example.org"}]
    assert nav_pages(nav) == ["index.md", "a/b.md", "a/index.md", "d.md"]


def test_readme_is_a_front_door():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md has {len(lines)} lines"
    # The two commands, as .ci/run and the Makefile use them.
    assert "make run " in "\n".join(lines) and "make test " in "\n".join(lines)


def test_every_page_of_docs_is_in_the_nav_and_exists():
    cfg = config()
    patterns = [line.strip() for line in cfg.get("exclude_docs", "").splitlines()
                if line.strip()]
    assert all(p.startswith("/") and p.endswith("/") for p in patterns), patterns
    listed = nav_pages(cfg["nav"])
    assert len(listed) == len(set(listed)), "a page listed twice"
    pages = {str(p.relative_to(DOCS)) for p in DOCS.rglob("*.md")
             if not excluded(str(p.relative_to(DOCS)), patterns)}
    assert pages - set(listed) == set(), "pages of docs/ outside mkdocs.yml's nav"
    assert set(listed) - pages == set(), "nav entries without a page"


def test_every_public_module_has_an_api_entry():
    documented = set()
    for page in (DOCS / "api").glob("*.md"):
        documented |= set(re.findall(r"^::: (\S+)$", page.read_text(), re.MULTILINE))
    modules = set()
    for path in (ROOT / "fdi_drake").rglob("*.py"):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if len(parts) > 1 and not any(part.startswith("_") for part in parts[1:]):
            modules.add(".".join(parts))
    modules -= {"fdi_drake.app", "fdi_drake.fdi", "fdi_drake.models", "fdi_drake.systems"}
    assert modules - documented == set(), "public modules missing from docs/api/*.md"
    assert documented - modules == set(), "API entries of modules that do not exist"


def test_strict_build_passes(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path)],
        cwd=ROOT, capture_output=True, text=True, env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert result.returncode == 0, result.stderr[-3000:]
    # The CLI reference holds the parser's own help, and the getting-started page the
    # README's example (both inserted at build time).
    cli = (tmp_path / "cli.html").read_text()
    assert "fdi-drake calibrate [-h]" in cli and "--without-faults" in cli
    example = re.sub(r"<[^>]+>", "", (tmp_path / "getting-started.html").read_text())
    assert "fdi = build_fdi_diagram(scenario)" in example
    assert (tmp_path / "api" / "app.html").exists()


def test_make_docs_builds_strictly_into_the_gitignored_site():
    dry = make_dry_run(ROOT, "docs")
    if dry.returncode != 0:
        pytest.skip("no make")
    assert dry.stdout.split()[-4:] == ["build", "--strict", "--site-dir", "site"], dry.stdout
    ignored = subprocess.run(["git", "check-ignore", "-q", "site/index.html"], cwd=ROOT)
    if ignored.returncode == 128:
        pytest.skip("not a git checkout")
    assert ignored.returncode == 0


def test_test_group_has_the_docs_group():
    import tomllib

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    assert set(extras["docs"]) <= set(extras["test"])


def test_cli_reference_has_every_command():
    import argparse

    from fdi_drake.app.cli import make_parser

    sub = next(a for a in make_parser()._actions if isinstance(a, argparse._SubParsersAction))
    page = (DOCS / "cli.md").read_text()
    # the marks the site hook replaces (one it does not match stays an empty comment)
    import importlib.util

    pytest.importorskip("mkdocs")
    spec = importlib.util.spec_from_file_location("site_hooks", DOCS / "hooks" / "site_hooks.py")
    hooks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hooks)
    marked = hooks.HELP_MARK.findall(page)
    for command in sub.choices:
        assert f"<!-- fdi-drake-help: {command} -->" in page, command
        assert command in marked, command
        assert f"| `fdi-drake {command}` |" in page, command
