"""One path-following law, two semantics: the exact Filippov solution and its zero-order hold.

Evidence by a second route: the anti-manifold facts are checked on the closed-form arc flow,
the exact engine against the independent ``solve_ivp`` integration of the same law, and the
sampled semantics converges to the exact one as ``h -> 0``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings

from benchmarks.baseline_solve_ivp import exact_time
from friwalk_verify.conventions import wrap_angle
from friwalk_verify.hybrid.exact import following_exact
from friwalk_verify.hybrid.law import equivalent_control, heading_error, held_demand
from friwalk_verify.hybrid.sampled import following_policy, sampled_run
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import arc_flow
from friwalk_verify.testing.strategies import initial_states

#: The paper's delta, a gentler feasible one, and one with an infeasible stretch
#: (|u_eq| > 1 on 0.241 < |l| < 0.472 for 1.2 atan(2 l); near the path for tanh(3 l)).
DELTAS = ("pi/2*tanh(l)", "1.2*atan(2*l)", "pi/2*tanh(3*l)")


def _fn(text: str) -> ApproachFunction:
    return ApproachFunction.parse(text)


def test_held_demand_rule_at_the_wrap_and_on_the_manifold():
    e = np.array([1e-12, -1e-12, -math.pi, math.pi - 1e-12, 0.0, 0.0, 0.0])
    ueq = np.array([0.0, 0.0, 0.0, 0.0, 0.2, -0.7, 3.0])
    assert held_demand(e, ueq).tolist() == [-1, 1, 1, -1, 0, -1, 1]
    # wrap maps pi to -pi: the law turns left there
    assert float(heading_error(_fn("pi/2*tanh(l)"), 0.0, math.pi)) == -math.pi


@pytest.mark.parametrize("text", DELTAS)
def test_anti_manifold_is_repelling_where_feasible_and_crossed_where_not(text):
    # second route: the closed-form arc flow, not the engine.  On A (theta = pi - delta),
    # e' = u + u_eq; both one-sided flows leave A iff |u_eq| < 1.
    fn = _fn(text)
    l = np.linspace(-3, 3, 601)
    th = math.pi - fn.value(l)
    ueq = equivalent_control(fn, l)
    tau = 1e-6
    away = {}
    for u in (-1.0, 1.0):  # u = -1 is commanded just below e = pi, u = +1 just above -pi
        l1, th1 = arc_flow(l, th, u, tau)
        de = (th1 + fn.value(l1) - (th + fn.value(l))) / tau
        np.testing.assert_allclose(de, u + ueq, atol=1e-4)
        away[u] = np.sign(de) == u  # moving from A into the side where u is commanded
    feasible, infeasible = np.abs(ueq) < 0.99, np.abs(ueq) > 1.01
    assert np.all(away[-1.0][feasible] & away[1.0][feasible])  # repelling
    # transversal: the side commanding -sign(u_eq) flows into A, the other out of it
    toward = np.where(ueq > 0, ~away[-1.0], ~away[1.0])
    assert np.all(toward[infeasible] & (away[-1.0] != away[1.0])[infeasible])
    assert infeasible.any() == (text != "pi/2*tanh(l)")


def test_exact_mode_crosses_the_anti_manifold_and_switches_the_turn():
    # pi/2 tanh(3 l): |u_eq| > 1 near the path.  From (0.024, 2.748) the walker turns right
    # (e = 2.86 > 0), reaches e = pi where u_eq = 2.34 > 1, crosses, and the law turns left.
    fn = _fn("pi/2*tanh(3*l)")
    res = following_exact(np.array([[0.024, 2.748]]), fn, record=True)
    segs = res.segments[0]
    assert [s.demand for s in segs[:2]] == [-1, 1]
    second = segs[1]
    assert float(heading_error(fn, second.l0, second.theta0)) == pytest.approx(-math.pi, abs=1e-9)
    assert float(equivalent_control(fn, second.l0)) > 1
    ref = exact_time(fn, 0.024, 2.748, rtol=1e-11, atol=1e-13, scan_ball=True)
    assert res.converged[0] and float(res.time[0]) == pytest.approx(ref, abs=1e-6)


def test_a_start_on_the_anti_manifold_turns_left_where_it_repels():
    fn = _fn("pi/2*tanh(l)")
    th0 = float(wrap_angle(math.pi - fn.value(2.0)))
    res = following_exact(np.array([[2.0, th0]]), fn, record=True)
    assert res.segments[0][0].demand == 1 and res.converged[0]
    tr = sampled_run(np.array([[2.0, th0]]), following_policy(fn, 1 / 30), h=1 / 30,
                     max_time=1.0, record=True)
    assert tr.us[0, 0] == 1


def _errors(fn: ApproachFunction, l0: float, th0: float, *, tau: float = 2.0,
            ks: tuple[int, ...] = (64, 128, 256), near: float = 0.2,
            realisation: str = "zoh") -> np.ndarray:
    """``max |x_sampled(t_k) - x_exact(t_k)|`` over the sample instants ``t_k <= tau``,
    per hold ``h = tau/k``, up to the exact run's entry into the box ``|l|, |theta| <= near``
    (inside it the sampled loop sits in its O(h) band around the origin)."""
    out = []
    for k in ks:
        h = tau / k
        ts = h * np.arange(1, k + 1)
        ex = following_exact(np.tile([[l0, th0]], (k, 1)), fn, max_time=ts)
        zoh = sampled_run(np.array([[l0, th0]]),
                          following_policy(fn, h, realisation=realisation), h=h, max_time=tau,
                          record=True)
        ys = zoh.ys[0, 1:]
        keep = np.cumsum(np.max(np.abs(ex.final), axis=1) <= near) == 0
        d = np.maximum(np.abs(ys[keep, 0] - ex.final[keep, 0]),
                       np.abs(wrap_angle(ys[keep, 1] - ex.final[keep, 1])))
        out.append(float(d.max(initial=0.0)))
    return np.array(out)


#: Observed, not derived: err <= C h with C = 2 (1 + max |delta'|).  The error of one switch
#: is the sample delay d in [0, h) times the turn rate 2, so single runs are linear in h with a
#: phase-dependent constant; the batch test below checks the order of the worst case.
_SLOPE_MAX = {"pi/2*tanh(l)": math.pi / 2, "1.2*atan(2*l)": 2.4, "pi/2*tanh(3*l)": 1.5 * math.pi}


@pytest.mark.parametrize("text", DELTAS)
@settings(max_examples=6)
@given(start=initial_states(l_range=(-3.0, 3.0)))
def test_sampled_converges_to_exact_linearly_in_h(text, start):
    fn = _fn(text)
    err = _errors(fn, *start)
    hs = 2.0 / np.array([64, 128, 256])
    bound = 2.0 * (1.0 + _SLOPE_MAX[text]) * hs
    assert np.all(err <= bound), (err, bound)
    assert err[2] <= err[0] + 1e-12  # h/4 is never worse than h


@pytest.mark.slow
@pytest.mark.parametrize("realisation", ["zoh", "quantised"])
@pytest.mark.parametrize("text", DELTAS)
def test_worst_case_error_over_starts_is_first_order(text, realisation):
    fn = _fn(text)
    rng = np.random.default_rng(7)
    starts = np.column_stack([rng.uniform(-3, 3, 24), rng.uniform(-math.pi, math.pi, 24)])
    worst = np.max([_errors(fn, *s, realisation=realisation) for s in starts], axis=0)
    order = math.log2(worst[0] / worst[2]) / 2  # over h -> h/4
    assert np.all(np.diff(worst) < 0), worst
    assert 0.65 < order < 1.35, (order, worst)  # first order, observed


@pytest.mark.parametrize("text", DELTAS)
def test_quantised_realisation_is_the_law_outside_a_band_of_width_o_h(text):
    fn = _fn(text)
    h = 1 / 30
    rng = np.random.default_rng(3)
    l, th = rng.uniform(-4, 4, 4000), rng.uniform(-math.pi, math.pi, 4000)
    e, ueq = heading_error(fn, l, th), equivalent_control(fn, l)
    outside = np.abs(e) >= (1.5 + np.abs(ueq)) * h
    q = following_policy(fn, h, realisation="quantised")(l, th)
    z = following_policy(fn, h)(l, th)
    np.testing.assert_array_equal(q[outside], z[outside])
    assert np.any(q[~outside] == 0)  # inside the band it commands Go Straight
