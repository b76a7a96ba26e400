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

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".approach_function": ("ApproachFunction",),
    ".symbols": ("l_symbol", "theta_symbol", "delta_symbol"),
    ".sampling": ("sample_initial_states", "DESIGNS"),
    ".turn_demand": ("worst_turn_demand", "max_turn_demand"),
    ".boundary_functions": ("sigma_right", "sigma_left", "sigma_negative", "sigma_positive"),
    ".canned": ("PAPER_DELTA_TEXT", "paper_delta", "PAPER_START_POSE"),
    ".expression": (
        "parse_expression", "FUNCTIONS", "MAX_LENGTH", "MAX_DEPTH", "MAX_EXPONENT",
        "MAX_CONSTANT_DIGITS",
    ),
    ".kinematics": ("frenet_rhs", "arc_flow", "turn_demand_on_manifold"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
