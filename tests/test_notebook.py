"""notebooks/paper_study.ipynb: runs end to end (in its short mode), and is committed clean."""

import base64
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat", reason="pip install -e '.[test]'")
nbclient = pytest.importorskip("nbclient", reason="pip install -e '.[test]'")
pytest.importorskip("ipykernel", reason="pip install -e '.[test]'")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "notebooks" / "paper_study.ipynb"
SHORT_DURATION = "60"  # s of simulated time; the full study is 3600 s


def code_cells(notebook):
    return [cell for cell in notebook.cells if cell.cell_type == "code"]


def test_committed_notebook_is_valid_and_has_no_outputs():
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(notebook)
    assert notebook.nbformat == 4
    assert notebook.metadata.kernelspec.name == "python3"
    cells = code_cells(notebook)
    assert cells
    for i, cell in enumerate(cells):
        assert cell.outputs == [], f"code cell {i} has outputs: clear them before committing"
        assert cell.execution_count is None, f"code cell {i} has an execution count"


def test_notebook_runs_in_short_mode(monkeypatch):
    # The kernel is a child process: it inherits this environment.
    monkeypatch.setenv("FDI_NOTEBOOK_DURATION", SHORT_DURATION)
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        notebook, kernel_name="python3", timeout=600,
        resources={"metadata": {"path": str(NOTEBOOK.parent)}})  # the kernel's cwd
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
    text = "\n".join(text)

    assert f"FDI_NOTEBOOK_DURATION={SHORT_DURATION}" in text  # short mode said so
    for system in ("control_input", "fault_injector", "plant", "estimator", "detector",
                   "isolator"):
        assert system in text
    assert "100 %" in text  # the simulation reached the (shortened) end
    assert f"final time {SHORT_DURATION} s" in text
    assert len(images) >= 3, f"expected the 3 figures as PNG, got {len(images)} images"
    assert all(image.startswith(b"\x89PNG") and len(image) > 10_000 for image in images)
