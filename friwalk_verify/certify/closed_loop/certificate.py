r"""A certificate that the closed loop converges: every start of a domain reaches the path.

The claim, for the exact (Filippov) semantics of the path-following law on a straight path
(``u = -sign(e)`` off the manifold, sliding on it; docs/conventions.md), over
:math:`D = [\tilde l_{lo}, \tilde l_{hi}] \times [-\pi, \pi)`:

    every trajectory that starts in :math:`D` stays in the *reach region*
    :math:`R = [\min(\tilde l_{lo}, 0) - 2,\ \max(\tilde l_{hi}, 0) + 2]` (times the circle of
    headings) and converges to the origin :math:`(\tilde l, \tilde\theta) = (0, 0)`.

It is decided in three steps, each certified with python-flint ``arb``:

1. **Manifold** (:mod:`.manifold`): cells of :math:`R` where sliding exists and moves towards
   the path, and the *basin* (the run of such cells through the origin).
2. **Refutations**: an equilibrium off the path (a zero of :math:`\sin\delta` at
   :math:`\tilde l^* \ne 0` in :math:`D`, bracketed by certified signs, where sliding exists:
   the start :math:`(\tilde l^*, -\delta(\tilde l^*))` never moves), or a run of cells sliding
   *away* from the path from a point of :math:`D` to the edge of :math:`R` (that start leaves
   :math:`R`).  Each counterexample is re-checked by an independent evaluation (sympy/mpmath at
   50 digits).
3. **Proof**. *Lemma* (straight path): if the basin is all of :math:`R`, every start reaches
   :math:`M` within one revolution (:math:`\tau < 2\pi`; along an arc :math:`c = \tilde\theta +
   \delta` changes by :math:`\mp 2\pi` per revolution and cannot cross the anti-manifold
   :math:`c = \pm\pi`, where :math:`c' = \mp 1 + u_{eq}` has the arc's sign), moves less than
   2 in :math:`\tilde l`, and lands in the basin.  *Otherwise* a box cover of :math:`D`: each
   box's arcs are enclosed (:mod:`.arcs`) up to their first landing on :math:`M`; a landing in
   the basin decides the box, a landing where :math:`|u_{eq}| > 1` is followed across
   :math:`M` (a bounded number of times); the rest is left undecided.

The result reports the boxes decided and undecided, a bound on the time to reach :math:`M`, on
the number of switches, and on the time to reach the ball :math:`|\tilde l| \le \varepsilon` on
:math:`M` (the origin itself is reached asymptotically when :math:`\delta'(0) = 0`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import sympy

from friwalk_verify.certify.closed_loop.arcs import ArcFunctions
from friwalk_verify.certify.closed_loop.cover import TWO_PI, Cover, Cycle, decide_box
from friwalk_verify.certify.closed_loop.manifold import (
    SidedFunction,
    partition_manifold,
    sliding_time_bound,
)
from friwalk_verify.certify.closed_loop.refute import find_counterexample
from friwalk_verify.certify.interval.enclosure import Unsupported
from friwalk_verify.outcomes import Outcome, Status, json_ready

__all__ = ["ClosedLoopCertificate", "certify_closed_loop", "not_decided", "reach_region", "METHOD",
           "COVER_EVALUATIONS"]

#: Default work budget of the box cover (arc enclosures): about 25 s on this 2-core machine,
#: 50 s under load; the wall-clock timeout is only a backstop, so the answer is reproducible.
COVER_EVALUATIONS = 1500

METHOD = (
    "interval arithmetic (python-flint arb): certified manifold cells, closed-form arc "
    "enclosures to the first switching surface, certified refutations"
)


@dataclass(frozen=True, kw_only=True)
class ClosedLoopCertificate:
    """Outcome of :func:`certify_closed_loop` (the ``closed_loop`` object of ``check``).

    Attributes
    ----------
    status : Status
        ``PROVED`` (every start of the domain converges), ``REFUTED`` (certified
        counterexample) or ``INCONCLUSIVE`` (see ``undecided_boxes`` and ``detail``).
    method : str
        How it was decided (``"lemma"`` or ``"box cover"`` is named in ``detail``).
    domain : (float, float)
        :math:`[\\tilde l_{lo}, \\tilde l_{hi}]`; headings cover :math:`[-\\pi, \\pi)`.
    region : (float, float)
        The reach region :math:`R` of the claim.
    ball : float
        Radius ε of the ball :math:`|\\tilde l| \\le \\varepsilon` on the manifold.
    boxes_decided, boxes_undecided : int
        Start boxes of :math:`D` decided / left undecided (the lemma decides :math:`D` as one box).
    manifold_cells : int
        Certified cells of the manifold.
    basin : (float, float) or None
        Sliding basin of the origin on :math:`M`.
    reaching_time_bound : float or None
        Certified bound of the normalised time τ to reach the basin on :math:`M`.
    ball_time_bound : float or None
        Certified bound of τ from the start to the ball (reaching + sliding).
    switch_bound : int or None
        Bound on the switching events before sliding to the origin.
    counterexample : mapping or None
        For ``REFUTED``: ``kind`` (``"equilibrium"`` or ``"leaves region"``), the start, and
        the certified values.
    undecided_boxes : tuple of (l_lo, l_hi, theta_lo, theta_hi)
        Start boxes left undecided (at most 200 listed; ``boxes_undecided`` counts them all).
    detail : str
        One or two sentences naming the argument and the set of the claim.
    elapsed : float
        Seconds taken.
    """

    status: Status
    method: str
    domain: tuple[float, float]
    region: tuple[float, float]
    ball: float
    boxes_decided: int = 0
    boxes_undecided: int = 0
    manifold_cells: int = 0
    basin: tuple[float, float] | None = None
    reaching_time_bound: float | None = None
    ball_time_bound: float | None = None
    switch_bound: int | None = None
    counterexample: Mapping[str, Any] | None = None
    undecided_boxes: tuple[tuple[float, float, float, float], ...] = field(default=())
    detail: str = ""
    elapsed: float = 0.0
    kappa_max: float = 0.0

    def outcome(self) -> Outcome:
        """The certificate as an :class:`~friwalk_verify.outcomes.Outcome`."""
        return Outcome(
            status=self.status, method=self.method, counterexample=self.counterexample,
            detail=self.detail,
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (the ``closed_loop`` object of the ``check`` report)."""
        return {
            "status": self.status.value,
            "method": self.method,
            "claim": "every start in domain x [-pi, pi) stays in region x [-pi, pi) and "
            "converges to the origin (exact semantics; paths: "
            + (f"every path with |kappa| <= {self.kappa_max:g}" if self.kappa_max else
               "straight") + ")",
            "kappa_max": self.kappa_max,
            "domain": list(self.domain),
            "region": list(self.region),
            "ball": self.ball,
            "boxes_decided": self.boxes_decided,
            "boxes_undecided": self.boxes_undecided,
            "manifold_cells": self.manifold_cells,
            "basin": None if self.basin is None else list(self.basin),
            "reaching_time_bound": json_ready(self.reaching_time_bound),
            "ball_time_bound": json_ready(self.ball_time_bound),
            "switch_bound": self.switch_bound,
            "counterexample": json_ready(self.counterexample),
            "undecided_boxes": [list(b) for b in self.undecided_boxes[:200]],
            "detail": self.detail,
            "elapsed": round(self.elapsed, 3),
        }


def _periodic_counterexample(expr: Any, var: Any, cycle: Cycle, domain) -> dict[str, Any] | None:
    """The exit point of a certified cycle as a counterexample (``None`` if it is not a start
    of the domain, or the floating-point replay disagrees)."""
    from friwalk_verify.certify.closed_loop.refute import retrace_periodic

    lo, hi = cycle.exit_set
    if not (domain[0] <= lo and hi <= domain[1]) or not retrace_periodic(expr, var, cycle.exit_set):
        return None
    x = 0.5 * (lo + hi)
    theta = -float(sympy.N(expr.subs(var, sympy.Float(x, 30)), 17))
    return {
        "kind": "periodic orbit",
        "l": x,
        "theta": theta,
        "exit_set": [lo, hi],
        "events": cycle.events,
        "detail": f"a periodic orbit: sliding ends at the exit point l* in [{lo:.9g}, {hi:.9g}] "
        f"(|u_eq| = 1), and the certified chain of arcs and crossings that leaves it returns to "
        f"it; the start (l*, -δ(l*)) ≈ ({x:.9g}, {theta:.9g}) cycles and never converges "
        "(replayed in floating point as a second route)",
    }


def reach_region(domain: tuple[float, float]) -> tuple[float, float]:
    """The reach region :math:`R = [\\min(\\tilde l_{lo}, 0) - 2, \\max(\\tilde l_{hi}, 0) + 2]`.

    A turning arc is a circle of normalised radius 1, so no start of the domain leaves
    :math:`R` before it reaches the manifold under the one-revolution lemma (h.3).
    """
    return (min(float(domain[0]), 0.0) - 2.0, max(float(domain[1]), 0.0) + 2.0)


def not_decided(
    domain: tuple[float, float], *, kappa_max: float = 0.0, detail: str, ball: float = 1e-3
) -> ClosedLoopCertificate:
    """The inconclusive certificate of a closed loop that was not attempted (``detail``: why)."""
    lo, hi = float(domain[0]), float(domain[1])
    return ClosedLoopCertificate(
        status=Status.INCONCLUSIVE, method=METHOD, domain=(lo, hi),
        region=reach_region((lo, hi)), ball=ball, kappa_max=kappa_max, detail=detail,
    )


def certify_closed_loop(
    expr: Any,
    domain: tuple[float, float],
    *,
    ball: float = 1e-3,
    timeout: float = 120.0,
    l_boxes: int | None = None,
    theta_boxes: int = 16,
    max_depth: int = 8,
    max_split: int = 3,
    kappa_max: float = 0.0,
    max_evaluations: int = COVER_EVALUATIONS,
) -> ClosedLoopCertificate:
    """Prove, refute or leave undecided the convergence of the closed loop on a domain.

    Parameters
    ----------
    expr : sympy.Expr
        δ in :func:`~friwalk_verify.model.approach_function.l_symbol` (a trusted tree).
    domain : (float, float)
        :math:`[\\tilde l_{lo}, \\tilde l_{hi}]` of the starts (headings: all of
        :math:`[-\\pi, \\pi)`).
    ball : float
        ε of the ball reached on the manifold for the time bound.
    timeout : float
        Wall-clock backstop of the box cover (undecided boxes are then reported, and the
        detail says that the result depends on the machine's speed).
    max_evaluations : int
        Work budget of the box cover in arc enclosures: the cover stops after this many, the
        same on every machine, so the certificate is reproducible unless ``timeout`` fires
        first.
    l_boxes, theta_boxes : int
        Initial box grid of the cover (``l_boxes`` default: one per 0.5 of :math:`\\tilde l`).
    max_depth : int
        Events (crossings, exits) followed per box.
    max_split : int
        Times an undecided box is split in four before it is reported undecided.
    kappa_max : float
        Bound :math:`\\bar\\kappa = K R` of the normalised path curvature.  With
        :math:`\\bar\\kappa > 0` the claim is for every path with :math:`|\\kappa| \\le
        \\bar\\kappa` whose projection is unique within the reach region: the lemma holds
        unchanged (a turn at the limit is a circle of radius ``R`` in the world; the distance
        to the path is 1-Lipschitz, so it moves less than 2; after one circle the walker is
        back at the same point and :math:`\\tilde\\theta` has lost :math:`2\\pi`), with
        :math:`|u_{eq}| < 1` for every curvature in the bound; the box cover needs the
        closed-form arcs of a straight path and is not run.  Counterexamples are on the
        straight path, one of the paths of the claim.

    Returns
    -------
    ClosedLoopCertificate
    """
    from friwalk_verify.derivations.feasibility import turn_demand_expression
    from friwalk_verify.model.approach_function import l_symbol

    start = time.monotonic()
    lo, hi = float(domain[0]), float(domain[1])
    region = reach_region((lo, hi))
    common: dict[str, Any] = {"method": METHOD, "domain": (lo, hi), "region": region, "ball": ball,
              "kappa_max": kappa_max}
    var = l_symbol()
    if kappa_max * max(-region[0], region[1]) >= 1.0:
        return ClosedLoopCertificate(
            status=Status.INCONCLUSIVE, elapsed=time.monotonic() - start,
            detail=f"the path frame is singular inside the reach region [{region[0]:g}, "
            f"{region[1]:g}] for the curvature bound (normalised {kappa_max:g}: needs "
            f"max|l| < {1 / kappa_max:.6g}); choose a smaller domain", **common,
        )
    try:
        part = partition_manifold(expr, var, region, kappa=kappa_max,
                                  deadline=start + timeout)
        fns = ArcFunctions.build(expr, var)
    except Unsupported as exc:
        return ClosedLoopCertificate(
            status=Status.INCONCLUSIVE, detail=f"δ cannot be enclosed: {exc}",
            elapsed=time.monotonic() - start, **common,
        )
    cells = len(part.cells)
    from friwalk_verify.certify.theorem.hypotheses import check_continuous

    continuous = check_continuous(expr, var, *region)
    if continuous.status is not Status.PROVED:  # Filippov solutions and the arguments need it
        return ClosedLoopCertificate(
            status=Status.INCONCLUSIVE, manifold_cells=cells,
            detail=f"δ is not certified continuous on the reach region [{region[0]:g}, "
            f"{region[1]:g}] ({continuous.status.value}: {continuous.detail})",
            elapsed=time.monotonic() - start, **common,
        )
    counter = find_counterexample(expr, var, part, (lo, hi), fns)
    if counter is not None:
        return ClosedLoopCertificate(
            status=Status.REFUTED, counterexample=counter, manifold_cells=cells,
            basin=part.basin, detail=counter["detail"], elapsed=time.monotonic() - start,
            **common,
        )
    if part.basin is None:
        return ClosedLoopCertificate(
            status=Status.INCONCLUSIVE, manifold_cells=cells,
            detail="the origin is not certified attractive on the manifold (sign hypothesis "
            "or |u_eq| < 1 not proved near l = 0)", elapsed=time.monotonic() - start, **common,
        )
    slide = max(sliding_time_bound(expr, var, ball, part.basin[0]),
                sliding_time_bound(expr, var, ball, part.basin[1]))
    paths = (f"every path with |κ| <= {kappa_max:g} (normalised; unique projection within the "
             "region)" if kappa_max else "the straight path")
    if part.basin == region:
        return ClosedLoopCertificate(
            status=Status.PROVED, boxes_decided=1, manifold_cells=cells, basin=part.basin,
            reaching_time_bound=TWO_PI, ball_time_bound=TWO_PI + slide, switch_bound=1,
            detail=f"lemma (one revolution): |u_eq| < 1 and l sin δ(l) > 0 are certified on "
            f"all of the reach region [{region[0]:g}, {region[1]:g}] ({cells} cells), so every "
            f"start in [{lo:g}, {hi:g}] x [-pi, pi) reaches the manifold within τ < 2π and "
            f"slides to the origin, for {paths}", elapsed=time.monotonic() - start, **common,
        )
    if kappa_max:
        return ClosedLoopCertificate(
            status=Status.INCONCLUSIVE, manifold_cells=cells, basin=part.basin,
            detail="|u_eq| < 1 for every curvature in the bound is not certified on all of the "
            f"reach region [{region[0]:g}, {region[1]:g}], and the box cover is for straight "
            "paths only", elapsed=time.monotonic() - start, **common,
        )
    cover = Cover(part=part, fns=fns, region=region, deadline=start + timeout,
                  max_depth=max_depth, max_split=max_split, max_evaluations=max_evaluations,
                  sin_delta=SidedFunction(sympy.sin(expr), var),
                  turn_demand=SidedFunction(turn_demand_expression(expr), var))
    nl = l_boxes or max(1, int(math.ceil((hi - lo) / 0.5)))
    try:
        for i in range(nl):
            l_box = (lo + (hi - lo) * i / nl, lo + (hi - lo) * (i + 1) / nl)
            for j in range(theta_boxes):
                th_box = (-math.pi + TWO_PI * j / theta_boxes,
                          -math.pi + TWO_PI * (j + 1) / theta_boxes)
                decide_box(cover, l_box, th_box, 0)
    except Cycle as cycle:
        counter = _periodic_counterexample(expr, var, cycle, (lo, hi))
        if counter is None:
            return ClosedLoopCertificate(
                status=Status.INCONCLUSIVE, manifold_cells=cells, basin=part.basin,
                boxes_decided=cover.decided,
                detail="a cycle of the certified event chain was found through the exit set "
                f"[{cycle.exit_set[0]:.9g}, {cycle.exit_set[1]:.9g}], but it is not a start of "
                "the domain or the floating-point replay did not confirm it",
                elapsed=time.monotonic() - start, **common,
            )
        return ClosedLoopCertificate(
            status=Status.REFUTED, counterexample=counter, manifold_cells=cells,
            basin=part.basin, boxes_decided=cover.decided, detail=counter["detail"],
            elapsed=time.monotonic() - start, **common,
        )
    elapsed = time.monotonic() - start
    timed_out = time.monotonic() > cover.deadline
    if not cover.undecided:
        return ClosedLoopCertificate(
            status=Status.PROVED, boxes_decided=cover.decided, manifold_cells=cells,
            basin=part.basin, reaching_time_bound=cover.reach,
            ball_time_bound=cover.reach + slide, switch_bound=cover.switches,
            detail=f"box cover: the arcs of all {cover.decided} start boxes of "
            f"[{lo:g}, {hi:g}] x [-pi, pi) land in the sliding basin "
            f"[{part.basin[0]:.6g}, {part.basin[1]:.6g}]", elapsed=elapsed, **common,
        )
    if timed_out:
        why = (f"the time budget of {timeout:g} s ran out before the work budget (which boxes "
               "are undecided depends on the machine's speed); ")
    elif cover.evaluations > cover.max_evaluations:
        why = f"the work budget of {max_evaluations} arc enclosures was spent; "
    else:
        why = ""
    return ClosedLoopCertificate(
        status=Status.INCONCLUSIVE, boxes_decided=cover.decided,
        boxes_undecided=len(cover.undecided), manifold_cells=cells, basin=part.basin,
        undecided_boxes=tuple(cover.undecided[:200]),
        detail=f"{why}{len(cover.undecided)} start boxes undecided (their arcs leave the reach "
        f"region, meet the manifold outside the sliding basin "
        f"[{part.basin[0]:.6g}, {part.basin[1]:.6g}], or cross it more than {max_depth} times)",
        elapsed=elapsed, **common,
    )
