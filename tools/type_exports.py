"""Write the ``if TYPE_CHECKING:`` re-exports of every lazy wing ``__init__`` from its ``_EXPORTS``.

A wing's public names resolve at run time through the ``__getattr__`` that
:func:`friwalk_verify._lazy.lazy_wing` makes; a type checker sees only ``__getattr__`` (so
``Any``). The block written here imports each name
``as`` itself under ``TYPE_CHECKING`` (never at run time), which mypy, pyright and ruff read as
an explicit re-export. ``tests/test_architecture.py`` checks that every block equals its
``_EXPORTS``; rerun this after changing one::

    .venv/bin/python tools/type_exports.py && .venv/bin/python -m ruff check --fix friwalk_verify
"""

from __future__ import annotations

import ast
import importlib
import re
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "friwalk_verify"
HEADER = "if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)\n"
_BLOCK = re.compile(r"\nif TYPE_CHECKING:  # the lazy names[^\n]*\n(?:    [^\n]*\n|\n(?=    ))*")


def block(exports: dict[str, str]) -> str:
    """The ``if TYPE_CHECKING:`` block importing ``{name: submodule}`` names as themselves."""
    lines = [HEADER]
    lines += [f"    from {module} import {name} as {name}\n"
              for name, module in sorted(exports.items(), key=lambda kv: (kv[1], kv[0]))]
    return "".join(lines)


def declared(source: str) -> dict[str, str]:
    """``{name: submodule}`` of the ``if TYPE_CHECKING:`` imports of an ``__init__`` source."""
    out = {}
    for node in ast.parse(source).body:
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING":
            for imp in node.body:
                if isinstance(imp, ast.ImportFrom):
                    module = "." * imp.level + (imp.module or "")
                    out.update({a.name: module for a in imp.names if a.asname == a.name})
    return out


def _wing_call_end(source: str) -> int | None:
    """Offset just after the top-level ``... = lazy_wing(...)`` statement of ``source``."""
    for node in ast.parse(source).body:
        if (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
                and getattr(node.value.func, "id", "") == "lazy_wing"):
            lines = source.splitlines(keepends=True)
            return sum(len(line) for line in lines[:node.end_lineno])
    return None


def rewrite(path: Path) -> bool:
    """Write the block of one ``__init__`` (after its ``lazy_wing`` call); ``True``: changed."""
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1]
    exports = dict(importlib.import_module(".".join(parts))._EXPORTS)
    text = path.read_text()
    if declared(text) == exports:
        return False
    new = _BLOCK.sub("", text)
    end = _wing_call_end(new)
    assert end is not None, f"{path}: no lazy_wing call"
    new = new[:end] + "\n" + block(exports) + new[end:]
    if "TYPE_CHECKING" not in text:
        future = "from __future__ import annotations\n\n"
        new = new.replace(future, future + "from typing import TYPE_CHECKING\n\n", 1)
    path.write_text(new)
    return True


def main() -> int:
    changed = [p for p in sorted(PACKAGE.rglob("__init__.py"))
               if "lazy_wing(" in p.read_text() and rewrite(p)]
    for p in changed:
        print(f"wrote {p.relative_to(PACKAGE.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
