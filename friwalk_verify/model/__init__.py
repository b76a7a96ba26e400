"""The model wing: what the walker and its controller are, in the paper's normalised units.

Kinematics (:mod:`.kinematics`), the boundary functions σ_R, σ_L, σ_N, σ_P
(:mod:`.boundary_functions`), the approach function δ(l̃) (:mod:`.approach_function`) and its
allow-list parser (:mod:`.expression`), the six settings of a sampled controller
(:mod:`.controller_settings`), the canned models of the paper (:mod:`.canned`), planned
paths (:mod:`.paths`), the sympy symbols ``l``, ``theta``, ``delta`` (:mod:`.symbols`), the
one initial-state sampler (:mod:`.sampling`) and the one sampled
worst-case turn-demand routine (:mod:`.turn_demand`).

Layer 1. May import: the ground floor (``conventions``, ``errors``, ``outcomes``, ``_plot``,
``_lazy``) only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".approach_function": ("ApproachFunction",),
    ".symbols": ("l_symbol", "theta_symbol", "delta_symbol"),
    ".sampling": ("sample_initial_states", "DESIGNS"),
    ".turn_demand": ("worst_turn_demand", "max_turn_demand"),
    ".boundary_functions": ("sigma_right", "sigma_left", "sigma_negative", "sigma_positive"),
    ".canned": ("PAPER_DELTA_TEXT", "paper_delta", "PAPER_START_POSE"),
    ".expression": ("parse_expression", "FUNCTIONS", "MAX_LENGTH", "MAX_DEPTH"),
    ".expression_tree": ("MAX_EXPONENT", "MAX_CONSTANT_DIGITS"),
    ".kinematics": ("frenet_rhs", "arc_flow", "turn_demand_on_manifold"),
    ".controller_settings": ("ControllerSettings",),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .approach_function import ApproachFunction as ApproachFunction
    from .boundary_functions import sigma_left as sigma_left
    from .boundary_functions import sigma_negative as sigma_negative
    from .boundary_functions import sigma_positive as sigma_positive
    from .boundary_functions import sigma_right as sigma_right
    from .canned import PAPER_DELTA_TEXT as PAPER_DELTA_TEXT
    from .canned import PAPER_START_POSE as PAPER_START_POSE
    from .canned import paper_delta as paper_delta
    from .controller_settings import ControllerSettings as ControllerSettings
    from .expression import FUNCTIONS as FUNCTIONS
    from .expression import MAX_DEPTH as MAX_DEPTH
    from .expression import MAX_LENGTH as MAX_LENGTH
    from .expression import parse_expression as parse_expression
    from .expression_tree import MAX_CONSTANT_DIGITS as MAX_CONSTANT_DIGITS
    from .expression_tree import MAX_EXPONENT as MAX_EXPONENT
    from .kinematics import arc_flow as arc_flow
    from .kinematics import frenet_rhs as frenet_rhs
    from .kinematics import turn_demand_on_manifold as turn_demand_on_manifold
    from .sampling import DESIGNS as DESIGNS
    from .sampling import sample_initial_states as sample_initial_states
    from .symbols import delta_symbol as delta_symbol
    from .symbols import l_symbol as l_symbol
    from .symbols import theta_symbol as theta_symbol
    from .turn_demand import max_turn_demand as max_turn_demand
    from .turn_demand import worst_turn_demand as worst_turn_demand
