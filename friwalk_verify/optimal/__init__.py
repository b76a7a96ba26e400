"""The optimal-control reference and delta synthesis (issue #5).

* :mod:`~friwalk_verify.optimal.dubins_line` -- closed-form minimum-length approach to a line;
* :mod:`~friwalk_verify.optimal.approach_length` -- closed-form manoeuvre of the hybrid approach
  automaton (the paper's partition) at a constant approach angle;
* :mod:`~friwalk_verify.optimal.ocp` -- the same optimum by CasADi + IPOPT (direct multiple
  shooting, free final time) on a straight path;
* :mod:`~friwalk_verify.optimal.ocp_curved` -- from a Cartesian pose to a curved path (lines,
  arcs, clothoids of :mod:`friwalk_verify.model.paths`);
* :mod:`~friwalk_verify.optimal.compare` -- hybrid length / optimal length over sampled states;
* :mod:`~friwalk_verify.optimal.synthesis` -- delta synthesis by a linear program (cvxpy).

casadi and cvxpy are imported only inside the modules that need them.

Layer 7. May import: everything below it (ground floor up to ``check``); not ``figures``,
``ci``, ``sweep``, ``testing`` or ``commands``.
"""

from __future__ import annotations

from friwalk_verify._lazy import lazy_exports

_EXPORTS = {
    "hybrid_approach_path": ".approach_length",
    "DeltaRow": ".compare",
    "Comparison": ".compare",
    "compare_approach": ".compare",
    "DubinsLinePath": ".dubins_line",
    "dubins_to_line": ".dubins_line",
    "candidate_paths": ".dubins_line",
    "check_state": ".dubins_line",
    "solve_approach_ocp": ".ocp",
    "warm_start_pieces": ".ocp",
    "OCP_TOLERANCE": ".ocp_check",
    "OcpCrossCheck": ".ocp_check",
    "ocp_cross_check": ".ocp_check",
    "CurvedOptimalApproach": ".ocp_curved",
    "solve_curved_approach_ocp": ".ocp_curved",
    "OcpSettings": ".ocp_result",
    "OptimalApproach": ".ocp_result",
    "exact_rollout": ".ocp_result",
    "plot_ratio_vs_delta": ".plot",
    "plot_approach_paths": ".plot",
    "synthesize_delta": ".synthesis",
    "delta_text": ".synthesis",
    "SynthesisSettings": ".synthesis_result",
    "SynthesisResult": ".synthesis_result",
}

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
