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
from functools import lru_cache, reduce
from typing import Any

import flint
import sympy
from flint import arb

from friwalk_verify.certify.interval.arithmetic import (
    UNDEFINED,
    Enclosure,
    Interval,
    add,
    box,
    int_pow,
    lower_of,
    make_interval,
    max_of,
    min_of,
    mul,
    upper_of,
)
from friwalk_verify.certify.interval.functions import (
    UNARY,
    atan2,
    clip_nonnegative,
    dirac,
    heaviside,
    log,
    rational_power,
    real_exponent_power,
)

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


def _constant(expr: Any) -> Callable[[], Interval]:
    if expr is sympy.pi:
        return lambda: Interval.of_ball(arb.pi())
    if expr is sympy.E:
        return lambda: Interval.of_ball(arb(1).exp())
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
    if isinstance(expr, sympy.Heaviside | sympy.Abs | sympy.exp | sympy.cosh | sympy.sech):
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
    if not (expr.is_Atom or expr.is_number or not _nonnegative(expr)):
        inner = fn
        fn = lambda x: clip_nonnegative(inner(x))  # noqa: E731
    return fn if expr.has(var) else _per_precision(fn)


def _per_precision(fn: Enclosure) -> Enclosure:
    """A constant subtree's enclosure, computed once per precision (``flint.ctx.prec``): it
    depends on nothing else, so the cached interval is the one a fresh evaluation gives."""
    cache: dict[int, Interval] = {}

    def constant(x: Interval) -> Interval:
        prec = flint.ctx.prec
        value = cache.get(prec)
        if value is None:
            value = cache[prec] = fn(x)
        return value

    return constant


def _fold(op: Callable[[Interval, Interval], Interval], args: list[Enclosure],
          constants: int) -> Enclosure:
    """``reduce(op, (f(x) for f in args))``, left to right as written; the leading
    ``constants`` arguments (free of the variable) are combined once per precision, which is
    the same left-to-right reduction."""
    if constants >= 2:
        head = args[:constants]
        args = [_per_precision(lambda x: reduce(op, (f(x) for f in head))), *args[constants:]]
    if len(args) == 1:
        return args[0]
    if len(args) == 2:
        f0, f1 = args
        return lambda x: op(f0(x), f1(x))
    return lambda x: reduce(op, (f(x) for f in args))


def _compile_node(expr: Any, var: Any) -> Enclosure:
    # Constants are evaluated at the precision in force (flint.ctx.prec), once per precision
    # (_per_precision in _compile).
    if expr == var:
        return lambda x: x
    if expr in (sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
        return lambda x: UNDEFINED
    if expr.is_Number or expr in (sympy.pi, sympy.E):
        const = _constant(expr)
        return lambda x: const()
    args = [_compile(a, var) for a in expr.args]
    if isinstance(expr, sympy.Add | sympy.Mul):
        constants = next((i for i, a in enumerate(expr.args) if a.has(var)), len(expr.args))
        return _fold(add if isinstance(expr, sympy.Add) else mul, args, constants)
    if isinstance(expr, sympy.Pow):
        base, exponent = expr.args
        b_fn = args[0]
        if exponent.has(var):
            e_fn, log_b = args[1], _compile(sympy.log(base), var)
            exp_fn = UNARY[sympy.exp]
            return lambda x: exp_fn(mul(e_fn(x), log_b(x)))
        if exponent.is_Integer:
            n = int(exponent)
            return lambda x: int_pow(b_fn(x), n)
        if exponent == sympy.Rational(1, 2):

            def sqrt(x: Interval) -> Interval:
                b = b_fn(x)
                if not b.defined or not b.lo >= 0 or not b.hi.is_finite():
                    return UNDEFINED
                return make_interval(lower_of(b.lo.sqrt()), upper_of(b.hi.sqrt()))

            return sqrt
        if exponent.is_Rational:
            return lambda x: rational_power(b_fn(x), exponent)
        e_fn = args[1]

        def real_power(x: Interval) -> Interval:
            e = e_fn(x)
            if e.is_finite() and e.lo == e.hi:
                return real_exponent_power(b_fn(x), e.lo)
            return UNARY[sympy.exp](mul(e, log(b_fn(x))))  # irrational exponent, base > 0

        return real_power
    if isinstance(expr, sympy.Min | sympy.Max):
        pick = min_of if isinstance(expr, sympy.Min) else max_of

        def extremum(x: Interval) -> Interval:
            values = [f(x) for f in args]
            if not all(v.defined for v in values):
                return UNDEFINED
            return Interval(pick([v.lo for v in values]), pick([v.hi for v in values]))

        if len(args) != 2:
            return extremum
        f0, f1 = args
        smaller = isinstance(expr, sympy.Min)

        def extremum2(x: Interval) -> Interval:  # two arguments, min_of / max_of inlined
            a, b = f0(x), f1(x)
            if not (a.defined and b.defined):
                return UNDEFINED
            if smaller:
                return Interval(a.lo if a.lo <= b.lo else b.lo, a.hi if a.hi <= b.hi else b.hi)
            return Interval(a.lo if a.lo >= b.lo else b.lo, a.hi if a.hi >= b.hi else b.hi)

        return extremum2
    if isinstance(expr, sympy.Heaviside):
        a0 = args[0]
        if len(expr.args) > 1:
            h0 = args[1]
            return lambda x: heaviside(a0(x), h0(x))
        half = Interval.of_ball(arb(1) / 2)
        return lambda x: heaviside(a0(x), half)
    if isinstance(expr, sympy.DiracDelta):
        a0 = args[0]
        return lambda x: dirac(a0(x))
    if isinstance(expr, sympy.atan2):
        y_fn, x_fn = args
        return lambda x: atan2(y_fn(x), x_fn(x))
    for kind, unary in UNARY.items():
        if isinstance(expr, kind) and len(args) == 1:
            return _apply(unary, args[0])
    raise Unsupported(f"{type(expr).__name__} in {sympy.sstr(expr)[:60]}")


def without_cancellation(expr: Any) -> Any:
    """``expr`` with every ``1 - tanh(w)**2`` rewritten as ``sech(w)**2`` (an identity)."""
    if not expr.has(sympy.tanh):
        return expr
    w = sympy.Wild("w")
    # factor_terms turns a - a*tanh(w)**2 into a*(1 - tanh(w)**2) (an identity).
    return sympy.factor_terms(expr).replace(1 - sympy.tanh(w) ** 2, sympy.sech(w) ** 2)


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
        """Compile ``expr`` and, if possible, its derivative (raises :class:`Unsupported`).

        The identity ``1 - tanh(w)**2 = sech(w)**2`` is applied first: it avoids the
        cancellation that makes ``1 - tanh(1000)**2`` undecidable at any practical precision.
        Memoised on the (structurally equal) sympy tree: the certificates rebuild the same
        functions many times, and a built function is pure (its enclosures depend only on the
        box and the precision in force).
        """
        return _built(expr, var, mean_value)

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
        offset = Interval(lower_of(arb(lo) - m), upper_of(arb(hi) - m))
        mean_value = add(centre, mul(slope, offset))
        if not mean_value.is_finite():
            return natural
        # max_of / min_of of the two ends, inlined (the first of equal ends is kept)
        lo_end = natural.lo if natural.lo >= mean_value.lo else mean_value.lo
        hi_end = natural.hi if natural.hi <= mean_value.hi else mean_value.hi
        return Interval(lo_end, hi_end) if lo_end <= hi_end else natural


@lru_cache(maxsize=512)
def _built(expr: Any, var: Any, mean_value: bool) -> RealFunction:
    """:meth:`RealFunction.build`, computed once per tree (an ``Unsupported`` is not kept)."""
    expr = without_cancellation(expr)
    f = compile_enclosure(expr, var)
    slope, df = None, None
    if mean_value:
        try:
            slope = sympy.diff(expr, var)
            df = compile_enclosure(slope, var)
        except Unsupported:
            slope, df = None, None
    return RealFunction(expr=expr, var=var, slope_expr=slope, _f=f, _df=df)
