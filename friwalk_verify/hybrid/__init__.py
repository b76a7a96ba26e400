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
"""
