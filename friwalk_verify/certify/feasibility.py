r"""Certified feasibility of the approach manifold against the turning limit.

On :math:`\tilde\theta = -\delta(\tilde l)` the walker needs the equivalent turn demand

.. math:: u_{eq}(\tilde l) = \delta'\sin\delta + \frac{\kappa\cos\delta}{1-\kappa\tilde l}

(:func:`~friwalk_verify.derivations.feasibility.turn_demand_expression`; the paper's condition
:math:`|\dot\delta| \le v/R` in the proof of ``th:StabProof``), feasible where
:math:`|u_{eq}| \le 1`.  For a curvature bound :math:`|\kappa| \le \bar\kappa` the path term is
a linear-fractional, hence monotone, function of :math:`\kappa` with no pole while
:math:`\bar\kappa|\tilde l| < 1`, so the worst case over :math:`\kappa` is attained at
:math:`\kappa = \pm\bar\kappa`: we bound :math:`\max(|u_{eq}(\bar\kappa)|, |u_{eq}(-\bar\kappa)|)`.

:func:`certify_feasibility` gives a certified upper bound of :math:`\max|u_{eq}|`, the best
estimate and its argmax, and the maximal infeasible sub-intervals; :func:`largest_feasible_gain`
bisects on the gain ``k`` of the family :math:`\delta(k\tilde l)`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy

from friwalk_verify.certify.branch_and_bound import LevelSet, Maximum, abs_max, level_set, maximise
from friwalk_verify.certify.interval import RealFunction, Unsupported
from friwalk_verify.certify.sides import Side, sides_of
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import Outcome, Status

__all__ = [
    "FeasibilityCertificate",
    "certify_feasibility",
    "GainCertificate",
    "largest_feasible_gain",
    "turn_demand_functions",
]

METHOD = "interval arithmetic (python-flint arb), branch and bound with mean-value forms"
RESOLUTION = 1e-7


def _exact(value: float) -> Any:
    """The float as an exact sympy number (a binary fraction, no decimal rounding)."""
    return sympy.Rational(*float(value).as_integer_ratio())


def turn_demand_functions(delta_expr: Any, kappa_max: float = 0.0) -> list[Any]:
    """The expressions whose worst absolute value is the turn demand (one or two of them)."""
    from friwalk_verify.derivations.feasibility import turn_demand_expression

    if kappa_max == 0.0:
        return [turn_demand_expression(delta_expr)]
    k = _exact(abs(kappa_max))
    return [turn_demand_expression(delta_expr, kappa=k), turn_demand_expression(delta_expr, -k)]


@dataclass(frozen=True, kw_only=True)
class FeasibilityCertificate:
    """Certified turn demand on the approach manifold over a domain of ``l_tilde``.

    Attributes
    ----------
    outcome : Outcome
        ``PROVED`` (``max |u_eq| <= 1``), ``REFUTED`` (a point with certified ``|u_eq| > 1``),
        or ``INCONCLUSIVE``.
    bound : float
        Certified upper bound of :math:`\\max|u_{eq}|` over the domain.
    maximum : float
        Best estimate of the maximum: a certified lower bound, attained at ``argmax``.
    argmax : float
        Where ``maximum`` is attained (``l_tilde``).
    infeasible_intervals : tuple of (float, float)
        Maximal sub-intervals of the domain where :math:`|u_{eq}| > 1`.
    endpoint_tolerance : float
        Each endpoint above is within this distance of the true one.
    intervals_decided : bool
        Every crossing of ``|u_eq| = 1`` was resolved to the tolerance.
    kappa_max : float
        Normalised curvature bound :math:`\\bar\\kappa = K R` used (0: straight path).
    """

    outcome: Outcome
    bound: float
    maximum: float
    argmax: float
    infeasible_intervals: tuple[tuple[float, float], ...]
    endpoint_tolerance: float
    intervals_decided: bool
    kappa_max: float


class TurnDemand:
    """The worst turn demand ``max_i |u_i|`` compiled side by side (:mod:`.sides`).

    ``l = 0`` itself is evaluated on the original expression; where it is undefined there (an
    unbounded slope, e.g. ``acos(1 - |l|)``), the bound covers ``l != 0`` and the one-sided
    limits.
    """

    def __init__(self, exprs: list[Any]) -> None:
        from friwalk_verify.model.approach_function import l_symbol

        l = l_symbol()
        self.exprs = exprs
        self.origin = abs_max([RealFunction.build(u, l, mean_value=False) for u in exprs])
        self.side_objectives: dict[int, Any] = {}
        self._l = l

    def objective(self, side: Side) -> Any:
        if side.sign not in self.side_objectives:
            fns = [RealFunction.build(side.expression(u, self._l), side.t) for u in self.exprs]
            self.side_objectives[side.sign] = abs_max(fns)
        return self.side_objectives[side.sign]

    def maximum(self, lo: float, hi: float, *, scale: float = 1.0, tol: float = 1e-9) -> Maximum:
        """Certified ``max |u|`` over ``[scale*lo, scale*hi]``, reported for ``l`` in ``[lo, hi]``
        (``scale`` is the gain ``k`` of the family ``delta(k l)``, whose demand is ``k u(k l)``).
        """
        parts: list[tuple[Maximum, Side | None]] = []
        for side in sides_of(lo, hi):
            best = maximise(
                self.objective(side), scale * side.t_lo, scale * side.t_hi, tol=tol / scale
            )
            parts.append((best, side))
        if lo <= 0.0 <= hi:
            low, up = self.origin(0.0, 0.0, 53)
            if math.isfinite(up):
                parts.append(
                    (Maximum(upper=up, lower=low, argmax=0.0, converged=True, boxes=1), None)
                )
        upper = max(p.upper for p, _ in parts)
        best, where = max(parts, key=lambda item: item[0].lower)
        arg = (best.argmax if where is None else where.to_l(best.argmax) / scale) + 0.0  # no -0
        return Maximum(
            upper=math.nextafter(upper * scale, math.inf) if scale != 1.0 else upper,
            lower=math.nextafter(best.lower * scale, -math.inf) if scale != 1.0 else best.lower,
            argmax=arg,
            converged=all(p.converged for p, _ in parts),
            boxes=sum(p.boxes for p, _ in parts),
        )

    def infeasible(self, lo: float, hi: float) -> LevelSet:
        """Maximal sub-intervals of ``[lo, hi]`` where ``|u| > 1``."""
        pieces: list[tuple[float, float]] = []
        tolerance, decided, boxes = 0.0, True, 0
        for side in sides_of(lo, hi):
            levels = level_set(
                self.objective(side), side.t_lo, side.t_hi, level=1.0, resolution=RESOLUTION
            )
            pieces += [side.l_interval(a, b) for a, b in levels.intervals]
            tolerance = max(tolerance, levels.tolerance)
            decided = decided and levels.decided
            boxes += levels.boxes
        pieces.sort()
        merged: list[tuple[float, float]] = []
        for a, b in pieces:
            if merged and a <= merged[-1][1]:
                merged[-1] = (merged[-1][0], max(b, merged[-1][1]))
            else:
                merged.append((a, b))
        return LevelSet(intervals=tuple(merged), tolerance=tolerance, decided=decided, boxes=boxes)


def certify_feasibility(
    delta_expr: Any, domain: tuple[float, float], *, kappa_max: float = 0.0
) -> FeasibilityCertificate:
    """Bound :math:`\\max_{\\tilde l \\in \\text{domain}} |u_{eq}(\\tilde l)|` with certificates.

    Raises
    ------
    InvalidArgument
        If ``kappa_max * max|l| >= 1`` on the domain (the path frame is singular there).
    """
    lo, hi = domain
    if kappa_max < 0 or not math.isfinite(kappa_max):
        raise InvalidArgument("curvature", kappa_max, "a finite non-negative curvature bound")
    if kappa_max * max(abs(lo), abs(hi)) >= 1.0:
        raise InvalidArgument(
            "curvature",
            kappa_max,
            f"a normalised curvature with kappa*max|l| < 1 on the domain [{lo:g}, {hi:g}]",
        )
    try:
        demand = TurnDemand(turn_demand_functions(delta_expr, kappa_max))
        best = demand.maximum(lo, hi)
        levels = demand.infeasible(lo, hi)
    except Unsupported as exc:
        none = Outcome(status=Status.INCONCLUSIVE, method=METHOD, detail=str(exc))
        return FeasibilityCertificate(
            outcome=none,
            bound=math.inf,
            maximum=math.nan,
            argmax=math.nan,
            infeasible_intervals=(),
            endpoint_tolerance=math.inf,
            intervals_decided=False,
            kappa_max=kappa_max,
        )
    if best.upper <= 1.0:
        status, counter = Status.PROVED, None
        detail = f"max |u_eq| <= {best.upper:.9g} <= 1 on the whole domain"
    elif best.lower > 1.0:
        status = Status.REFUTED
        counter = {"l": best.argmax, "turn_demand": best.lower}
        detail = f"|u_eq| = {best.lower:.9g} > 1 at l = {best.argmax:.9g}"
    else:
        status, counter = Status.INCONCLUSIVE, None
        detail = (
            "the maximum is within the certification tolerance of 1"
            if math.isfinite(best.upper)
            else "no finite enclosure of u_eq somewhere on the domain"
        )
    if not best.converged:
        detail += f"; branch and bound stopped after {best.boxes} boxes (bound not tight)"
    if not levels.decided:
        detail += "; some crossings of |u_eq| = 1 were not resolved"
    outcome = Outcome(
        status=status,
        method=METHOD,
        margin=1.0 - best.upper,
        counterexample=counter,
        detail=detail,
    )
    return FeasibilityCertificate(
        outcome=outcome,
        bound=best.upper,
        maximum=best.lower,
        argmax=best.argmax,
        infeasible_intervals=levels.intervals,
        endpoint_tolerance=levels.tolerance,
        intervals_decided=levels.decided,
        kappa_max=kappa_max,
    )


@dataclass(frozen=True, kw_only=True)
class GainCertificate:
    """The largest feasible gain ``k`` of the family :math:`\\delta(k\\tilde l)`.

    Attributes
    ----------
    outcome : Outcome
        ``PROVED`` when both brackets are certified (``k_feasible`` feasible, ``k_infeasible``
        infeasible); otherwise ``INCONCLUSIVE`` with why.
    k_feasible : float
        Largest gain found with certified :math:`\\max|u_{eq}| \\le 1` (best estimate of k*).
    k_infeasible : float
        Smallest gain found with a certified point :math:`|u_{eq}| > 1`.
    """

    outcome: Outcome
    k_feasible: float
    k_infeasible: float


def _worst_demand(delta_expr: Any, domain: tuple[float, float], kappa_max: float) -> Any:
    """``k -> Maximum`` of the worst turn demand of ``delta(k l)`` on the domain.

    On a straight path the demand of ``delta(k l)`` is ``k u(k l)``: one compiled ``u`` serves
    every ``k``.  With a curvature term the scaled expression is rebuilt for each ``k``.
    """
    from friwalk_verify.model.approach_function import l_symbol

    lo, hi = domain
    if kappa_max == 0.0:
        demand = TurnDemand(turn_demand_functions(delta_expr))
        return lambda k: demand.maximum(lo, hi, scale=k, tol=1e-10)
    l = l_symbol()
    gain = sympy.Symbol("k", positive=True)
    family = turn_demand_functions(delta_expr.subs(l, gain * l), kappa_max)  # derived once

    def worst_curved(k: float) -> Maximum:
        exprs = [u.subs(gain, _exact(k)) for u in family]
        return TurnDemand(exprs).maximum(lo, hi, tol=1e-10)

    return worst_curved


def _inconclusive_gain(
    detail: str, low: float = math.nan, high: float = math.nan
) -> GainCertificate:
    return GainCertificate(
        outcome=Outcome(status=Status.INCONCLUSIVE, method=METHOD, detail=detail),
        k_feasible=low,
        k_infeasible=high,
    )


def largest_feasible_gain(
    delta_expr: Any,
    domain: tuple[float, float],
    *,
    kappa_max: float = 0.0,
    rtol: float = 1e-7,
    k_max: float = 1e6,
) -> GainCertificate:
    """Bracket the largest gain with :math:`\\max|u_{eq}| \\le 1` for the family δ(k l̃).

    On a straight path :math:`u_{eq}^{(k)}(\\tilde l) = k\\,u_{eq}^{(1)}(k\\tilde l)`, so for a
    domain containing 0 the worst demand :math:`g(k) = k\\max_{kD}|u^{(1)}_{eq}|` is
    non-decreasing in ``k`` and the feasible gains form an interval ``(0, k*]``.  The fixed
    point :math:`k = 1/\\max_{kD}|u^{(1)}_{eq}|` gives an estimate; certified evaluations on
    either side of it, then bisection, bracket ``k*`` between a certified feasible and a
    certified infeasible gain.
    """
    try:
        worst = _worst_demand(delta_expr, domain, kappa_max)

        def classify(k: float) -> int:
            best = worst(k)
            return 1 if best.upper <= 1.0 else (-1 if best.lower > 1.0 else 0)

        k, g = 1.0, worst(1.0).lower
        previous: tuple[float, float] | None = None
        for _ in range(10):  # secant on g(k) = 1, started by the fixed point k / g(k)
            if not (math.isfinite(g) and g > 0):
                return _inconclusive_gain(f"no finite positive turn demand at k = {k:g}")
            if abs(g - 1.0) <= 1e-9:
                break
            k_next = k / g
            if previous is not None and previous[1] != g:
                k_prev, g_prev = previous
                secant = k - (g - 1.0) * (k - k_prev) / (g - g_prev)
                k_next = secant if secant > 0 else k_next
            k_next = min(max(k_next, 1.0 / k_max), k_max)
            previous, k = (k, g), k_next
            g = worst(k).lower
        low, high = math.nan, math.nan
        step = 1e-7
        while math.isnan(low) or math.isnan(high):
            if step > 1.0:
                return _inconclusive_gain("could not bracket the largest feasible gain", low, high)
            below, above = k * (1 - step), k * (1 + step)
            if math.isnan(low) and classify(below) == 1:
                low = below
            if math.isnan(high) and classify(above) == -1:
                high = above
            step *= 8
    except Unsupported as exc:
        return _inconclusive_gain(str(exc))
    while high - low > rtol * low:
        mid = 0.5 * (low + high)
        c = classify(mid)
        if c == 0:  # within tolerance of 1: the bracket is as good as the certificates
            break
        low, high = (mid, high) if c == 1 else (low, mid)
    return GainCertificate(
        outcome=Outcome(
            status=Status.PROVED,
            method=METHOD + ", fixed-point estimate and bisection on k",
            margin=high - low,
            detail=f"k = {low:.9g} is certified feasible and k = {high:.9g} infeasible on "
            f"[{domain[0]:g}, {domain[1]:g}]; feasible gains form an interval when the domain "
            "contains 0 and the path is straight",
        ),
        k_feasible=low,
        k_infeasible=high,
    )
