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
   :math:`\tilde l^* \ne 0` in :math:`D`, inside the origin cell too, bracketed by certified
   signs, where sliding exists; the stable one is named first), or a run of cells sliding
   *away* from the path from a point of :math:`D` to the edge of :math:`R`.  Each is re-checked
   by an independent evaluation (sympy/mpmath at 50 digits).
3. **Proof**. *Lemma* (h.3): if the basin is all of :math:`R`, every start reaches :math:`M`
   within one revolution (:math:`c = \tilde\theta + \delta` changes by :math:`\mp 2\pi` per
   revolution and cannot cross the anti-manifold, where :math:`c' = \mp 1 + u_{eq}` has the
   arc's sign), moves less than 2 in :math:`\tilde l`, and lands in the basin.  *Otherwise*
   the **transition graph** (h.4, :mod:`.cover`, :mod:`.starts`): columns of starts where the
   lemma holds locally and boxes whose arcs are enclosed (:mod:`.arcs`) land on nodes of the
   switching surfaces (exit sets, crossing cells, anti-manifold cells), each expanded once;
   convergence when every path ends in the basin, a periodic orbit (refuted, replayed in
   floating point) when a deterministic cycle passes an exit set.  The work (arc enclosures)
   is bounded by ``effort``, the same on every machine.

The result reports the boxes decided and undecided, a bound on the time to reach :math:`M`, on
the number of switches, and on the time to reach the ball :math:`|\tilde l| \le \varepsilon` on
:math:`M` (the origin itself is reached asymptotically when :math:`\delta'(0) = 0`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import sympy

from friwalk_verify.certify.closed_loop.arcs import ArcFunctions
from friwalk_verify.certify.closed_loop.cover import TWO_PI, Cover, Cycle
from friwalk_verify.certify.closed_loop.inconclusive import (
    proved_subdomain,
    reason_text,
    suggestion,
    undecided_regions,
)
from friwalk_verify.certify.closed_loop.manifold import (
    SidedFunction,
    partition_manifold,
    sliding_time_bound,
)
from friwalk_verify.certify.closed_loop.refute import find_counterexample
from friwalk_verify.certify.closed_loop.result import (
    EFFORT,
    MAX_EFFORT,
    METHOD,
    ClosedLoopCertificate,
    not_decided,
    reach_region,
)
from friwalk_verify.certify.closed_loop.starts import decide_box, decide_column
from friwalk_verify.certify.interval.enclosure import Unsupported
from friwalk_verify.outcomes import Status

__all__ = ["ClosedLoopCertificate", "certify_closed_loop", "not_decided", "reach_region", "METHOD",
           "EFFORT", "MAX_EFFORT"]

def _periodic_counterexample(expr: Any, var: Any, cycle: Cycle, domain) -> dict[str, Any] | None:
    """A start of the domain on a certified cycle as a counterexample (``None`` if no node of
    the cycle lies in the domain, or the floating-point replay disagrees).

    The exit point itself when it lies in the domain; otherwise the middle of the first node
    of the cycle inside it: every state of a node of the cycle is carried (certified, one
    successor at each node) to the exit set, whose trajectory returns to it.
    """
    from friwalk_verify.certify.closed_loop.cover import node_interval
    from friwalk_verify.certify.closed_loop.refute import retrace_periodic

    lo, hi = cycle.exit_set
    if not retrace_periodic(expr, var, cycle.exit_set):
        return None
    x, where = 0.5 * (lo + hi), "the exit point l* itself"
    base = 0.0
    if not (domain[0] <= lo and hi <= domain[1]):
        inside = [n for n in cycle.nodes if n[0] in ("cross", "anti")
                  and domain[0] <= node_interval(n)[0] and node_interval(n)[1] <= domain[1]]
        if not inside:
            return None
        a, b = node_interval(inside[0])
        x = 0.5 * (a + b)
        base = math.pi if inside[0][0] == "anti" else 0.0
        where = (f"a point of the cycle inside the domain, on the "
                 f"{'anti-manifold' if base else 'manifold'} at l in [{a:.9g}, {b:.9g}], which "
                 "the certified chain carries to the exit set")
    theta = base - float(sympy.N(expr.subs(var, sympy.Float(x, 30)), 17))
    theta = (theta + math.pi) % (2.0 * math.pi) - math.pi if base else theta
    return {
        "kind": "periodic orbit",
        "l": x,
        "theta": theta,
        "exit_set": [lo, hi],
        "events": cycle.events,
        "detail": f"a periodic orbit: sliding ends at the exit point l* in [{lo:.9g}, {hi:.9g}] "
        f"(|u_eq| = 1), and the certified chain of arcs and crossings that leaves it returns to "
        f"it; the start (l, θ) ≈ ({x:.9g}, {theta:.9g}), {where}, cycles and never converges "
        "(replayed in floating point as a second route; the orbit attracts on the manifold, "
        "where sliding carries nearby states to the exit point)",
    }


def certify_closed_loop(
    expr: Any,
    domain: tuple[float, float],
    *,
    ball: float = 1e-3,
    timeout: float = 120.0,
    l_boxes: int | None = None,
    theta_boxes: int = 16,
    max_depth: int = 400,
    max_split: int = 3,
    kappa_max: float = 0.0,
    effort: int = EFFORT,
    progress: Callable[[int, int], None] | None = None,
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
    effort : int
        Work budget of the box cover in arc enclosures: the cover stops after this many, the
        same on every machine, so the certificate is reproducible unless ``timeout`` fires
        first (``backstop`` then says so).  More effort decides no fewer boxes.
    progress : callable or None
        Called as ``progress(done, total)`` after each column of start boxes (for a progress
        bar; it must not raise).
    l_boxes, theta_boxes : int
        Initial box grid of the cover (``l_boxes`` default: one per 0.5 of :math:`\\tilde l`).
    max_depth : int
        Longest chain of nodes of the transition graph followed from a start
        (:mod:`.cover`).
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
                              "kappa_max": kappa_max, "effort": effort}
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
                  max_depth=max_depth, max_split=max_split, max_evaluations=effort,
                  sin_delta=SidedFunction(sympy.sin(expr), var),
                  turn_demand=SidedFunction(turn_demand_expression(expr), var))
    nl = l_boxes or max(1, int(math.ceil((hi - lo) / 0.5)))
    cut = False  # the backstop fired between columns: the remaining ones are not looked at
    try:
        for i in range(nl):
            l_box = (lo + (hi - lo) * i / nl, lo + (hi - lo) * (i + 1) / nl)
            cut = cut or time.monotonic() > cover.deadline
            # (the one-revolution lemma of a column counts no effort: without this check a
            # wide domain ran on for minutes after the deadline, column after column)
            column = False if cut else decide_column(cover, l_box, theta_boxes)
            for j in range(theta_boxes) if column is not True else ():
                th_box = (-math.pi + TWO_PI * j / theta_boxes,
                          -math.pi + TWO_PI * (j + 1) / theta_boxes)
                if column is None:
                    decide_box(cover, l_box, th_box, 0)
                else:
                    cover.undecided.append((l_box[0], l_box[1], th_box[0], th_box[1]))
            if progress is not None:
                progress(i + 1, nl)
    except Cycle as cycle:
        counter = _periodic_counterexample(expr, var, cycle, (lo, hi))
        work: dict[str, Any] = {"evaluations": cover.evaluations,
                                "reasons": dict(cover.failures)}
        if counter is None:
            return ClosedLoopCertificate(
                status=Status.INCONCLUSIVE, manifold_cells=cells, basin=part.basin,
                boxes_decided=cover.decided,
                detail="a cycle of the certified event chain was found through the exit set "
                f"[{cycle.exit_set[0]:.9g}, {cycle.exit_set[1]:.9g}], but it is not a start of "
                "the domain or the floating-point replay did not confirm it",
                elapsed=time.monotonic() - start, **work, **common,
            )
        return ClosedLoopCertificate(
            status=Status.REFUTED, counterexample=counter, manifold_cells=cells,
            basin=part.basin, boxes_decided=cover.decided, detail=counter["detail"],
            elapsed=time.monotonic() - start, **work, **common,
        )
    elapsed = time.monotonic() - start
    backstop = cut or (time.monotonic() > cover.deadline and cover.evaluations < effort)
    work = {"evaluations": cover.evaluations, "reasons": dict(cover.failures),
            "backstop": backstop}
    if not cover.undecided:
        return ClosedLoopCertificate(
            status=Status.PROVED, boxes_decided=cover.decided, manifold_cells=cells,
            basin=part.basin, reaching_time_bound=cover.reach,
            ball_time_bound=cover.reach + slide, switch_bound=cover.switches,
            detail=f"transition graph: the arcs of all {cover.decided} start boxes of "
            f"[{lo:g}, {hi:g}] x [-pi, pi) reach the sliding basin "
            f"[{part.basin[0]:.6g}, {part.basin[1]:.6g}] along every path of a certified graph "
            f"of {len(cover.edges)} nodes on the switching surfaces (exit sets of sliding, "
            "crossings of the manifold and the anti-manifold), with no cycle",
            elapsed=elapsed, **work, **common,
        )
    if backstop:
        why = (f"the wall-clock backstop of {timeout:g} s fired before the work budget of "
               f"{effort} arc enclosures was spent (which boxes are undecided depends on the "
               "machine's speed); ")
    elif cover.evaluations >= effort:
        why = f"the work budget of {effort} arc enclosures was spent; "
    else:
        why = ""
    regions = undecided_regions(cover.undecided)
    sub = proved_subdomain((lo, hi), cover.undecided)
    return ClosedLoopCertificate(
        status=Status.INCONCLUSIVE, boxes_decided=cover.decided,
        boxes_undecided=len(cover.undecided), manifold_cells=cells, basin=part.basin,
        undecided_boxes=tuple(cover.undecided[:200]), undecided_regions=regions,
        proved_subdomain=sub, suggestion=suggestion(cover, effort, backstop, sub, MAX_EFFORT),
        detail=f"{why}{len(cover.undecided)} start boxes undecided, in "
        + ", ".join(f"l in [{a:.4g}, {b:.4g}] x theta in [{c:.4g}, {d:.4g}]"
                    for a, b, c, d in regions)
        + f" ({reason_text(cover.failures)})", elapsed=elapsed, **work, **common,
    )
