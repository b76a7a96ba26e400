"""Every notebook in ``notebooks/`` is executed, so none can rot (issue 6).

The kernel is the interpreter running the tests (``sys.executable``, i.e. the venv's), through
a kernel spec named ``python3`` written to a temporary ``JUPYTER_PATH``.  A notebook lists the
modules it needs in ``metadata.friwalk.requires``; if one is not built yet the notebook is
skipped with the module's name.  Committed notebooks must have no outputs.

Executed once per ``make test`` (issue 19): where MkDocs is installed (the ``docs`` extra,
which ``make test`` installs), ``tests/test_docs_build.py`` builds the site and its hook
(``tools/mkdocs_notebooks.py``) executes every notebook with this interpreter, failing on any
cell error, and that test checks each notebook's executed page; the execution here is then
skipped.  Without MkDocs it runs here.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
#: the docs build of this suite executes the notebooks (module docstring)
EXECUTED_BY_DOCS_BUILD = importlib.util.find_spec("mkdocs") is not None


@pytest.fixture(scope="module")
def venv_kernel(tmp_path_factory: pytest.TempPathFactory) -> str:
    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / "python3"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "friwalk-verify venv", "language": "python",
    }))
    mp = pytest.MonkeyPatch()
    mp.setenv("JUPYTER_PATH", str(root))
    mp.setenv("MPLBACKEND", "Agg")
    mp.setenv("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    yield "python3"
    mp.undo()


def test_notebooks_exist_and_are_stripped() -> None:
    assert len(NOTEBOOKS) >= 4
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "code":
                assert cell.outputs == [] and cell.execution_count is None, path.name


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::DeprecationWarning")
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(path: Path, venv_kernel: str) -> None:
    if EXECUTED_BY_DOCS_BUILD:
        pytest.skip("executed once, by the docs build (tests/test_docs_build.py)")
    nb = nbformat.read(path, as_version=4)
    for module in nb.metadata.get("friwalk", {}).get("requires", []):
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:
            # skip only for the listed module itself (or its package) being absent; a missing
            # import *inside* a built module is a failure, not a reason to skip
            if exc.name is None or not (module == exc.name or module.startswith(exc.name + ".")):
                raise
            pytest.skip(f"{path.name} needs {module}, not built yet ({exc.name} missing)")
    # the kernel must be this interpreter (the venv), not whatever "python" is on PATH
    nb.cells.insert(0, nbformat.v4.new_code_cell(
        f"import sys\nassert sys.executable == {sys.executable!r}, sys.executable"))
    client = nbclient.NotebookClient(nb, kernel_name=venv_kernel, timeout=60,
                                     resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert not errors
