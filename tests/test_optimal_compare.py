"""Hybrid approach length vs the optimum: the paper's delta = pi/2 claim and the pi/3 cost."""

from __future__ import annotations

import math

import numpy as np
import pytest

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.sampling import sample_initial_states
from friwalk_verify.optimal.approach_length import hybrid_approach_path
from friwalk_verify.optimal.compare import compare_approach
from friwalk_verify.optimal.dubins_line import dubins_to_line


def sample_states(n, *, seed, l_range=(2.0, 6.0)):
    """``n`` states, ``|l|`` uniform in ``l_range`` on a random side (the compare command's)."""
    return sample_initial_states(n, seed=seed, domain_l=l_range, design="two_sided")


STATES = sample_states(200, seed=5)


def _mean_ratio_by_hand(states: np.ndarray, delta: float) -> float:
    """Closed-form prediction, written out for l > 0 after the mirror (l, theta) -> (-l, -theta).

    Far from the path (|l| >= 2) the manoeuvre is always Turning - Straight - Controlled:
    turn to -delta (the shorter whole manoeuvre of the two directions), go straight down to
    the corner l = 1 - cos(delta), turn left by delta.
    """
    ratios = []
    for l, th in states:
        if l < 0:
            l, th = -l, -th
        best = math.inf
        for u in (-1, 1):
            turn = (u * (-delta - th)) % (2 * math.pi)
            l_a = l - (math.cos(delta) - math.cos(th)) / u
            best = min(best, turn + (l_a - 1 + math.cos(delta)) / math.sin(delta) + delta)
        ratios.append(best / dubins_to_line(l, th).length)
    return float(np.mean(ratios))


def test_closed_form_manoeuvres_end_at_the_origin():
    for delta in (math.pi / 6, math.pi / 3, math.pi / 2, 2.0):
        for l, th in STATES[:50]:
            path = hybrid_approach_path(l, th, delta)
            assert path is not None  # |l| >= 2: the full manoeuvre always applies
            l_end, th_end = path.end_state()
            assert abs(l_end) < 1e-9 and abs(math.remainder(th_end, 2 * math.pi)) < 1e-9


def test_hybrid_at_pi_2_equals_the_optimum_closed_form():
    result = compare_approach(STATES, [math.pi / 2, math.pi / 3], hybrid="closed-form")
    assert result.balluchi.status.value == "sampled evidence"
    np.testing.assert_allclose(result.ratio[0], 1.0, rtol=0, atol=1e-9)


def test_pi_3_costs_length_and_matches_the_hand_prediction():
    result = compare_approach(STATES, [math.pi / 3], hybrid="closed-form")
    row = result.rows[0]
    assert row.n == STATES.shape[0]
    assert row.mean > 1.0 and row.minimum > 1.0
    assert row.mean == pytest.approx(_mean_ratio_by_hand(STATES, math.pi / 3), rel=1e-12)


def test_hybrid_is_never_shorter_than_the_optimum():
    # near the path too (where the closed form may not apply): never below L*
    states = sample_states(300, seed=9, l_range=(0.05, 3.0))
    result = compare_approach(states, [0.4, math.pi / 3, math.pi / 2, 2.5], hybrid="closed-form")
    ratio = result.ratio[np.isfinite(result.ratio)]
    assert ratio.size > 0.8 * result.ratio.size
    assert np.all(ratio >= 1.0 - 1e-12)


def test_simulated_hybrid_at_pi_2_equals_the_optimum():
    result = compare_approach(STATES, [math.pi / 2], hybrid="simulate")
    assert result.hybrid_source == "simulate"
    assert result.balluchi.status.value == "sampled evidence", result.balluchi
    np.testing.assert_allclose(result.ratio[0], 1.0, rtol=0, atol=1e-7)


def test_simulated_hybrid_at_pi_3_matches_the_closed_form():
    result = compare_approach(STATES, [math.pi / 3], hybrid="simulate")
    assert result.routes.status.value == "sampled evidence", result.routes
    assert result.rows[0].mean > 1.0
    # the default rule of the simulator is the paper's partition, so the two routes agree
    np.testing.assert_allclose(result.simulated_length, result.closed_form_length, rtol=0,
                               atol=1e-9)


@pytest.mark.parametrize("delta", [0.4, math.pi / 3, math.pi / 2, 2.5])
def test_shortest_rule_is_never_longer_than_the_paper_rule(delta):
    from friwalk_verify.hybrid.simulation import simulate_batch

    states = np.vstack([STATES, sample_states(300, seed=9, l_range=(0.05, 3.0))])
    paper = simulate_batch(approach_angle=delta, initial_states=states)
    short = simulate_batch(approach_angle=delta, initial_states=states,
                           approach_rule="shortest")
    assert paper.approach_rule == "paper" and short.approach_rule == "shortest"
    assert paper.converged.all() and short.converged.all()
    assert np.all(short.length <= paper.length + 1e-9)
    # and neither is below the Dubins-to-line optimum (the lower bound of every manoeuvre)
    opt = np.array([dubins_to_line(float(l), float(th)).length for l, th in states])
    assert np.all(short.length >= opt - 1e-9)


def test_the_disagreeing_state_is_a_full_manoeuvre_in_the_paper_partition():
    # the counterexample (see test_sim_approach_rules), checked without the simulator:
    # the state is in region E, so the paper's manoeuvre is Turning - Straight - Controlled even
    # though turning right past -delta onto C_L (sigma_L = 0) and then left would be shorter
    from friwalk_verify.hybrid.approach_automaton import plan_approach

    l, th, d = 2.581894152746127, -0.9176279462588175, math.pi / 3
    sigma_r, sigma_p = l + 1 - math.cos(th), l - 1 + 2 * math.cos(d) - math.cos(th)
    assert sigma_r > 0 and sigma_p > 0  # not the light-grey (Turning - Controlled) band
    ours = hybrid_approach_path(l, th, d)
    assert ours.word == "RSL"
    # by hand: Turn Right th -> -d (sigma_R invariant), straight to the corner, Turn Left by d
    l_a = l + math.cos(d) - math.cos(th)
    assert ours.length == pytest.approx((th + d) + (l_a - 1 + math.cos(d)) / math.sin(d) + d,
                                        rel=1e-12)
    star = math.acos(1 - sigma_r / 2)  # C_L heading reached by turning right
    shortcut = (th + star) + star
    # the shortcut is a manoeuvre: Turn Right to -star, then Turn Left by star ends at l = 0
    l_1 = l + math.cos(star) - math.cos(th)
    assert l_1 - 1 + math.cos(star) == pytest.approx(0.0, abs=1e-12)
    # second route for its length: the automaton's minimum-length rule
    short = plan_approach(l, th, d, rule="shortest")
    assert float(short.length) == pytest.approx(shortcut, rel=1e-12)
    assert shortcut < ours.length


def test_bad_input():
    with pytest.raises(InvalidArgument, match="delta"):
        compare_approach(STATES, [0.0])
    with pytest.raises(InvalidArgument, match="states"):
        compare_approach(np.zeros((3, 3)), [1.0])
    with pytest.raises(InvalidArgument, match="n="):
        sample_states(0, seed=1)


def test_paper_partition_at_pi_2_is_not_minimum_length_near_the_path():
    # FINDING: read literally, the paper's partition at delta = pi/2 is the optimum far from the
    # path but not near it, heading away: at (0.865, 2.19) it turns left into the dark-grey
    # manoeuvre (5.840) while the optimum turns right briefly and then left by 4.49 rad > pi
    # along sigma_L = 0 (4.882), a final arc outside the Controlled branch theta in (-pi, 0).
    from friwalk_verify.optimal.ocp import solve_approach_ocp

    near = sample_states(300, seed=3, l_range=(0.01, 2.0))
    result = compare_approach(near, [math.pi / 2], hybrid="closed-form")
    assert result.balluchi.status.value == "refuted"
    assert result.balluchi.counterexample is not None
    l, th = 0.865, 2.19
    paper = hybrid_approach_path(l, th, math.pi / 2)
    ocp = solve_approach_ocp(l, th)  # second route for the optimum
    assert ocp.success
    assert paper.length > 1.19 * ocp.length
    assert ocp.length == pytest.approx(dubins_to_line(l, th).length, rel=1e-6)


def test_a_length_by_one_route_only_is_a_disagreement(monkeypatch):
    # a simulator run that does not converge (NaN) where the closed form has a manoeuvre must
    # refute the route check, not be left out of it
    import friwalk_verify.optimal.compare as compare

    states = STATES[:6]

    def lose_one(s, delta):
        out = np.array([hybrid_approach_path(float(l), float(th), delta).length for l, th in s])
        out[2] = np.nan
        return out

    monkeypatch.setattr(compare, "_simulated_lengths", lose_one)
    result = compare_approach(states, [math.pi / 3], hybrid="simulate")
    assert result.routes.status.value == "refuted"
    assert result.routes.counterexample["l"] == pytest.approx(float(states[2, 0]))
    assert result.routes.to_dict()["counterexample"]["simulated"] is None
    # and with every length present the same check passes
    monkeypatch.setattr(compare, "_simulated_lengths",
                        lambda s, d: np.array([hybrid_approach_path(float(l), float(th), d).length
                                               for l, th in s]))
    ok = compare_approach(states, [math.pi / 3], hybrid="simulate")
    assert ok.routes.status.value == "sampled evidence"
