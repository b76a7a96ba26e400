r"""Level sets by branch and bound: where a certified objective exceeds a level.

:func:`level_set` covers an interval with boxes certified ``g <= c`` (F), ``g > c`` (I) or left
undecided (U) around the crossings, and reads off the maximal sub-intervals where ``g > c``
with endpoints to a tolerance.  Undecided runs that are not a resolved crossing (a tangency, a
spike narrower than the resolution, ``g`` undefined) are returned as such: the list of
intervals is then *incomplete*, and says so.  An undecided run narrower than the resolution
between two certified ``g > c`` runs (``g`` jumps there, e.g. at a kink of ``delta``) is part
of one interval: adjacent intervals are merged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from friwalk_verify.certify.interval.branch_and_bound import MAX_PRECISION, Objective, split_point

__all__ = ["LevelSet", "level_set"]


@dataclass(frozen=True, kw_only=True)
class LevelSet:
    """Result of :func:`level_set`: where ``g > level`` on ``[lo, hi]``.

    Attributes
    ----------
    intervals : tuple of (float, float)
        The maximal sub-intervals where ``g > level``; each endpoint is the midpoint of the
        undecided region around the crossing, so it is within ``tolerance`` of the true one.
    tolerance : float
        Largest half-width of an undecided region at an endpoint.
    decided : bool
        Every undecided region is narrower than the requested resolution and borders a
        certified ``g > level`` box on one side and ``g <= level`` on the other.
    boxes : int
        Number of boxes evaluated.
    undecided : tuple of (float, float)
        The undecided runs that are not a resolved crossing (``decided`` is ``False`` iff
        there is one): ``g`` may exceed ``level`` there, or be undefined.
    """

    intervals: tuple[tuple[float, float], ...]
    tolerance: float
    decided: bool
    boxes: int
    undecided: tuple[tuple[float, float], ...] = ()


def level_set(
    objective: Objective,
    lo: float,
    hi: float,
    *,
    level: float = 1.0,
    resolution: float = 1e-7,
    max_boxes: int = 20_000,
) -> LevelSet:
    """Cover ``[lo, hi]`` by boxes certified ``g <= level`` (F), ``g > level`` (I) or undecided (U).

    Runs ``... F U I I U F ...`` give the infeasible intervals; an undecided run that is not
    between an F and an I box (a tangency, or ``g`` undefined) makes the result undecided.
    """
    stack: list[tuple[float, float, int]] = [(lo, hi, 53)]
    labelled: list[tuple[float, float, str]] = []
    boxes = 0
    while stack:
        a, b, prec = stack.pop()
        boxes += 1
        low, upper = objective(a, b, prec)
        if upper <= level:
            labelled.append((a, b, "F"))
            continue
        if low > level:
            labelled.append((a, b, "I"))
            continue
        mid = split_point(a, b)
        if mid is None or b - a <= resolution or boxes >= max_boxes:
            if prec < MAX_PRECISION and boxes < max_boxes and mid is not None:
                p_low, p_up = objective(mid, mid, prec)
                if p_low <= level < p_up < math.inf:  # the point is undecided too: more bits
                    stack.append((a, b, 2 * prec))
                    continue
            labelled.append((a, b, "U"))
            continue
        stack.append((mid, b, prec))
        stack.append((a, mid, prec))
    labelled.sort()
    starts: list[float] = []  # merged consecutive boxes of the same label
    ends: list[float] = []
    tags: list[str] = []
    for a, b, tag in labelled:
        if tags and tags[-1] == tag:
            ends[-1] = b
        else:
            starts.append(a)
            ends.append(b)
            tags.append(tag)
    n = len(tags)
    intervals: list[tuple[float, float]] = []
    tolerance = 0.0
    unresolved: list[tuple[float, float]] = []
    for i in range(n):
        if tags[i] != "U":
            continue
        left = tags[i - 1] if i > 0 else "edge"
        right = tags[i + 1] if i + 1 < n else "edge"
        width = ends[i] - starts[i]
        between = {left, right} == {"F", "I"} or ("edge" in (left, right) and "I" in (left, right))
        # g > level certified on both sides: a jump of g inside (the derivative at a kink of a
        # Min/Max saturation), read as part of the interval (a gap narrower than the
        # resolution is not resolved, as a crossing's position is not)
        jump = left == right == "I"
        if not (between or jump) or width > 10 * resolution:
            unresolved.append((starts[i], ends[i]))
        tolerance = max(tolerance, width / 2)
    # Read off the I runs, extending each endpoint to the middle of an adjacent U run (to the
    # domain edge when that U run is the first or the last).
    for i in range(n):
        if tags[i] != "I":
            continue
        start, stop = starts[i], ends[i]
        if i > 0 and tags[i - 1] == "U":
            start = starts[0] if i - 1 == 0 else 0.5 * (starts[i - 1] + ends[i - 1])
        if i + 1 < n and tags[i + 1] == "U":
            stop = ends[i + 1] if i + 1 == n - 1 else 0.5 * (starts[i + 1] + ends[i + 1])
        if intervals and start <= intervals[-1][1] + 10 * resolution:
            intervals[-1] = (intervals[-1][0], stop)
        else:
            intervals.append((start, stop))
    return LevelSet(
        intervals=tuple(intervals),
        tolerance=tolerance,
        decided=not unresolved,
        boxes=boxes,
        undecided=tuple(unresolved),
    )
