"""Lazy re-exports for the wings' ``__init__`` modules (ground floor; imports nothing of ours).

A wing lists its public names and the submodule each lives in; the submodule is imported on first
attribute access, so ``import friwalk_verify.<wing>`` stays cheap and sympy, scipy, casadi, cvxpy
and matplotlib load only when a name that needs them is used.  Every wing's ``__init__`` makes
its module attributes with one call::

    _EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
        ".verify": ("verify", "STABILITY_OBLIGATIONS"),
        ".report": ("VerificationReport",),
    })

followed by the ``if TYPE_CHECKING:`` imports that ``tools/type_exports.py`` writes from
``_EXPORTS`` (for type checkers, which do not run ``__getattr__``).  A wing that shares its
name with its verb (``sweep``, ``design``) is made callable by :func:`callable_wing`.
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_wing", "callable_wing", "lazy_exports", "by_module"]


def by_module(table: Mapping[str, tuple[str, ...]]) -> dict[str, str]:
    """Invert ``{submodule: (name, ...)}`` into the ``{name: submodule}`` of :func:`lazy_exports`.

    Examples
    --------
    >>> by_module({".verify": ("verify", "STABILITY_OBLIGATIONS"), ".report": ("render",)})
    {'verify': '.verify', 'STABILITY_OBLIGATIONS': '.verify', 'render': '.report'}
    """
    out: dict[str, str] = {}
    for module, names in table.items():
        for name in names:
            if name in out:
                raise ValueError(f"{name!r} exported from {out[name]} and {module}")
            out[name] = module
    return out


def lazy_exports(package: str, exports: Mapping[str, str]) -> Callable[[str], Any]:
    """Return a module ``__getattr__`` resolving ``exports[name]`` (a submodule path) lazily.

    Parameters
    ----------
    package : str
        The wing's ``__name__``.
    exports : mapping of str to str
        Public name -> submodule of ``package`` that defines it (``".verify"`` style, relative).

    Returns
    -------
    callable
        A PEP 562 module ``__getattr__``.

    Examples
    --------
    >>> get = lazy_exports("friwalk_verify", {"wrap_angle": ".conventions"})
    >>> get("wrap_angle").__name__
    'wrap_angle'
    """

    def __getattr__(name: str) -> Any:
        try:
            module = exports[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        return getattr(importlib.import_module(module, package), name)

    return __getattr__


def lazy_wing(package: str, table: Mapping[str, tuple[str, ...]]) -> tuple[
        dict[str, str], list[str], Callable[[str], Any], Callable[[], list[str]]]:
    """The ``_EXPORTS``, ``__all__``, ``__getattr__`` and ``__dir__`` of a lazy wing.

    Parameters
    ----------
    package : str
        The wing's ``__name__``.
    table : mapping of str to tuple of str
        Submodule of ``package`` (``".verify"`` style, relative) -> the public names it defines.

    Returns
    -------
    tuple
        ``{name: submodule}`` (:func:`by_module`), the sorted public names, the PEP 562
        ``__getattr__`` (:func:`lazy_exports`) and a ``__dir__`` that lists the lazy names
        beside the module's own attributes.

    Examples
    --------
    >>> exports, names, get, _ = lazy_wing("friwalk_verify", {".conventions": ("wrap_angle",)})
    >>> exports, names, get("wrap_angle").__name__
    ({'wrap_angle': '.conventions'}, ['wrap_angle'], 'wrap_angle')
    """
    exports = by_module(table)

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return exports, sorted(exports), lazy_exports(package, exports), __dir__


def callable_wing(package: str, verb: str) -> None:
    """Make the module ``package`` callable as its lazy name ``verb``.

    ``friwalk_verify.sweep(config, ...)`` is ``friwalk_verify.sweep.run.sweep(config, ...)``,
    so that the verb and its wing may share a name; the verb is still imported on first use.
    """

    class _CallableWing(types.ModuleType):
        __doc__ = f"The module {package}, callable as its {verb}."

        def __call__(self, *args: Any, **kwargs: Any) -> Any:
            return getattr(self, verb)(*args, **kwargs)

    sys.modules[package].__class__ = _CallableWing
