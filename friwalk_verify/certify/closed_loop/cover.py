r"""The box cover of the closed-loop certificate, as a transition graph on the switching surfaces.

Every start box is enclosed arc by arc
(:func:`~friwalk_verify.certify.closed_loop.arcs.first_landing`) up to its first landing on
the manifold :math:`M`.  After a landing the state is *on a
switching surface*, where it is fixed by :math:`\tilde l` alone (:math:`\tilde\theta =
-\delta(\tilde l)` on :math:`M`, :math:`\pi - \delta(\tilde l)` on the anti-manifold), so what
follows is one of finitely many **nodes** of a graph:

* ``("cross", u, w, i)``: leaving :math:`M` transversally with turn ``u`` from
  :math:`\tilde l \in [i w, (i+1) w]` (after a crossing, or where an arc arrives on a crossing
  cell);
* ``("anti", u, w, i)``: leaving the anti-manifold with turn ``u`` from that cell;
* ``("exit", lo, hi, u)``: leaving :math:`M` tangentially from an exit set of sliding
  (:math:`|u_{eq}| = 1`), with ``u = sign(u_eq)``.

Each node is expanded **once** (memoised, independent of how it was reached): its arcs are
enclosed to their landing, and the landing split by
:func:`~friwalk_verify.certify.closed_loop.events.landing_groups` into the basin (done), sliding
runs that end at exit sets, crossings and the basin's edge -- the node's successors.  A cell
whose arcs cannot be enclosed is replaced by its four sub-cells (down to ``CROSS_PIECE / 64``).
The walker converges from a start box when every path of the graph from it ends in the basin;
the bounds are the longest path (time) and its length (switches).

*Theorem (transition graph).*  If every path from every start box ends in the basin, every
trajectory of the exact semantics from :math:`D` reaches the basin along a path of the graph
(every edge is an enclosure of all the motions it stands for), within the longest path's time,
and then slides to the origin.  A path that returns to a node it left is a cycle: when every
node on it has a single successor and it passes an exit set (a set fixed by certified
arithmetic, replayed in floating point as a second route), it is a periodic orbit and refutes
convergence (:class:`Cycle`); otherwise the nodes on it are undecided.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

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

__all__ = ["Cover", "Cycle", "Refine", "node_interval", "successors", "solve", "exit_node",
           "TWO_PI", "FINEST"]

TWO_PI = 2.0 * math.pi
#: Finest cell of a crossing or anti-manifold node.
FINEST = CROSS_PIECE / 64
#: Widest set followed as itself on the chain of an exit set (wider ones: grid cells).
THIN = CROSS_PIECE / 8
#: Longest chain of nodes followed from one start (a longer one is undecided).
MAX_CHAIN = 400

_FAIL = None


@dataclass
class Cover:
    """Book-keeping of the transition graph (local to one call of the certificate).

    ``evaluations`` counts arc enclosures; ``max_evaluations`` is the deterministic work
    budget, ``deadline`` the wall-clock backstop.
    """

    part: ManifoldPartition
    fns: ArcFunctions
    region: tuple[float, float]
    deadline: float
    max_depth: int = MAX_CHAIN
    decided: int = 0
    undecided: list[tuple[float, float, float, float]] = field(default_factory=list)
    sin_delta: Any = None
    turn_demand: Any = None
    reach: float = 0.0
    switches: int = 0
    evaluations: int = 0
    max_split: int = 3
    max_evaluations: int = 1500
    #: node -> ``None`` (undecided) or ``(successors, own time)``; successors are
    #: ``(node, extra time)``
    edges: dict[Any, Any] = field(default_factory=dict)
    #: node -> ``None`` (undecided) or ``(time, switches)`` to the basin
    solved: dict[Any, Any] = field(default_factory=dict)
    #: why nodes were left undecided (counts by step)
    failures: dict[str, int] = field(default_factory=dict)
    #: cells refined to break a cycle of the over-approximation
    refined: int = 0
    #: caches of the event certificates (:mod:`.events`), by kind
    memo: dict[str, Any] = field(default_factory=dict)
    #: the cycles of the over-approximation met (chains of nodes)
    cycles: list[Any] = field(default_factory=list)

    def spent(self) -> bool:
        """The work budget or the wall-clock backstop is exhausted."""
        return self.evaluations >= self.max_evaluations or time.monotonic() > self.deadline

    def fail(self, why: str) -> None:
        """Count an undecided step."""
        self.failures[why] = self.failures.get(why, 0) + 1


class Refine(Exception):
    """A cycle of the over-approximation passes ``node``: refine it and solve again."""

    def __init__(self, node: Any) -> None:
        super().__init__(node)
        self.node = node


def _refine(cover: Cover, node: Any) -> None:
    """Replace ``node``'s successors by its four sub-cells and forget every undecided result
    (it may have come from the cycle that the refinement breaks)."""
    cover.edges[node] = ([(n, 0.0) for n in _subcells(node)], 0.0, True)
    cover.solved = {n: r for n, r in cover.solved.items() if r is not None}
    cover.refined += 1


def solve(cover: Cover, node: Any):
    """:func:`_solve` from ``node``, refining the coarsest cell of each over-approximated cycle
    met (each refinement narrows a cell, so this ends)."""
    while True:
        try:
            return _solve(cover, node, [], {})
        except Refine as r:
            _refine(cover, r.node)


class Cycle(Exception):
    """A deterministic chain of nodes returned to an exit set it left: a periodic orbit."""

    def __init__(self, exit_set: tuple[float, float], events: list[str],
                 nodes: tuple[Any, ...] = ()) -> None:
        super().__init__(exit_set)
        self.exit_set = exit_set
        self.events = events
        #: the nodes of the cycle (each with one successor: every state of a node goes round)
        self.nodes = nodes


def _cells(kind: str, u: int, a: float, b: float, thin: bool = False):
    """The nodes of ``kind`` covering ``[a, b]``: grid cells of ``CROSS_PIECE``, shared by every
    path that meets them, or (``thin``, on the chain of one exit set, where the set stays
    narrow) ``[a, b]`` itself, so that the chain stays deterministic."""
    if thin and b - a < THIN:
        return [(kind, u, 0.0, a, b)]
    width = CROSS_PIECE
    return [(kind, u, width, i) for i in range(math.floor(a / width), math.floor(b / width) + 1)]


def successors(cover: Cover, hit: Any, u: int, thin: bool = False
                ) -> list[tuple[Any, float]] | None:
    """The nodes that follow a landing of arcs ``u`` (``None``: undecidable)."""
    out: list[tuple[Any, float]] = []
    if hit.surface == "anti":  # crossed c = +-pi: the law turns the other way from there
        return [(n, 0.0) for n in _cells("anti", -u, hit.l_lo, hit.l_hi, thin)]
    if hit.anti is not None:  # some starts may cross c = +-pi first: follow them from there
        out += [(n, 0.0) for n in _cells("anti", -u, hit.anti[0], hit.anti[1], thin)]
    groups = landing_groups(cover.part, hit.l_lo, hit.l_hi)
    if groups is None:
        cover.fail("landing on undecided manifold cells")
        return None
    for group in groups:
        kind, a, b = group[0], group[1], group[2]
        if kind == "basin":
            continue
        if kind == "cross":
            for pa, pb in possible_arrivals(cover.part, a, b, u):
                if excursion_returns(cover, pa, pb):
                    continue  # a crossing beside the basin's edge comes straight back into it
                pieces = (split_excursions(cover, pa, pb) if cover.part.basin is not None
                          and near_basin(cover.part, pa, pb) else [(pa, pb)])
                if pieces is None:
                    return None
                for qa, qb in pieces:
                    out += [(n, 0.0) for n in _cells("cross", -u, qa, qb, thin)]
            continue
        if kind == "edge":
            # at the basin's edge (|u_eq| = 1 inside): the walker slides into the basin, or
            # leaves tangentially (crossing there, or an exit point), turning towards sign(u_eq)
            s = cover.sin_delta.enclose(a, b)
            inward = down(s) > 0.0 if a > 0.0 else up(s) < 0.0
            if inward and excursion_returns(cover, a, b):
                continue  # no departure is possible there: it slides into the basin
            node = exit_node(cover, (a, b)) if inward else None
            if node is None:
                cover.fail("basin edge")
                return None
            out.append((node, 0.0))
            continue
        exit_set, slid = group[3], group[4]
        node = exit_node(cover, exit_set)
        if node is None:
            cover.fail("exit set without a certified turn")
            return None
        out.append((node, slide_time(cover, slid)))
    return out


def exit_node(cover: Cover, exit_set: tuple[float, float]):
    """The node leaving ``exit_set`` tangentially, turning with the certified sign of
    :math:`u_{eq}` there (``None`` when the sign is not certified)."""
    memo = cover.memo.setdefault("turn", {})  # the certified sign, by exit set
    key = (exit_set[0], exit_set[1])
    if key not in memo:
        demand = cover.turn_demand.enclose(*exit_set)
        # |u_eq| = 1 on the exit set: the law turns towards sign(u_eq)
        memo[key] = +1 if down(demand) > 0.0 else -1 if up(demand) < 0.0 else 0
    sign = memo[key]
    return ("exit", exit_set[0], exit_set[1], sign) if sign else None


def _expand(cover: Cover, node: Any):
    """``(successors, time)`` of a surface node, or ``None``; memoised."""
    if node in cover.edges:
        return cover.edges[node]
    if cover.spent():
        return None  # not memoised: the budget, not the node, is the reason
    cover.evaluations += 1
    kind = node[0]
    if kind == "exit":
        lo, hi, u = node[1], node[2], node[3]
        d = cover.fns.delta.enclose(lo, hi)
        hit = first_landing(cover.fns, (lo, hi), (-up(d), -down(d)), u, region=cover.region,
                            leaving_manifold=True, tangent=True)
    else:
        u, width = node[1], node[2]
        lo, hi = node_interval(node)
        d = cover.fns.delta.enclose(lo, hi)
        if kind == "cross":
            th = (-up(d), -down(d))
        else:  # after the anti-manifold c continues from -pi (u = +1) or +pi (u = -1)
            base = -math.pi if u > 0 else math.pi
            th = (base - up(d), base - down(d))
        hit = first_landing(cover.fns, (lo, hi), th, u, region=cover.region,
                            leaving_manifold=kind == "cross", graze=width <= FINEST)
    thin = kind == "exit" or node[2] == 0.0
    result = None
    if hit is not None:
        succ = successors(cover, hit, u, thin)
        if succ is not None:
            result = (succ, hit.time, False)
    else:
        cover.fail(f"{kind} arcs not enclosed to a landing")
    if result is None and kind != "exit":
        if node[2] == 0.0:  # a thin set that failed: its grid cells, refined as they need
            result = ([(n, 0.0) for n in _cells(kind, u, lo, hi)], 0.0, True)
        elif node[2] > FINEST:  # refine the cell
            result = ([(n, 0.0) for n in _subcells(node)], 0.0, True)
    cover.edges[node] = result
    return result


def _solve(cover: Cover, node: Any, stack: list[Any], index: dict[Any, int]):
    """``(time, switches)`` from ``node`` to the basin along every path, or ``None``.

    Raises :class:`Cycle` for a deterministic cycle through an exit set.
    """
    if node in cover.solved:
        return cover.solved[node]
    if node in index:  # back on the chain: a cycle of the graph
        start = index[node]
        chain = stack[start:]
        single = all(len(cover.edges[n][0]) == 1 for n in chain)
        exits = [n for n in chain if n[0] == "exit"]
        if single and exits:
            raise Cycle((exits[0][1], exits[0][2]), [_describe(n) for n in chain], tuple(chain))
        coarse = [n for n in chain if n[0] != "exit" and n[2] > FINEST and not cover.edges[n][2]]
        if coarse and not cover.spent():
            raise Refine(max(coarse, key=lambda n: (n[2], n)))
        cover.fail("cycle of the over-approximation")
        cover.cycles.append(tuple(chain))
        return None
    if len(stack) >= cover.max_depth:
        cover.fail("chain too long")
        return None
    expanded = _expand(cover, node)
    if expanded is None:
        return None
    succ, own, refined = expanded
    index[node] = len(stack)
    stack.append(node)
    worst_time, worst_switches = 0.0, 0
    result: tuple[float, int] | None = None
    try:
        for nxt, extra in succ:
            got = _solve(cover, nxt, stack, index)
            if got is None:
                break
            worst_time = max(worst_time, extra + got[0])
            worst_switches = max(worst_switches, got[1])
        else:
            result = (own + worst_time, worst_switches + (0 if refined else 1))
    finally:
        stack.pop()
        del index[node]
    if result is not None or not cover.spent():
        cover.solved[node] = result
    return result


def _subcells(node: Any) -> list[Any]:
    """The four grid cells of a quarter of the width that make up the grid cell ``node``."""
    kind, u, width, i = node[:4]
    return [(kind, u, width / 4, 4 * i + k) for k in range(4)]


def node_interval(node: Any) -> tuple[float, float]:
    """The range of :math:`\\tilde l` of a node."""
    if node[0] == "exit":
        return node[1], node[2]
    if node[2] == 0.0:
        return node[3], node[4]
    return node[3] * node[2], (node[3] + 1) * node[2]


def _describe(node: Any) -> str:
    if node[0] == "exit":
        return (f"leaves M tangentially from the exit set l in [{node[1]:.9g}, {node[2]:.9g}] "
                f"turning u={node[3]:+d}")
    where = "M" if node[0] == "cross" else "the anti-manifold"
    lo, hi = node_interval(node)
    return f"leaves {where} at l in [{lo:.9g}, {hi:.9g}] turning u={node[1]:+d}"
