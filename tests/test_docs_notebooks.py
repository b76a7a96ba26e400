"""The notebook pages of the documentation site (``tools/mkdocs_notebooks.py``, a MkDocs hook).

Fast checks of the renderer on constructed notebooks; the build itself, with the notebooks
executed, is ``tests/test_docs_build.py``.
"""

from __future__ import annotations

import base64
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _hook():
    spec = importlib.util.spec_from_file_location("mkdocs_notebooks",
                                                  ROOT / "tools" / "mkdocs_notebooks.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


OUT = '``` { .text .nb-output title="output" }\n'


def _code(source, outputs):
    return {"cell_type": "code", "source": source, "outputs": outputs, "metadata": {}}


def test_a_notebook_renders_its_cells_and_outputs_in_order():
    png = b"\x89PNG\r\n\x1a\nnot really an image"
    nb = {"cells": [
        {"cell_type": "markdown", "source": ["# Title\n", "Some $x$ text."], "metadata": {}},
        _code("print(1 + 1)", [{"output_type": "stream", "name": "stdout", "text": ["2\n"]}]),
        _code("x = 3\nx", [{"output_type": "execute_result", "execution_count": 2,
                            "data": {"text/plain": "3"}, "metadata": {}}]),
        _code("plot()", [{"output_type": "display_data", "metadata": {},
                          "data": {"image/png": base64.b64encode(png).decode(),
                                   "text/plain": "<Figure>"}}]),
        _code("   ", []),
    ]}
    page, images = _hook().render(nb, "07_demo")
    assert page.startswith("# Title\n")  # the page's title, then the note
    assert "`notebooks/07_demo.ipynb`, executed during the documentation build" in page
    order = [page.index(s) for s in ("# Title", "```python\nprint(1 + 1)\n```",
                                     OUT + "2\n```", "```python\nx = 3\nx\n```",
                                     OUT + "3\n```", "![output of cell 3](07_demo-3-0.png)")]
    assert order == sorted(order)
    assert "<Figure>" not in page  # the image stands for the figure
    assert images == {"07_demo-3-0.png": png}


def test_an_error_output_fails_with_the_cell_named():
    nb = {"cells": [_code("1/0", [{"output_type": "error", "ename": "ZeroDivisionError",
                                   "evalue": "division by zero", "traceback": []}])]}
    with pytest.raises(RuntimeError, match=r"07_demo.ipynb cell 0: ZeroDivisionError"):
        _hook().render(nb, "07_demo")


def test_a_fence_is_longer_than_the_backticks_it_holds():
    block = _hook()._fence("text", "```python\ncode\n```\n")
    assert block.startswith("````text\n") and block.endswith("\n````\n")


def test_every_notebook_has_a_page_in_the_nav():
    # the site's nav must list each generated page (strict mode fails otherwise, slowly)
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    assert "- tools/mkdocs_notebooks.py" in nav
    for notebook in sorted((ROOT / "notebooks").glob("*.ipynb")):
        assert f"- notebooks/{notebook.stem}.md" in nav, notebook.name
