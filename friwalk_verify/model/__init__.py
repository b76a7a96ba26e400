"""The model wing: what the walker and its controller are, in the paper's normalised units.

Kinematics (:mod:`.kinematics`), the boundary functions σ_R, σ_L, σ_N, σ_P
(:mod:`.boundary_functions`), the approach function δ(l̃) (:mod:`.approach_function`) and its
allow-list parser (:mod:`.expression`), the canned models of the paper (:mod:`.canned`), planned
paths (:mod:`.paths`), the sympy symbols ``l``, ``theta``, ``delta`` (:mod:`.symbols`), the
one initial-state sampler (:mod:`.sampling`) and the one sampled
worst-case turn-demand routine (:mod:`.turn_demand`).

Layer 1. May import: the ground floor (``conventions``, ``errors``, ``outcomes``, ``_plot``,
``_lazy``) only.
"""

from __future__ import annotations

from friwalk_verify._lazy import lazy_exports

_EXPORTS = {
    "ApproachFunction": ".approach_function",
    "l_symbol": ".symbols",
    "theta_symbol": ".symbols",
    "delta_symbol": ".symbols",
    "sample_initial_states": ".sampling",
    "DESIGNS": ".sampling",
    "worst_turn_demand": ".turn_demand",
    "max_turn_demand": ".turn_demand",
    "sigma_right": ".boundary_functions",
    "sigma_left": ".boundary_functions",
    "sigma_negative": ".boundary_functions",
    "sigma_positive": ".boundary_functions",
    "PAPER_DELTA_TEXT": ".canned",
    "paper_delta": ".canned",
    "PAPER_START_POSE": ".canned",
    "parse_expression": ".expression",
    "FUNCTIONS": ".expression",
    "MAX_LENGTH": ".expression",
    "MAX_DEPTH": ".expression",
    "MAX_EXPONENT": ".expression",
    "MAX_CONSTANT_DIGITS": ".expression",
    "frenet_rhs": ".kinematics",
    "arc_flow": ".kinematics",
    "turn_demand_on_manifold": ".kinematics",
}

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
