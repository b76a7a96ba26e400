r"""Interval arithmetic with exact ``arb`` endpoints: the primitives of :mod:`.interval`.

An :class:`Interval` holds two exact ``arb`` points ``lo <= hi`` (possibly infinite), or is
:data:`UNDEFINED`.  It is a set of *real numbers*: an infinite endpoint is an open end (a
limit, never a value), so ``[1, +inf]`` means :math:`[1, \infty)`, and an interval with no real
number in it (``[+inf, +inf]``, the "value" of ``0**(-1/2)``) does not exist: it is
:data:`UNDEFINED`.  That is what makes ``0 * [1, +inf] = [0, 0]`` sound, and what keeps a pole
from becoming a bound.  Every operation computes its endpoints with ``arb`` balls and keeps the
outer bound of each ball, so results are rigorous and exact endpoints stay exact.
The elementary functions are in :mod:`.functions`.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import reduce
from typing import Any

from flint import arb

__all__ = [
    "Interval", "UNDEFINED", "box", "add", "mul", "int_pow", "abs_interval", "make_interval",
    "lower_of", "upper_of", "min_of", "max_of",
]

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
        return mul(self, other if isinstance(other, Interval) else Interval.point(other))

    def __repr__(self) -> str:
        if not self.defined:
            return "Interval(undefined)"
        return f"Interval([{float(self.lo)!r}, {float(self.hi)!r}])"


UNDEFINED = Interval(arb.nan(), arb.nan(), defined=False)

Enclosure = Callable[[Interval], Interval]


def box(lo: float, hi: float) -> Interval:
    """The interval ``[lo, hi]`` (floats are exact binary numbers)."""
    return Interval(arb(lo), arb(hi))


def lower_of(ball: arb) -> arb:
    """The lower end of a ball (an exact ``arb`` point)."""
    return ball.lower()


def upper_of(ball: arb) -> arb:
    """The upper end of a ball (an exact ``arb`` point)."""
    return ball.upper()


def min_of(values: list[arb]) -> arb:
    """The least of exact points."""
    return reduce(lambda a, b: a if a <= b else b, values)


def max_of(values: list[arb]) -> arb:
    """The greatest of exact points."""
    return reduce(lambda a, b: a if a >= b else b, values)


def make_interval(lo: arb, hi: arb) -> Interval:
    """An interval from endpoint balls' outer bounds; undefined if anything is NaN, or if no
    real number lies in it (``lo = +inf`` or ``hi = -inf``: a pole, not a value)."""
    if lo.is_nan() or hi.is_nan() or not lo <= hi:
        return UNDEFINED
    if lo == _INF or hi == _NINF:
        return UNDEFINED
    return Interval(lo, hi)


def add(x: Interval, y: Interval) -> Interval:
    """``x + y``, rounded outward (:func:`make_interval` of the sums' outer ends, inlined)."""
    if not (x.defined and y.defined):
        return UNDEFINED
    lo, hi = (x.lo + y.lo).lower(), (x.hi + y.hi).upper()
    if lo.is_nan() or hi.is_nan() or not lo <= hi or lo == _INF or hi == _NINF:
        return UNDEFINED
    return Interval(lo, hi)


def _neg(x: Interval) -> Interval:
    return Interval(-x.hi, -x.lo) if x.defined else UNDEFINED


def _hull_of(corners: tuple[arb, ...]) -> Interval:
    """The interval from the least lower and the greatest upper end of product balls, as
    :func:`make_interval` makes it (undefined with a NaN ball)."""
    if any(c.is_nan() for c in corners):
        return UNDEFINED
    lo, hi = corners[0].lower(), corners[0].upper()
    for c in corners[1:]:
        a, b = c.lower(), c.upper()
        if not lo <= a:
            lo = a
        if not hi >= b:
            hi = b
    return make_interval(lo, hi)


# The hull of finite corner balls, unrolled (the hot path of the certificates): none of
# make_interval's checks can fail (every lower end is below every ball's upper end, and no end
# is infinite), and a ball *certainly* above the least lower end found so far has no lower end
# below it (its end is rounded down to the precision, at which that end is a number), so its
# end is not computed; likewise for the upper ends.  The hull is the same interval as
# _hull_of's (equal ends are equal numbers, whichever ball gave them).


def _least(lo: arb, c: arb) -> arb:
    """The lesser of ``lo`` and ``c``'s lower end (not computed when ``c`` is certainly above)."""
    if not c >= lo:
        end = c.lower()
        if not lo <= end:
            return end
    return lo


def _greatest(hi: arb, c: arb) -> arb:
    """The greater of ``hi`` and ``c``'s upper end (not computed when ``c`` is certainly below)."""
    if not c <= hi:
        end = c.upper()
        if not hi >= end:
            return end
    return hi


def _hull2(c0: arb, c1: arb) -> Interval:
    if not (c0.is_finite() and c1.is_finite()):
        return _hull_of((c0, c1))
    return Interval(_least(c0.lower(), c1), _greatest(c1.upper(), c0))


def _hull4(c0: arb, c1: arb, c2: arb, c3: arb) -> Interval:
    if not (c0.is_finite() and c1.is_finite() and c2.is_finite() and c3.is_finite()):
        return _hull_of((c0, c1, c2, c3))
    lo = _least(_least(_least(c0.lower(), c1), c2), c3)
    hi = _greatest(_greatest(_greatest(c3.upper(), c0), c1), c2)
    return Interval(lo, hi)


def mul(x: Interval, y: Interval) -> Interval:
    """``x * y`` from the corner products, rounded outward (``0 * inf = 0``).

    A degenerate factor (``lo == hi``, a point such as a constant) has two distinct corners;
    the other two would be the same balls again (arb is deterministic), so they are not
    recomputed: the hull is the same.
    """
    if not (x.defined and y.defined):
        return UNDEFINED
    # 0 * inf = 0 here: an infinite end is an open limit, never a member of the interval, so
    # every product of real members with the exact 0 is 0.  (A point "value" inf cannot reach
    # this line: an interval with no real member is UNDEFINED, see ``make_interval``.)
    xl, xh, yl, yh = x.lo, x.hi, y.lo, y.hi
    if xl == xh:
        if xl == _ZERO:
            return Interval(_ZERO, _ZERO)
        return _hull2(_ZERO if yl == _ZERO else xl * yl, _ZERO if yh == _ZERO else xl * yh)
    if yl == yh:
        if yl == _ZERO:
            return Interval(_ZERO, _ZERO)
        return _hull2(_ZERO if xl == _ZERO else xl * yl, _ZERO if xh == _ZERO else xh * yl)
    zxl, zxh, zyl, zyh = xl == _ZERO, xh == _ZERO, yl == _ZERO, yh == _ZERO
    return _hull4(_ZERO if zxl or zyl else xl * yl, _ZERO if zxl or zyh else xl * yh,
                  _ZERO if zxh or zyl else xh * yl, _ZERO if zxh or zyh else xh * yh)


def _recip(x: Interval) -> Interval:
    if not x.defined:
        return UNDEFINED
    if x.lo > 0 or x.hi < 0:
        return make_interval(lower_of(_ONE / x.hi), upper_of(_ONE / x.lo))
    if x.lo.is_zero() and x.hi > 0:
        return make_interval(lower_of(_ONE / x.hi), _INF)
    if x.hi.is_zero() and x.lo < 0:
        return make_interval(_NINF, upper_of(_ONE / x.lo))
    return UNDEFINED


def abs_interval(x: Interval) -> Interval:
    """``|x|``."""
    if not x.defined:
        return UNDEFINED
    if x.lo >= 0:
        return x
    if x.hi <= 0:
        return _neg(x)
    return Interval(_ZERO, max_of([-x.lo, x.hi]))


def int_pow(x: Interval, n: int) -> Interval:
    """``x**n`` for an integer ``n`` (a negative one through the reciprocal)."""
    if n == 0:
        return Interval(_ONE, _ONE) if x.defined else UNDEFINED
    if n < 0:
        return _recip(int_pow(x, -n))
    base = abs_interval(x) if n % 2 == 0 else x
    if not base.is_finite():
        return UNDEFINED
    return make_interval(lower_of(base.lo**n), upper_of(base.hi**n))
