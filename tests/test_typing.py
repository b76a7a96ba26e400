"""Types that help: the lazy names are visible to type checkers, and ``make lint`` runs from the
project's own files (``.ci/run`` -> ``make lint`` -> the ``dev`` extra the Makefile installs)."""

from __future__ import annotations

import importlib
import re
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import type_exports  # noqa: E402

LAZY = sorted(p for p in (ROOT / "friwalk_verify").rglob("__init__.py")
              if "lazy_wing(" in p.read_text())


def test_every_lazy_wing_is_found() -> None:
    names = {str(p.parent.relative_to(ROOT)) for p in LAZY}
    assert {"friwalk_verify", "friwalk_verify/certify", "friwalk_verify/certify/interval",
            "friwalk_verify/hybrid", "friwalk_verify/sweep"} <= names


@pytest.mark.parametrize("path", LAZY, ids=lambda p: str(p.parent.relative_to(ROOT)))
def test_type_checking_block_equals_the_lazy_exports(path: Path) -> None:
    module = importlib.import_module(".".join(path.parent.relative_to(ROOT).parts))
    declared = type_exports.declared(path.read_text())
    assert declared == dict(module._EXPORTS), (
        f"{path.relative_to(ROOT)}: rerun tools/type_exports.py (the TYPE_CHECKING block "
        "differs from _EXPORTS)")


def test_declared_reads_only_self_aliased_imports() -> None:
    source = ("from typing import TYPE_CHECKING\n"
              "if TYPE_CHECKING:\n"
              "    from .a import x as x\n"
              "    from .b.c import y as y\n"
              "    from .d import z\n"
              "    from .e import w as v\n")
    assert type_exports.declared(source) == {"x": ".a", "y": ".b.c"}


def test_block_round_trips() -> None:
    exports = {"f": ".m", "G": ".m", "h": ".n.o"}
    text = "from __future__ import annotations\n\n" + type_exports.block(exports)
    assert type_exports.declared(text) == exports


def test_lint_runs_from_the_projects_own_files() -> None:
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    assert {re.split(r"[<>=\[]", d)[0] for d in extras["dev"]} >= {"ruff", "mypy"}
    make = (ROOT / "Makefile").read_text()
    stamp = re.search(r"^\$\(STAMP\):.*\n((?:\t.*\n)+)", make, re.M)
    assert stamp and re.search(r"pip install .*-e '\.\[[^\]]*\bdev\b", stamp.group(1))
    lint = re.search(r"^lint: \$\(STAMP\)\n((?:\t.*\n)+)", make, re.M)
    assert lint, "make lint must depend on the stamp that installs the dev extra"
    assert "pip install" not in lint.group(1)
    assert "ruff check" in lint.group(1) and "mypy friwalk_verify" in lint.group(1)
    steps = [line for line in (ROOT / ".ci" / "run").read_text().splitlines()
             if line.startswith("make ")]
    assert steps[:2] == ["make lint", "make test"]
