"""Hybrid controllers of the FriWalk and their semantics.

One module per concept: :mod:`.modes` (automaton states), :mod:`.approach_automaton` (constant
approach angle, closed-form plans), :mod:`.law` (the one path-following law: turn demand of
the state, guards), :mod:`.path_following` (state-dependent ``delta(l)``, sliding),
:mod:`.handover` (approach, then follow), :mod:`.reversal` (``v < 0``),
:mod:`.exact` and :mod:`.sampled` (the two semantics; :mod:`.arc_event` locates an exact
arc's first guard crossing, :mod:`.fast_delta` compiles ``delta`` for the hot loops;
:mod:`.trace` turns their records into
plottable traces), :mod:`.disturbed` (the sampled law under set-valued disturbances) and
:mod:`.adversary` (those disturbances played against it), :mod:`.curved` (Cartesian walker on a
:class:`~friwalk_verify.model.paths.Path`); initial states come from
:mod:`friwalk_verify.model.sampling`.
The verbs live in :mod:`.simulation`, their results in :mod:`.trajectory`, the request
validation and engine dispatch in :mod:`.dispatch`.
The user-facing verbs are :func:`friwalk_verify.simulate` and :func:`friwalk_verify.simulate_batch`.

Layer 4. May import: the ground floor, ``model``, ``derivations`` and ``certify``; scipy
lazily.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".approach_automaton": (
        "ApproachPlan", "RULES", "check_rule", "plan_approach", "plan_segments",
    ),
    ".curved": ("CurvedRun", "PathTrajectory", "curved_sampled", "summarise"),
    ".adversary": ("AdversaryRun", "adversarial_band", "POLICIES"),
    ".disturbed": ("Disturbances", "DisturbedRun", "simulate_disturbed"),
    ".exact": ("ExactBatch", "Segment", "approach_exact", "following_exact", "ARC_GRID"),
    ".handover": ("handover_point",),
    ".law": (
        "LAW_NAME", "heading_error", "equivalent_control", "held_demand", "crossing_demand",
        "arc_guard_value", "ARC_REGION",
    ),
    ".modes": ("Mode", "PAPER_ORDER", "is_paper_subsequence"),
    ".path_following": ("ManifoldTable",),
    ".plot": (
        "plot_plane", "plot_run_phase_portrait", "plot_run_errors", "plot_path_trajectory",
        "write_simulation_figures",
    ),
    ".reversal": ("mirror_states", "mirror_action"),
    ".sampled": (
        "SampledBatch", "following_policy", "approach_policy", "sampled_run", "BAND_LIMIT_FACTOR",
        "REALISATIONS", "path_band_limit", "EQUILIBRIUM_GRID",
    ),
    ".simulation": (
        "Trajectory", "BatchResult", "simulate", "simulate_batch", "simulate_path", "DEFAULT_BALL",
    ),
    ".trace": ("trace_exact", "trace_sampled"),
    ".uncooperative": (
        "UncooperativeRow", "UncooperativeStudy", "uncooperative_policy", "uncooperative_study",
        "BEHAVIOURS",
    ),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .adversary import POLICIES as POLICIES
    from .adversary import AdversaryRun as AdversaryRun
    from .adversary import adversarial_band as adversarial_band
    from .approach_automaton import RULES as RULES
    from .approach_automaton import ApproachPlan as ApproachPlan
    from .approach_automaton import check_rule as check_rule
    from .approach_automaton import plan_approach as plan_approach
    from .approach_automaton import plan_segments as plan_segments
    from .curved import CurvedRun as CurvedRun
    from .curved import PathTrajectory as PathTrajectory
    from .curved import curved_sampled as curved_sampled
    from .curved import summarise as summarise
    from .disturbed import Disturbances as Disturbances
    from .disturbed import DisturbedRun as DisturbedRun
    from .disturbed import simulate_disturbed as simulate_disturbed
    from .exact import ARC_GRID as ARC_GRID
    from .exact import ExactBatch as ExactBatch
    from .exact import Segment as Segment
    from .exact import approach_exact as approach_exact
    from .exact import following_exact as following_exact
    from .handover import handover_point as handover_point
    from .law import ARC_REGION as ARC_REGION
    from .law import LAW_NAME as LAW_NAME
    from .law import arc_guard_value as arc_guard_value
    from .law import crossing_demand as crossing_demand
    from .law import equivalent_control as equivalent_control
    from .law import heading_error as heading_error
    from .law import held_demand as held_demand
    from .modes import PAPER_ORDER as PAPER_ORDER
    from .modes import Mode as Mode
    from .modes import is_paper_subsequence as is_paper_subsequence
    from .path_following import ManifoldTable as ManifoldTable
    from .plot import plot_path_trajectory as plot_path_trajectory
    from .plot import plot_plane as plot_plane
    from .plot import plot_run_errors as plot_run_errors
    from .plot import plot_run_phase_portrait as plot_run_phase_portrait
    from .plot import write_simulation_figures as write_simulation_figures
    from .reversal import mirror_action as mirror_action
    from .reversal import mirror_states as mirror_states
    from .sampled import BAND_LIMIT_FACTOR as BAND_LIMIT_FACTOR
    from .sampled import EQUILIBRIUM_GRID as EQUILIBRIUM_GRID
    from .sampled import REALISATIONS as REALISATIONS
    from .sampled import SampledBatch as SampledBatch
    from .sampled import approach_policy as approach_policy
    from .sampled import following_policy as following_policy
    from .sampled import path_band_limit as path_band_limit
    from .sampled import sampled_run as sampled_run
    from .simulation import DEFAULT_BALL as DEFAULT_BALL
    from .simulation import BatchResult as BatchResult
    from .simulation import Trajectory as Trajectory
    from .simulation import simulate as simulate
    from .simulation import simulate_batch as simulate_batch
    from .simulation import simulate_path as simulate_path
    from .trace import trace_exact as trace_exact
    from .trace import trace_sampled as trace_sampled
    from .uncooperative import BEHAVIOURS as BEHAVIOURS
    from .uncooperative import UncooperativeRow as UncooperativeRow
    from .uncooperative import UncooperativeStudy as UncooperativeStudy
    from .uncooperative import uncooperative_policy as uncooperative_policy
    from .uncooperative import uncooperative_study as uncooperative_study
