"""Certificates of the claims of theorem ``th:StabProof``, δ by δ.

* :mod:`.claims`: sign claims side by side of the origin, as outcomes;
* :mod:`.hypotheses`: the hypotheses of ``th:StabProof`` (corrected and printed readings);
* :mod:`.feasibility`: the turn demand against the turning limit;
* :mod:`.gain`: the largest feasible gain of the family ``delta(k l)``;
* :mod:`.lyapunov`: ``dV/dtau < 0`` on the manifold and the Controlled branches.

Sub-wing of ``certify`` (layer 3). May import: the ground floor, ``model``, ``derivations`` and
``certify.interval``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".claims": ("strict_sign_claim", "weak_sign_claim", "scope_text", "METHOD", "ORIGIN_METHOD"),
    ".feasibility": (
        "FeasibilityCertificate", "certify_feasibility", "turn_demand_functions", "TurnDemand",
    ),
    ".gain": ("GainCertificate", "largest_feasible_gain"),
    ".hypotheses": ("HYPOTHESES", "PRINTED_HYPOTHESES", "check_hypotheses"),
    ".lyapunov": ("certify_negative", "implied_by_hypotheses", "lyapunov_outcomes"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .claims import METHOD as METHOD
    from .claims import ORIGIN_METHOD as ORIGIN_METHOD
    from .claims import scope_text as scope_text
    from .claims import strict_sign_claim as strict_sign_claim
    from .claims import weak_sign_claim as weak_sign_claim
    from .feasibility import FeasibilityCertificate as FeasibilityCertificate
    from .feasibility import TurnDemand as TurnDemand
    from .feasibility import certify_feasibility as certify_feasibility
    from .feasibility import turn_demand_functions as turn_demand_functions
    from .gain import GainCertificate as GainCertificate
    from .gain import largest_feasible_gain as largest_feasible_gain
    from .hypotheses import HYPOTHESES as HYPOTHESES
    from .hypotheses import PRINTED_HYPOTHESES as PRINTED_HYPOTHESES
    from .hypotheses import check_hypotheses as check_hypotheses
    from .lyapunov import certify_negative as certify_negative
    from .lyapunov import implied_by_hypotheses as implied_by_hypotheses
    from .lyapunov import lyapunov_outcomes as lyapunov_outcomes
