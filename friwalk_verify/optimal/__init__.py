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

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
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

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .approach_length import hybrid_approach_path as hybrid_approach_path
    from .compare import Comparison as Comparison
    from .compare import DeltaRow as DeltaRow
    from .compare import compare_approach as compare_approach
    from .dubins_line import DubinsLinePath as DubinsLinePath
    from .dubins_line import candidate_paths as candidate_paths
    from .dubins_line import check_state as check_state
    from .dubins_line import dubins_to_line as dubins_to_line
    from .ocp import solve_approach_ocp as solve_approach_ocp
    from .ocp import warm_start_pieces as warm_start_pieces
    from .ocp_check import OCP_TOLERANCE as OCP_TOLERANCE
    from .ocp_check import OcpCrossCheck as OcpCrossCheck
    from .ocp_check import ocp_cross_check as ocp_cross_check
    from .ocp_curved import CurvedOptimalApproach as CurvedOptimalApproach
    from .ocp_curved import solve_curved_approach_ocp as solve_curved_approach_ocp
    from .ocp_result import OcpSettings as OcpSettings
    from .ocp_result import OptimalApproach as OptimalApproach
    from .ocp_result import exact_rollout as exact_rollout
    from .plot import plot_approach_paths as plot_approach_paths
    from .plot import plot_ratio_vs_delta as plot_ratio_vs_delta
    from .synthesis import delta_text as delta_text
    from .synthesis import synthesize_delta as synthesize_delta
    from .synthesis_result import SynthesisResult as SynthesisResult
    from .synthesis_result import SynthesisSettings as SynthesisSettings
