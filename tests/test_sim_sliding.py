"""Sliding on the manifold: times by a second route, mirror symmetry, equilibria off the path.

Regression tests of issue 11 section 3: the sliding time lost precision when delta'(0) = 0
(one prefix sum through the near-origin cells), and an equilibrium off the path was placed at
a grid cell's end (and reported as converged at l = 0 when M misses the ball).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings

from benchmarks.baseline_solve_ivp import exact_time
from friwalk_verify.hybrid.exact import following_exact
from friwalk_verify.hybrid.path_following import ManifoldTable
from friwalk_verify.hybrid.simulation import simulate
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.testing.strategies import initial_states

CUBE = "pi/2*tanh(l)**3"


def _fn(text: str) -> ApproachFunction:
    return ApproachFunction.parse(text)


@pytest.mark.parametrize("text", [CUBE, "pi/2*tanh(l)", "1.2*atan(2*l)"])
@settings(max_examples=25)
@given(start=initial_states(l_range=(-6.0, 6.0)))
def test_odd_delta_gives_mirror_symmetric_times(text, start):
    # delta odd => (l, theta) -> (-l, -theta) maps solutions to solutions: same time
    fn = _fn(text)
    l0, th0 = start
    states = np.array([[l0, th0], [-l0, -th0]])
    res = following_exact(states, fn, max_time=1e7)
    assert res.converged[0] == res.converged[1]
    assert res.switches[0] == res.switches[1]
    if res.converged[0]:
        assert res.time[0] == pytest.approx(res.time[1], rel=1e-10, abs=1e-12)


def test_cube_mirror_starts_reproduction():
    fn = _fn(CUBE)
    a = simulate(delta=fn, l=3.0, theta=0.0, max_time=1e7)
    b = simulate(delta=fn, l=-3.0, theta=0.0, max_time=1e7)
    assert a.converged and b.converged
    assert a.time == pytest.approx(b.time, rel=1e-12)


def _sliding_time(fn: ApproachFunction, l0: float) -> float:
    res = following_exact(np.array([[l0, -float(fn.value(l0))]]), fn, max_time=1e8)
    assert res.converged[0] and res.switches[0] == 0
    return float(res.time[0])


@pytest.mark.parametrize("l0", [0.01, 0.3, 2.0, -4.5])
def test_sliding_time_matches_closed_form_for_atan(l0):
    # delta = atan(l): d tau = dl / sin(atan l) = sqrt(1 + l^2)/l dl, whose antiderivative is
    # F(x) = w - atanh(1/w) = w - log((1 + w)/x), w = sqrt(1 + x^2) (the second form keeps
    # its precision at small x); the ball edge is |l| = 1e-3 (|atan l| < |l|)
    def big_f(x):
        w = math.sqrt(1 + x * x)
        return w - math.log((1 + w) / x)

    expected = big_f(abs(l0)) - big_f(1e-3)
    assert _sliding_time(_fn("atan(l)"), l0) == pytest.approx(expected, rel=1e-11)


@pytest.mark.parametrize("l0", [0.05, 0.5, 3.0, -3.0])
def test_sliding_time_with_flat_origin_matches_high_precision_quadrature(l0):
    import mpmath

    mpmath.mp.dps = 30
    f = lambda x: 1 / mpmath.sin(mpmath.pi / 2 * mpmath.tanh(x) ** 3)  # noqa: E731
    lo = mpmath.mpf("1e-3")  # the ball edge: |delta(l)| << |l| near 0
    pts = [lo] + [p for p in mpmath.linspace(mpmath.log(lo), mpmath.log(abs(l0)), 30)][1:]
    pts = [lo] + [mpmath.e ** p for p in pts[1:]]
    expected = float(mpmath.quad(f, pts))
    assert _sliding_time(_fn(CUBE), l0) == pytest.approx(expected, rel=1e-10)


def test_offset_equilibrium_is_located_by_root_isolation():
    # pi/2 tanh(l - 0.5) + 0.3 vanishes at l* = 0.5 + atanh(-0.6/pi); the manifold misses the
    # ball (|delta(0)| = 0.43), so no run converges, and sliding settles at l*
    text = "pi/2*tanh(l - 0.5) + 0.3"
    star = 0.5 + math.atanh(-0.6 / math.pi)
    table = ManifoldTable.build(_fn(text), ball=1e-3, extent=8.0)
    assert table.equilibria.tolist() == [pytest.approx(star, abs=4e-16)]
    for max_time in (50.0, 200.0, 1000.0):
        for start in ((-3.0, 0.5), (3.0, 0.0), (-0.5, 0.0)):
            tr = simulate(delta=text, l=start[0], theta=start[1], max_time=max_time)
            assert not tr.converged
            assert tr.final[0] == pytest.approx(star, abs=1e-15)
            assert tr.final[1] == pytest.approx(0.0, abs=1e-15)


def test_offset_run_stops_short_of_the_equilibrium_at_a_short_budget():
    text = "pi/2*tanh(l - 0.5) + 0.3"
    star = 0.5 + math.atanh(-0.6 / math.pi)
    fn = _fn(text)
    tr = simulate(delta=text, l=-3.0, theta=0.5, max_time=3.0)
    assert tr.final[0] < star - 1e-3
    # second route: the remaining sliding time to a point near l* is positive
    table = ManifoldTable.build(fn, ball=1e-3, extent=8.0)
    rest = table.duration(np.array([tr.final[0]]), np.array([star - 1e-6]))
    assert rest[0] > 0


def test_sliding_start_next_to_an_infeasible_stretch_is_not_an_equilibrium():
    # 1.2 atan(2 l): re-entering M at l = -0.2398, just inside |l| < 0.24125 where sliding is
    # feasible, used to be taken for an equilibrium and run out the clock
    fn = _fn("1.2*atan(2*l)")
    tr = simulate(delta=fn, l=1.59090909, theta=2.92739315)
    ref = exact_time(fn, 1.59090909, 2.92739315, rtol=1e-11, atol=1e-13, scan_ball=True)
    assert tr.converged and tr.time == pytest.approx(ref, abs=1e-6)
