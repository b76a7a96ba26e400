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

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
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
        "plot_plane", "plot_phase_portrait", "plot_errors", "plot_path_trajectory",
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

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
