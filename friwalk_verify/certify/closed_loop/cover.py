r"""The box cover of the closed-loop certificate: follow every start box to the basin.

Each box of starts is enclosed arc by arc
(:func:`~friwalk_verify.certify.closed_loop.arcs.first_landing`); its landing is split by
:func:`~friwalk_verify.certify.closed_loop.events.landing_groups` and each continuation
followed in turn: crossings of :math:`M` and of the anti-manifold flip the turn,
sliding runs end at exit sets that are left tangentially.  A chain of events that returns,
deterministically, to an exit set it has left is a periodic orbit (:class:`Cycle`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from friwalk_verify.certify.closed_loop.arcs import ArcFunctions, first_landing
from friwalk_verify.certify.closed_loop.events import (
    CROSS_PIECE,
    excursion_returns,
    landing_groups,
    near_basin,
    possible_arrivals,
    slide_time,
    split_excursions,
)
from friwalk_verify.certify.closed_loop.manifold import ManifoldPartition
from friwalk_verify.certify.interval.branch_and_bound import down, up

__all__ = ["Cover", "Trail", "Cycle", "decide_box", "TWO_PI"]

TWO_PI = 2.0 * math.pi


@dataclass
class Cover:
    """Mutable book-keeping of the box cover (local to one call of the certificate)."""

    part: ManifoldPartition
    fns: ArcFunctions
    region: tuple[float, float]
    deadline: float
    max_depth: int
    decided: int = 0
    undecided: list[tuple[float, float, float, float]] = field(default_factory=list)
    sin_delta: Any = None
    turn_demand: Any = None
    reach: float = 0.0
    switches: int = 0
    evaluations: int = 0
    exits: dict[Any, Any] = field(default_factory=dict)
    max_split: int = 2
    crossings: dict[Any, Any] = field(default_factory=dict)
    #: deterministic work budget (arc enclosures); the wall-clock ``deadline`` is a backstop
    max_evaluations: int = 1500

    def spent(self) -> bool:
        """The work budget or the wall-clock backstop is exhausted."""
        return self.evaluations > self.max_evaluations or time.monotonic() > self.deadline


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


class Trail(NamedTuple):
    """Exit sets met along one chain of events: all of them (``seen``), and those left since
    the chain became deterministic (``certain``: every landing met one continuation only)."""

    seen: tuple[tuple[float, float], ...] = ()
    certain: tuple[tuple[float, float], ...] = ()

    def uncertain(self) -> Trail:
        """The same trail after a branching (a union of alternatives follows)."""
        return Trail(self.seen, ())


class Cycle(Exception):
    """A chain of certified events returned to an exit set it left from: a periodic orbit."""

    def __init__(self, exit_set: tuple[float, float], events: list[str]) -> None:
        super().__init__(exit_set)
        self.exit_set = exit_set
        self.events = events


def _follow(
    cover: Cover, l_box: tuple[float, float], th_box: tuple[float, float], u: int,
    depth: int, leaving: int, exits: Trail, events: list[str],
) -> tuple[float, int] | None:
    """Time and switches until every arc from the box is sliding in the basin, or ``None``.

    ``leaving`` is 0 for a start off the manifold, 1 after a transversal crossing and 2 at an
    exit point of sliding (tangent departure).  Raises :class:`Cycle` when the chain of
    events comes back to an exit set it has left (a certified periodic orbit).
    """
    cover.evaluations += 1
    if cover.spent() or depth > cover.max_depth:
        return None
    hit = first_landing(
        cover.fns, l_box, th_box, u, region=cover.region, leaving_manifold=leaving > 0,
        tangent=leaving == 2,
    )
    if hit is None:
        return None
    if hit.surface == "anti":  # crossed c = +-pi: the law turns the other way from there
        nxt = _anti(cover, hit.l_lo, hit.l_hi, -u, depth + 1, exits, [
            *events, f"u={u:+d} arc crosses the anti-manifold at l in "
            f"[{hit.l_lo:.6g}, {hit.l_hi:.6g}]"], CROSS_PIECE)
        return None if nxt is None else (hit.time + nxt[0], 1 + nxt[1])
    groups = landing_groups(cover.part, hit.l_lo, hit.l_hi)
    if groups is None:
        return None
    if len(groups) > 1:
        exits = exits.uncertain()
    events = [*events, f"u={u:+d} arc lands on M at l in [{hit.l_lo:.6g}, {hit.l_hi:.6g}]"]
    worst_time, worst_switches = 0.0, 1
    for group in groups:
        kind, a, b = group[0], group[1], group[2]
        if kind == "basin":
            continue
        if kind == "cross":
            for pa, pb in possible_arrivals(cover.part, a, b, u):
                if excursion_returns(cover, pa, pb):
                    continue  # a crossing beside the basin's edge comes straight back into it
                if cover.part.basin is not None and near_basin(cover.part, pa, pb):
                    pieces = split_excursions(cover, pa, pb)
                    if pieces is None:
                        return None
                    for qa, qb in pieces:
                        nxt = _cross(cover, qa, qb, -u, depth + 1, exits, [
                            *events, f"crosses M at l in [{qa:.6g}, {qb:.6g}]"], CROSS_PIECE)
                        if nxt is None:
                            return None
                        worst_time = max(worst_time, nxt[0])
                        worst_switches = max(worst_switches, 1 + nxt[1])
                    continue
                nxt = _cross(cover, pa, pb, -u, depth + 1, exits,
                             [*events, f"crosses M at l in [{pa:.6g}, {pb:.6g}]"], CROSS_PIECE)
                if nxt is None:
                    return None
                worst_time = max(worst_time, nxt[0])
                worst_switches = max(worst_switches, 1 + nxt[1])
            continue
        if kind == "edge":
            # at the basin's edge (|u_eq| = 1 inside): the walker slides into the basin, or
            # leaves tangentially (crossing there, or an exit point), turning towards sign(u_eq)
            s = cover.sin_delta.enclose(a, b)
            inward = down(s) > 0.0 if a > 0.0 else up(s) < 0.0
            if inward and excursion_returns(cover, a, b):
                continue  # no departure is possible there: it slides into the basin
            nxt = _leave(cover, (a, b), depth, exits, [
                *events, f"meets M at the basin's edge l in [{a:.9g}, {b:.9g}]"]
            ) if inward else None
            if nxt is None:
                return None
            worst_time, worst_switches = max(worst_time, nxt[0]), max(worst_switches, 2 + nxt[1])
            continue
        exit_set, slid = group[3], group[4]
        nxt = _leave(cover, exit_set, depth, exits, [
            *events, f"slides to the exit set l in [{exit_set[0]:.9g}, {exit_set[1]:.9g}]"])
        if nxt is None:
            return None
        worst_time = max(worst_time, slide_time(cover, slid) + nxt[0])
        worst_switches = max(worst_switches, 2 + nxt[1])
    return hit.time + worst_time, worst_switches


def _cross(cover: Cover, a: float, b: float, u: int, depth: int, exits, events,
           width: float) -> tuple[float, int] | None:
    """Follow the arcs ``u`` leaving ``M`` from ``[a, b]``, covered by the cells of a fixed grid
    of width ``width`` (each followed whole: a superset, so results are cached by cell; a cell
    that fails is covered again by a grid four times finer, down to ``CROSS_PIECE / 16``)."""
    worst_time, worst_switches = 0.0, 0
    first, last = math.floor(a / width), math.floor(b / width)
    if last > first:
        exits = exits.uncertain()
    for i in range(first, last + 1):
        lo, hi = i * width, (i + 1) * width
        key = (width, i, u, depth, exits)
        if key not in cover.crossings:  # the whole grid cell, as a superset: cacheable
            d = cover.fns.delta.enclose(lo, hi)
            cover.crossings[key] = _follow(cover, (lo, hi), (-up(d), -down(d)), u, depth, 1,
                                           exits, events)
        got = cover.crossings[key]
        if got is None and width > CROSS_PIECE / 64:
            got = _cross(cover, max(a, lo), min(b, hi), u, depth, exits.uncertain(), events,
                         width / 4)
        if got is None:
            return None
        worst_time, worst_switches = max(worst_time, got[0]), max(worst_switches, got[1])
    return worst_time, worst_switches


def _anti(cover: Cover, a: float, b: float, u: int, depth: int, exits, events,
          width: float) -> tuple[float, int] | None:
    """Follow the arcs ``u`` from the anti-manifold :math:`c = \\mp\\pi` over ``[a, b]`` (after
    the crossing, ``c`` continues from ``-pi`` for ``u = +1`` and from ``+pi`` for ``u = -1``),
    in grid cells of ``width`` like :func:`_cross`."""
    worst_time, worst_switches = 0.0, 0
    if math.floor(b / width) > math.floor(a / width):
        exits = exits.uncertain()
    for i in range(math.floor(a / width), math.floor(b / width) + 1):
        lo, hi = max(a, i * width), min(b, (i + 1) * width)
        d = cover.fns.delta.enclose(lo, hi)
        base = -math.pi if u > 0 else math.pi
        got = _follow(cover, (lo, hi), (base - up(d), base - down(d)), u, depth, 0, exits,
                      events)
        if got is None and width > CROSS_PIECE / 64:
            got = _anti(cover, lo, hi, u, depth, exits.uncertain(), events, width / 4)
        if got is None:
            return None
        worst_time, worst_switches = max(worst_time, got[0]), max(worst_switches, got[1])
    return worst_time, worst_switches


def _leave(cover: Cover, exit_set, depth: int, exits, events):
    """The continuation from an exit set of sliding (cached: many boxes reach the same one)."""
    if exit_set in exits.certain:  # back where a deterministic chain left: a periodic orbit
        raise Cycle(exit_set, events)
    if exit_set in exits.seen:  # a loop of the over-approximation only: undecided
        return None
    demand = cover.turn_demand.enclose(*exit_set)
    if down(demand) > 0.0:  # |u_eq| = 1 on the exit set: the law turns towards sign(u_eq)
        u_exit = +1
    elif up(demand) < 0.0:
        u_exit = -1
    else:
        return None
    key = (exit_set, u_exit)
    if key not in cover.exits:
        d = cover.fns.delta.enclose(*exit_set)
        cover.exits[key] = _follow(cover, exit_set, (-up(d), -down(d)), u_exit, depth + 1, 2,
                                   Trail((*exits.seen, exit_set), (*exits.certain, exit_set)),
                                   events)
    return cover.exits[key]


def decide_box(cover: Cover, l_box, th_box, level: int) -> None:
    arcs = _arcs_of(cover, l_box, th_box)
    results: list[tuple[float, int]] | None = [] if arcs is not None else None
    for u, shift in arcs or ():
        got = _follow(cover, l_box, (th_box[0] + shift, th_box[1] + shift), u, 0, 0, Trail(), [])
        if got is None or results is None:
            results = None
            break
        results.append(got)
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

