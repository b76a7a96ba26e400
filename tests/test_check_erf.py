"""erf joins the grammar because the certifier encloses it (python-flint arb); checked by mpmath."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
import sympy
from hypothesis import given
from hypothesis import strategies as st

from friwalk_verify.certify.interval.enclosure import RealFunction
from friwalk_verify.model.expression import parse_expression

L = sympy.Symbol("l", real=True)


@given(st.floats(-6, 6), st.floats(0, 3))
def test_the_erf_enclosure_contains_mpmaths_values(a: float, width: float) -> None:
    b = a + width
    f = RealFunction.build(sympy.erf(2 * L) + L, L)
    box = f.enclose(a, b)
    for x in np.linspace(a, b, 7):
        value = float(mpmath.erf(2 * mpmath.mpf(float(x))) + mpmath.mpf(float(x)))
        assert float(box.lo) <= value + 1e-15 and value - 1e-15 <= float(box.hi)
    # and it is tight on a small box: the slope of erf(2l) + l is <= 1 + 4/sqrt(pi)
    if width < 1e-3:
        assert float(box.hi) - float(box.lo) <= 4 * width + 1e-12


def test_erf_parses_and_its_numerics_match_mpmath() -> None:
    from friwalk_verify.model.approach_function import ApproachFunction

    expr = parse_expression("pi/2*erf(l)")
    assert expr == sympy.pi / 2 * sympy.erf(L)
    f = ApproachFunction.parse("pi/2*erf(l)")
    xs = np.array([-2.0, -0.3, 0.0, 0.7, 3.0])
    ref = [float(mpmath.pi / 2 * mpmath.erf(x)) for x in xs]
    np.testing.assert_allclose(f.value(xs), ref, rtol=1e-14, atol=1e-15)
    dref = [float(mpmath.sqrt(mpmath.pi) * mpmath.exp(-mpmath.mpf(x) ** 2)) for x in xs]
    np.testing.assert_allclose(f.slope(xs), dref, rtol=1e-13)


def test_pi_half_erf_is_not_refuted_and_its_certified_turn_demand_matches_mpmath() -> None:
    from friwalk_verify.check.verify import verify

    report = verify("pi/2*erf(l)", simulation=False, closed_loop_timeout=10)
    # infeasible near |l| = 0.55: the one-revolution lemma does not apply, so the verdict rests
    # on the box cover (verified only if it decides every box); it never refutes a design
    # whose closed loop converges
    assert str(report.verdict) in ("verified", "inconclusive")
    assert report.closed_loop.status.value in ("proved", "inconclusive")
    # second route: u_eq = sqrt(pi) exp(-l^2) sin(pi/2 erf(l)), maximised with mpmath
    def u(x):
        return (mpmath.sqrt(mpmath.pi) * mpmath.exp(-x * x)
                * mpmath.sin(mpmath.pi / 2 * mpmath.erf(x)))

    grid = np.linspace(0.0, 3.0, 3001)
    start = float(grid[int(np.argmax([float(u(mpmath.mpf(float(x)))) for x in grid]))])
    x_star = mpmath.findroot(lambda x: mpmath.diff(u, x), start)
    best = float(u(x_star))
    assert best == pytest.approx(1.0136183816, abs=1e-9)  # infeasible: erf is steeper than tanh
    assert report.turn_demand_bound >= best - 1e-12 and report.turn_demand_bound - best < 1e-6
    assert not report.feasible and abs(abs(report.turn_demand_argmax) - float(x_star)) < 1e-3
    gain = report.largest_feasible_gain
    assert gain is not None and gain.k_feasible is not None and gain.k_infeasible is not None
    # the gain bracket holds independently: k* = the k with max_l |u_eq(k l)| = 1, i.e. k * best = 1
    assert gain.k_feasible <= 1.0 / best <= gain.k_infeasible
