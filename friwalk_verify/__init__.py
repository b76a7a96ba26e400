"""friwalk-verify: machine-checked analysis of the FriWalk bang-bang path follower.

The public verbs are :func:`verify` (``check`` wing), :func:`simulate` and :func:`simulate_batch`
(``hybrid`` wing), :func:`sweep` (``sweep`` wing, on Dask) and :func:`design` (``design`` wing,
on the same Dask engine); they import on first use so that
``import friwalk_verify`` stays fast.
The layout of the package is described in ``docs/architecture.md``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

#: The version of the package, in this one place (``pyproject.toml`` reads it; CHANGELOG.md).
__version__ = "0.2.0"

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".check.verify": ("verify",),
    ".design.run": ("design",),
    ".hybrid.simulation": ("simulate", "simulate_batch"),
    ".sweep.run": ("sweep",),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .check.verify import verify as verify
    from .design.run import design as design
    from .hybrid.simulation import simulate as simulate
    from .hybrid.simulation import simulate_batch as simulate_batch
    from .sweep.run import sweep as sweep
