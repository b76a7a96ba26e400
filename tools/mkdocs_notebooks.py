r"""MkDocs hook: execute the notebooks of ``notebooks/`` and add them to the site as pages.

``mkdocs.yml`` lists this file under ``hooks:``.  On every build (``make docs``, and
``tests/test_docs_build.py`` in ``make test``) each ``notebooks/NAME.ipynb`` (stored with its
outputs stripped) is executed with :mod:`nbclient`, its kernel the interpreter running MkDocs
(``sys.executable``: the venv's, through a kernel spec in a temporary ``JUPYTER_PATH``), with
``MPLBACKEND=Agg``, in ``notebooks/`` as working directory.  The executed notebook becomes the
Markdown page ``notebooks/NAME.md`` of the site: Markdown cells as they are, code cells as
``python`` blocks, each followed by its outputs (text streams and ``text/plain`` results as
text blocks titled "output", class ``nb-output``; ``image/png`` outputs as PNG files next to
the page).  A cell that raises
fails the build, as does a page missing from ``nav`` (strict mode).

Executions are cached in ``build/docs-notebooks/`` under the SHA-256 of the notebook, of every
file of the ``friwalk_verify`` package, of the interpreter version and of the installed
distributions' versions, so a rebuild with the same inputs reuses the same outputs (the outputs
of an execution are deterministic: seeded samples, no clocks printed).  ``make clean`` removes
the cache; ``FRIWALK_DOCS_NOTEBOOK_CACHE=0`` bypasses it.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import sys
import tempfile
from importlib import metadata
from pathlib import Path
from typing import Any

__all__ = ["on_files"]

#: Seconds a single cell may run before the build fails.
CELL_TIMEOUT = 300


def _inputs_digest(package: Path) -> bytes:
    """The part of the cache key shared by every notebook (module docstring)."""
    h = hashlib.sha256()
    for path in sorted(p for p in package.rglob("*") if p.is_file()
                       and "__pycache__" not in p.parts):
        h.update(path.relative_to(package).as_posix().encode())
        h.update(path.read_bytes())
    h.update(sys.version.encode())
    # a set: ``PYTHONPATH=.`` (the docs-build test) lists the checkout's egg-info once more,
    # and the same key must serve ``make docs`` and ``make test`` (one execution, issue 19)
    versions = sorted({f"{d.metadata['Name']}=={d.version}" for d in metadata.distributions()})
    h.update("\n".join(versions).encode())
    return h.digest()


def _execute(notebook: Path) -> Any:
    """The notebook executed by a kernel of ``sys.executable`` (raises on a cell error)."""
    import nbclient
    import nbformat

    nb = nbformat.read(notebook, as_version=4)
    saved = {k: os.environ.get(k) for k in ("JUPYTER_PATH", "MPLBACKEND",
                                            "PYDEVD_DISABLE_FILE_VALIDATION")}
    with tempfile.TemporaryDirectory() as root:
        spec = Path(root) / "kernels" / "python3"
        spec.mkdir(parents=True)
        (spec / "kernel.json").write_text(json.dumps({
            "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
            "display_name": "friwalk-verify docs", "language": "python"}))
        os.environ.update(JUPYTER_PATH=root, MPLBACKEND="Agg",
                          PYDEVD_DISABLE_FILE_VALIDATION="1")
        from jupyter_client.manager import KernelManager

        # IPC (Unix sockets in the temporary directory), not TCP on localhost: no network, and
        # no IPKernelApp warning about unencrypted TCP on every notebook
        km = KernelManager(kernel_name="python3", transport="ipc",
                           connection_file=str(Path(root) / "kernel.json"),
                           ip=str(Path(root) / "kernel-ipc"))
        try:
            nbclient.NotebookClient(nb, km=km, timeout=CELL_TIMEOUT,
                                    resources={"metadata": {"path": str(notebook.parent)}}
                                    ).execute()
        finally:
            if km.has_kernel:  # a kernel manager we own: its kernel ends with the notebook,
                km.shutdown_kernel(now=True)  # not at MkDocs' exit ("Parent appears ...")
            for key, value in saved.items():
                if value is None:
                    os.environ.pop(key, None)
                else:
                    os.environ[key] = value
    return nb


def _executed(notebook: Path, inputs: bytes, cache: Path) -> dict[str, Any]:
    """The executed notebook as JSON, from the cache when its key matches."""
    use_cache = os.environ.get("FRIWALK_DOCS_NOTEBOOK_CACHE", "1") != "0"
    digest = hashlib.sha256(inputs + notebook.read_bytes()).hexdigest()
    key = cache / f"{notebook.stem}-{digest}.ipynb"
    if use_cache and key.is_file():
        return json.loads(key.read_text(encoding="utf-8"))
    import nbformat

    nb = _execute(notebook)
    text = nbformat.writes(nb)
    if use_cache:
        cache.mkdir(parents=True, exist_ok=True)
        for old in cache.glob(f"{notebook.stem}-*.ipynb"):
            old.unlink()
        tmp = key.with_suffix(".tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(key)
    return json.loads(text)


#: The fence header of an output block: plain text, class ``nb-output``, titled "output".
OUTPUT = '{ .text .nb-output title="output" }'


def _fence(lang: str, text: str) -> str:
    """A fenced block whose fence is longer than any run of backticks inside ``text``."""
    longest = run = 0
    for ch in text:
        run = run + 1 if ch == "`" else 0
        longest = max(longest, run)
    ticks = "`" * max(3, longest + 1)
    head = f"{ticks} {lang}" if lang.startswith("{") else f"{ticks}{lang}"
    return f"{head}\n{text.rstrip()}\n{ticks}\n"


def _source(cell: dict[str, Any]) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def render(nb: dict[str, Any], stem: str) -> tuple[str, dict[str, bytes]]:
    """The Markdown page of an executed notebook and its images ``{file name: PNG bytes}``.

    Raises ``RuntimeError`` naming the cell if an output is an error.
    """
    note = (f"!!! note \"Executed notebook\"\n    `notebooks/{stem}.ipynb`, executed during "
            "the documentation build with the package at this commit; every output below was "
            "computed by that run.\n")
    parts: list[str] = []
    images: dict[str, bytes] = {}
    for i, cell in enumerate(nb["cells"]):
        src = _source(cell)
        if i == 0 and cell["cell_type"] == "markdown" and src.startswith("# "):
            title, _, src = src.partition("\n")  # the page title stays the first line
            parts.append(title + "\n")
        if i == 0:
            parts.append(note)
        if cell["cell_type"] == "markdown":
            parts.append(src.strip() + "\n")
            continue
        if cell["cell_type"] != "code" or not src.strip():
            continue
        parts.append(_fence("python", src))
        for j, out in enumerate(cell.get("outputs", [])):
            kind = out["output_type"]
            if kind == "error":
                raise RuntimeError(f"notebooks/{stem}.ipynb cell {i}: {out['ename']}: "
                                   f"{out['evalue']}")
            if kind == "stream":
                parts.append(_fence(OUTPUT, _source({"source": out["text"]})))
                continue
            data = out.get("data", {})
            if "image/png" in data:
                name = f"{stem}-{i}-{j}.png"
                images[name] = base64.b64decode(_source({"source": data["image/png"]}))
                parts.append(f"![output of cell {i}]({name})\n")
            elif "text/plain" in data:
                parts.append(_fence(OUTPUT, _source({"source": data["text/plain"]})))
    return "\n".join(parts), images


def on_files(files: Any, config: Any) -> Any:
    """MkDocs event: add ``notebooks/NAME.md`` (and its images) for every notebook."""
    from mkdocs.exceptions import PluginError
    from mkdocs.structure.files import File

    root = Path(config["config_file_path"]).resolve().parent
    cache = root / "build" / "docs-notebooks"
    inputs = _inputs_digest(root / "friwalk_verify")
    import logging
    import time

    log = logging.getLogger("mkdocs.hooks.notebooks")  # shown by mkdocs build (INFO)
    for notebook in sorted((root / "notebooks").glob("*.ipynb")):
        start = time.monotonic()
        log.info("notebook %s: executing (or read from the cache %s)", notebook.name,
                 cache.relative_to(root))
        try:
            page, images = render(_executed(notebook, inputs, cache),
                                  notebook.stem)
        except Exception as exc:  # a failing cell, a dead kernel, a timeout: the build fails
            raise PluginError(f"notebook {notebook.name} did not execute: {exc}") from exc
        log.info("notebook %s: done in %.0f s", notebook.name, time.monotonic() - start)
        files.append(File.generated(config, f"notebooks/{notebook.stem}.md", content=page))
        for name, data in images.items():
            files.append(File.generated(config, f"notebooks/{name}", content=data))
    return files
