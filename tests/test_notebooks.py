"""The notebooks of ``notebooks/`` (jupytext percent-format text), each executed as Jupyter
would run it: converted in memory, run by nbclient on a python3 kernel in ``notebooks/``; a
cell that raises (an assertion of the notebook included) fails the test."""

import subprocess
from pathlib import Path

import jupytext
import pytest
from nbclient import NotebookClient

FOLDER = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = sorted(FOLDER.glob("[0-9][0-9]_*.py"))
#: Per cell (s): a warm cell runs in seconds; a cold numba cache compiles for minutes.
CELL_TIMEOUT_S = 600


def test_the_notebooks_are_text_only():
    assert [path.name for path in NOTEBOOKS] == [
        "01_reproduce_the_paper.py",
        "02_explore_a_study.py",
        "03_your_own_controller.py",
    ]
    tracked = subprocess.run(
        ["git", "ls-files", "*.ipynb"], cwd=FOLDER, capture_output=True, text=True, check=True
    )
    assert tracked.stdout == ""
    for path in NOTEBOOKS:
        notebook = jupytext.read(path)
        assert notebook.metadata["jupytext"]["text_representation"]["format_name"] == "percent"
        kinds = {cell.cell_type for cell in notebook.cells}
        assert kinds == {"markdown", "code"}, f"{path.name}: prose and code cells"


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda path: path.stem)
def test_the_notebook_runs(path):
    notebook = jupytext.read(path)
    client = NotebookClient(
        notebook,
        timeout=CELL_TIMEOUT_S,
        kernel_name="python3",
        resources={"metadata": {"path": str(FOLDER)}},
    )
    client.execute()
    images = [
        output
        for cell in notebook.cells
        if cell.cell_type == "code"
        for output in cell.outputs
        if "image/png" in output.get("data", {})
    ]
    assert images, f"{path.name} shows no figure"
