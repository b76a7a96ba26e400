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

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".claims": ("strict_sign_claim", "weak_sign_claim", "scope_text", "METHOD", "ORIGIN_METHOD"),
    ".feasibility": (
        "FeasibilityCertificate", "certify_feasibility", "turn_demand_functions", "TurnDemand",
    ),
    ".gain": ("GainCertificate", "largest_feasible_gain"),
    ".hypotheses": ("HYPOTHESES", "PRINTED_HYPOTHESES", "check_hypotheses"),
    ".lyapunov": ("certify_negative", "implied_by_hypotheses", "lyapunov_outcomes"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
