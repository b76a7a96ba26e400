r"""Every state gets a plan: the approach automaton's partition, interval-certified.

The approach automaton with a constant approach angle ``d in (0, pi)`` (paper, Sec.
"Generalised Hybrid Solution"; rule "paper" of the approach automaton) assigns a plan by the
signs of the boundary functions of eq. ``Boundary``.  Only four predicates matter:

.. math::

    R = [\sigma_R > 0],\quad P = [\sigma_P < 0],\quad L = [\sigma_L < 0],\quad
    N = [\sigma_N > 0];

light grey is ``R and P``, dark grey ``L and N``, and outside both (region E) the plans
``E+R`` (``l >= 0``, needs ``not P``), ``E+L`` (``l >= 0``, ``not L``), ``E-R`` (``l <= 0``,
``not R``), ``E-L`` (``l <= 0``, ``not N``) apply; where several apply the shortest is flown
(:mod:`.approach_endpoints` lists the plans and proves they end at the origin).

:func:`certify_approach_plans` covers ``D = [l_lo, l_hi] x [-pi, pi]`` by boxes (``l = 0``
and ``theta = +-d``, where the E plans' first turn jumps by ``2 pi``, are edges).  On a box
each predicate is certain (true or false) or unknown from arb enclosures of the four sigmas;
every *sign cell* (one choice per unknown predicate) is a set of states with one set of
applicable plans (:func:`~.approach_cells.sign_cells`).  A box is **decided** when every cell
has an applicable plan; inside a cell the sigmas are clipped to the cell's signs and to the gap
identities ``sigma_R - sigma_P = sigma_N - sigma_L = 2 (1 - cos d)`` (so the grey arcs'
``arccos`` arguments lie in ``[-1, 1]`` and Straight lengths are ``>= 0``), and the flown length
is bounded by the smallest upper bound of the cell's plans (the flown plan is the shortest
applicable one, so no longer than any of them).  A turn ``x mod 2 pi`` whose enclosure meets a
multiple of ``2 pi`` is bounded by ``2 pi``.  The box's bound is the largest over its cells.
Undecided boxes are split down to ``min_width`` and then reported with their location; a
refutation is a box centre whose cell is certain and has no plan.  The largest bound is
refined by branch and bound against the exact length at box centres (a lower bound).

``rule="shortest"`` certifies the minimum-length extension the same way: its eight
predicates (targets ``S+``, ``S-`` and the whole circles ``C_L``, ``C_R`` along either turn,
see :func:`~.approach_cells.sign_cells`) replace the four.

Every plan has at most three segments (Turning, Straight, Controlled; the grey ones two), so
a decided box has a plan of at most three segments ending at the origin.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from dataclasses import dataclass, field
from typing import Any

from friwalk_verify.certify.approach.cells import (
    SHORTEST_PLANS,
    Angle,
    Box,
    point_plans,
    sign_cells,
)
from friwalk_verify.certify.approach.endpoints import PLANS, endpoint_identities
from friwalk_verify.errors import InvalidArgument, check_approach_angle, check_domain, check_real
from friwalk_verify.outcomes import Outcome, Serialised, Status

__all__ = ["ApproachPlanCertificate", "certify_approach_plans", "point_plans", "METHOD"]

METHOD = ("interval arithmetic (python-flint arb) over sign cells of the boundary functions, "
          "branch and bound; plan end points by sympy simplify")


@dataclass(frozen=True, kw_only=True)
class ApproachPlanCertificate(Serialised):
    """The paper's partition of the approach automaton, certified on a box cover of ``D``.

    Attributes
    ----------
    approach_angle : float
        The constant ``d`` (rad).
    domain : tuple of float
        ``(l_lo, l_hi)``; ``theta`` ranges over ``[-pi, pi]``.
    rule : str
        ``"paper"`` or ``"shortest"``.
    outcome : Outcome
        ``PROVED``: every box decided and every plan's end point proved; ``REFUTED``: a state
        without a plan (``counterexample``); ``INCONCLUSIVE``: undecided boxes remain.
    boxes_decided, boxes_undecided : int
        Leaves of the cover (decided / undecided); ``boxes_split_cells`` of the decided ones
        straddle a guard boundary (several sign cells).
    undecided : tuple of Box
        ``(l_lo, l_hi, theta_lo, theta_hi)`` of each undecided box.
    max_length_bound : float
        Certified upper bound of the manoeuvre length (= time, ``|v| = 1``) over ``D``.
    max_length_seen : float
        Largest exact length at a box centre (a lower bound of the supremum), at ``worst_state``.
    max_segments : int
        Largest number of segments of a plan (3).
    identities : tuple
        :class:`~friwalk_verify.certify.approach.endpoints.EndpointIdentity` per plan.
    plans_used : dict
        How many decided boxes fly each plan in some cell (the plan of the smallest bound).
    leaves : tuple
        ``(box, length bound)`` of every decided box (not in :meth:`to_dict`; its size is
        ``boxes_decided``).
    elapsed : float
        Seconds.
    """

    approach_angle: float
    domain: tuple[float, float]
    rule: str
    outcome: Outcome
    boxes_decided: int
    boxes_undecided: int
    boxes_split_cells: int
    undecided: tuple[Box, ...]
    max_length_bound: float
    max_length_seen: float
    worst_state: tuple[float, float]
    max_segments: int
    identities: tuple[Any, ...]
    plans_used: dict[str, int] = field(default_factory=dict)
    leaves: tuple[tuple[Box, float], ...] = ()
    elapsed: float = 0.0

    @property
    def status(self) -> Status:
        """The outcome's status."""
        return self.outcome.status

    #: The JSON object (not the leaves).
    JSON_FIELDS = ("approach_angle", "domain", "rule", "outcome", "boxes_decided",
                   "boxes_undecided", "boxes_split_cells", "undecided", "max_length_bound",
                   "max_length_seen", "worst_state", "max_segments", "identities", "plans_used",
                   "elapsed")

@dataclass(frozen=True, kw_only=True)
class _Assessed:
    decided: bool
    upper: float          # bound of the flown length on the box (inf if undecided)
    lower: float          # exact length at a certain point (-inf unless the box is a point)
    cells: int
    plans: frozenset[str]
    empty_cell: bool      # a possible cell without a plan


def _assess(box: Box, c: Angle, rule: str) -> _Assessed:
    worst, best_low, cells, used, empty = -math.inf, -math.inf, 0, set(), False
    for applicable, bounds in sign_cells(box, c, rule):
        if not applicable:
            empty = True
            continue
        cells += 1
        name = min(bounds, key=lambda nm: float(bounds[nm][1]))
        used.add(name)
        high = bounds[name][1]
        worst = max(worst, math.nextafter(float(high), math.inf) if high.is_finite()
                    else math.inf)
        best_low = max(best_low, min(math.nextafter(float(b[0]), -math.inf)
                                     for b in bounds.values()))
    point = box[0] == box[1] and box[2] == box[3] and cells == 1
    return _Assessed(decided=not empty and cells > 0, upper=worst if not empty else math.inf,
                     lower=best_low if point else -math.inf, cells=cells,
                     plans=frozenset(used), empty_cell=empty)


def _split(box: Box) -> list[Box]:
    l_lo, l_hi, t_lo, t_hi = box
    lm, tm = 0.5 * (l_lo + l_hi), 0.5 * (t_lo + t_hi)
    return [(a, b, u, v) for a, b in ((l_lo, lm), (lm, l_hi)) for u, v in ((t_lo, tm), (tm, t_hi))]


def _edges(cuts: list[float], n: int) -> list[float]:
    """About ``n`` even pieces of ``[cuts[0], cuts[-1]]``, with every cut an edge."""
    out = [cuts[0]]
    for a, b in itertools.pairwise(cuts):
        k = max(1, round(n * (b - a) / (cuts[-1] - cuts[0])))
        out += [a + (b - a) * i / k for i in range(1, k)] + [b]
    return out


def _initial(lo: float, hi: float, n_l: int, n_t: int, delta: float) -> list[Box]:
    """The first cover: ``l = 0`` and ``theta = +-delta`` (where the E plans' turns jump by
    ``2 pi``) are edges."""
    ls = _edges([lo, 0.0, hi] if lo < 0.0 < hi else [lo, hi], n_l)
    ts = _edges([-math.pi, -delta, delta, math.pi], n_t)
    return [(a, b, u, v) for a, b in itertools.pairwise(ls) for u, v in itertools.pairwise(ts)]


def certify_approach_plans(approach_angle: float, domain: tuple[float, float] = (-10.0, 10.0),
                           *, rule: str = "paper", grid: tuple[int, int] = (40, 32),
                           tol: float = 1e-3, min_width: float = 1e-6,
                           max_boxes: int = 200_000) -> ApproachPlanCertificate:
    r"""Certify that every state of ``D`` gets a plan of <= 3 segments ending at the origin.

    Parameters
    ----------
    approach_angle : float
        Constant ``d in (0, pi)``.
    domain : (float, float)
        ``(l_lo, l_hi)``; ``D = [l_lo, l_hi] x [-pi, pi]``.
    rule : {"paper", "shortest"}
        The paper's partition (default), or the minimum-length extension (every target
        ``S+``, ``S-``, ``C_L``, ``C_R`` along either turn, the shortest flown).
    grid : (int, int)
        Initial boxes along ``l`` and ``theta``.
    tol : float
        Branch and bound stops when the length bound is within ``tol`` of the largest exact
        length at a box centre.
    min_width : float
        Undecided boxes are split down to this width, then reported.
    max_boxes : int
        Budget of evaluated boxes (the run always ends).

    Returns
    -------
    ApproachPlanCertificate

    Examples
    --------
    >>> cert = certify_approach_plans(math.pi / 3, (-1.0, 1.0), grid=(4, 8), tol=0.1)
    >>> cert.status.value, cert.max_segments, cert.boxes_undecided
    ('proved', 3, 0)
    """
    t0 = time.perf_counter()
    delta = check_approach_angle(approach_angle)
    lo, hi = check_domain("domain", domain)
    if rule not in ("paper", "shortest"):
        raise InvalidArgument("rule", rule, "'paper' or 'shortest'")
    if not (isinstance(grid, tuple) and len(grid) == 2 and all(
            isinstance(g, int) and not isinstance(g, bool) and 1 <= g <= 10_000 for g in grid)):
        raise InvalidArgument("grid", grid, "a pair of integers in [1, 10000]")
    for name, value in (("tol", tol), ("min_width", min_width)):
        check_real(name, value, low=0.0, open_low=True, expected="a positive finite number")
    c = Angle(delta)
    evaluated, undecided, refutation = 0, [], None
    heap: list[tuple[float, Box]] = []
    best_low, worst_state = -math.inf, (math.nan, math.nan)
    pending = _initial(lo, hi, *grid, delta)
    split_cells: dict[Box, tuple[int, frozenset[str], float]] = {}

    def centre(box: Box) -> None:
        nonlocal best_low, worst_state
        lm, tm = 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3])
        pt = _assess((lm, lm, tm, tm), c, rule)
        if pt.lower > best_low:
            best_low, worst_state = pt.lower, (lm, tm)

    while pending and evaluated < max_boxes:
        box = pending.pop()
        evaluated += 1
        res = _assess(box, c, rule)
        if res.decided:
            heapq.heappush(heap, (-res.upper, box))
            split_cells[box] = (res.cells, res.plans, res.upper)
            centre(box)
        elif min(box[1] - box[0], box[3] - box[2]) <= min_width:
            lm, tm = 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3])
            pt = _assess((lm, lm, tm, tm), c, rule)
            if pt.empty_cell and pt.cells == 0 and refutation is None:
                refutation = {"l": lm, "theta": tm}
            undecided.append(box)
        else:
            pending += _split(box)
    # refine the largest bound (branch and bound on the decided leaves)
    while heap and evaluated < max_boxes and not pending:
        neg, box = heap[0]
        if -neg - best_low <= tol or max(box[1] - box[0], box[3] - box[2]) <= min_width:
            break
        heapq.heappop(heap)
        del split_cells[box]
        for child in _split(box):
            evaluated += 1
            res = _assess(child, c, rule)
            if not res.decided:     # cannot happen for a child of a decided box
                pending.append(child)
                continue
            heapq.heappush(heap, (-res.upper, child))
            split_cells[child] = (res.cells, res.plans, res.upper)
            centre(child)
    undecided += pending
    identities = endpoint_identities()
    bound = -heap[0][0] if heap and not undecided else math.inf
    used = {p: sum(p in v[1] for v in split_cells.values())
            for p in (PLANS if rule == "paper" else SHORTEST_PLANS)}
    n_dec = len(split_cells)
    scope = f"[{lo:g}, {hi:g}] x [-pi, pi], delta = {delta:.12g}"
    ids_ok = all(e.symbolic for e in identities)
    if refutation is not None:
        outcome = Outcome(status=Status.REFUTED, method=METHOD, counterexample=refutation,
                          detail="a state whose sign cell is certain and has no plan",
                          scope=scope)
    elif undecided or not ids_ok or not heap:
        outcome = Outcome(status=Status.INCONCLUSIVE, method=METHOD, scope=scope, detail=(
            f"{len(undecided)} undecided boxes (first {undecided[:1]})" if undecided else
            "an end-point identity did not simplify to zero"))
    else:
        outcome = Outcome(status=Status.PROVED, method=METHOD, margin=bound - best_low,
                          scope=scope, detail=(
                              f"every state gets a plan of <= 3 segments ending at the origin; "
                              f"length <= {bound:.6g} (seen {best_low:.6g}); "
                              f"{n_dec} boxes, {evaluated} evaluated"))
    return ApproachPlanCertificate(
        approach_angle=delta, domain=(lo, hi), rule=rule, outcome=outcome,
        boxes_decided=n_dec, boxes_undecided=len(undecided),
        boxes_split_cells=sum(v[0] > 1 for v in split_cells.values()),
        undecided=tuple(undecided), max_length_bound=math.nextafter(bound, math.inf),
        max_length_seen=best_low, worst_state=worst_state,
        max_segments=max(e.segments for e in identities), identities=identities,
        plans_used=used, leaves=tuple((b, v[2]) for b, v in split_cells.items()),
        elapsed=time.perf_counter() - t0)
