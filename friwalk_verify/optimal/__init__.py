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

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".approach_length": ("hybrid_approach_path",),
    ".compare": ("DeltaRow", "Comparison", "compare_approach"),
    ".dubins_line": ("DubinsLinePath", "dubins_to_line", "candidate_paths", "check_state"),
    ".ocp": ("solve_approach_ocp", "warm_start_pieces"),
    ".ocp_check": ("OCP_TOLERANCE", "OcpCrossCheck", "ocp_cross_check"),
    ".ocp_curved": ("CurvedOptimalApproach", "solve_curved_approach_ocp"),
    ".ocp_result": ("OcpSettings", "OptimalApproach", "exact_rollout"),
    ".plot": ("plot_ratio_vs_delta", "plot_approach_paths"),
    ".synthesis": ("synthesize_delta", "delta_text"),
    ".synthesis_result": ("SynthesisSettings", "SynthesisResult"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
