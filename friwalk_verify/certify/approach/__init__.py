"""The approach automaton's certificate: every state has a plan of at most 3 segments.

* :mod:`.endpoints`: the endpoint identities of the boundary functions;
* :mod:`.cells`: the partition's cells and their point plans;
* :mod:`.plans`: :func:`certify_approach_plans`.

Sub-wing of ``certify`` (layer 3). May import: the ground floor, ``model``, ``derivations`` and
``certify.interval``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".plans": ("ApproachPlanCertificate", "certify_approach_plans"),
    ".cells": ("point_plans",),
    ".endpoints": ("endpoint_identities",),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .cells import point_plans as point_plans
    from .endpoints import endpoint_identities as endpoint_identities
    from .plans import ApproachPlanCertificate as ApproachPlanCertificate
    from .plans import certify_approach_plans as certify_approach_plans
