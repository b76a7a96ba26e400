r"""Interval evaluation of sympy trees with python-flint ``arb``, by exact endpoints.

:func:`compile_enclosure` turns a trusted sympy expression in one real variable into a function
``F(X: Interval) -> Interval`` such that for every real ``x`` in ``X`` where the expression is
defined, ``f(x)`` lies in ``F(X)`` (the *natural interval extension*).  An :class:`Interval`
holds two exact ``arb`` points ``lo <= hi`` (possibly infinite); every operation computes its
endpoints with ``arb`` balls and keeps the outer endpoint of each ball, so the result is
rigorous, and exact endpoints stay exact (``1 - 0.9*[0, h]`` has upper endpoint exactly 1, so
``acos`` of it is defined; a ball midpoint/radius form would overshoot 1 by rounding).

Where the expression is not defined on all of ``X`` (``log`` of an interval reaching 0,
``acos`` of one leaving [-1, 1], division by an interval with 0 inside, ``DiracDelta`` at its
singularity) the result is :data:`UNDEFINED`, which callers treat as "no information".  A
reciprocal of ``[0, b]`` is ``[1/b, +inf]``: half-infinite intervals carry one-sided bounds of
unbounded derivatives (``d/dx sqrt(x)`` at 0).

Piecewise pieces are enclosed exactly as sets: ``Abs`` by ``[min |x|, max |x|]``, ``sign`` by
the signs present, ``Min``/``Max`` elementwise, ``Heaviside`` (the derivative of
``Max``/``Min``) by ``[0, 1]`` at its jump.  So the enclosure of a piecewise derivative covers
every one-sided derivative, which is what the mean-value form needs.

:class:`RealFunction` bundles an expression with its derivative and evaluates on a box
``[a, b]`` by the natural extension intersected with the mean-value form

.. math:: f([a,b]) \subseteq f(m) + f'([a,b])\,([a,b] - m),\qquad m = (a+b)/2,

valid for a continuous, piecewise differentiable ``f``; it tightens enclosures quadratically.
Precision is a parameter (``flint.ctx.prec``): callers raise it where 53 bits cannot decide.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import reduce
from typing import Any

import flint
import sympy
from flint import arb

__all__ = [
    "Interval",
    "UNDEFINED",
    "compile_enclosure",
    "RealFunction",
    "box",
    "Unsupported",
    "working_precision",
]


class Unsupported(Exception):
    """A sympy node that this evaluator does not know (callers report *inconclusive*)."""


class working_precision:  # noqa: N801 - used as a context manager, like flint's own
    """Context manager setting ``flint.ctx.prec`` (bits) and restoring it on exit."""

    def __init__(self, bits: int) -> None:
        self.bits = bits
        self.saved = 53

    def __enter__(self) -> working_precision:
        self.saved = flint.ctx.prec
        flint.ctx.prec = self.bits
        return self

    def __exit__(self, *exc: object) -> None:
        flint.ctx.prec = self.saved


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
    """An interval from endpoint balls' outer bounds; undefined if anything is NaN."""
    if lo.is_nan() or hi.is_nan() or not bool(lo <= hi):
        return UNDEFINED
    return Interval(lo, hi)


def _add(x: Interval, y: Interval) -> Interval:
    if not (x.defined and y.defined):
        return UNDEFINED
    return _make(_lo(x.lo + y.lo), _hi(x.hi + y.hi))


def _neg(x: Interval) -> Interval:
    return Interval(-x.hi, -x.lo) if x.defined else UNDEFINED


def _times(a: arb, b: arb) -> arb:
    if a.is_zero() or b.is_zero():  # 0 * inf = 0 here: the infinite end is a limit, not a value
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
    sympy.sin: _ball(lambda t: t.sin()),
    sympy.cos: _ball(lambda t: t.cos()),
    sympy.tan: _ball(lambda t: t.tan()),
    sympy.Abs: _abs,
    sympy.sign: _sign,
    sympy.re: lambda x: x,  # every enclosed value is real (a non-real one is UNDEFINED)
    sympy.im: lambda x: Interval(_ZERO, _ZERO) if x.defined else UNDEFINED,
}


def _constant(expr: Any) -> Callable[[], Interval]:
    if expr is sympy.pi:
        return lambda: Interval.of_ball(arb.pi())
    if expr is sympy.E:
        return lambda: Interval.of_ball(_ONE.exp())
    if isinstance(expr, sympy.Integer):
        value = arb(int(expr))
        return lambda: Interval(value, value)
    if isinstance(expr, sympy.Rational):
        p, q = int(expr.p), int(expr.q)
        return lambda: Interval.of_ball(arb(p) / q)
    if isinstance(expr, sympy.Float):
        sign, man, exp, _ = expr._mpf_
        mant = -int(man) if sign else int(man)
        return lambda: Interval.of_ball(arb(mant) * arb(2) ** int(exp))
    raise Unsupported(f"constant {expr!r}")


def compile_enclosure(expr: Any, var: Any) -> Callable[[Any], Interval]:
    """Compile ``expr`` (a sympy tree in the real symbol ``var``) to an interval enclosure.

    The compiled function accepts an :class:`Interval`, a float or an ``arb`` (a ball is taken
    as its hull).  Where a structural argument proves a node non-negative (``Abs``,
    ``Heaviside``, even powers, their sums and products, ...), the node's interval is cut at 0.

    Raises
    ------
    Unsupported
        If the tree contains a node this evaluator cannot enclose.
    """
    fn = _compile(expr, var)

    def enclosure(x: Any) -> Interval:
        if not isinstance(x, Interval):
            x = Interval.point(x) if not isinstance(x, arb) or x.is_exact() else Interval.of_ball(x)
        return fn(x)

    return enclosure


def _nonnegative(expr: Any) -> bool:
    """A structural proof that ``expr >= 0`` wherever it is defined (``False``: no proof)."""
    if isinstance(expr, sympy.Heaviside | sympy.Abs | sympy.exp | sympy.cosh):
        return True
    if expr.is_number:
        return bool(expr.is_nonnegative)
    if isinstance(expr, sympy.Pow):
        base, exponent = expr.args
        if exponent.is_Integer and int(exponent) % 2 == 0:
            return True
        if exponent.is_Rational and not exponent.is_Integer:
            return True  # real rational powers are taken on a base >= 0 only
        return _nonnegative(base)
    if isinstance(expr, sympy.Mul | sympy.Add):
        return all(_nonnegative(a) for a in expr.args)
    return bool(expr.is_nonnegative)


def _compile(expr: Any, var: Any) -> Enclosure:
    fn = _compile_node(expr, var)
    if expr.is_Atom or expr.is_number or not _nonnegative(expr):
        return fn
    return lambda x: _clip_nonnegative(fn(x))


def _compile_node(expr: Any, var: Any) -> Enclosure:
    # Constants are recomputed at each call, at the precision in force (flint.ctx.prec).
    if expr == var:
        return lambda x: x
    if expr in (sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
        return lambda x: UNDEFINED
    if expr.is_Number or expr in (sympy.pi, sympy.E):
        const = _constant(expr)
        return lambda x: const()
    args = [_compile(a, var) for a in expr.args]
    if isinstance(expr, sympy.Add):
        return lambda x: reduce(_add, (f(x) for f in args))
    if isinstance(expr, sympy.Mul):
        return lambda x: reduce(_mul, (f(x) for f in args))
    if isinstance(expr, sympy.Pow):
        base, exponent = expr.args
        b_fn = args[0]
        if exponent.has(var):
            e_fn, log_b = args[1], _compile(sympy.log(base), var)
            exp_fn = _UNARY[sympy.exp]
            return lambda x: exp_fn(_mul(e_fn(x), log_b(x)))
        if exponent.is_Integer:
            n = int(exponent)
            return lambda x: _int_pow(b_fn(x), n)
        if exponent == sympy.Rational(1, 2):

            def sqrt(x: Interval) -> Interval:
                b = b_fn(x)
                if not b.defined or not b.lo >= 0 or not b.hi.is_finite():
                    return UNDEFINED
                return _make(_lo(b.lo.sqrt()), _hi(b.hi.sqrt()))

            return sqrt
        if exponent.is_Rational:
            return lambda x: _rational_power(b_fn(x), exponent)
        e_fn = args[1]

        def real_power(x: Interval) -> Interval:
            e = e_fn(x)
            if e.is_finite() and e.lo == e.hi:
                return _real_power(b_fn(x), e.lo)
            return _UNARY[sympy.exp](_mul(e, _log(b_fn(x))))  # irrational exponent, base > 0

        return real_power
    if isinstance(expr, sympy.Min | sympy.Max):
        pick = _min if isinstance(expr, sympy.Min) else _max

        def extremum(x: Interval) -> Interval:
            values = [f(x) for f in args]
            if not all(v.defined for v in values):
                return UNDEFINED
            return Interval(pick([v.lo for v in values]), pick([v.hi for v in values]))

        return extremum
    if isinstance(expr, sympy.Heaviside):
        a0 = args[0]
        if len(expr.args) > 1:
            h0 = args[1]
            return lambda x: _heaviside(a0(x), h0(x))
        half = Interval.of_ball(_ONE / 2)
        return lambda x: _heaviside(a0(x), half)
    if isinstance(expr, sympy.DiracDelta):
        a0 = args[0]
        return lambda x: _dirac(a0(x))
    if isinstance(expr, sympy.atan2):
        y_fn, x_fn = args
        return lambda x: _atan2(y_fn(x), x_fn(x))
    for kind, unary in _UNARY.items():
        if isinstance(expr, kind) and len(args) == 1:
            return _apply(unary, args[0])
    raise Unsupported(f"{type(expr).__name__} in {sympy.sstr(expr)[:60]}")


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


def _apply(unary: Callable[[Interval], Interval], inner: Enclosure) -> Enclosure:
    return lambda x: unary(inner(x))


@dataclass(frozen=True)
class RealFunction:
    """A real function of one variable with its (piecewise) derivative, for certification.

    Attributes
    ----------
    expr : sympy.Expr
        The function.
    var : sympy.Symbol
        Its variable.
    slope_expr : sympy.Expr or None
        ``d expr / d var`` (``None`` when it cannot be enclosed; the natural extension is used).
    """

    expr: Any
    var: Any
    slope_expr: Any = None
    _f: Callable[[Any], Interval] = field(repr=False, compare=False, default=None)  # type: ignore[assignment]
    _df: Callable[[Any], Interval] | None = field(repr=False, compare=False, default=None)

    @classmethod
    def build(cls, expr: Any, var: Any, *, mean_value: bool = True) -> RealFunction:
        """Compile ``expr`` and, if possible, its derivative (raises :class:`Unsupported`)."""
        f = compile_enclosure(expr, var)
        slope, df = None, None
        if mean_value:
            try:
                slope = sympy.diff(expr, var)
                df = compile_enclosure(slope, var)
            except Unsupported:
                slope, df = None, None
        return cls(expr=expr, var=var, slope_expr=slope, _f=f, _df=df)

    def point(self, x: float) -> Interval:
        """An enclosure of ``f(x)`` at the exact binary number ``x``."""
        return self._f(Interval.point(x))

    def enclose(self, lo: float, hi: float) -> Interval:
        """An enclosure of ``f`` over ``[lo, hi]``: natural extension ∩ mean-value form."""
        X = box(lo, hi)
        natural = self._f(X)
        if self._df is None or lo == hi or not natural.is_finite():
            return natural
        slope = self._df(X)
        if not slope.is_finite():
            return natural
        m = 0.5 * (lo + hi)
        centre = self._f(Interval.point(m))
        if not centre.is_finite():
            return natural
        offset = Interval(_lo(arb(lo) - m), _hi(arb(hi) - m))
        mean_value = _add(centre, _mul(slope, offset))
        if not mean_value.is_finite():
            return natural
        lo_end = _max([natural.lo, mean_value.lo])
        hi_end = _min([natural.hi, mean_value.hi])
        return Interval(lo_end, hi_end) if lo_end <= hi_end else natural
