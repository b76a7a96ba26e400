r"""The largest feasible gain ``k`` of the family :math:`\delta(k\tilde l)`, certified.

On a straight path :math:`u_{eq}^{(k)}(\tilde l) = k\,u_{eq}^{(1)}(k\tilde l)`: one compiled
turn demand (:class:`~friwalk_verify.certify.theorem.feasibility.TurnDemand`) serves every ``k``.
:func:`largest_feasible_gain` brackets the largest ``k`` with :math:`\max|u_{eq}| \le 1`
between a certified feasible gain and a certified infeasible one; the infeasible one is
confirmed by an independent evaluation at its worst point (:mod:`.counterexample`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy

from friwalk_verify.certify.interval.branch_and_bound import Maximum
from friwalk_verify.certify.interval.counterexample import exact_number
from friwalk_verify.certify.interval.enclosure import Unsupported
from friwalk_verify.certify.theorem.feasibility import METHOD, TurnDemand, turn_demand_functions
from friwalk_verify.outcomes import Outcome, Status

__all__ = ["GainCertificate", "largest_feasible_gain"]

_exact = exact_number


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
    from friwalk_verify.model.symbols import l_symbol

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


def _confirmed_infeasible(delta_expr: Any, kappa_max: float, k: float, x: float) -> bool:
    """Second route: ``|u_eq| > 1`` at ``l = x`` for ``delta(k l)``, by exact evaluation."""
    from friwalk_verify.model.symbols import l_symbol

    if not math.isfinite(x):
        return False
    l = l_symbol()
    exprs = turn_demand_functions(delta_expr.subs(l, _exact(k) * l), kappa_max)
    return TurnDemand(exprs).confirmed_demand(x) is not None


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
    if not _confirmed_infeasible(delta_expr, kappa_max, high, worst(high).argmax):
        return _inconclusive_gain(
            f"k = {high:.9g} is infeasible by intervals, but the independent evaluation at its "
            "worst point does not confirm it; please report this",
            low,
            math.nan,
        )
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
