"""Lazy re-exports for the wings' ``__init__`` modules (ground floor; imports nothing of ours).

A wing lists its public names and the submodule each lives in; the submodule is imported on first
attribute access, so ``import friwalk_verify.<wing>`` stays cheap and sympy, scipy, casadi, cvxpy
and matplotlib load only when a name that needs them is used.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_exports", "by_module"]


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
