"""The README's Python example ("In Python") prints what its comments say."""

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def example():
    """The code of the README's first python block after its heading '## In Python'."""
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## In Python"):]
    return section.split("```python\n", 1)[1].split("```", 1)[0]


def said_detections(comment):
    """{(time, signal)} of a comment like 'a and b at 1.5 s, a again at 2.0 s'."""
    pairs = set()
    for part in comment.rstrip(":").split(", "):
        signals, time = re.fullmatch(r"(.+?)(?: again)? at ([\d.]+) s", part.strip()).groups()
        pairs |= {(float(time), s) for s in signals.split(" and ")}
    return pairs


def test_said_detections_reads_the_comment():
    assert said_detections("x and y at 1.5 s, x again at 2 s:") == {
        (1.5, "x"), (1.5, "y"), (2.0, "x")}


@pytest.mark.slow
def test_readme_python_example_prints_what_its_comments_say():
    code = example()
    lines = code.splitlines()
    prints = [i for i, line in enumerate(lines) if line.startswith("print(")]
    comments = [lines[i - 1].lstrip("# ").rstrip() for i in prints]
    assert all(lines[i - 1].startswith("# ") for i in prints), "a comment above each print"
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                            text=True, check=True)
    detections, last = result.stdout.strip().splitlines()
    printed = {(round(d["time"], 1), d["signal"]) for d in ast.literal_eval(detections)}
    assert printed == said_detections(comments[0])
    assert ast.literal_eval(last) == ast.literal_eval(comments[1].rstrip(":"))
