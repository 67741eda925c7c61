"""The example notebook docs/examples/speed-wobble.ipynb runs top to bottom."""

import pathlib

import pytest

NOTEBOOK = pathlib.Path(__file__).resolve().parents[3] / "docs" / "examples" / "speed-wobble.ipynb"


def test_notebook_runs(tmp_path, monkeypatch):
    # the kernel draws inline (PNG outputs) unless a backend is forced
    monkeypatch.delenv("MPLBACKEND", raising=False)
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("matplotlib")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # every figure cell produced an image
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 3
