"""MkDocs hooks of the documentation site (mkdocs.yml, `hooks:`).

- The CLI reference (docs/cli.md) shows each subcommand's `--help` as the installed
  parser prints it: a line `<!-- fdi-drake-help: SUBCOMMAND -->` becomes a code block of
  that text (`<!-- fdi-drake-help: -->` the top-level help), so the page cannot drift
  from the code.
- Files of the repository outside docs/ that the pages show (the paper study's diagram,
  diagrams/paper_3dof.svg) are added to the site under their repository path.
"""

import argparse
import contextlib
import io
import os
import re
import sys
from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # this checkout's fdi_drake, whatever else is installed
REPOSITORY_FILES = ("diagrams/paper_3dof.svg",)
HELP_MARK = re.compile(r"^<!-- fdi-drake-help: ?([a-z-]*) -->$", re.MULTILINE)
HELP_WIDTH = "88"


def cli_help(subcommand):
    """What `fdi-drake SUBCOMMAND --help` prints (`fdi-drake --help` for "")."""
    from fdi_drake.app.cli import make_parser

    columns = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = HELP_WIDTH  # argparse wraps to the terminal's width
    try:
        parser = make_parser()
        if subcommand:
            commands = next(action for action in parser._actions
                            if isinstance(action, argparse._SubParsersAction))
            parser = commands.choices[subcommand]
        text = io.StringIO()
        with contextlib.redirect_stdout(text):
            parser.print_help()
    finally:
        if columns is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = columns
    return text.getvalue().rstrip()


def on_files(files, config):
    for path in REPOSITORY_FILES:
        files.append(File.generated(config, path, abs_src_path=str(ROOT / path)))
    return files


def on_page_markdown(markdown, page, config, files):
    if page.file.src_uri != "cli.md":
        return markdown
    return HELP_MARK.sub(lambda m: "```text\n" + cli_help(m.group(1)) + "\n```", markdown)
