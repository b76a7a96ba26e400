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

from friwalk_verify.certify.branch_and_bound import abs_max, level_set, maximise
from friwalk_verify.certify.interval import RealFunction, Unsupported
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


def certify_feasibility(
    delta_expr: Any, domain: tuple[float, float], *, kappa_max: float = 0.0
) -> FeasibilityCertificate:
    """Bound :math:`\\max_{\\tilde l \\in \\text{domain}} |u_{eq}(\\tilde l)|` with certificates.

    Raises
    ------
    InvalidArgument
        If ``kappa_max * max|l| >= 1`` on the domain (the path frame is singular there).
    """
    from friwalk_verify.approach_function import l_symbol

    lo, hi = domain
    if kappa_max < 0 or not math.isfinite(kappa_max):
        raise InvalidArgument("curvature", kappa_max, "a finite non-negative curvature bound")
    if kappa_max * max(abs(lo), abs(hi)) >= 1.0:
        raise InvalidArgument(
            "curvature",
            kappa_max,
            f"a normalised curvature with kappa*max|l| < 1 on the domain [{lo:g}, {hi:g}]",
        )
    l = l_symbol()
    try:
        fns = [RealFunction.build(u, l) for u in turn_demand_functions(delta_expr, kappa_max)]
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
    objective = abs_max(fns)
    best = maximise(objective, lo, hi, tol=1e-9)
    levels = level_set(objective, lo, hi, level=1.0, resolution=RESOLUTION)
    if best.upper <= 1.0:
        status, counter = Status.PROVED, None
        detail = f"max |u_eq| <= {best.upper:.9g} <= 1 on the whole domain"
    elif best.lower > 1.0:
        status = Status.REFUTED
        counter = {"l": best.argmax, "turn_demand": best.lower}
        detail = f"|u_eq| = {best.lower:.9g} > 1 at l = {best.argmax:.9g}"
    else:
        status, counter = Status.INCONCLUSIVE, None
        detail = "the maximum is within the certification tolerance of 1"
    if not best.converged:
        detail += f"; branch and bound stopped after {best.boxes} boxes (bound not tight)"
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


def _classify(delta_expr: Any, k: float, domain: tuple[float, float], kappa_max: float) -> int:
    """``+1`` certified feasible at gain ``k``, ``-1`` certified infeasible, ``0`` undecided."""
    from friwalk_verify.approach_function import l_symbol

    l = l_symbol()
    scaled = delta_expr.subs(l, _exact(k) * l)
    fns = [RealFunction.build(u, l) for u in turn_demand_functions(scaled, kappa_max)]
    best = maximise(abs_max(fns), domain[0], domain[1], tol=1e-10)
    if best.upper <= 1.0:
        return 1
    if best.lower > 1.0:
        return -1
    return 0


def largest_feasible_gain(
    delta_expr: Any,
    domain: tuple[float, float],
    *,
    kappa_max: float = 0.0,
    rtol: float = 1e-7,
    k_max: float = 1e6,
) -> GainCertificate:
    """Bisect on ``k > 0`` for the largest gain with :math:`\\max|u_{eq}| \\le 1` for δ(k l̃).

    On a straight path :math:`u_{eq}^{(k)}(\\tilde l) = k\\,u_{eq}^{(1)}(k\\tilde l)`, so for a
    domain containing 0 the worst turn demand :math:`k\\max_{kD}|u^{(1)}_{eq}|` is
    non-decreasing in ``k`` and the feasible gains form an interval ``(0, k*]``: bisection
    brackets ``k*`` between a certified feasible and a certified infeasible gain.
    """
    try:
        first = _classify(delta_expr, 1.0, domain, kappa_max)
    except Unsupported as exc:
        return GainCertificate(
            outcome=Outcome(status=Status.INCONCLUSIVE, method=METHOD, detail=str(exc)),
            k_feasible=math.nan,
            k_infeasible=math.nan,
        )
    low, high = (1.0, math.nan) if first == 1 else (math.nan, 1.0)
    if first == 0:
        return GainCertificate(
            outcome=Outcome(
                status=Status.INCONCLUSIVE,
                method=METHOD,
                detail="max |u_eq| at k = 1 is within the certification tolerance of 1",
            ),
            k_feasible=math.nan,
            k_infeasible=math.nan,
        )
    k = 1.0
    while math.isnan(high) and k < k_max:  # grow until infeasible
        k *= 2.0
        c = _classify(delta_expr, k, domain, kappa_max)
        if c == 1:
            low = k
        elif c == -1:
            high = k
        else:
            high = k
            break
    while math.isnan(low) and k > 1.0 / k_max:  # shrink until feasible
        k /= 2.0
        c = _classify(delta_expr, k, domain, kappa_max)
        if c == 1:
            low = k
        else:
            high = k
    if math.isnan(low) or math.isnan(high):
        return GainCertificate(
            outcome=Outcome(
                status=Status.INCONCLUSIVE,
                method=METHOD,
                detail=f"no {'infeasible' if math.isnan(high) else 'feasible'} gain found in "
                f"[{1 / k_max:g}, {k_max:g}]",
            ),
            k_feasible=low,
            k_infeasible=high,
        )
    undecided = 0
    while high - low > rtol * low:
        mid = 0.5 * (low + high)
        c = _classify(delta_expr, mid, domain, kappa_max)
        if c == 1:
            low = mid
        elif c == -1:
            high = mid
        else:  # within tolerance of 1: stop, the bracket is as good as the certificates
            undecided += 1
            break
    return GainCertificate(
        outcome=Outcome(
            status=Status.PROVED,
            method=METHOD + ", bisection on k",
            margin=high - low,
            detail=f"k = {low:.9g} is certified feasible and k = {high:.9g} infeasible on "
            f"[{domain[0]:g}, {domain[1]:g}]; feasible gains form an interval when the domain "
            "contains 0 and the path is straight",
        ),
        k_feasible=low,
        k_infeasible=high,
    )
