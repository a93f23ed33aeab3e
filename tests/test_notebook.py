"""examples/notebook.ipynb runs top to bottom in a fresh kernel and draws its figures."""

from __future__ import annotations

from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

NOTEBOOK = Path(__file__).resolve().parent.parent / "examples" / "notebook.ipynb"


def test_notebook_is_stored_without_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(not c.outputs and c.execution_count is None for c in code)


def test_notebook_executes_and_shows_its_figures(tmp_path):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) == 4  # hit test of the paper's robot and of the new design, robustness, verification
    text = "".join(o.get("text", "") for o in outputs)
    assert "out of reach" in text and ("PASS" in text or "FAIL" in text)


def test_notebook_is_what_its_script_writes(tmp_path):
    # scripts/make_notebook.py is the notebook's source: the committed file must be its output, byte for byte
    import importlib.util

    script = NOTEBOOK.parent.parent / "scripts" / "make_notebook.py"
    spec = importlib.util.spec_from_file_location("make_notebook", script)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "notebook.ipynb"
    nbformat.write(mod.build(), out)
    assert out.read_bytes() == NOTEBOOK.read_bytes()
