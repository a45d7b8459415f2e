"""The notebooks run from any folder: none reaches into the repository by a relative path."""

import json
import os
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def _code(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    return ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_notebook_imports_from_the_repository(path):
    """No code cell changes sys.path or names a folder relative to the working directory."""
    for i, source in enumerate(_code(path)):
        assert not re.search(r"sys\.path|os\.pardir|\.\./|['\"]tests['\"]", source), f"cell {i} of {path.name}"


def test_notebook_03_runs_from_another_folder(tmp_path, monkeypatch):
    """Notebook 03 (finite cells, with its grid comparison) runs with a working directory outside
    the repository."""
    import nbclient
    import nbformat
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(ROOT / "notebooks" / "03-finite-cells.ipynb", as_version=4)
    client = nbclient.NotebookClient(nb, timeout=180, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
