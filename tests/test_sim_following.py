"""The path-following law in exact mode: convergence at scale and an independent solve_ivp check."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks.baseline_solve_ivp import ScalarDelta, exact_time
from friwalk_verify.hybrid.simulation import simulate, simulate_batch
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.sampling import sample_initial_states
from friwalk_verify.model.symbols import l_symbol


def ivp_time(delta, l0, th0):
    """Independent hybrid integration: arcs with terminal events, then the sliding ODE.

    The benchmark's ``solve_ivp`` baseline, tightened (``rtol=1e-11``, ``atol=1e-13``) and with
    the ball found on the dense output, so that a crossing inside one step is not missed.
    δ and δ' are ``math`` functions lambdified from the expression (``ScalarDelta``), not the
    package's evaluator: the route shares no numerics with the engine it judges.
    """
    return exact_time(ScalarDelta(delta), l0, th0, rtol=1e-11, atol=1e-13, scan_ball=True)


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
    import friwalk_verify.hybrid.arc_event as arc_event

    s = sample_initial_states(2000, seed=21, domain_l=(-10, 10))
    coarse = simulate_batch(delta=text, initial_states=s)
    monkeypatch.setattr(arc_event, "ARC_GRID", 16 * arc_event.ARC_GRID)
    fine = simulate_batch(delta=text, initial_states=s)
    np.testing.assert_array_equal(coarse.switches, fine.switches)
    np.testing.assert_allclose(coarse.time, fine.time, rtol=0, atol=1e-9)
