"""The fast paths of the interval core give the very intervals of the plain formulas.

The closed-loop certificate spends its time in ``mul`` and ``add`` of
:mod:`friwalk_verify.certify.interval.arithmetic`, the monotone functions and the compiled
trees, so these skip work that cannot change a result: the repeated corners of a point factor,
the checks of :func:`make_interval` on finite ends, the outer end of a corner ball that lies
certainly inside the hull found so far, constants evaluated again at the same
precision, the box-free terms of an arc's time step.  Second route: the plain formulas (the
four corner products, ``min``/``max`` of their outer ends, ``make_interval``; a fresh
compilation), on a seeded set of intervals with zeros, points, infinities and huge and tiny
ends, at three precisions.  Identical means the same exact ``arb`` endpoints: the certificates'
work counts and verdicts depend on the last bit.
"""

from __future__ import annotations

import math
import random
from functools import reduce

import pytest
import sympy
from flint import arb

from friwalk_verify.certify.closed_loop import arcs
from friwalk_verify.certify.interval import arithmetic as ar
from friwalk_verify.certify.interval.enclosure import (
    RealFunction,
    compile_enclosure,
    working_precision,
)
from friwalk_verify.certify.interval.functions import UNARY
from friwalk_verify.certify.interval.sides import sides_of
from friwalk_verify.model.symbols import l_symbol

L = l_symbol()
PRECISIONS = (20, 53, 106)
_SPECIAL = (0.0, 1.0, -1.0, 0.5, 3.0, 1 / 3, -2 / 7, 1e-300, -1e300, float("inf"), float("-inf"))


def _reference_make(lo: arb, hi: arb) -> ar.Interval:
    if lo.is_nan() or hi.is_nan() or not bool(lo <= hi):
        return ar.UNDEFINED
    if bool(lo == arb.pos_inf()) or bool(hi == arb.neg_inf()):
        return ar.UNDEFINED
    return ar.Interval(lo, hi)


def _reference_mul(x: ar.Interval, y: ar.Interval) -> ar.Interval:
    if not (x.defined and y.defined):
        return ar.UNDEFINED
    corners = [arb(0) if a.is_zero() or b.is_zero() else a * b
               for a in (x.lo, x.hi) for b in (y.lo, y.hi)]
    if any(c.is_nan() for c in corners):
        return ar.UNDEFINED
    return _reference_make(reduce(lambda a, b: a if a <= b else b, [c.lower() for c in corners]),
                           reduce(lambda a, b: a if a >= b else b, [c.upper() for c in corners]))


def _reference_add(x: ar.Interval, y: ar.Interval) -> ar.Interval:
    if not (x.defined and y.defined):
        return ar.UNDEFINED
    return _reference_make((x.lo + y.lo).lower(), (x.hi + y.hi).upper())


def _same(a: ar.Interval, b: ar.Interval) -> bool:
    if a.defined != b.defined:
        return False
    return not a.defined or (bool(a.lo == b.lo) and bool(a.hi == b.hi))


def _intervals(n: int, seed: int) -> list[ar.Interval]:
    rng = random.Random(seed)

    def end() -> float:
        if rng.random() < 0.3:
            return rng.choice(_SPECIAL)
        return rng.uniform(-10.0, 10.0) * 10.0 ** rng.randint(-20, 20)

    out = [ar.UNDEFINED, ar.Interval.point(0.0), ar.Interval.point(2.0)]
    for _ in range(n):
        a, b = sorted((end(), end()))
        shape = rng.random()
        if shape < 0.2:  # a point
            b = a
        elif shape < 0.35 and math.isfinite(a):  # one ulp wide: corner balls that overlap
            b = math.nextafter(a, math.inf)
        out.append(ar.make_interval(arb(a), arb(b)))
    return out


@pytest.mark.parametrize("prec", PRECISIONS)
def test_mul_and_add_give_the_intervals_of_the_corner_formula(prec: int) -> None:
    boxes = _intervals(400, seed=prec)
    rng = random.Random(7)
    points = 0
    with working_precision(prec):
        for _ in range(4000):
            x, y = rng.choice(boxes), rng.choice(boxes)
            points += x.defined and bool(x.lo == x.hi)
            assert _same(ar.mul(x, y), _reference_mul(x, y)), (x, y)
            assert _same(ar.add(x, y), _reference_add(x, y)), (x, y)
    assert points > 400  # the two-corner path of a point factor was exercised


@pytest.mark.parametrize("prec", PRECISIONS)
@pytest.mark.parametrize("name", ["tanh", "atan", "erf", "acos", "asin"])
def test_monotone_functions_give_the_intervals_of_make_interval(name: str, prec: int) -> None:
    fn = UNARY[getattr(sympy, name)]
    method = getattr(arb, name)
    increasing = name != "acos"
    domain = name in ("acos", "asin")
    with working_precision(prec):
        for x in _intervals(300, seed=3):
            got = fn(x)
            if not x.is_finite() or (domain and not (x >= -1 and x <= 1)):
                assert not got.defined, x
                continue
            a, b = method(x.lo), method(x.hi)
            if not (a.is_finite() and b.is_finite()):
                assert not got.defined, x
                continue
            want = (_reference_make(a.lower(), b.upper()) if increasing
                    else _reference_make(b.lower(), a.upper()))
            assert _same(got, want), (name, x, got, want)


@pytest.mark.parametrize("text",
                         ["pi/3 + sqrt(2)*l", "exp(1)*pi*tanh(2*l)/7", "2*atan(3*l) - pi/5"])
def test_constant_subtrees_are_enclosed_at_the_precision_in_force(text: str) -> None:
    expr = sympy.sympify(text, locals={"l": L})
    warm = compile_enclosure(expr, L)
    x = ar.box(0.25, 0.75)
    with working_precision(200):
        fine = warm(x)
    with working_precision(53):
        again = warm(x)
        fresh = compile_enclosure(expr, L)(x)
    assert _same(again, fresh)
    # the 200-bit constants were not reused at 53 bits: the enclosures differ
    assert not _same(fine, again)


def test_the_time_terms_of_an_arc_step_are_those_of_a_fresh_evaluation() -> None:
    l0, th0 = ar.box(0.5, 0.625), ar.box(-1.0, -0.75)
    for prec in (53, 30, 53, 106):
        with working_precision(prec):
            cached = arcs.step_state(l0, th0, -1, 0.2, 0.4)
            t = ar.box(0.2, 0.4)
            ut = ar.mul(ar.Interval.point(-1.0), t)
            half = ar.mul(ar.Interval.point(0.5), ut)
            sin = UNARY[sympy.sin]
            l = ar.add(l0, ar.mul(ar.Interval.point(-2.0),
                                  ar.mul(sin(ar.add(th0, half)), sin(half))))
            assert _same(cached[0], l) and _same(cached[1], ar.add(th0, ut)), prec


def test_built_functions_are_shared_only_between_equal_trees() -> None:
    a = RealFunction.build(sympy.Float(2.0) * sympy.tanh(L), L)
    b = RealFunction.build(2 * sympy.tanh(L), L)
    assert RealFunction.build(2 * sympy.tanh(L), L) is b
    assert a is not b and a.expr != b.expr  # a Float and an Integer are different trees
    # a side's regular form is memoised: the same tree as the computation it stands for
    side = sides_of(-1.0, 1.0)[1]
    g = L / sympy.sqrt(L**2 + L**4)
    regular = side.regular_expression(g, L)
    assert regular == side._regular_expression(g, L)
    assert regular != side.expression(g, L)  # the simplified form (the plain one is 0/0 at 0)


@pytest.mark.parametrize("kind", [sympy.Min, sympy.Max])
def test_a_two_argument_extremum_gives_the_interval_of_min_of_and_max_of(kind) -> None:
    f, g = sympy.tanh(3 * L) - sympy.Rational(1, 3), sympy.sin(L) / 2
    pick = ar.min_of if kind is sympy.Min else ar.max_of
    assert isinstance(kind(f, g), kind) and len(kind(f, g).args) == 2
    both = compile_enclosure(kind(f, g), L)
    parts = compile_enclosure(f, L), compile_enclosure(g, L)
    rng = random.Random(5)
    for _ in range(300):
        a = rng.uniform(-2.0, 2.0)
        x = ar.box(a, a + rng.choice([0.0, 1e-9, 0.01, 0.5, 3.0]))
        values = [p(x) for p in parts]
        want = ar.Interval(pick([v.lo for v in values]), pick([v.hi for v in values]))
        assert _same(both(x), want), x
