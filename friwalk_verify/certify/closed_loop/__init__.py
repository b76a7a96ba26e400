"""The closed-loop certificate behind ``check``'s verdict: every start of the domain converges.

* :mod:`.certificate`: :func:`certify_closed_loop` and its result;
* :mod:`.manifold`: certified cells of the approach manifold (sliding in / out, crossing) and
  the sliding basin of the origin;
* :mod:`.arcs`: closed-form arcs enclosed up to their first switching surface;
* :mod:`.cover`, :mod:`.events`: the box cover of the starts and what happens where an arc lands;
* :mod:`.refute`: certified counterexamples (equilibria, runs that leave the region, cycles);
* :mod:`.obligation`: the obligation ``h-closed-loop`` of ``proofs/``.

Sub-wing of ``certify`` (layer 3). May import: the ground floor, ``model``, ``derivations``,
``certify.interval`` and ``certify.theorem``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".arcs": ("first_landing",),
    ".certificate": ("ClosedLoopCertificate", "certify_closed_loop", "not_decided",
                     "reach_region"),
    ".manifold": ("ManifoldPartition", "partition_manifold"),
    ".obligation": ("closed_loop_obligation",),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .arcs import first_landing as first_landing
    from .certificate import ClosedLoopCertificate as ClosedLoopCertificate
    from .certificate import certify_closed_loop as certify_closed_loop
    from .certificate import not_decided as not_decided
    from .certificate import reach_region as reach_region
    from .manifold import ManifoldPartition as ManifoldPartition
    from .manifold import partition_manifold as partition_manifold
    from .obligation import closed_loop_obligation as closed_loop_obligation
