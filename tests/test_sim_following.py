"""The path-following law in exact mode: convergence at scale and an independent solve_ivp check."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from friwalk_verify.approach_function import ApproachFunction, l_symbol
from friwalk_verify.hybrid.batch import sample_initial_states
from friwalk_verify.models import paper_delta
from friwalk_verify.simulation import simulate, simulate_batch

RTOL, ATOL = 1e-11, 1e-13


def ivp_time(delta, l0, th0, *, ball=1e-3, max_time=200.0):
    """Independent hybrid integration: arcs with terminal events, then the sliding ODE."""
    value, slope = delta.value, delta.slope
    t, l, th = 0.0, float(l0), float(th0)
    sb = math.sin(ball / 2)

    def in_ball(_t, y):
        return max(abs(y[0]) - ball, abs(math.sin(y[1] / 2)) - sb)

    in_ball.terminal, in_ball.direction = True, -1
    for _ in range(64):
        if max(abs(l), abs(math.remainder(th, 2 * math.pi))) <= ball:
            return t
        e = math.remainder(th + float(value(l)), 2 * math.pi)
        ueq = float(slope(l)) * math.sin(float(value(l)))
        if abs(e) < 1e-9 and abs(ueq) < 1:
            def edge(_t, y):
                return max(abs(y[0]), abs(float(value(y[0])))) - ball

            edge.terminal = True

            def leave(_t, y):  # the manifold stops being feasible: |u_eq| = 1
                return abs(float(slope(y[0])) * math.sin(float(value(y[0])))) - 1.0

            leave.terminal = True
            sol = solve_ivp(lambda _t, y: [-math.sin(float(value(y[0])))], (t, max_time), [l],
                            events=[edge, leave], rtol=RTOL, atol=ATOL)
            if sol.t_events[0].size:
                return float(sol.t_events[0][0])
            if not sol.t_events[1].size:
                return math.inf
            t, l = float(sol.t_events[1][0]), float(sol.y_events[1][0][0])
            th = -float(value(l))
            e, ueq = 0.0, float(slope(l)) * math.sin(float(value(l)))
        u = (1.0 if ueq > 0 else -1.0) if abs(e) < 1e-9 else (-1.0 if e > 0 else 1.0)

        def hit(_t, y):
            return math.sin((y[1] + float(value(y[0]))) / 2)

        hit.terminal = True
        # e crosses its branch 2 pi k upwards when turning left, downwards when turning right;
        # sin(E/2) has slope sign (-1)^k there
        k = round((th + float(value(l))) / (2 * math.pi))
        hit.direction = u * (-1.0) ** k
        sol = solve_ivp(lambda _t, y, u=u: [math.sin(y[1]), u], (t, t + 2 * math.pi + 0.2),
                        [l, th], events=[hit], rtol=RTOL, atol=ATOL, max_step=0.05,
                        dense_output=True)
        # the ball (radius 1e-3) can be crossed inside one step: scan the dense output finely
        end = float(sol.t[-1])
        grid = np.arange(t, end, ball / 8)
        if grid.size:
            y = sol.sol(grid)
            inside = np.maximum(np.abs(y[0]), np.abs(np.sin(y[1] / 2)) - sb + ball) <= ball
            if inside.any():
                j = int(np.argmax(inside))
                if j == 0:
                    return float(grid[0])
                return brentq(lambda s, sol=sol: in_ball(s, sol.sol(s)), grid[j - 1], grid[j],
                              xtol=1e-14)
        t, l = float(sol.t_events[0][0]), float(sol.y_events[0][0][0])
        th = -float(value(l))
    return math.inf


def test_paper_delta_converges_from_ten_thousand_states():
    b = simulate_batch(delta=paper_delta(), sample=10_000, seed=0, domain_l=(-10, 10))
    assert b.n == 10_000 and b.converged_fraction == 1.0 and b.counterexamples.shape == (0, 2)
    assert np.all(np.isfinite(b.time)) and int(b.switches.max()) <= 1  # one arc, then sliding


@pytest.mark.slow
def test_exact_agrees_with_solve_ivp_paper_delta():
    s = sample_initial_states(200, seed=11, domain_l=(-10, 10))
    b = simulate_batch(delta=paper_delta(), initial_states=s)
    ref = np.array([ivp_time(paper_delta(), *x) for x in s])
    np.testing.assert_allclose(b.time, ref, rtol=0, atol=1e-6)


@pytest.mark.slow
def test_exact_agrees_with_solve_ivp_infeasible_delta():
    # pi/2 tanh(3 l) is infeasible near the path (max |u_eq| = 3 * 0.8355 > 1): the walker
    # leaves the manifold, turns at the limit and re-enters it.
    delta = ApproachFunction.from_sympy(__import__("sympy").pi / 2
                                        * __import__("sympy").tanh(3 * l_symbol()))
    s = sample_initial_states(64, seed=12, domain_l=(-6, 6))
    b = simulate_batch(delta=delta, initial_states=s)
    ref = np.array([ivp_time(delta, *x) for x in s])
    assert b.converged_fraction == 1.0
    assert int(b.switches.max()) >= 2  # leave/re-enter events are exercised
    np.testing.assert_allclose(b.time, ref, rtol=0, atol=1e-6)


def test_destabilising_delta_is_reported_not_hung():
    b = simulate_batch(delta="-pi/2*tanh(l)", sample=32, seed=0, max_time=50.0)
    assert b.converged_fraction < 1.0
    assert len(b.counterexamples) == int(np.count_nonzero(~b.converged))
    tr = b.counterexample_trajectories(limit=1)[0]
    assert not tr.converged and tr.ts[-1] <= 50.0 + 1e-9


def test_sliding_stretch_lies_on_the_manifold():
    tr = simulate(delta=paper_delta(), l=4.0, theta=1.0)
    on = tr.ts >= tr.switch_times[0]
    np.testing.assert_allclose(tr.ys[on, 1], -paper_delta().value(tr.ys[on, 0]), atol=1e-12)
    assert tr.converged and max(abs(tr.final[0]), abs(tr.final[1])) <= 1e-3 + 1e-12


def test_event_budget_bounds_every_run():
    # an infeasible delta needs several leave/re-enter events; a budget of 2 stops the run and
    # reports it as zeno instead of looping
    delta = "pi/2*tanh(3*l)"
    b = simulate_batch(delta=delta, sample=32, seed=4, domain_l=(-6, 6), max_events=2)
    assert np.all(b.switches <= 2)
    assert np.any(b.zeno) and np.all(~b.converged[b.zeno])
    assert b.to_dict()["zeno"] == int(np.count_nonzero(b.zeno))


def test_backward_law_is_the_mirrored_forward_law():
    from friwalk_verify.conventions import WalkerParameters

    back = simulate(delta=paper_delta(), l=2.5, theta=-0.7, params=WalkerParameters(speed=-0.5))
    fwd = simulate(delta=paper_delta(), l=-2.5, theta=-0.7)
    assert back.converged and back.time == pytest.approx(fwd.time, abs=1e-12)
    np.testing.assert_allclose(back.ys[:, 0], -fwd.ys[:, 0], atol=1e-12)
    # backwards the walker is steered to theta = +delta(l): l' = -sin(theta) < 0 for l > 0
    on = back.ts >= back.switch_times[0]
    np.testing.assert_allclose(back.ys[on, 1], paper_delta().value(back.ys[on, 0]), atol=1e-12)


@pytest.mark.parametrize("text", ["pi/2*tanh(l)", "pi/2*tanh(3*l)"])
def test_bracketing_grid_misses_no_crossing(monkeypatch, text):
    # a grid cell could hide a pair of crossings; a 16x finer bracketing grid must not change
    # a single result
    import friwalk_verify.hybrid.exact as exact

    s = sample_initial_states(2000, seed=21, domain_l=(-10, 10))
    coarse = simulate_batch(delta=text, initial_states=s)
    monkeypatch.setattr(exact, "ARC_GRID", 16 * exact.ARC_GRID)
    fine = simulate_batch(delta=text, initial_states=s)
    np.testing.assert_array_equal(coarse.switches, fine.switches)
    np.testing.assert_allclose(coarse.time, fine.time, rtol=0, atol=1e-9)
