"""Hybrid controllers of the FriWalk and their semantics.

One module per concept: :mod:`.modes` (automaton states), :mod:`.approach_automaton` (constant
approach angle, closed-form plans), :mod:`.law` (the one path-following law: turn demand of
the state, guards), :mod:`.path_following` (state-dependent ``delta(l)``, sliding),
:mod:`.handover` (approach, then follow), :mod:`.reversal` (``v < 0``),
:mod:`.exact` and :mod:`.sampled` (the two semantics; :mod:`.trace` turns their records into
plottable traces), :mod:`.curved` (Cartesian walker on a
:class:`~friwalk_verify.model.paths.Path`); initial states come from
:mod:`friwalk_verify.model.sampling`.
The verbs live in :mod:`.simulation`, their results in :mod:`.trajectory`, the request
validation and engine dispatch in :mod:`.dispatch`.
The user-facing verbs are :func:`friwalk_verify.simulate` and :func:`friwalk_verify.simulate_batch`.

Layer 4. May import: the ground floor, ``model``, ``derivations`` and ``certify``; scipy
lazily.
"""

from __future__ import annotations

from friwalk_verify._lazy import lazy_exports

_EXPORTS = {
    "ApproachPlan": ".approach_automaton",
    "RULES": ".approach_automaton",
    "check_rule": ".approach_automaton",
    "plan_approach": ".approach_automaton",
    "plan_segments": ".approach_automaton",
    "CurvedRun": ".curved",
    "PathTrajectory": ".curved",
    "curved_sampled": ".curved",
    "summarise": ".curved",
    "Disturbances": ".disturbed",
    "DisturbedRun": ".disturbed",
    "simulate_disturbed": ".disturbed",
    "ExactBatch": ".exact",
    "Segment": ".exact",
    "approach_exact": ".exact",
    "following_exact": ".exact",
    "ARC_GRID": ".exact",
    "handover_point": ".handover",
    "LAW_NAME": ".law",
    "heading_error": ".law",
    "equivalent_control": ".law",
    "held_demand": ".law",
    "crossing_demand": ".law",
    "arc_guard_value": ".law",
    "ARC_REGION": ".law",
    "Mode": ".modes",
    "PAPER_ORDER": ".modes",
    "is_paper_subsequence": ".modes",
    "ManifoldTable": ".path_following",
    "plot_plane": ".plot",
    "plot_phase_portrait": ".plot",
    "plot_errors": ".plot",
    "plot_path_trajectory": ".plot",
    "write_simulation_figures": ".plot",
    "mirror_states": ".reversal",
    "mirror_action": ".reversal",
    "SampledBatch": ".sampled",
    "following_policy": ".sampled",
    "approach_policy": ".sampled",
    "sampled_run": ".sampled",
    "BAND_LIMIT_FACTOR": ".sampled",
    "REALISATIONS": ".sampled",
    "Trajectory": ".simulation",
    "BatchResult": ".simulation",
    "simulate": ".simulation",
    "simulate_batch": ".simulation",
    "simulate_path": ".simulation",
    "DEFAULT_BALL": ".simulation",
    "trace_exact": ".trace",
    "trace_sampled": ".trace",
    "UncooperativeRow": ".uncooperative",
    "UncooperativeStudy": ".uncooperative",
    "uncooperative_policy": ".uncooperative",
    "uncooperative_study": ".uncooperative",
    "BEHAVIOURS": ".uncooperative",
}

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
