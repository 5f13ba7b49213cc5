"""The Makefile's study targets write only into results/ (gitignored), so `make run` and
its siblings leave `git status` clean; the targets that re-make committed documents
(docs-*) write only files that are committed. Checked on `make -n` (the commands, not
run), with the virtual environment's set-up left out (-o)."""

import shlex
import shutil
import subprocess
from pathlib import Path

import pytest
from _helpers import make_dry_run

ROOT = Path(__file__).resolve().parents[1]
STUDY_TARGETS = ("run", "run-bluerov2", "run-bluerov2-noisy")
DOCS_TARGETS = ("docs-paper", "docs-bluerov2", "docs-bluerov2-noisy")

pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="no make")


def dry_run(*targets):
    """The shell commands `make -n TARGETS` prints, continuation lines joined."""
    result = make_dry_run(ROOT, *targets)
    assert result.returncode == 0, result.stderr
    return result.stdout.replace("\\\n", " ").splitlines()


def written_paths(command):
    """The paths a recipe command writes: --out arguments, cp/mv destinations, mkdir's
    folders, redirections. A program this does not know fails the test: teach it what
    that program writes."""
    words = shlex.split(command)
    written = []
    for op in (">", ">>"):
        while op in words:
            i = words.index(op)
            written.append(words[i + 1])
            del words[i:i + 2]
    program = Path(words[0]).name
    if program in ("cp", "mv"):
        written.append(words[-1])
    elif program == "mkdir":
        written += [w for w in words[1:] if not w.startswith("-")]
    elif program == "fdi-drake":
        assert "--out" in words, f"{command!r}: fdi-drake without --out"
        written.append(words[words.index("--out") + 1])
    else:
        raise AssertionError(f"{command!r}: what does {program} write?")
    return written


def test_written_paths_reads_outs_copies_and_redirections():
    assert written_paths("fdi-drake run s.yaml --out results/x") == ["results/x"]
    assert written_paths("cp a b docs/") == ["docs/"]
    assert written_paths("fdi-drake run s.yaml --out results/x > docs/log") == [
        "docs/log", "results/x"]
    with pytest.raises(AssertionError, match="what does tee write"):
        written_paths("tee docs/f")


def test_study_targets_write_only_into_results():
    commands = dry_run(*STUDY_TARGETS)
    assert len(commands) >= len(STUDY_TARGETS)
    for command in commands:
        for path in written_paths(command):
            assert Path(path).parts[0] == "results", f"{command!r} writes {path}"


def test_results_is_gitignored():
    result = subprocess.run(["git", "check-ignore", "-q", "results/paper_3dof/summary.json"],
                            cwd=ROOT)
    if result.returncode == 128:
        pytest.skip("not a git checkout")
    assert result.returncode == 0


@pytest.mark.parametrize("target", DOCS_TARGETS)
def test_docs_targets_rewrite_only_committed_files(target):
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    if tracked.returncode != 0:
        pytest.skip("not a git checkout")
    tracked = set(tracked.stdout.splitlines())
    copies = [c for c in dry_run(target) if shlex.split(c)[0] == "cp"]
    assert copies, f"{target} copies nothing"
    for command in copies:
        *sources, folder = shlex.split(command)[1:]
        for source in sources:
            assert Path(source).parts[0] == "results"
            destination = (Path(folder) / Path(source).name).as_posix()
            assert destination in tracked, f"{target}: {destination} is not committed"
