r"""Certified counterexamples to closed-loop convergence, each re-checked by a second route.

Two kinds, both on the sliding motion of the manifold :math:`M` (:mod:`.manifold`):

* **equilibrium off the path**: a zero :math:`\tilde l^* \ne 0` of :math:`\sin\delta` in the
  domain, isolated in a bracket :math:`[a, b]` whose end values have certified opposite signs
  (the intermediate value theorem gives the zero), with :math:`|u_{eq}| < 1` certified on the
  bracket.  At :math:`\tilde l^*` the sliding motion :math:`\tilde l' = -\sin\delta = 0` is at
  rest: the walker follows a line parallel to the path (or walks it backwards where
  :math:`\delta = \pm\pi`) and never converges.
* **leaves the reach region**: a start :math:`(\tilde l_0, -\delta(\tilde l_0))` of the domain
  from which every manifold cell up to the edge of the reach region slides *away* from the path
  (:math:`|u_{eq}| < 1`, :math:`\tilde l\sin\delta < 0`): the walker slides monotonically out of
  the region of the claim, within a certified time.

The second route evaluates :math:`\sin\delta` at the bracket ends (or the start) with sympy's
``evalf`` at 50 digits (mpmath, independent of arb); a disagreement drops the counterexample.
"""

from __future__ import annotations

import math
from typing import Any

import sympy

from friwalk_verify.certify.closed_loop.manifold import (
    ManifoldPartition,
    SidedFunction,
    sliding_time_over,
)
from friwalk_verify.certify.interval.branch_and_bound import down, up
from friwalk_verify.certify.interval.enclosure import RealFunction

__all__ = ["find_counterexample"]


def _sign(fn: RealFunction, x: float) -> int:
    value = fn.point(x)
    lo, hi = down(value), up(value)
    return 1 if lo > 0 else -1 if hi < 0 else 0


def _mp_sign(expr: Any, var: Any, x: float) -> int:
    value = sympy.sin(expr).subs(var, sympy.Float(x, 60)).evalf(50)
    if not value.is_real:
        return 0
    return 1 if value > 0 else -1 if value < 0 else 0


def _bracket(sin_delta: RealFunction, a: float, b: float, sa: int, sb: int):
    """Bisect a certified sign change of ``sin δ`` on ``[a, b]`` down to rounding."""
    for _ in range(200):
        mid = 0.5 * (a + b)
        if mid in (a, b):
            break
        sm = _sign(sin_delta, mid)
        if sm == 0:
            break
        a, b, sa, sb = (mid, b, sm, sb) if sm == sa else (a, mid, sa, sm)
    return a, b, sa, sb


def _probe_points(part: ManifoldPartition, lo: float, hi: float) -> list[float]:
    r"""Cell edges in ``[lo, hi]``, and inside the origin cell a geometric grid
    :math:`\pm r 2^{-k}` (``k <= 60``): an equilibrium next to the path is bracketed too."""
    r = max(-part.origin[0], part.origin[1])
    inner = [sign * r * 2.0 ** -k for k in range(61) for sign in (-1.0, 1.0)]
    points = {c.lo for c in part.cells} | {c.hi for c in part.cells} | {lo, hi} | set(inner)
    return sorted(p for p in points if lo <= p <= hi and p != 0.0)


def _equilibria(expr, var, part, domain, sin_delta, turn_demand, limit: int = 8):
    """Certified equilibria off the path in the domain (at most ``limit``), each a dict."""
    lo, hi = domain
    points = _probe_points(part, lo, hi)
    signs = [_sign(sin_delta, p) for p in points]
    found: list[dict[str, Any]] = []
    for a, b, sa, sb in zip(points, points[1:], signs, signs[1:], strict=False):
        if sa * sb >= 0 or a < 0.0 < b:
            continue
        a, b, sa, sb = _bracket(sin_delta, a, b, sa, sb)
        u = turn_demand.enclose(a, b)
        if not (-1.0 < down(u) and up(u) < 1.0):
            continue
        if _mp_sign(expr, var, a) != sa or _mp_sign(expr, var, b) != sb:
            continue  # the independent evaluation disagrees: no counterexample
        l_star = 0.5 * (a + b)
        theta = -float(sympy.N(expr.subs(var, sympy.Float(l_star, 30)), 17))
        # on M the motion is l' = -sin δ: it points at l* from both sides when sin δ < 0 to
        # the left and > 0 to the right (and M attracts, |u_eq| < 1): a stable equilibrium
        stable = sa < 0 < sb
        found.append({
            "kind": "equilibrium",
            "l": [a, b],
            "theta": theta,
            "turn_demand": [down(u), up(u)],
            "stability": "stable" if stable else "unstable",
            "detail": f"an equilibrium off the path: sin δ changes sign (certified) on "
            f"[{a:.17g}, {b:.17g}] in the domain, where |u_eq| < 1; the start (l, θ) = "
            f"(l*, -δ(l*)) ≈ ({l_star:.9g}, {theta:.9g}) slides nowhere and never converges "
            + ("(stable: sliding on M moves towards it from both sides, so nearby starts, and "
               "a floating-point replay, stay there too)" if stable else
               "(unstable: sliding on M moves away from it on both sides; a floating-point "
               "replay of the start may drift off)"),
        })
        if len(found) >= limit:
            break
    return found


def _equilibrium(expr, var, part, domain, sin_delta, turn_demand) -> dict[str, Any] | None:
    """The most robust certified equilibrium off the path: a stable one where one exists (the
    others are listed under ``others``)."""
    found = _equilibria(expr, var, part, domain, sin_delta, turn_demand)
    if not found:
        return None
    best = next((e for e in found if e["stability"] == "stable"), found[0])
    others = [{"l": e["l"], "stability": e["stability"]} for e in found if e is not best]
    return {**best, "others": others} if others else best


def _leaves(expr, var, part, domain, sin_delta, *, away: bool = False) -> dict[str, Any] | None:
    """A start that slides out of the region; with ``away``, a cell edge of the run halfway
    to the domain's end rather than its inner end (next to an unstable equilibrium there, where
    sliding is slow and a floating-point replay lingers)."""
    lo, hi = domain
    cells = part.cells
    for side in (+1, -1):
        run = list(cells) if side > 0 else list(reversed(cells))
        # the outermost stretch of "out" cells reaching the edge of the region
        k = len(run)
        while k > 0 and run[k - 1].kind == "out":
            k -= 1
        if k == len(run):
            continue
        first = run[k]  # innermost cell of the run
        start = first.lo if side > 0 else first.hi
        if not (lo <= start <= hi) or start == 0.0:
            continue
        if away:  # a cell edge of the run about halfway to the end of the domain
            end = hi if side > 0 else lo
            edges = [c.lo if side > 0 else c.hi for c in run[k:]]
            edges = [e for e in edges if lo <= e <= hi]
            target = 0.5 * (start + end)
            pick = min(edges, key=lambda e: (abs(e - target), e))
            k += edges.index(pick) if pick in edges else 0
            start = pick
        if _mp_sign(expr, var, start) != -side or _sign(sin_delta, start) != -side:
            continue
        total = sliding_time_over(sin_delta, run[k:])
        edge = part.region[1] if side > 0 else part.region[0]
        theta = -float(sympy.N(expr.subs(var, sympy.Float(start, 30)), 17))
        return {
            "kind": "leaves region",
            "l": start,
            "theta": theta,
            "edge": edge,
            "time_bound": total,
            "detail": f"the start (l, θ) = ({start:.9g}, -δ(l)) ≈ ({start:.9g}, {theta:.9g}) "
            f"slides away from the path on the manifold (|u_eq| < 1 and l sin δ < 0 certified "
            f"from it to l = {edge:g}) and leaves the reach region within τ <= {total:.6g}",
        }
    return None


def find_counterexample(
    expr: Any, var: Any, part: ManifoldPartition, domain: tuple[float, float], fns: Any
) -> dict[str, Any] | None:
    """A certified counterexample to convergence from the domain, or ``None``.

    Parameters
    ----------
    expr, var : sympy objects
        δ and its variable.
    part : ManifoldPartition
        The certified manifold cells over the reach region.
    domain : (float, float)
        The starts' range of :math:`\\tilde l`.
    fns : ArcFunctions
        Unused today (kept for periodic-orbit searches on the return map).
    """
    from friwalk_verify.derivations.feasibility import turn_demand_expression

    sin_delta = SidedFunction(sympy.sin(expr), var)
    turn_demand = SidedFunction(turn_demand_expression(expr), var)
    equilibrium = _equilibrium(expr, var, part, domain, sin_delta, turn_demand)
    if equilibrium is not None and equilibrium.get("stability") == "stable":
        return equilibrium
    # an unstable equilibrium is a counterexample that a floating-point replay may drift off:
    # a start that slides out of the region, where there is one, is the robust one to name
    leaves = _leaves(expr, var, part, domain, sin_delta, away=equilibrium is not None)
    if leaves is not None and equilibrium is not None:
        others = [{"l": equilibrium["l"], "stability": equilibrium["stability"]},
                  *equilibrium.get("others", ())]
        return {**leaves, "others": others}
    return equilibrium or leaves


def retrace_periodic(expr: Any, var: Any, exit_set: tuple[float, float], *, events: int = 24
                     ) -> bool:
    """Second route for a periodic orbit: replay the law in floating point from the exit point.

    From the midpoint of ``exit_set`` on the manifold, arcs are evaluated in closed form on a
    fine time grid (first sign change of the wrapped error, refined by bisection), crossings
    and anti-manifold crossings flip the turn, and sliding follows :math:`|u_{eq}| < 1` to the
    next exit.  Returns ``True`` when the replay comes back to ``exit_set`` (within 1e-6)
    without reaching the origin's basin.
    """
    import numpy as np

    from friwalk_verify.model.numeric import value_and_slope

    def delta(x: Any) -> Any:
        value = value_and_slope(expr, np.asarray(x, dtype=float))[0]
        return value if np.ndim(x) else float(value)

    def demand(x: Any) -> Any:  # u_eq = delta' sin(delta) on a straight path
        value, slope = value_and_slope(expr, np.asarray(x, dtype=float))
        out = slope * np.sin(value)
        return out if np.ndim(x) else float(out)
    lo, hi = exit_set
    target = 0.5 * (lo + hi)
    l, theta, u = target, -float(delta(target)), 1.0 if demand(target) > 0 else -1.0
    tau = np.linspace(1e-3, 4.0 * math.pi, 200_001)  # skips the tangent start and rounding

    def wrapped(t: Any, l0: float, th0: float, u: float) -> Any:
        th = th0 + u * t
        return np.mod(th + delta(l0 - (np.cos(th) - math.cos(th0)) / u) + math.pi,
                      2.0 * math.pi) - math.pi

    with np.errstate(all="ignore"):
        for _ in range(events):
            e = wrapped(tau, l, theta, u)
            flips = np.flatnonzero(np.sign(e[1:]) != np.sign(e[:-1]))
            if flips.size == 0:
                return False
            k = int(flips[0])
            a, b = tau[k], tau[k + 1]
            for _ in range(60):
                m = 0.5 * (a + b)
                if np.sign(wrapped(np.array([m]), l, theta, u)[0]) == np.sign(e[k]):
                    a = m
                else:
                    b = m
            anti = abs(e[k]) > 1.0  # the wrap at +-pi, not the manifold
            th = theta + u * b
            l = l - (math.cos(th) - math.cos(theta)) / u
            theta = th
            if anti or abs(float(demand(l))) >= 1.0:
                u = -u  # a transversal crossing: the law turns the other way
                continue
            # sliding towards the path until |u_eq| = 1 (an exit) or the origin
            side = 1.0 if l > 0 else -1.0
            grid = l - side * np.linspace(0.0, abs(l), 200_001)[1:]
            bad = np.flatnonzero(np.abs(demand(grid)) >= 1.0)
            if bad.size == 0:
                return False  # slides to the origin: no periodic orbit
            j = int(bad[0])
            inner, outer = float(grid[j]), float(grid[j - 1]) if j > 0 else l
            for _ in range(60):  # the exit point to rounding: |u_eq| = 1 between the two
                m = 0.5 * (inner + outer)
                inner, outer = (m, outer) if abs(float(demand(m))) >= 1.0 else (inner, m)
            x = inner
            if lo - 1e-6 <= x <= hi + 1e-6:
                return True
            l, theta, u = x, -float(delta(x)), 1.0 if demand(x) > 0 else -1.0
    return False
