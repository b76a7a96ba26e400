r"""Interval enclosures of the closed-loop arcs up to their first hit of a switching surface.

Off the approach manifold the path-following law turns at the limit, ``u = -sign(e)`` with the
wrapped heading error :math:`e = \operatorname{wrap}(\tilde\theta + \delta(\tilde l))`, and on a
straight path the motion is a closed-form circle (paper, eq. ``kin``;
:mod:`friwalk_verify.model.kinematics`)

.. math::

    \tilde\theta(\tau) = \tilde\theta_0 + u\tau,\qquad
    \tilde l(\tau) = \tilde l_0 + 2u\,\sin\!\bigl(\tilde\theta_0 + u\tau/2\bigr)\sin(u\tau/2),

(the second form of :math:`\tilde l_0 - (\cos\tilde\theta(\tau) - \cos\tilde\theta_0)/u` names
:math:`\tilde\theta_0` once, which keeps the enclosures tight).  Along the arc the *continuous*
error :math:`c(\tau) = \tilde\theta(\tau) + \delta(\tilde l(\tau))` is followed; the switching
surfaces are the manifold :math:`c \in 2\pi\mathbb Z` and the anti-manifold
:math:`c \in \pi + 2\pi\mathbb Z`.

:func:`first_landing` encloses a whole box of starts at once, over time steps
:math:`[k\,\Delta\tau, (k+1)\Delta\tau]`, with python-flint ``arb`` endpoints (outward rounding):
the first hit of the manifold lies in the union of the steps whose enclosure of :math:`c`
contains 0, before the first step where every start is certainly past it.  A possible crossing
of the anti-manifold is excluded by the sign of :math:`c' = u + \delta'(\tilde l)\sin\tilde\theta`
on that step (at an upward crossing :math:`c' \ge 0` would be needed), or the box is left
undecided.  Every statement is about every start of the box: the result is a certificate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import flint
import sympy
from flint import arb

from friwalk_verify.certify.interval.arithmetic import add, mul
from friwalk_verify.certify.interval.branch_and_bound import down, up
from friwalk_verify.certify.interval.enclosure import Interval, RealFunction, Unsupported, box
from friwalk_verify.certify.interval.functions import UNARY

__all__ = ["ArcFunctions", "Landing", "first_landing", "step_state", "second_derivative"]

_SIN = UNARY[sympy.sin]
_PI_LO = down(Interval.of_ball(arb.pi()))
_PI_HI = up(Interval.of_ball(arb.pi()))


@dataclass(frozen=True)
class ArcFunctions:
    """Enclosures of ``delta`` and ``delta'`` used along the arcs.

    Attributes
    ----------
    delta, slope : RealFunction
        :math:`\\delta(\\tilde l)` and :math:`\\delta'(\\tilde l)` with interval evaluation.
    """

    delta: RealFunction
    slope: RealFunction
    curvature: RealFunction | None

    @classmethod
    def build(cls, expr: object, var: object) -> ArcFunctions:
        """Compile δ, δ' and δ'' (raises ``Unsupported`` when δ or δ' is not enclosable)."""
        slope = sympy.diff(expr, var)
        try:
            second = RealFunction.build(sympy.diff(slope, var), var)
        except Unsupported:
            second = None
        return cls(delta=RealFunction.build(expr, var), slope=RealFunction.build(slope, var),
                   curvature=second)


@dataclass(frozen=True, kw_only=True)
class Landing:
    """Where a box of starts first meets a switching surface.

    Attributes
    ----------
    l_lo, l_hi : float
        Certified hull of the hit points :math:`\\tilde l`.
    time : float
        Certified upper bound of the time :math:`\\tau` of the first hit.
    surface : str
        ``"manifold"`` (:math:`\\tilde\\theta = -\\delta`) or ``"anti"`` (the anti-manifold
        :math:`\\tilde\\theta = \\pi - \\delta`, crossed transversally: the law turns the other
        way).
    """

    l_lo: float
    l_hi: float
    time: float
    surface: str = "manifold"
    #: For a ``"manifold"`` landing: the hull of :math:`\tilde l` where some of the starts may
    #: have crossed the anti-manifold first (those turn the other way from there; the landing
    #: covers the others), or ``None``.
    anti: tuple[float, float] | None = None


def _hull(x: Interval) -> tuple[float, float]:
    return down(x), up(x)


@lru_cache(maxsize=1 << 14)
def _time_terms(u: int, t_a: float, t_b: float, prec: int) -> tuple[Interval, Interval, Interval]:
    """``(u t, u t / 2, sin(u t / 2))`` for ``t`` in ``[t_a, t_b]`` at ``prec`` bits: the
    terms of :func:`step_state` that do not depend on the box, shared by every box stepped on
    the same time grid (``prec`` is in the key: the result is the one a fresh evaluation at
    the precision in force gives)."""
    ut = mul(Interval.point(float(u)), box(t_a, t_b))
    half = mul(Interval.point(0.5), ut)
    return ut, half, _SIN(half)


def step_state(
    l0: Interval, th0: Interval, u: int, t_a: float, t_b: float
) -> tuple[Interval, Interval]:
    """Enclosures of ``(l(tau), theta(tau))`` for all starts in the box and ``tau`` in
    ``[t_a, t_b]``."""
    ut, half, sin_half = _time_terms(u, t_a, t_b, flint.ctx.prec)
    theta = add(th0, ut)
    l = add(l0, mul(Interval.point(2.0 * u), mul(_SIN(add(th0, half)), sin_half)))
    return l, theta


def second_derivative(
    fns: ArcFunctions, l_lo: float, l_hi: float, theta: Interval, slope: Interval, u: int
) -> tuple[float, float]:
    """Enclosure of
    :math:`c'' = \\delta''(\\tilde l)\\sin^2\\tilde\\theta + u\\delta'\\cos\\tilde\\theta`."""
    if fns.curvature is None:
        return -math.inf, math.inf
    second = fns.curvature.enclose(l_lo, l_hi)
    sin = _SIN(theta)
    cos = UNARY[sympy.cos](theta)
    value = add(mul(second, mul(sin, sin)), mul(Interval.point(float(u)), mul(slope, cos)))
    lo, hi = _hull(value)
    return (lo, hi) if math.isfinite(lo) and math.isfinite(hi) else (-math.inf, math.inf)


def first_landing(
    fns: ArcFunctions,
    l_box: tuple[float, float],
    theta_box: tuple[float, float],
    u: int,
    *,
    region: tuple[float, float],
    step: float = 0.2,
    horizon: float = 2.0 * math.pi + 0.5,
    leaving_manifold: bool = False,
    tangent: bool = False,
    graze: bool = True,
) -> Landing | None:
    """First hit of the manifold by the arcs ``u`` from every start of a box, or ``None``.

    Parameters
    ----------
    fns : ArcFunctions
        Enclosures of δ and δ'.
    l_box, theta_box : (float, float)
        The starts :math:`[\\tilde l_a, \\tilde l_b] \\times [\\tilde\\theta_a, \\tilde\\theta_b]`,
        with θ̃ shifted so that :math:`c = \\tilde\\theta + \\delta(\\tilde l)` is in
        :math:`(0, \\pi]` for ``u = -1`` and :math:`[-\\pi, 0)` for ``u = +1`` (a superset of
        starts is allowed: every statement covers the whole box).
    u : {-1, +1}
        The turn demand of the arc.
    region : (float, float)
        The arcs must stay in this range of :math:`\\tilde l` (else ``None``).
    step, horizon : float
        Time step of the enclosure and the longest arc considered.
    leaving_manifold : bool
        The starts lie on the manifold (``c = 0``) and the arc leaves it; the first step must
        certify :math:`c' \\ne 0` with the sign of ``u``'s side (else ``None``).
    tangent : bool
        With ``leaving_manifold``: the arc leaves where sliding ends (:math:`c'(0) = 0` at the
        exit point, where :math:`|u_{eq}| = 1`), so only the sign of
        :math:`c'' = \\delta''\\sin^2\\tilde\\theta + u\\,\\delta'\\cos\\tilde\\theta` is used.
        Without it, the sign of :math:`c'` is tried first, then that of :math:`c''` (valid
        after a transversal crossing, where :math:`c'(0) = u - u_{eq}` has the sign of ``u``'s
        side by the crossing cell's certificate).

    Returns
    -------
    Landing or None
        ``None`` when the box cannot be decided: an enclosure left the region or was not finite,
        an anti-manifold crossing could not be excluded, or no hit within the horizon.
        Memoised on the arguments and the precision in force (the enclosures depend on
        nothing else): a box met again, in this certificate or a later one for the same δ,
        is not enclosed again.  The callers count the work budget, so the count is the same.
    """
    return _first_landing(fns, tuple(l_box), tuple(theta_box), u, tuple(region), step, horizon,
                          leaving_manifold, tangent, graze, flint.ctx.prec)


@lru_cache(maxsize=1 << 15)
def _first_landing(
    fns: ArcFunctions, l_box: tuple[float, float], theta_box: tuple[float, float], u: int,
    region: tuple[float, float], step: float, horizon: float, leaving_manifold: bool,
    tangent: bool, graze: bool, prec: int,
) -> Landing | None:
    l0, th0 = box(*l_box), box(*theta_box)
    landing: list[float] | None = None
    anti: list[float] | None = None
    maybe: list[float] | None = None  # where some (not all) starts may cross c = +-pi
    t_start = 0.0
    if leaving_manifold:
        t_start = 0.0 if tangent else _departure_window(fns, l0, th0, u, step, False)
        if t_start <= 0.0:  # second order: valid at an exit point and where c'(0) has u's sign
            t_start = _departure_window(fns, l0, th0, u, step, True)
        if t_start <= 0.0:
            return None
    queue = [(t_start + k * step, t_start + (k + 1) * step)
             for k in range(int(math.ceil((horizon - t_start) / step)))]
    queue.reverse()
    # refining time below the spread of the box itself tightens nothing
    finest = max(step / 128, 0.5 * ((l_box[1] - l_box[0]) + (theta_box[1] - theta_box[0])))
    while queue:
        t_a, t_b = queue.pop()
        l, theta = step_state(l0, th0, u, t_a, t_b)
        l_lo, l_hi = _hull(l)
        if not (math.isfinite(l_lo) and math.isfinite(l_hi)):
            return None
        if l_lo < region[0] or l_hi > region[1]:
            return None
        d = fns.delta.enclose(l_lo, l_hi)
        if not d.is_finite():
            return None
        c_lo, c_hi = _hull(add(theta, d))
        # toward the manifold: u = -1 means c decreases to 0 from above
        past = c_hi < 0.0 if u < 0 else c_lo > 0.0
        touches = c_lo <= 0.0 <= c_hi
        near_anti = c_hi >= _PI_LO if u < 0 else c_lo <= -_PI_LO
        if (touches or near_anti) and t_b - t_a > finest:  # refine in time first
            mid = 0.5 * (t_a + t_b)
            queue.append((mid, t_b))
            queue.append((t_a, mid))
            continue
        beyond = c_lo > _PI_HI if u < 0 else c_hi < -_PI_HI  # certainly across the anti-manifold
        if beyond:  # every start crossed c = +-pi first (transversally, c' towards it)
            if landing is not None:
                return None
            if anti is None or maybe is not None:
                if maybe is None:
                    return None
                lo_, hi_ = (maybe[0], maybe[1]) if anti is None else (
                    min(maybe[0], anti[0]), max(maybe[1], anti[1]))
                return Landing(l_lo=lo_, l_hi=hi_, time=t_b, surface="anti")
            return Landing(l_lo=anti[0], l_hi=anti[1], time=t_b, surface="anti")
        if near_anti:
            r_lo, r_hi = _rate(fns, l_lo, l_hi, theta, u)
            away = r_hi < 0.0 if u < 0 else r_lo > 0.0  # c moves in the arc's own direction
            if not away:
                towards = r_lo > 0.0 if u < 0 else r_hi < 0.0
                if touches:
                    return None
                if towards and landing is None and maybe is None:
                    anti = [l_lo, l_hi] if anti is None else [
                        min(anti[0], l_lo), max(anti[1], l_hi)]
                    continue
                if not graze:
                    return None
                # some starts of the box may reach c = +-pi here (a graze near |u_eq| = 1, or
                # after others landed): those turn the other way from the anti-manifold at an
                # l of this step; the others go on along the same arc, which stays enclosed
                maybe = [l_lo, l_hi] if maybe is None else [
                    min(maybe[0], l_lo), max(maybe[1], l_hi)]
                if anti is not None:
                    maybe = [min(maybe[0], anti[0]), max(maybe[1], anti[1])]
                    anti = None
                continue
        if anti is not None:  # a crossing of c = +-pi started: it must complete first
            if not graze:
                return None
            maybe = anti if maybe is None else [min(maybe[0], anti[0]), max(maybe[1], anti[1])]
            anti = None
        if past:
            if landing is None:
                return None  # pragma: no cover - a hit is always seen before it is passed
            return Landing(l_lo=landing[0], l_hi=landing[1], time=t_b,
                           anti=None if maybe is None else (maybe[0], maybe[1]))
        if touches:
            landing = [l_lo, l_hi] if landing is None else [
                min(landing[0], l_lo), max(landing[1], l_hi)]
    return None


def _rate(fns: ArcFunctions, l_lo: float, l_hi: float, theta: Interval, u: int
          ) -> tuple[float, float]:
    """Enclosure of :math:`c' = u + \\delta'(\\tilde l)\\sin\\tilde\\theta`."""
    dd = fns.slope.enclose(l_lo, l_hi)
    lo, hi = _hull(add(Interval.point(float(u)), mul(dd, _SIN(theta))))
    return (lo, hi) if math.isfinite(lo) and math.isfinite(hi) else (-math.inf, math.inf)


def _departure_window(
    fns: ArcFunctions, l0: Interval, th0: Interval, u: int, step: float, tangent: bool
) -> float:
    """The longest ``T`` (doubling from ``step/8``) such that ``c`` certainly stays on the side
    of ``u`` (``c < 0`` for ``u = +1``) on ``(0, T]`` after leaving the manifold; 0 if none.

    Transversal departure: the sign of :math:`c'` over all states of ``[0, T]``.  Tangent
    departure (an exit point of sliding, :math:`c'(0) = 0`): the sign of :math:`c''`.
    """
    best, t = 0.0, step / 256
    while t <= 4.0:
        l, theta = step_state(l0, th0, u, 0.0, t)
        l_lo, l_hi = _hull(l)
        if not (math.isfinite(l_lo) and math.isfinite(l_hi)):
            break
        if tangent:
            slope = fns.slope.enclose(l_lo, l_hi)
            r_lo, r_hi = second_derivative(fns, l_lo, l_hi, theta, slope, u)
        else:
            r_lo, r_hi = _rate(fns, l_lo, l_hi, theta, u)
        if not (r_hi < 0.0 if u > 0 else r_lo > 0.0):
            break
        best, t = t, 2 * t
    return best
