r"""The start boxes of the closed-loop certificate: how every start of the domain reaches the
transition graph (:mod:`.cover`).

A column :math:`[\tilde l_a, \tilde l_b] \times [-\pi, \pi)` is decided at once by the
one-revolution lemma where it holds locally (:func:`revolution_successors`); elsewhere each box
is enclosed arc by arc to its first landing (:func:`decide_box`), split in four up to
``max_split`` times, and the landing's nodes are solved on the graph.
"""

from __future__ import annotations

import math

from friwalk_verify.certify.closed_loop.arcs import first_landing
from friwalk_verify.certify.closed_loop.cover import (
    TWO_PI,
    Cover,
    exit_node,
    solve,
    successors,
)
from friwalk_verify.certify.closed_loop.events import landing_groups, slide_time
from friwalk_verify.certify.interval.branch_and_bound import down, up

__all__ = ["revolution_successors", "decide_column", "decide_box"]


def _arcs_of(cover: Cover, l_box: tuple[float, float], th_box: tuple[float, float]):
    """The arcs ``(u, theta shift)`` to enclose for a box, by the range of ``c = theta + delta``."""
    d = cover.fns.delta.enclose(*l_box)
    c_lo, c_hi = th_box[0] + down(d), th_box[1] + up(d)
    if not (math.isfinite(c_lo) and math.isfinite(c_hi)) or c_hi - c_lo >= math.pi:
        return None
    m = round(0.5 * (c_lo + c_hi) / TWO_PI)
    shift = -TWO_PI * m
    c_lo, c_hi = c_lo + shift, c_hi + shift
    if 0.0 < c_lo and c_hi < math.pi:
        return [(-1, shift)]
    if -math.pi < c_lo and c_hi < 0.0:
        return [(+1, shift)]
    if c_lo <= 0.0 <= c_hi:
        return [(-1, shift), (+1, shift)]
    if c_hi >= math.pi:  # straddles the anti-manifold c = pi: both sides, as a superset
        return [(-1, shift), (+1, shift - TWO_PI)]
    return [(+1, shift), (-1, shift + TWO_PI)]


def revolution_successors(cover: Cover, l_box: tuple[float, float]):
    r"""The one-revolution lemma on a column of starts ``l_box x [-pi, pi)``, or ``None``.

    If :math:`|u_{eq}| < 1` and sliding goes towards the path (``"in"`` cells) on all of
    :math:`W = [\tilde l_a - 2, \tilde l_b + 2]` (inside the region), every arc from the column
    reaches :math:`M` within one revolution (:math:`c` loses :math:`2\pi` per revolution and
    cannot cross the anti-manifold, where :math:`c' = \mp 1 + u_{eq}` has the arc's sign) at a
    point of :math:`W` (a unit circle moves less than 2 in :math:`\tilde l`); from there it
    slides into the basin or to the exit set that ends its sliding run.  Returns the successor
    nodes (exit sets, with the sliding time) of that landing.
    """
    lo, hi = l_box[0] - 2.0, l_box[1] + 2.0
    if lo < cover.region[0] or hi > cover.region[1]:
        return None
    if any(c.kind != "in" and not cover.part.in_basin(c.lo, c.hi)
           for c in cover.part.cells if c.hi >= lo and c.lo <= hi):
        return None
    groups = landing_groups(cover.part, lo, hi)
    if groups is None or any(g[0] not in ("basin", "exit") for g in groups):
        return None
    out = []
    for group in groups:
        if group[0] == "exit":
            node = exit_node(cover, group[3])
            if node is None:
                return None
            out.append((node, slide_time(cover, group[4])))
    return out


def decide_column(cover: Cover, l_box: tuple[float, float], theta_boxes: int) -> bool | None:
    """Decide every start of ``l_box x [-pi, pi)`` by :func:`revolution_successors` (counted as
    ``theta_boxes`` decided boxes): ``True``; ``None`` when the lemma does not apply (the box
    cover decides the column); ``False`` when it applies but a node it lands on is undecided
    (the column's arcs all land on that stretch: the box cover would not decide it either)."""
    succ = revolution_successors(cover, l_box)
    if succ is None:
        return None
    worst_time, worst_switches = 0.0, 0
    for nxt, extra in succ:
        got = solve(cover, nxt)
        if got is None:
            return False
        worst_time = max(worst_time, extra + got[0])
        worst_switches = max(worst_switches, got[1])
    cover.decided += theta_boxes
    cover.reach = max(cover.reach, TWO_PI + worst_time)
    cover.switches = max(cover.switches, 1 + worst_switches)
    return True


def decide_box(cover: Cover, l_box, th_box, level: int) -> None:
    """Decide the start box ``l_box x th_box`` (split in four up to ``max_split`` times)."""
    arcs = _arcs_of(cover, l_box, th_box)
    results: list[tuple[float, int]] | None = [] if arcs is not None else None
    for u, shift in arcs or ():
        if cover.spent():
            results = None
            break
        cover.evaluations += 1
        hit = first_landing(cover.fns, l_box, (th_box[0] + shift, th_box[1] + shift), u,
                            region=cover.region, graze=level >= cover.max_split)
        succ = successors(cover, hit, u) if hit is not None else None
        if succ is None or results is None:
            results = None
            break
        worst_time, worst_switches = 0.0, 0
        for nxt, extra in succ:
            got = solve(cover, nxt)
            if got is None:
                results = None
                break
            worst_time = max(worst_time, extra + got[0])
            worst_switches = max(worst_switches, got[1])
        if results is None or hit is None:
            break
        results.append((hit.time + worst_time, 1 + worst_switches))
    if results is not None:
        cover.decided += 1
        cover.reach = max(cover.reach, *(t for t, _ in results))
        cover.switches = max(cover.switches, *(s for _, s in results))
        return
    if level < cover.max_split and not cover.spent():
        lm, tm = 0.5 * (l_box[0] + l_box[1]), 0.5 * (th_box[0] + th_box[1])
        for lb in ((l_box[0], lm), (lm, l_box[1])):
            for tb in ((th_box[0], tm), (tm, th_box[1])):
                decide_box(cover, lb, tb, level + 1)
        return
    cover.undecided.append((l_box[0], l_box[1], th_box[0], th_box[1]))
