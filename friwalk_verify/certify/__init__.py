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
  automaton's partition gives every state a plan of <= 3 segments ending at the origin;
* :mod:`.manifold`: certified cells of the approach manifold (sliding in / out, crossing) and
  the sliding basin of the origin;
* :mod:`.arcs`: closed-form arcs enclosed up to their first switching surface;
* :mod:`.closed_loop` (with :mod:`.closed_loop_cover`, :mod:`.closed_loop_events`,
  :mod:`.closed_loop_refute`): the closed-loop certificate behind ``check``'s verdict;
* :mod:`.closed_loop_obligation`: the obligation ``h-closed-loop`` of ``proofs/``.

Layer 3. May import: the ground floor, ``model`` and ``derivations``; python-flint and sympy
inside the modules that use them.
"""

from __future__ import annotations

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".approach_plans": ("ApproachPlanCertificate", "certify_approach_plans"),
    ".approach_cells": ("point_plans",),
    ".approach_endpoints": ("endpoint_identities",),
    ".arcs": ("first_landing",),
    ".closed_loop": ("ClosedLoopCertificate", "certify_closed_loop"),
    ".closed_loop_obligation": ("closed_loop_obligation",),
    ".manifold": ("ManifoldPartition", "partition_manifold"),
    ".band": ("BandCertificate", "closure", "attraction", "RangeTable", "decide"),
    ".band_map": ("BandSettings", "StepTables", "build_tables", "down", "up", "CODE", "MAX_QUEUE"),
    ".band_search": ("certify_band", "DEFAULT_DOMAIN", "DEFAULT_LIMIT"),
    ".branch_and_bound": (
        "Objective", "signed", "abs_max", "maximise", "Maximum", "certify_sign", "SignCertificate",
        "MAX_PRECISION",
    ),
    ".claims": ("strict_sign_claim", "weak_sign_claim", "scope_text", "METHOD", "ORIGIN_METHOD"),
    ".counterexample": (
        "PointValue", "evaluate_at", "undefined_at", "exact_number", "DIGITS", "CONFIRMATION",
    ),
    ".feasibility": (
        "FeasibilityCertificate", "certify_feasibility", "turn_demand_functions", "TurnDemand",
    ),
    ".gain": ("GainCertificate", "largest_feasible_gain"),
    ".hypotheses": ("HYPOTHESES", "PRINTED_HYPOTHESES", "check_hypotheses"),
    ".interval": (
        "Interval", "UNDEFINED", "compile_enclosure", "RealFunction", "box", "Unsupported",
        "working_precision",
    ),
    ".level_set": ("LevelSet", "level_set"),
    ".lyapunov": ("certify_negative", "implied_by_hypotheses", "lyapunov_outcomes"),
    ".origin": ("OriginSign", "sign_near_origin", "PIECEWISE"),
    ".sides": ("Side", "sides_of"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
