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
estimate and its argmax, and the maximal infeasible sub-intervals
(:func:`~friwalk_verify.certify.theorem.gain.largest_feasible_gain` bisects on the gain ``k`` of the
family :math:`\delta(k\tilde l)`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy

from friwalk_verify.certify.interval.branch_and_bound import Maximum, abs_max, maximise
from friwalk_verify.certify.interval.counterexample import (
    CONFIRMATION,
    PointValue,
    evaluate_at,
    undefined_at,
)
from friwalk_verify.certify.interval.enclosure import RealFunction, Unsupported
from friwalk_verify.certify.interval.level_set import LevelSet, level_set
from friwalk_verify.certify.interval.sides import Side, sides_of
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import Outcome, Status

__all__ = [
    "FeasibilityCertificate",
    "certify_feasibility",
    "turn_demand_functions",
    "TurnDemand",
]

METHOD = "interval arithmetic (python-flint arb), branch and bound with mean-value forms"
#: Width at which the level set stops bisecting a crossing of ``|u_eq| = 1``: the endpoints of
#: the infeasible intervals are within half of it, plus rounding (issue 18: within 1e-8 of the
#: true ones, also at a kink of a Min/Max saturation, where ``u_eq`` jumps).
RESOLUTION = 1e-9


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
        Every sub-interval of the domain found where :math:`|u_{eq}| > 1` (maximal when
        ``intervals_decided``), however narrow; a certified infeasible point ``x`` that no
        resolved interval covers is listed as ``(x, x)``.
    endpoint_tolerance : float
        Each endpoint above is within this distance of the true one.
    intervals_decided : bool
        Every crossing of ``|u_eq| = 1`` was resolved to the tolerance, so
        ``infeasible_intervals`` is the complete list (the JSON's
        ``infeasible_intervals_complete``).
    undecided_intervals : tuple of (float, float)
        Where the level set was not resolved (``u_eq`` may exceed 1 there, or be undefined).
    undefined_at : tuple of float
        Points of the domain where ``u_eq`` is undefined, confirmed by exact evaluation
        (:mod:`.counterexample`); every bound holds wherever ``u_eq`` is defined.
    scope : str
        The set on which the bound is claimed, e.g. ``"[0, 2] \\ {0}"``.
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
    undecided_intervals: tuple[tuple[float, float], ...] = ()
    undefined_at: tuple[float, ...] = ()
    scope: str = ""


class TurnDemand:
    """The worst turn demand ``max_i |u_i|`` compiled side by side (:mod:`.sides`).

    ``l = 0`` itself is evaluated on the original expression; where it is undefined there (an
    unbounded slope, e.g. ``acos(1 - |l|)``), the bound covers ``l != 0`` and the one-sided
    limits.
    """

    def __init__(self, exprs: list[Any]) -> None:
        from friwalk_verify.model.symbols import l_symbol

        l = l_symbol()
        self.exprs = exprs
        self.origin = abs_max([RealFunction.build(u, l, mean_value=False) for u in exprs])
        self.side_objectives: dict[int, Any] = {}
        self._l = l

    def objective(self, side: Side) -> Any:
        if side.sign not in self.side_objectives:
            fns = [
                RealFunction.build(side.regular_expression(u, self._l), side.t) for u in self.exprs
            ]
            self.side_objectives[side.sign] = abs_max(fns)
        return self.side_objectives[side.sign]

    def maximum(self, lo: float, hi: float, *, scale: float = 1.0, tol: float = 1e-9) -> Maximum:
        """Certified ``max |u|`` over ``[scale*lo, scale*hi]``, reported for ``l`` in ``[lo, hi]``
        (``scale`` is the gain ``k`` of the family ``delta(k l)``, whose demand is ``k u(k l)``).
        """
        parts: list[tuple[Maximum, Side | None]] = []
        unevaluated: list[float] = []
        for side in sides_of(lo, hi):
            best = maximise(
                self.objective(side),
                scale * side.t_lo,
                scale * side.t_hi,
                tol=tol / scale,
                open_lo=side.touches_origin,  # t = 0 is a limit; l = 0 is examined below
            )
            parts.append((best, side))
            # t = 0 is the one-sided limit, not a point of this side: l = 0 is examined below
            unevaluated += [side.to_l(t) / scale + 0.0 for t in best.unevaluated if t != 0.0]
        if lo <= 0.0 <= hi:
            low, up = self.origin(0.0, 0.0, 53)
            if math.isfinite(low) and math.isfinite(up):
                parts.append(
                    (Maximum(upper=up, lower=low, argmax=0.0, converged=True, boxes=1), None)
                )
            else:  # no value at l = 0 itself (0/0, an unbounded slope): never a bound
                unevaluated.append(0.0)
        upper = max(p.upper for p, _ in parts)
        best, where = max(parts, key=lambda item: item[0].lower)
        arg = (best.argmax if where is None else where.to_l(best.argmax) / scale) + 0.0  # no -0
        return Maximum(
            upper=math.nextafter(upper * scale, math.inf) if scale != 1.0 else upper,
            lower=math.nextafter(best.lower * scale, -math.inf) if scale != 1.0 else best.lower,
            argmax=arg,
            converged=all(p.converged for p, _ in parts),
            boxes=sum(p.boxes for p, _ in parts),
            unevaluated=tuple(sorted(set(unevaluated))),
        )

    def undefined_points(self, points: tuple[float, ...]) -> tuple[float, ...]:
        """The ``points`` where some ``u`` is certainly undefined (exact evaluation)."""
        return tuple(x for x in points if any(undefined_at(u, self._l, x) for u in self.exprs))

    def confirmed_demand(self, x: float) -> PointValue | None:
        """The worst ``|u(x)|``, evaluated independently, if it certainly exceeds 1."""
        for u in self.exprs:
            for sign in (1, -1):
                excess = evaluate_at(sign * u - 1, self._l, x)
                if excess.sign == 1:
                    return evaluate_at(sign * u, self._l, x)
        return None

    def infeasible(self, lo: float, hi: float) -> LevelSet:
        """Maximal sub-intervals of ``[lo, hi]`` where ``|u| > 1``."""
        pieces: list[tuple[float, float]] = []
        undecided: list[tuple[float, float]] = []
        tolerance, decided, boxes = 0.0, True, 0
        for side in sides_of(lo, hi):
            objective = self.objective(side)
            levels = level_set(objective, side.t_lo, side.t_hi, level=1.0, resolution=RESOLUTION)
            pieces += [side.l_interval(a, b) for a, b in levels.intervals]
            tolerance = max(tolerance, levels.tolerance)
            boxes += levels.boxes
            for a, b in levels.undecided:  # narrower than the resolution: look closer, once
                finer = level_set(
                    objective, a, b, level=1.0, resolution=(b - a) * 1e-6, max_boxes=5_000
                )
                boxes += finer.boxes
                pieces += [side.l_interval(u, v) for u, v in finer.intervals]
                # an undecided run at the edge of [a, b] is a crossing whose endpoint was
                # put at the edge, so the tolerance is the whole run's width there
                tolerance = max(tolerance, 2 * finer.tolerance)
                undecided += [side.l_interval(u, v) for u, v in finer.undecided]
                decided = decided and finer.decided
        pieces.sort()
        merged: list[tuple[float, float]] = []
        for a, b in pieces:
            if merged and a <= merged[-1][1]:
                merged[-1] = (merged[-1][0], max(b, merged[-1][1]))
            else:
                merged.append((a, b))
        return LevelSet(
            intervals=tuple(merged),
            tolerance=tolerance,
            decided=decided,
            boxes=boxes,
            undecided=tuple(sorted(undecided)),
        )


def _cover_point(intervals: tuple[tuple[float, float], ...], complete: bool, x: float,
                 near: float) -> tuple[tuple[tuple[float, float], ...], bool]:
    """The intervals with the certified infeasible point ``x`` covered (never dropped).

    Within ``near`` of an interval (the point beyond an endpoint by less than the endpoints'
    uncertainty, e.g. the supremum of a jump at a kink, found by the maximiser on the other
    side of the level set's endpoint) that interval is extended to ``x``; farther, ``x`` is
    listed as ``(x, x)`` and the list is incomplete (the level set missed a stretch).
    """
    if any(a <= x <= b for a, b in intervals):
        return intervals, complete
    gaps = [max(a - x, x - b) for a, b in intervals]
    if gaps and min(gaps) <= near:
        i = gaps.index(min(gaps))
        a, b = intervals[i]
        return intervals[:i] + ((min(a, x), max(b, x)),) + intervals[i + 1:], complete
    return tuple(sorted((*intervals, (x, x)))), False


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
    undefined = demand.undefined_points(best.unevaluated)
    scope = f"l in [{lo:g}, {hi:g}]" + (
        " \\ {" + ", ".join(f"{x:.9g}" for x in undefined) + "}" if undefined else ""
    )
    where = f"on {scope}" + (
        " (u_eq is undefined at l = " + ", ".join(f"{x:.9g}" for x in undefined) + ")"
        if undefined
        else ""
    )
    intervals, complete = levels.intervals, levels.decided
    counter = None
    if best.upper <= 1.0:
        status = Status.PROVED
        detail = f"max |u_eq| <= {best.upper:.9g} <= 1 {where}"
    elif best.lower > 1.0 and (confirmed := demand.confirmed_demand(best.argmax)) is not None:
        status = Status.REFUTED
        counter = {
            "l": best.argmax,
            "turn_demand": abs(confirmed.value or math.nan),
            "confirmed": f"|u_eq| = {confirmed.text.lstrip('-')} by {CONFIRMATION}",
        }
        detail = f"|u_eq| = {best.lower:.9g} > 1 at l = {best.argmax:.9g}"
        intervals, complete = _cover_point(intervals, complete, best.argmax,
                                           max(2 * levels.tolerance, RESOLUTION))
    else:
        status = Status.INCONCLUSIVE
        if best.lower > 1.0:
            detail = (
                f"internal disagreement: intervals give |u_eq| >= {best.lower:.9g} > 1 at l = "
                f"{best.argmax:.9g}, which the independent evaluation does not confirm; "
                "please report this"
            )
        elif math.isfinite(best.upper):
            detail = "the maximum is within the certification tolerance of 1"
        else:
            detail = "no finite enclosure of u_eq somewhere on the domain"
        if undefined:
            detail += "; u_eq is undefined at l = " + ", ".join(f"{x:.9g}" for x in undefined)
    if not best.converged:
        detail += f"; branch and bound stopped after {best.boxes} boxes (bound not tight)"
    if not complete:
        detail += "; the list of infeasible intervals is incomplete" + (
            " (undecided near "
            + ", ".join(f"[{a:.12g}, {b:.12g}]" for a, b in levels.undecided[:3])
            + ")"
            if levels.undecided
            else ""
        )
    outcome = Outcome(
        status=status,
        method=METHOD,
        margin=1.0 - best.upper,
        counterexample=counter,
        detail=detail,
        scope=scope if status is Status.PROVED else "",
    )
    return FeasibilityCertificate(
        outcome=outcome,
        bound=best.upper,
        maximum=best.lower,
        argmax=best.argmax,
        infeasible_intervals=intervals,
        endpoint_tolerance=levels.tolerance,
        intervals_decided=complete,
        undecided_intervals=levels.undecided,
        undefined_at=undefined,
        scope=scope,
        kappa_max=kappa_max,
    )
