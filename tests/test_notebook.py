"""The notebooks (paper_study.ipynb, bluerov2_study.ipynb): each runs end to end in its
short mode, and is committed clean."""

import base64
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat", reason="pip install -e '.[test]'")
nbclient = pytest.importorskip("nbclient", reason="pip install -e '.[test]'")
pytest.importorskip("ipykernel", reason="pip install -e '.[test]'")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "notebooks" / "paper_study.ipynb"
SHORT_DURATION = "60"  # s of simulated time; the full study is 3600 s
BLUEROV2 = ROOT / "notebooks" / "bluerov2_study.ipynb"
BLUEROV2_SHORT = "2700"  # s: T5's fault (2000 s) detected and isolated; the study is 6000 s


def code_cells(notebook):
    return [cell for cell in notebook.cells if cell.cell_type == "code"]


@pytest.mark.parametrize("path", [NOTEBOOK, BLUEROV2], ids=lambda p: p.stem)
def test_committed_notebook_is_valid_and_has_no_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    nbformat.validate(notebook)
    assert notebook.nbformat == 4
    assert notebook.metadata.kernelspec.name == "python3"
    cells = code_cells(notebook)
    assert cells
    for i, cell in enumerate(cells):
        assert cell.outputs == [], f"code cell {i} has outputs: clear them before committing"
        assert cell.execution_count is None, f"code cell {i} has an execution count"


def run_notebook(path, duration, monkeypatch):
    """(text output, PNG images) of the notebook run with FDI_NOTEBOOK_DURATION."""
    # The kernel is a child process: it inherits this environment.
    monkeypatch.setenv("FDI_NOTEBOOK_DURATION", duration)
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        notebook, kernel_name="python3", timeout=600,
        resources={"metadata": {"path": str(path.parent)}})  # the kernel's cwd
    client.execute()  # raises CellExecutionError, with the traceback, if a cell fails

    text, images = [], []
    for cell in code_cells(notebook):
        assert cell.execution_count is not None
        for output in cell.outputs:
            assert output.output_type != "error"
            if output.output_type == "stream":
                text.append(output.text)
            elif output.output_type in ("execute_result", "display_data"):
                text.append(output.data.get("text/plain", ""))
                if "image/png" in output.data:
                    images.append(base64.b64decode(output.data["image/png"]))
    return "\n".join(text), images


def test_notebook_runs_in_short_mode(monkeypatch):
    text, images = run_notebook(NOTEBOOK, SHORT_DURATION, monkeypatch)

    assert f"FDI_NOTEBOOK_DURATION={SHORT_DURATION}" in text  # short mode said so
    for system in ("control_input", "fault_injector", "plant", "estimator", "detector",
                   "isolator"):
        assert system in text
    assert "100 %" in text  # the simulation reached the (shortened) end
    assert f"final time {SHORT_DURATION} s" in text
    assert len(images) >= 3, f"expected the 3 figures as PNG, got {len(images)} images"
    assert all(image.startswith(b"\x89PNG") and len(image) > 10_000 for image in images)


@pytest.mark.slow
def test_bluerov2_notebook_runs_in_short_mode(monkeypatch):
    """Short mode keeps T5's fault: detected, isolated by parameter and by component, and
    the exported log analysed gives the same detections and reports."""
    text, images = run_notebook(BLUEROV2, BLUEROV2_SHORT, monkeypatch)
    assert f"FDI_NOTEBOOK_DURATION={BLUEROV2_SHORT}" in text
    assert "model bluerov2_heavy: nq = 7, nv = 6, nu = 8, 85 parameters" in text
    assert "t5         6 parameters: a15, a25, a35, a45, a55, a65" in text
    assert f"final time {BLUEROV2_SHORT} s" in text
    assert "detection: nominal_error   at t = 2000." in text
    assert ("fault ['a35', 'a45', 'a55']; components: fault ['t5']" in text), text
    assert "detections equal: True" in text
    (line,) = [x for x in text.splitlines() if x.startswith("isolation reports equal:")]
    same, total = line.split(":")[1].split(" of ")
    assert int(same) == int(total) > 250, line
    assert len(images) == 3
    assert all(image.startswith(b"\x89PNG") and len(image) > 10_000 for image in images)
