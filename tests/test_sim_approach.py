"""The approach automaton: segment sequence, the closed-form length for delta < pi/2, reversal."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from friwalk_verify.conventions import Action
from friwalk_verify.conventions import WalkerParameters as WP
from friwalk_verify.hybrid.approach_automaton import plan_approach
from friwalk_verify.hybrid.modes import Mode, is_paper_subsequence
from friwalk_verify.hybrid.simulation import simulate, simulate_batch
from friwalk_verify.model.boundary_functions import sigma_left, sigma_right
from friwalk_verify.model.sampling import sample_initial_states

angles = st.floats(0.05, math.pi - 0.05)
ls = st.floats(-8, 8)
thetas = st.floats(-math.pi, math.pi, exclude_max=True)


@given(angles, ls, thetas)
def test_sequence_is_a_subsequence_and_ends_at_origin(delta, l, th):
    tr = simulate(approach_angle=delta, l=l, theta=th)
    assert is_paper_subsequence(tr.modes) and len(tr.segments) <= 3
    # integrate the recorded segments independently (closed-form Cartesian-free arcs)
    y = np.array([l, th])
    bounds = np.concatenate([[0.0], tr.switch_times, [tr.time]])
    for a, t0, t1 in zip(tr.segments, bounds[:-1], bounds[1:], strict=False):
        tau, u = t1 - t0, {"TURN_RIGHT": -1, "TURN_LEFT": 1, "GO_STRAIGHT": 0}[a.value]
        th1 = y[1] + u * tau
        y = np.array([y[0] - (math.cos(th1) - math.cos(y[1])) / u if u else
                      y[0] + tau * math.sin(y[1]), th1])
    assert abs(y[0]) < 1e-9 and abs(math.remainder(y[1], 2 * math.pi)) < 1e-9


def test_controlled_branches_need_no_turning():
    th = -1.0
    assert [m for m in simulate(approach_angle=1.0, l=1 - math.cos(th), theta=th).modes] == [
        Mode.CONTROLLED]
    assert [m for m in simulate(approach_angle=1.0, l=math.cos(2.0) - 1, theta=2.0).modes] == [
        Mode.CONTROLLED]
    # on the approach line beyond the corner: Straight then Controlled (trajectory F)
    assert simulate(approach_angle=1.0, l=4.0, theta=-1.0).modes == (Mode.STRAIGHT,
                                                                    Mode.CONTROLLED)


@pytest.mark.parametrize("delta", [math.pi / 6, math.pi / 4, math.pi / 3, 1.3])
def test_generic_manoeuvre_length_closed_form(delta):
    # l >= 4 and theta in (-delta, 0.5): Turn Right onto theta = -delta, Straight,
    # Controlled Left.  Closed form derived here from the invariant sigma_R of Turn Right.
    rng = np.random.default_rng(7)
    l = rng.uniform(4, 9, 200)
    th = rng.uniform(-delta, 0.5, 200)
    turn = th + delta
    l1 = l + math.cos(delta) - np.cos(th)          # sigma_R(l, th) = sigma_R(l1, -delta)
    expected = turn + (l1 - 1 + math.cos(delta)) / math.sin(delta) + delta
    plan = plan_approach(l, th, delta)
    np.testing.assert_allclose(plan.length, expected, rtol=0, atol=1e-12)
    assert np.all(plan.turn_demand == -1) and np.all(plan.control_demand == 1)


def test_smaller_angle_is_longer_than_half_pi():
    s = sample_initial_states(512, seed=3, domain_l=(-8, 8))
    # the reference is the minimum-length rule at pi/2 (the Dubins-to-line optimum, see
    # test_sim_dubins_reference): the paper rule at pi/2 is not minimum near the path
    ref = plan_approach(s[:, 0], s[:, 1], math.pi / 2, rule="shortest").length
    for delta in (math.pi / 6, math.pi / 3, 1.4):
        other = plan_approach(s[:, 0], s[:, 1], delta).length
        assert np.all(other >= ref - 1e-9)
        assert np.all(plan_approach(s[:, 0], s[:, 1], delta, rule="shortest").length
                      >= ref - 1e-9)
        far = np.abs(s[:, 0]) > 3
        assert np.all(other[far] > ref[far] + 1e-6)  # strictly longer away from the path


def test_guards_are_the_boundary_functions():
    # the Straight segment ends exactly on sigma_L = 0 (l > 0) / sigma_R = 0 (l < 0)
    for l, th in [(6.0, 0.3), (-6.0, -0.2)]:
        tr = simulate(approach_angle=math.pi / 3, l=l, theta=th)
        k = list(tr.modes).index(Mode.CONTROLLED)
        y = tr.ys[np.searchsorted(tr.ts, tr.switch_times[k - 1]) ]
        sig = sigma_left(*y) if l > 0 else sigma_right(*y)
        assert abs(float(sig)) < 1e-9


def test_backward_motion_mirrors_the_regions():
    back = simulate(approach_angle=1.0, l=3.0, theta=0.5, params=WP(speed=-0.5))
    fwd = simulate(approach_angle=1.0, l=-3.0, theta=0.5)
    assert back.time == pytest.approx(fwd.time, abs=1e-12)
    swap = {Action.TURN_LEFT: Action.TURN_RIGHT, Action.TURN_RIGHT: Action.TURN_LEFT,
            Action.GO_STRAIGHT: Action.GO_STRAIGHT}
    assert back.segments == tuple(swap[a] for a in fwd.segments)
    # independent check: integrate the raw backward dynamics l' = -sin th, th' = -u
    y = np.array([3.0, 0.5])
    bounds = np.concatenate([[0.0], back.switch_times, [back.time]])
    for a, t0, t1 in zip(back.segments, bounds[:-1], bounds[1:], strict=False):
        u = {"TURN_RIGHT": -1, "TURN_LEFT": 1, "GO_STRAIGHT": 0}[a.value]
        n = 4000
        dt = (t1 - t0) / n
        for _ in range(n):  # RK4 on the backward model
            f = lambda z, u=u: np.array([-math.sin(z[1]), -u])  # noqa: E731
            k1 = f(y)
            k2 = f(y + dt / 2 * k1)
            k3 = f(y + dt / 2 * k2)
            k4 = f(y + dt * k3)
            y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert np.max(np.abs(y)) < 1e-8


def test_batch_never_exceeds_three_segments():
    b = simulate_batch(approach_angle=math.pi / 3, sample=4096, seed=1)
    assert b.converged_fraction == 1.0 and int(b.switches.max()) <= 2
