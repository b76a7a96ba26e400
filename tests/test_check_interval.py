"""Soundness of the interval evaluator: every enclosure contains the true values.

Second route: mpmath at 40 digits at points of the box (the enclosure must contain them), for
random expressions built from the admitted functions, including the piecewise ones.
"""

from __future__ import annotations

import mpmath
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from friwalk_verify.certify.interval.enclosure import Interval, RealFunction, box, compile_enclosure
from friwalk_verify.model.symbols import l_symbol

L = l_symbol()

_LEAVES = st.one_of(
    st.just(L),
    st.integers(-3, 3).map(sympy.Integer),
    st.sampled_from([sympy.Rational(1, 3), sympy.Rational(-7, 10), sympy.pi / 4]),
)


def _extend(children: st.SearchStrategy) -> st.SearchStrategy:
    unary = st.tuples(
        st.sampled_from(
            [sympy.tanh, sympy.atan, sympy.sin, sympy.cos, sympy.Abs, sympy.sign, sympy.sinh]
        ),
        children,
    ).map(lambda t: t[0](t[1]))
    bounded = children.map(lambda c: sympy.exp(sympy.tanh(c)))
    root = children.map(lambda c: sympy.sqrt(sympy.Abs(c)))
    arc = children.map(lambda c: sympy.acos(sympy.tanh(c) / 2))
    ops = st.tuples(children, children, st.sampled_from(["+", "-", "*"])).map(
        lambda t: {"+": t[0] + t[1], "-": t[0] - t[1], "*": t[0] * t[1]}[t[2]]
    )
    power = st.tuples(children, st.integers(2, 3)).map(lambda t: t[0] ** t[1])
    extremum = st.tuples(st.sampled_from([sympy.Min, sympy.Max]), children, children).map(
        lambda t: t[0](t[1], t[2])
    )
    return st.one_of(unary, bounded, root, arc, ops, power, extremum)


EXPRESSIONS = _extend(_extend(st.recursive(_LEAVES, _extend, max_leaves=4)))  # >= 2 levels


def _true_value(expr: sympy.Expr, x: float) -> float | None:
    with mpmath.workdps(40):
        value = complex(expr.subs(L, sympy.Float(x, 40)).evalf(40))
    if value.imag != 0 or value.real != value.real:
        return None
    return value.real


def _contains(enclosure: Interval, value: float) -> bool:
    slack = 1e-25 * (1 + abs(value))
    return float(enclosure.lo) - slack <= value <= float(enclosure.hi) + slack


@settings(max_examples=120)
@given(
    EXPRESSIONS,
    st.floats(-4, 4),
    st.floats(1e-6, 3),
    st.lists(st.floats(0, 1), min_size=3, max_size=3),
)
def test_enclosures_contain_the_true_values(expr, lo, width, fractions) -> None:
    hi = lo + width
    natural = compile_enclosure(expr, L)(box(lo, hi))
    fn = RealFunction.build(expr, L)
    combined = fn.enclose(lo, hi)
    for fraction in [0.0, 1.0, *fractions]:
        x = lo + fraction * (hi - lo)
        value = _true_value(expr, x)
        if value is None:
            continue
        if natural.defined:
            assert _contains(natural, value), (expr, x, value, natural)
        if combined.defined:
            assert _contains(combined, value), (expr, x, value, combined)
        point = fn.point(x)
        if point.defined:
            assert _contains(point, value), (expr, x, value, point)


@pytest.mark.parametrize(
    "expr",
    [
        sympy.Abs(L - 1),
        sympy.cos(L),
        sympy.sin(3 * L),
        sympy.Min(L, 1 - L),
        sympy.Max(L**2, sympy.Rational(1, 2)),
        (L - sympy.Rational(1, 2)) ** 2,
        sympy.tanh(L) * L,
        sympy.acos(L / 3),
        sympy.sign(L - sympy.Rational(1, 3)),
    ],
)
def test_known_enclosures_on_straddling_boxes(expr) -> None:
    fn = RealFunction.build(expr, L)
    for lo, hi in [(-1.0, 2.0), (0.0, 1.0), (-0.25, 0.75)]:
        enclosure = fn.enclose(lo, hi)
        for i in range(41):
            x = lo + (hi - lo) * i / 40
            assert _contains(enclosure, _true_value(expr, x)), (expr, lo, hi, x)


def test_exact_endpoints_keep_domain_boundaries_exact() -> None:
    # 1 - 0.9*|l| on [0, h] has upper end exactly 1, so acos of it is defined (a ball would
    # overshoot 1 by rounding) and its lower end is exactly 0.
    expr = sympy.acos(1 - sympy.Rational(9, 10) * sympy.Abs(L))
    enclosure = compile_enclosure(expr, L)(box(0.0, 0.125))
    assert enclosure.defined and enclosure.lo.is_zero()
    # d/dl sqrt(l) at 0 is unbounded: a half-infinite interval, not "undefined".
    slope = compile_enclosure(sympy.diff(sympy.sqrt(L), L), L)(box(0.0, 0.25))
    assert slope.defined and float(slope.lo) == pytest.approx(1.0) and not slope.hi.is_finite()
    # Outside the domain there is no enclosure.
    assert not compile_enclosure(sympy.log(L), L)(box(-1.0, 1.0)).defined
    assert not compile_enclosure(1 / L, L)(box(-1.0, 1.0)).defined


def test_piecewise_derivatives_cover_both_one_sided_values() -> None:
    slope = compile_enclosure(sympy.diff(sympy.Max(L, -L / 2), L), L)(box(-0.5, 0.5))
    assert slope.contains(1) and slope.contains(-0.5)
    assert compile_enclosure(sympy.sign(L), L)(box(0.0, 1.0)).contains(0)
    assert float(compile_enclosure(sympy.sign(L), L)(box(0.0, 1.0)).lo) == 0.0


SMALL_EXPRESSIONS = _extend(st.recursive(_LEAVES, _extend, max_leaves=3))


@settings(max_examples=15)
@given(SMALL_EXPRESSIONS)
def test_certified_turn_demand_bound_is_never_below_dense_samples(expr) -> None:
    import numpy as np

    from friwalk_verify.certify.theorem.feasibility import certify_feasibility

    delta = sympy.atan(expr)  # any real expression, squashed into (-pi/2, pi/2)
    cert = certify_feasibility(delta, (-3.0, 3.0))
    # DiracDelta terms of a kink's derivative vanish at every sample point but the kink itself
    zero = {"DiracDelta": lambda x, *k: 0.0 * x}
    u = sympy.lambdify(L, sympy.diff(delta, L) * sympy.sin(delta), [zero, "numpy"])
    xs = np.linspace(-3.0, 3.0, 20_001)
    with np.errstate(all="ignore"):
        values = np.abs(np.broadcast_to(u(xs), xs.shape))
    sampled = float(np.nanmax(values)) if np.any(np.isfinite(values)) else 0.0
    assert cert.bound >= sampled or not np.isfinite(sampled), (delta, cert.bound, sampled)
