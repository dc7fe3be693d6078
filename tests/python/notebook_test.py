"""docs/notebooks/ristow1997.ipynb executed headless (nbclient, ipykernel) against a real
granlabd on the 60-grain layer (GRANLAB_NOTEBOOK_SMALL): every cell must run.
    python3 -m pytest -c tests/pytest.ini tests/python/notebook_test.py --build-dir BUILD"""
import os

import nbformat
from nbclient import NotebookClient

NOTEBOOK = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "notebooks",
                        "ristow1997.ipynb")


def test_the_notebook_runs_every_cell(daemon, monkeypatch):
    monkeypatch.setenv("GRANLAB_SERVER", f"http://127.0.0.1:{daemon.port}")
    monkeypatch.setenv("GRANLAB_NOTEBOOK_SMALL", "1")
    monkeypatch.setenv("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": os.path.dirname(NOTEBOOK)}}).execute()
    codes = [c for c in nb.cells if c.cell_type == "code"]
    assert codes and all(c.get("execution_count") for c in codes)
    errors = [o for c in codes for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, errors
    images = [o for c in codes for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert len(images) == 3, "T_gran(f), the exponent fits and f_c(A0)"
