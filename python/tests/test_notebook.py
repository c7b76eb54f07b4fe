"""The example notebook runs from top to bottom in a fresh kernel (its cells assert the
paper's resonance and the Dask sweep's identity)."""

import os
import pathlib

import pytest

if os.environ.get("CI"):
    import nbclient  # CI installs them: missing, this test fails rather than skips
    import nbformat
else:
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")

NOTEBOOK = pathlib.Path(__file__).resolve().parents[2] / "examples" / "resonance.ipynb"


def test_the_example_notebook_runs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3").execute()
    outputs = "".join(
        o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
    )
    assert "natural frequencies: x 212.40 Hz" in outputs
    assert "identical: True" in outputs
