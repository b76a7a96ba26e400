"""``make docs`` in the suite: the site builds with MkDocs in strict mode (a broken reference,
a missing page or an unparsable docstring fails), into a temporary directory, with the
notebooks executed into it (cached by their inputs in ``build/docs-notebooks/``)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_the_documentation_site_builds_strictly(tmp_path: Path) -> None:
    pytest.importorskip("mkdocs", reason="the docs extra is installed by make test")
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir",
                           str(tmp_path / "site")], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    api = (tmp_path / "site" / "api" / "simulation" / "index.html").read_text(encoding="utf-8")
    assert "initial_states" in api and "domain_theta" in api  # simulate_batch's parameters
    testing = (tmp_path / "site" / "api" / "testing" / "index.html").read_text(encoding="utf-8")
    assert "assert_delta_verified" in testing and "assert_batch_converges" in testing
    # the notebooks are executed into the site (tools/mkdocs_notebooks.py): the page of
    # 02_verify_delta shows its source and, in a text block after it, what the run printed
    # (the f-string '{text:16s} max |u_eq| = {u.max():.4f}' formatted: only an execution
    # writes it; 0.8355 is the paper's bound, certified by check)
    page = (tmp_path / "site" / "notebooks" / "02_verify_delta" / "index.html").read_text(
        encoding="utf-8")
    source = page.index("turn_demand_on_manifold")
    printed = page.index("pi/2*tanh(l)     max |u_eq| = 0.8355 at l = ")
    assert source < printed and 'class="nb-output' in page[source:printed]
    assert "Executed notebook" in page
    # every notebook is executed here, once per make test (tests/test_notebooks.py skips its
    # own execution when this test runs): each has its executed page, and a cell error would
    # have failed the build
    for notebook in sorted((ROOT / "notebooks").glob("*.ipynb")):
        html = (tmp_path / "site" / "notebooks" / notebook.stem / "index.html").read_text(
            encoding="utf-8")
        assert "Executed notebook" in html and 'class="nb-output' in html, notebook.name
    # the mathematics is typeset: the docstrings' reST math became arithmatex spans
    # (tools/mkdocs_math.py) and MathJax is loaded for them
    core = (tmp_path / "site" / "api" / "core" / "index.html").read_text(encoding="utf-8")
    check = (tmp_path / "site" / "api" / "check" / "index.html").read_text(encoding="utf-8")
    for html in (core, check):
        assert ":math:<code>" not in html and "<p>.. math::</p>" not in html
        assert "javascripts/mathjax.js" in html and "javascripts/mathjax/tex-svg.js" in html
    assert '<div class="arithmatex">\\[\\frac{d\\tilde l}{d\\tau}' in core
    assert '<span class="arithmatex">\\(\\max|u_{eq}| \\le 1\\)</span>' in check
    # offline: MathJax is vendored, no page loads a script, a style or a font from elsewhere
    # (the MathJax of the site is the vendored file; no CDN at build or view time)
    assert (tmp_path / "site" / "javascripts" / "mathjax" / "tex-svg.js").stat().st_size > 10**6
    for page in (tmp_path / "site").rglob("*.html"):
        html = page.read_text(encoding="utf-8")
        assert not re.search(r'<script[^>]+src="(https?:)?//', html), page
        assert not re.search(r'<link[^>]+href="(https?:)?//[^"]*(font|css|js)', html), page
    # the schemas shipped in the package are published beside schema.md
    for name in ("check", "ci", "simulate"):
        assert (tmp_path / "site" / "schema" / f"{name}.json").read_bytes() == (
            ROOT / "friwalk_verify" / "schemas" / f"{name}.json").read_bytes()
    # no warning in the build (IPKernelApp's TCP warning is gone with IPC transport), and
    # the notebooks report their progress
    assert "WARNING" not in proc.stderr and "IPKernelApp" not in proc.stderr, proc.stderr
    assert "notebook 01_derivations_tour.ipynb: done in" in proc.stderr


def test_make_docs_and_the_suite_share_the_notebook_cache() -> None:
    """The cache key of an executed notebook is the same with ``PYTHONPATH=.`` (this suite's
    docs build) as without it (``make docs``), so the notebooks run once for both (issue 19:
    the checkout's egg-info, listed twice on that path, once changed the key)."""
    code = ("import runpy, pathlib; hook = runpy.run_path('tools/mkdocs_notebooks.py'); "
            "print(hook['_inputs_digest'](pathlib.Path('friwalk_verify')).hex())")
    base = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    keys = [subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True,
                           text=True, check=True, timeout=120).stdout.strip()
            for env in (base, {**base, "PYTHONPATH": str(ROOT)})]
    assert len(keys[0]) == 64 and keys[0] == keys[1]
