"""The layout is the architecture: checked, not only described (docs/architecture.md).

* every wing's ``__all__`` resolves, and every function or class in it has a docstring (module
  constants are documented by ``#:`` comments, which are not introspectable: they must exist);
* every wing's docstring says what it may import;
* no module imports from a wing above its own layer (an AST walk over every import, including
  those inside functions), and wings of one layer do not import each other, except the
  explicit sideways edges in :data:`SIDEWAYS`;
* no module is over 400 lines, and ``import friwalk_verify.cli`` loads none of sympy, scipy,
  matplotlib, casadi, cvxpy, dask;
* ``certify`` is five sub-wings that import only lower ones;
* no private name (``_x``) is imported from another module, across sub-wings or within one: what
  a module needs of another is in that module's ``__all__``; and no two modules import each
  other (at any depth).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest

import friwalk_verify

PACKAGE = Path(friwalk_verify.__file__).resolve().parent

#: The unit of each top-level module or wing: the ground floor and the front are one unit each.
UNIT = {
    **dict.fromkeys(("conventions", "errors", "outcomes", "_plot", "_lazy", "_atomic", "budget",
                     "_format", "toml_config"), "ground"),
    **{wing: wing for wing in ("model", "derivations", "certify", "hybrid", "brakes", "check",
                               "optimal", "figures", "ci", "sweep", "testing",
                               "design")},
    **dict.fromkeys(("commands", "cli", "__main__", "__init__"), "front"),
}

#: Layer of each unit, bottom to top (docs/architecture.md).
LAYER = {
    "ground": 0,
    "model": 1,
    "derivations": 2,
    "certify": 3,
    "hybrid": 4,
    "brakes": 5,
    "check": 6,
    "optimal": 7,
    "figures": 8,
    "ci": 8,
    "sweep": 8,
    "testing": 9,
    "design": 9,
    "front": 10,
}

#: The imports between different wings of one layer: none (``ci`` and ``sweep`` read their TOML
#: files with the ground floor's :mod:`friwalk_verify.toml_config`).
SIDEWAYS: set[tuple[str, str]] = set()

WINGS = sorted(p.parent.name for p in PACKAGE.glob("*/__init__.py"))
MODULES = sorted(PACKAGE.rglob("*.py"))


def _unit(path: Path) -> str:
    first = path.relative_to(PACKAGE).parts[0]
    return UNIT[first.removesuffix(".py")]


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _root_exports() -> dict[str, str]:
    return dict(friwalk_verify._EXPORTS)


def _targets(path: Path) -> list[tuple[int, str]]:
    """``(line, unit)`` of every import of ours in ``path``, at any depth."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    return _targets_in(path.read_text(), package)


def _targets_in(source: str, package: str) -> list[tuple[int, str]]:
    tree = ast.parse(source)
    exports = _root_exports()
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [(a.name, None) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            names = [(module, a.name) for a in node.names]
        else:
            continue
        for module, name in names:
            parts = module.split(".")
            if parts[0] != "friwalk_verify":
                continue
            if len(parts) > 1:
                first = parts[1]
            elif name in exports:
                first = exports[name].lstrip(".").split(".")[0]
            elif name == "__version__":
                continue
            else:
                first = name
            out.append((node.lineno, UNIT[first]))
    return out


def test_every_module_belongs_to_a_layer() -> None:
    for path in MODULES:
        first = path.relative_to(PACKAGE).parts[0].removesuffix(".py")
        assert first in UNIT, f"{path}: place {first!r} in a layer (UNIT, LAYER, docs)"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_run_downward(path: Path) -> None:
    own = _unit(path)
    for line, target in _targets(path):
        if target == own:
            continue
        where = f"{path.relative_to(PACKAGE)}:{line} imports {target}"
        assert LAYER[target] <= LAYER[own], f"{where}, a layer above {own}"
        if LAYER[target] == LAYER[own]:
            assert (own, target) in SIDEWAYS, f"{where}, beside {own} (not in SIDEWAYS)"


def test_the_import_walk_sees_every_spelling() -> None:
    # the walker must not miss an import hidden in a function, a relative one, or a lazy
    # re-export of the package root; otherwise the layer test above would pass vacuously
    source = ("import numpy\n"
              "def f():\n    from friwalk_verify.check.verify import verify\n"
              "from ..hybrid import simulation\n"
              "from . import sampling\n"
              "from friwalk_verify import simulate_batch, __version__\n"
              "import friwalk_verify.errors\n")
    assert sorted(_targets_in(source, "friwalk_verify.model")) == [
        (3, "check"), (4, "hybrid"), (5, "model"), (6, "hybrid"), (7, "ground")]


@pytest.mark.parametrize("wing", WINGS)
def test_wing_all_resolves_and_is_documented(wing: str) -> None:
    module = importlib.import_module(f"friwalk_verify.{wing}")
    assert module.__doc__ and "May import" in module.__doc__, (
        f"friwalk_verify.{wing}: the docstring must say what the wing may import")
    names = getattr(module, "__all__", None)
    assert names is not None, f"friwalk_verify.{wing} declares no __all__"
    assert names or wing == "commands", f"friwalk_verify.{wing}: an empty __all__"
    assert len(set(names)) == len(names)
    for name in names:
        obj = getattr(module, name)  # raises if a lazy export is broken
        if inspect.isfunction(obj) or inspect.isclass(obj):
            doc = inspect.getdoc(obj)
            assert doc and doc.strip().splitlines()[0], f"{wing}.{name} has no docstring"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_over_400_lines(path: Path) -> None:
    n = len(path.read_text().splitlines())
    assert n <= 400, f"{path.relative_to(PACKAGE)} has {n} lines: two concepts, split it"


def test_the_cli_imports_no_heavy_library() -> None:
    code = ("import sys, friwalk_verify.cli; print(sorted(m for m in ('sympy', 'scipy', "
            "'matplotlib', 'casadi', 'cvxpy', 'dask') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


#: The sub-wings of ``certify``, bottom to top: a sub-wing imports only those of a lower level
#: (closed_loop, approach and band stand side by side and never import each other).
CERTIFY_LEVEL = {"interval": 0, "theorem": 1, "closed_loop": 2, "approach": 2, "band": 2}
CERTIFY = sorted((PACKAGE / "certify").rglob("*.py"))


def _certify_targets(path: Path) -> list[tuple[int, str]]:
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([module] if module else []))
            modules = [module]
        elif isinstance(node, ast.Import):
            modules = [a.name for a in node.names]
        else:
            continue
        for module in modules:
            parts = module.split(".")
            if parts[:2] == ["friwalk_verify", "certify"] and len(parts) > 2:
                out.append((node.lineno, parts[2]))
    return out


def test_certify_is_split_into_sub_wings() -> None:
    top = {p.name for p in (PACKAGE / "certify").iterdir() if p.suffix == ".py"}
    assert top == {"__init__.py"}, f"certify/ holds modules outside its sub-wings: {top}"
    subs = {p.parent.name for p in (PACKAGE / "certify").glob("*/__init__.py")}
    assert subs == set(CERTIFY_LEVEL)


@pytest.mark.parametrize("path", [p for p in CERTIFY if p.parent.name in CERTIFY_LEVEL],
                         ids=lambda p: str(p.relative_to(PACKAGE)))
def test_certify_sub_wings_import_downward(path: Path) -> None:
    own = path.parent.name
    for line, target in _certify_targets(path):
        if target == own:
            continue
        assert CERTIFY_LEVEL[target] < CERTIFY_LEVEL[own], (
            f"{path.relative_to(PACKAGE)}:{line} imports certify.{target}, not below "
            f"certify.{own}")


def _imported_names(path: Path) -> list[tuple[int, str, str]]:
    """``(line, module, name)`` of every ``from friwalk_verify... import name`` in ``path``
    (relative imports resolved; ``module`` may be a package whose submodule ``name`` is)."""
    return _imported_names_in(path.read_text(), _module_name(path), path.name == "__init__.py")


def _imported_names_in(source: str, name: str, is_package: bool) -> list[tuple[int, str, str]]:
    package = name if is_package else name.rpartition(".")[0]
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([module] if module else []))
            if module.split(".")[0] == "friwalk_verify":
                out += [(node.lineno, module, a.name) for a in node.names]
    return out


def _is_private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_private_name_is_imported_across_modules(path: Path) -> None:
    # what one module (or sub-wing) needs of another is that module's public internal API:
    # the certify sub-wings, optimal/ocp*, check/robustness*, hybrid/dispatch included
    own = _module_name(path)
    for line, module, name in _imported_names(path):
        assert module == own or not _is_private(name), (
            f"{path.relative_to(PACKAGE)}:{line} imports the private {module}.{name}; make it "
            "public in its module's __all__")


def test_the_private_import_walk_sees_relative_and_nested_imports() -> None:
    source = ("from friwalk_verify.certify.interval.arithmetic import add, _lo\n"
              "def f():\n    from .arcs import _step_state\n"
              "from ..interval import branch_and_bound\n")
    got = _imported_names_in(source, "friwalk_verify.certify.closed_loop.events", False)
    assert [(line, m, n) for line, m, n in got if _is_private(n)] == [
        (1, "friwalk_verify.certify.interval.arithmetic", "_lo"),
        (3, "friwalk_verify.certify.closed_loop.arcs", "_step_state")]
    assert (4, "friwalk_verify.certify.interval", "branch_and_bound") in got


def test_no_two_modules_import_each_other() -> None:
    # a package __init__ re-exports its modules (lazily, or for type checkers): not a cycle
    names = {_module_name(p): p for p in MODULES if p.name != "__init__.py"}
    edges: dict[str, set[str]] = {}
    for name, path in names.items():
        targets = {f"{m}.{n}" if f"{m}.{n}" in names else m for _, m, n in _imported_names(path)}
        targets |= {a.name for node in ast.walk(ast.parse(path.read_text()))
                    if isinstance(node, ast.Import) for a in node.names}
        edges[name] = {t for t in targets if t in names and t != name}
    cycles = sorted((a, b) for a in edges for b in edges[a] if a < b and a in edges[b])
    assert cycles == [], f"modules importing each other: {cycles}"



def _doc_sections() -> dict[str, set[str]]:
    """Heading -> the words in backticks of its ``###`` section of docs/architecture.md."""
    text = (PACKAGE.parent / "docs" / "architecture.md").read_text()
    out = {}
    for section in text.split("\n### ")[1:]:
        section = section.split("\n## ")[0]
        spans = re.findall(r"`([^`]+)`", section)
        out[section.partition("\n")[0]] = {w for span in spans for w in re.findall(r"\w+", span)}
    return out


def _doc_heading(path: Path, headings: list[str]) -> str:
    parts = path.relative_to(PACKAGE).parts
    if parts[0] in ("cli.py", "commands"):
        return next(h for h in headings if h.startswith("Front"))
    if len(parts) == 1:
        return next(h for h in headings if h.startswith("Ground floor"))
    return next(h for h in headings if f"`{parts[0]}/`" in h)


DOCUMENTED = [p for p in MODULES if p.parent != PACKAGE or p.name not in ("__init__.py",
                                                                          "__main__.py")]


@pytest.mark.parametrize("path", DOCUMENTED, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_docs_architecture_names_every_module(path: Path) -> None:
    # the page is the map of the tree: a module it does not name is one nobody will find
    sections = _doc_sections()
    heading = _doc_heading(path, list(sections))
    name = path.parent.name if path.name == "__init__.py" else path.stem
    assert name in sections[heading], (
        f"docs/architecture.md, section {heading!r}, does not name {path.relative_to(PACKAGE)}")


def test_a_lazy_wing_lists_its_names_and_a_verb_wing_calls_its_verb(monkeypatch) -> None:
    import math
    import types

    import friwalk_verify.check as check
    from friwalk_verify._lazy import callable_wing, lazy_wing
    from friwalk_verify.conventions import wrap_angle

    assert check.__all__ == sorted(check._EXPORTS) and set(check.__all__) <= set(dir(check))
    assert "__doc__" in dir(check)  # the module's own attributes too
    exports, names, get, listing = lazy_wing("fake_wing", {"friwalk_verify.conventions": (
        "wrap_angle",)})
    assert exports == {"wrap_angle": "friwalk_verify.conventions"} and names == ["wrap_angle"]
    with pytest.raises(AttributeError, match="'fake_wing' has no attribute 'nope'"):
        get("nope")
    module = types.ModuleType("fake_wing")
    module.__getattr__ = get  # type: ignore[method-assign]
    monkeypatch.setitem(sys.modules, "fake_wing", module)
    assert listing() == sorted(set(vars(module)) | {"wrap_angle"})
    callable_wing("fake_wing", "wrap_angle")
    assert module(3 * math.pi) == wrap_angle(3 * math.pi)  # type: ignore[operator]
    for wing in ("sweep", "design"):
        module = importlib.import_module(f"friwalk_verify.{wing}")
        assert isinstance(module, types.ModuleType) and callable(module)
        assert type(module).__doc__ == f"The module friwalk_verify.{wing}, callable as its {wing}."


def _dataclasses_showing_arrays(source: str) -> list[tuple[str, bool]]:
    """``(class name, uses ArrayFields' repr)`` of each dataclass of ``source`` with an array
    field (annotation naming ``ndarray``) that its ``repr`` shows."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.ClassDef):
            continue
        decorators = [d for d in node.decorator_list
                      if "dataclass" in ast.unparse(d.func if isinstance(d, ast.Call) else d)]
        if not decorators:
            continue
        shown = [stmt for stmt in node.body if isinstance(stmt, ast.AnnAssign)
                 and "ndarray" in ast.unparse(stmt.annotation)
                 and "repr=False" not in ast.unparse(stmt.value or ast.Constant(None))]
        if shown:
            call = decorators[0]
            no_generated_repr = isinstance(call, ast.Call) and any(
                k.arg == "repr" and isinstance(k.value, ast.Constant) and k.value.value is False
                for k in call.keywords)
            mixin = any(ast.unparse(base).endswith("ArrayFields") for base in node.bases)
            found.append((node.name, no_generated_repr and mixin))
    return found


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_dataclass_shows_its_arrays_by_shape(path: Path) -> None:
    """One repr rule for results that hold arrays (``outcomes.ArrayFields``), not a
    ``field(repr=False)`` on each array or the values of all of them."""
    for name, ok in _dataclasses_showing_arrays(path.read_text(encoding="utf-8")):
        assert ok, (f"{path.relative_to(PACKAGE)}: dataclass {name} shows an array field: "
                    "declare it @dataclass(..., repr=False) with the mixin ArrayFields")


def test_the_array_repr_rule_sees_a_plain_dataclass() -> None:
    plain = ("@dataclass(frozen=True)\nclass Run:\n    n: int\n    ts: np.ndarray\n")
    hidden = plain.replace("np.ndarray", "np.ndarray = field(repr=False)")
    ruled = plain.replace("(frozen=True)", "(frozen=True, repr=False)").replace(
        "class Run:", "class Run(Serialised, ArrayFields):")
    assert _dataclasses_showing_arrays(plain) == [("Run", False)]
    assert _dataclasses_showing_arrays(hidden) == []
    assert _dataclasses_showing_arrays(ruled) == [("Run", True)]
    assert _dataclasses_showing_arrays(plain.replace("(frozen=True)", "")) == [("Run", False)]
