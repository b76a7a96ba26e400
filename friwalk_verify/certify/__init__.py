"""Interval certificates with python-flint ``arb``.

* :mod:`.interval_arithmetic`: intervals with exact arb endpoints and their operations;
* :mod:`.interval`: enclosures of sympy trees (natural extension ∩ mean-value form), including
  ``Abs``, ``sign``, ``Min``, ``Max`` and their piecewise derivatives;
* :mod:`.branch_and_bound`: certified maxima, sign certificates;
* :mod:`.level_set`: where a certified objective exceeds a level (infeasible intervals);
* :mod:`.counterexample`: independent (sympy ``evalf``) confirmation of every counterexample;
* :mod:`.sides`: the two sides of the origin, l = ±t with t > 0;
* :mod:`.origin`: the sign next to the origin from the leading Taylor term;
* :mod:`.claims`: sign claims side by side, as outcomes;
* :mod:`.hypotheses`: the hypotheses of ``th:StabProof`` (corrected and printed readings);
* :mod:`.feasibility`: the turn demand against the turning limit;
* :mod:`.gain`: the largest feasible gain of the family ``delta(k l)``;
* :mod:`.lyapunov`: ``dV/dtau < 0`` on the manifold and the Controlled branches;
* :mod:`.approach_endpoints`, :mod:`.approach_cells`, :mod:`.approach_plans`: the approach
  automaton's partition gives every state a plan of <= 3 segments ending at the origin.

Layer 3. May import: the ground floor, ``model`` and ``derivations``; python-flint and sympy
inside the modules that use them.
"""

from __future__ import annotations

from friwalk_verify._lazy import lazy_exports

_EXPORTS = {
    "ApproachPlanCertificate": ".approach_plans",
    "certify_approach_plans": ".approach_plans",
    "point_plans": ".approach_cells",
    "endpoint_identities": ".approach_endpoints",
    "BandCertificate": ".band",
    "closure": ".band",
    "attraction": ".band",
    "RangeTable": ".band",
    "decide": ".band",
    "BandSettings": ".band_map",
    "StepTables": ".band_map",
    "build_tables": ".band_map",
    "down": ".band_map",
    "up": ".band_map",
    "CODE": ".band_map",
    "MAX_QUEUE": ".band_map",
    "certify_band": ".band_search",
    "DEFAULT_DOMAIN": ".band_search",
    "DEFAULT_LIMIT": ".band_search",
    "Objective": ".branch_and_bound",
    "signed": ".branch_and_bound",
    "abs_max": ".branch_and_bound",
    "maximise": ".branch_and_bound",
    "Maximum": ".branch_and_bound",
    "certify_sign": ".branch_and_bound",
    "SignCertificate": ".branch_and_bound",
    "MAX_PRECISION": ".branch_and_bound",
    "strict_sign_claim": ".claims",
    "weak_sign_claim": ".claims",
    "scope_text": ".claims",
    "METHOD": ".claims",
    "ORIGIN_METHOD": ".claims",
    "PointValue": ".counterexample",
    "evaluate_at": ".counterexample",
    "undefined_at": ".counterexample",
    "exact_number": ".counterexample",
    "DIGITS": ".counterexample",
    "CONFIRMATION": ".counterexample",
    "FeasibilityCertificate": ".feasibility",
    "certify_feasibility": ".feasibility",
    "turn_demand_functions": ".feasibility",
    "TurnDemand": ".feasibility",
    "GainCertificate": ".gain",
    "largest_feasible_gain": ".gain",
    "HYPOTHESES": ".hypotheses",
    "PRINTED_HYPOTHESES": ".hypotheses",
    "check_hypotheses": ".hypotheses",
    "Interval": ".interval",
    "UNDEFINED": ".interval",
    "compile_enclosure": ".interval",
    "RealFunction": ".interval",
    "box": ".interval",
    "Unsupported": ".interval",
    "working_precision": ".interval",
    "LevelSet": ".level_set",
    "level_set": ".level_set",
    "certify_negative": ".lyapunov",
    "implied_by_hypotheses": ".lyapunov",
    "lyapunov_outcomes": ".lyapunov",
    "OriginSign": ".origin",
    "sign_near_origin": ".origin",
    "PIECEWISE": ".origin",
    "Side": ".sides",
    "sides_of": ".sides",
}

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
