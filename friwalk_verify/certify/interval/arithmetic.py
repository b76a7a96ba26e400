r"""Interval arithmetic with exact ``arb`` endpoints: the primitives of :mod:`.interval`.

An :class:`Interval` holds two exact ``arb`` points ``lo <= hi`` (possibly infinite), or is
:data:`UNDEFINED`.  It is a set of *real numbers*: an infinite endpoint is an open end (a
limit, never a value), so ``[1, +inf]`` means :math:`[1, \infty)`, and an interval with no real
number in it (``[+inf, +inf]``, the "value" of ``0**(-1/2)``) does not exist: it is
:data:`UNDEFINED`.  That is what makes ``0 * [1, +inf] = [0, 0]`` sound, and what keeps a pole
from becoming a bound.  Every operation computes its endpoints with ``arb`` balls and keeps the
outer bound of each ball, so results are rigorous and exact endpoints stay exact.  Monotone
functions are applied to the endpoints; ``sin``, ``cos`` and ``tan`` go through the ball hull.
Functions evaluated outside their domain give :data:`UNDEFINED`.  The names starting with an
underscore are private to :mod:`friwalk_verify.certify`.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import reduce
from typing import Any

import sympy
from flint import arb

__all__ = ["Interval", "UNDEFINED", "box"]

_ZERO = arb(0)
_ONE = arb(1)
_INF = arb.pos_inf()
_NINF = arb.neg_inf()


class Interval:
    """A closed real interval ``[lo, hi]`` with exact ``arb`` endpoints (or undefined).

    Comparisons with a number are *certain* statements about every point: ``X > 0`` means
    ``lo > 0``; ``X >= 0`` means ``lo >= 0``.
    """

    __slots__ = ("lo", "hi", "defined")

    def __init__(self, lo: arb, hi: arb, defined: bool = True) -> None:
        self.lo = lo
        self.hi = hi
        self.defined = defined

    @classmethod
    def of_ball(cls, ball: arb) -> Interval:
        """The interval hull of an ``arb`` ball (undefined for a non-finite ball)."""
        if not ball.is_finite():
            return UNDEFINED
        return cls(ball.lower(), ball.upper())

    @classmethod
    def point(cls, x: Any) -> Interval:
        """The degenerate interval of an exact number (a float or an exact ``arb``)."""
        value = arb(x)
        if not value.is_exact():
            return cls.of_ball(value)
        return cls(value, value)

    def is_finite(self) -> bool:
        """Defined, with finite endpoints."""
        return self.defined and self.lo.is_finite() and self.hi.is_finite()

    def is_zero(self) -> bool:
        """Exactly the point 0."""
        return self.defined and self.lo.is_zero() and self.hi.is_zero()

    def contains(self, other: Any) -> bool:
        """``other`` (a number or an interval) lies inside."""
        if not self.defined:
            return False
        o = other if isinstance(other, Interval) else Interval.point(other)
        return o.defined and bool(self.lo <= o.lo) and bool(o.hi <= self.hi)

    def overlaps(self, other: Interval) -> bool:
        """The two intervals share a point (undefined ones overlap everything)."""
        if not (self.defined and other.defined):
            return True
        return bool(self.lo <= other.hi) and bool(other.lo <= self.hi)

    def lower(self) -> arb:
        """The lower endpoint (exact)."""
        return self.lo

    def upper(self) -> arb:
        """The upper endpoint (exact)."""
        return self.hi

    def mid(self) -> arb:
        """A point inside (the midpoint of finite endpoints)."""
        if not self.is_finite():
            return arb.nan()
        return ((self.lo + self.hi) / 2).mid()

    def _cmp(self, other: Any) -> arb:
        return other if isinstance(other, arb) else arb(other)

    def __gt__(self, other: Any) -> bool:
        return self.defined and bool(self.lo > self._cmp(other))

    def __ge__(self, other: Any) -> bool:
        return self.defined and bool(self.lo >= self._cmp(other))

    def __lt__(self, other: Any) -> bool:
        return self.defined and bool(self.hi < self._cmp(other))

    def __le__(self, other: Any) -> bool:
        return self.defined and bool(self.hi <= self._cmp(other))

    def __mul__(self, other: Any) -> Interval:
        return _mul(self, other if isinstance(other, Interval) else Interval.point(other))

    def __repr__(self) -> str:
        if not self.defined:
            return "Interval(undefined)"
        return f"Interval([{float(self.lo)!r}, {float(self.hi)!r}])"


UNDEFINED = Interval(arb.nan(), arb.nan(), defined=False)

Enclosure = Callable[[Interval], Interval]


def box(lo: float, hi: float) -> Interval:
    """The interval ``[lo, hi]`` (floats are exact binary numbers)."""
    return Interval(arb(lo), arb(hi))


def _lo(ball: arb) -> arb:
    return ball.lower()


def _hi(ball: arb) -> arb:
    return ball.upper()


def _min(values: list[arb]) -> arb:
    return reduce(lambda a, b: a if a <= b else b, values)


def _max(values: list[arb]) -> arb:
    return reduce(lambda a, b: a if a >= b else b, values)


def _make(lo: arb, hi: arb) -> Interval:
    """An interval from endpoint balls' outer bounds; undefined if anything is NaN, or if no
    real number lies in it (``lo = +inf`` or ``hi = -inf``: a pole, not a value)."""
    if lo.is_nan() or hi.is_nan() or not bool(lo <= hi):
        return UNDEFINED
    if bool(lo == _INF) or bool(hi == _NINF):
        return UNDEFINED
    return Interval(lo, hi)


def _add(x: Interval, y: Interval) -> Interval:
    if not (x.defined and y.defined):
        return UNDEFINED
    return _make(_lo(x.lo + y.lo), _hi(x.hi + y.hi))


def _neg(x: Interval) -> Interval:
    return Interval(-x.hi, -x.lo) if x.defined else UNDEFINED


def _times(a: arb, b: arb) -> arb:
    # 0 * inf = 0 here: an infinite end is an open limit, never a member of the interval, so
    # every product of real members with the exact 0 is 0.  (A point "value" inf cannot reach
    # this line: an interval with no real member is UNDEFINED, see ``_make``.)
    if a.is_zero() or b.is_zero():
        return _ZERO
    return a * b


def _mul(x: Interval, y: Interval) -> Interval:
    if not (x.defined and y.defined):
        return UNDEFINED
    corners = [_times(a, b) for a in (x.lo, x.hi) for b in (y.lo, y.hi)]
    if any(c.is_nan() for c in corners):
        return UNDEFINED
    return _make(_min([_lo(c) for c in corners]), _max([_hi(c) for c in corners]))


def _recip(x: Interval) -> Interval:
    if not x.defined:
        return UNDEFINED
    if x.lo > 0 or x.hi < 0:
        return _make(_lo(_ONE / x.hi), _hi(_ONE / x.lo))
    if x.lo.is_zero() and x.hi > 0:
        return _make(_lo(_ONE / x.hi), _INF)
    if x.hi.is_zero() and x.lo < 0:
        return _make(_NINF, _hi(_ONE / x.lo))
    return UNDEFINED


def _abs(x: Interval) -> Interval:
    if not x.defined:
        return UNDEFINED
    if x.lo >= 0:
        return x
    if x.hi <= 0:
        return _neg(x)
    return Interval(_ZERO, _max([-x.lo, x.hi]))


def _int_pow(x: Interval, n: int) -> Interval:
    if n == 0:
        return Interval(_ONE, _ONE) if x.defined else UNDEFINED
    if n < 0:
        return _recip(_int_pow(x, -n))
    base = _abs(x) if n % 2 == 0 else x
    if not base.is_finite():
        return UNDEFINED
    return _make(_lo(base.lo**n), _hi(base.hi**n))


def _monotone(f: Callable[[arb], arb], increasing: bool = True) -> Callable[[Interval], Interval]:
    def apply(x: Interval) -> Interval:
        if not x.is_finite():
            return UNDEFINED
        try:
            a, b = f(x.lo), f(x.hi)
        except (ValueError, ArithmeticError):  # pragma: no cover - flint returns NaN instead
            return UNDEFINED
        if not (a.is_finite() and b.is_finite()):
            return UNDEFINED
        return _make(_lo(a), _hi(b)) if increasing else _make(_lo(b), _hi(a))

    return apply


def _ball(f: Callable[[arb], arb]) -> Callable[[Interval], Interval]:
    """Non-monotone functions (sin, cos, tan): evaluate on the ball hull of the interval."""

    def apply(x: Interval) -> Interval:
        if not x.is_finite():
            return UNDEFINED
        return Interval.of_ball(f(arb.union(x.lo, x.hi)))

    return apply


def _in_domain(lo: arb | None, hi: arb | None, *, open_ends: bool = False):
    def check(x: Interval) -> bool:
        if not x.is_finite():
            return False
        ok_lo = lo is None or (x.lo > lo if open_ends else x.lo >= lo)
        ok_hi = hi is None or (x.hi < hi if open_ends else x.hi <= hi)
        return bool(ok_lo) and bool(ok_hi)

    return check


def _restricted(
    f: Callable[[Interval], Interval], inside: Callable[[Interval], bool]
) -> Callable[[Interval], Interval]:
    return lambda x: f(x) if inside(x) else UNDEFINED


def _log(x: Interval) -> Interval:
    if not x.is_finite() or not x.lo > 0:
        return UNDEFINED
    return _make(_lo(x.lo.log()), _hi(x.hi.log()))


def _sech(x: Interval) -> Interval:
    a = _abs(x)
    if not a.is_finite():
        return UNDEFINED
    return _make(_lo(a.hi.sech()), _hi(a.lo.sech()))


def _cosh(x: Interval) -> Interval:
    a = _abs(x)
    if not a.is_finite():
        return UNDEFINED
    return _make(_lo(a.lo.cosh()), _hi(a.hi.cosh()))


def _real_power(x: Interval, e: arb) -> Interval:
    """``x**e`` for a non-integer constant ``e``: real only on ``x >= 0``."""
    if not x.defined or not x.lo >= 0:
        return UNDEFINED

    def power(t: arb) -> arb:
        if t.is_zero():
            return _ZERO if e > 0 else _INF
        if not t.is_finite():
            return _INF if e > 0 else _ZERO
        return (e * t.log()).exp()

    a, b = power(x.lo), power(x.hi)
    if a.is_nan() or b.is_nan():
        return UNDEFINED
    if e > 0:
        return _make(_lo(a) if a.is_finite() else a, _hi(b) if b.is_finite() else b)
    if e < 0:
        return _make(_lo(b) if b.is_finite() else b, _hi(a) if a.is_finite() else a)
    return UNDEFINED


def _sign(x: Interval) -> Interval:
    if not x.defined:
        return UNDEFINED
    lo = -1 if x.lo < 0 else (0 if x.lo.is_zero() else 1)
    hi = 1 if x.hi > 0 else (0 if x.hi.is_zero() else -1)
    return Interval(arb(lo), arb(hi))


def _heaviside(x: Interval, at_zero: Interval) -> Interval:
    if not (x.defined and at_zero.defined):
        return UNDEFINED
    if x > 0:
        return Interval(_ONE, _ONE)
    if x < 0:
        return Interval(_ZERO, _ZERO)
    if x.is_zero():
        return at_zero
    lo = _ZERO if x.lo < 0 else at_zero.lo
    hi = _ONE if x.hi > 0 else at_zero.hi
    return Interval(_min([lo, at_zero.lo]), _max([hi, at_zero.hi]))


def _dirac(x: Interval) -> Interval:
    if x.defined and (x > 0 or x < 0):
        return Interval(_ZERO, _ZERO)
    return UNDEFINED


def _atan2(y: Interval, x: Interval) -> Interval:
    if not (x.is_finite() and y.is_finite()):
        return UNDEFINED
    if not (x > 0 or y > 0 or y < 0):  # the branch cut x <= 0, y = 0 (and the origin)
        return UNDEFINED
    return Interval.of_ball(arb.atan2(arb.union(y.lo, y.hi), arb.union(x.lo, x.hi)))


def _clip_nonnegative(x: Interval) -> Interval:
    if not x.defined or x.lo >= 0:
        return x
    if x.hi < 0:  # pragma: no cover - impossible for a provably non-negative node
        return UNDEFINED
    return Interval(_ZERO, x.hi)


_UNARY: dict[type, Callable[[Interval], Interval]] = {
    sympy.tanh: _monotone(lambda t: t.tanh()),
    sympy.atan: _monotone(lambda t: t.atan()),
    sympy.erf: _monotone(lambda t: t.erf()),
    sympy.sinh: _monotone(lambda t: t.sinh()),
    sympy.asinh: _monotone(lambda t: t.asinh()),
    sympy.exp: _monotone(lambda t: t.exp()),
    sympy.log: _log,
    sympy.asin: _restricted(_monotone(lambda t: t.asin()), _in_domain(-_ONE, _ONE)),
    sympy.acos: _restricted(_monotone(lambda t: t.acos(), False), _in_domain(-_ONE, _ONE)),
    sympy.atanh: _restricted(
        _monotone(lambda t: t.atanh()), _in_domain(-_ONE, _ONE, open_ends=True)
    ),
    sympy.cosh: _cosh,
    sympy.sech: _sech,
    sympy.sin: _ball(lambda t: t.sin()),
    sympy.cos: _ball(lambda t: t.cos()),
    sympy.tan: _ball(lambda t: t.tan()),
    sympy.Abs: _abs,
    sympy.sign: _sign,
    sympy.re: lambda x: x,  # every enclosed value is real (a non-real one is UNDEFINED)
    sympy.im: lambda x: Interval(_ZERO, _ZERO) if x.defined else UNDEFINED,
}


def _rational_power(b: Interval, exponent: Any) -> Interval:
    """``b**(p/q)`` for a non-integer rational: monotone on ``b >= 0``, endpoints enclosed."""
    if not b.defined or not b.lo >= 0:
        return UNDEFINED
    p, q = int(exponent.p), int(exponent.q)

    def at(t: arb, outer: Callable[[arb], arb]) -> arb:
        if t.is_zero():
            return _ZERO if p > 0 else _INF
        if not t.is_finite():
            return _INF if p > 0 else _ZERO
        return outer((t.root(q)) ** p) if p > 0 else outer(_ONE / (t.root(q) ** (-p)))

    if p > 0:
        return _make(at(b.lo, _lo), at(b.hi, _hi))
    return _make(at(b.hi, _lo), at(b.lo, _hi))
