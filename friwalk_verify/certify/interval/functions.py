r"""Elementary functions of intervals (:class:`~.arithmetic.Interval`), and :data:`UNARY`,
the table the expression compiler (:mod:`.enclosure`) and the closed-loop arcs apply.

Monotone functions are applied to the endpoints; ``sin``, ``cos`` and ``tan`` go through the
ball hull.  Functions evaluated outside their domain give :data:`~.arithmetic.UNDEFINED`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import sympy
from flint import arb

from friwalk_verify.certify.interval.arithmetic import (
    UNDEFINED,
    Interval,
    abs_interval,
    lower_of,
    make_interval,
    max_of,
    min_of,
    upper_of,
)

__all__ = [
    "UNARY", "log", "atan2", "dirac", "heaviside", "clip_nonnegative", "rational_power",
    "real_exponent_power",
]

_ZERO = arb(0)
_ONE = arb(1)
_INF = arb.pos_inf()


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
        # make_interval of finite ends, inlined: only the order can fail
        lo, hi = (a.lower(), b.upper()) if increasing else (b.lower(), a.upper())
        return Interval(lo, hi) if lo <= hi else UNDEFINED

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


def log(x: Interval) -> Interval:
    """``log x`` on ``x > 0`` (else undefined)."""
    if not x.is_finite() or not x.lo > 0:
        return UNDEFINED
    return make_interval(lower_of(x.lo.log()), upper_of(x.hi.log()))


def _sech(x: Interval) -> Interval:
    a = abs_interval(x)
    if not a.is_finite():
        return UNDEFINED
    return make_interval(lower_of(a.hi.sech()), upper_of(a.lo.sech()))


def _cosh(x: Interval) -> Interval:
    a = abs_interval(x)
    if not a.is_finite():
        return UNDEFINED
    return make_interval(lower_of(a.lo.cosh()), upper_of(a.hi.cosh()))


def real_exponent_power(x: Interval, e: arb) -> Interval:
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
        return make_interval(lower_of(a) if a.is_finite() else a,
                             upper_of(b) if b.is_finite() else b)
    if e < 0:
        return make_interval(lower_of(b) if b.is_finite() else b,
                             upper_of(a) if a.is_finite() else a)
    return UNDEFINED


def _sign(x: Interval) -> Interval:
    if not x.defined:
        return UNDEFINED
    lo = -1 if x.lo < 0 else (0 if x.lo.is_zero() else 1)
    hi = 1 if x.hi > 0 else (0 if x.hi.is_zero() else -1)
    return Interval(arb(lo), arb(hi))


def heaviside(x: Interval, at_zero: Interval) -> Interval:
    """The step ``H(x)``, with the value ``at_zero`` at 0."""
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
    return Interval(min_of([lo, at_zero.lo]), max_of([hi, at_zero.hi]))


def dirac(x: Interval) -> Interval:
    """``DiracDelta(x)``: 0 away from 0, undefined where ``x`` may be 0."""
    if x.defined and (x > 0 or x < 0):
        return Interval(_ZERO, _ZERO)
    return UNDEFINED


def atan2(y: Interval, x: Interval) -> Interval:
    """``atan2(y, x)`` off the branch cut ``x <= 0, y = 0`` (else undefined)."""
    if not (x.is_finite() and y.is_finite()):
        return UNDEFINED
    if not (x > 0 or y > 0 or y < 0):  # the branch cut x <= 0, y = 0 (and the origin)
        return UNDEFINED
    return Interval.of_ball(arb.atan2(arb.union(y.lo, y.hi), arb.union(x.lo, x.hi)))


def clip_nonnegative(x: Interval) -> Interval:
    """``x`` cut to ``[0, inf)`` (for a node known to be non-negative)."""
    if not x.defined or x.lo >= 0:
        return x
    if x.hi < 0:  # pragma: no cover - impossible for a provably non-negative node
        return UNDEFINED
    return Interval(_ZERO, x.hi)


UNARY: dict[type, Callable[[Interval], Interval]] = {
    sympy.tanh: _monotone(lambda t: t.tanh()),
    sympy.atan: _monotone(lambda t: t.atan()),
    sympy.erf: _monotone(lambda t: t.erf()),
    sympy.sinh: _monotone(lambda t: t.sinh()),
    sympy.asinh: _monotone(lambda t: t.asinh()),
    sympy.exp: _monotone(lambda t: t.exp()),
    sympy.log: log,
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
    sympy.Abs: abs_interval,
    sympy.sign: _sign,
    sympy.re: lambda x: x,  # every enclosed value is real (a non-real one is UNDEFINED)
    sympy.im: lambda x: Interval(_ZERO, _ZERO) if x.defined else UNDEFINED,
}


def rational_power(b: Interval, exponent: Any) -> Interval:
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
        return make_interval(at(b.lo, lower_of), at(b.hi, upper_of))
    return make_interval(at(b.hi, lower_of), at(b.lo, upper_of))
