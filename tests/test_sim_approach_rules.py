"""The approach automaton's two guard rules: ``"paper"`` (default) and ``"shortest"``.

The closed forms here are written out independently of the library from the boundary functions
(eq. ``Boundary``) and the invariants of the turns (``sigma_R``, ``sigma_P`` along Turn Right,
``sigma_L``, ``sigma_N`` along Turn Left).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from friwalk_verify.cli import main as cli_main
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.approach_automaton import plan_approach
from friwalk_verify.hybrid.simulation import simulate, simulate_batch
from friwalk_verify.model.sampling import sample_initial_states
from friwalk_verify.optimal.approach_length import hybrid_approach_path

TWO_PI = 2.0 * math.pi


def _sigmas(l, th, d):
    c = np.cos(th)
    return l + 1 - c, l - 1 + c, l + 1 - 2 * math.cos(d) + c, l - 1 + 2 * math.cos(d) - c


def _region_e_length(l, th, d):
    """Turning onto theta = -sign(l) d (shorter direction), Straight to the corner, Controlled d.

    For l > 0 the walker turns (right: u = -1, left: u = +1) to -d; along the turn
    l - u (1 - cos theta) is invariant, so it meets the line at l_a = l - u (cos d - cos th)
    and goes straight (l_a - (1 - cos d)) / sin d.  l < 0 is the mirror image.
    """
    s = np.sign(l)
    lm, tm = s * l, s * th  # mirror to l > 0
    best = np.full(np.shape(l), np.inf)
    for u in (-1, 1):
        turn = np.mod(u * (-d - tm), TWO_PI)
        turn = np.where(turn > TWO_PI - 1e-12, 0.0, turn)
        straight = (lm - u * (math.cos(d) - np.cos(tm)) - 1 + math.cos(d)) / math.sin(d)
        best = np.where(straight >= 0, np.minimum(best, turn + straight + d), best)
    return best


def _states(n, seed):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-6, 6, n), rng.uniform(-math.pi, math.pi, n)])


@pytest.mark.parametrize("delta", [0.3, math.pi / 6, math.pi / 3, 1.3])
def test_paper_rule_is_the_region_e_closed_form_in_region_e(delta):
    states = _states(2000, seed=11)
    l, th = states[:, 0], states[:, 1]
    s_r, s_l, s_n, s_p = _sigmas(l, th, delta)
    region_e = ~((s_r > 0) & (s_p < 0)) & ~((s_l < 0) & (s_n > 0))
    assert region_e.sum() > 1000
    batch = simulate_batch(approach_angle=delta, initial_states=states[region_e])
    np.testing.assert_allclose(batch.length, _region_e_length(l, th, delta)[region_e],
                               rtol=0, atol=1e-9)


@pytest.mark.parametrize("delta", [0.3, math.pi / 3, 1.3])
def test_paper_rule_in_the_grey_regions_turns_then_controls_no_steeper_than_delta(delta):
    states = _states(4000, seed=12) * [0.5, 1.0]  # |l| <= 3, where the bands are
    l, th = states[:, 0], states[:, 1]
    s_r, s_l, s_n, s_p = _sigmas(l, th, delta)
    light = (s_r > 1e-9) & (s_p < -1e-9) & ~((s_l < 0) & (s_n > 0))
    dark = (s_l < -1e-9) & (s_n > 1e-9) & ~((s_r > 0) & (s_p < 0))
    assert light.sum() > 50 and dark.sum() > 50
    plan = plan_approach(l, th, delta)
    # light grey: Turn Right until sigma_L = 0, i.e. theta = -arccos(1 - sigma_R/2)
    star = np.arccos(np.clip(1 - s_r / 2, -1, 1))
    assert np.all(plan.straight_length[light] == 0) and np.all(plan.control_demand[light] == 1)
    np.testing.assert_allclose(plan.control_angle[light], star[light], atol=1e-9)
    np.testing.assert_allclose(plan.length[light],
                               (np.mod(th + star, TWO_PI) + star)[light], atol=1e-9)
    star = np.arccos(np.clip(1 + s_l / 2, -1, 1))
    assert np.all(plan.control_demand[dark] == -1)
    np.testing.assert_allclose(plan.length[dark],
                               (np.mod(star - th, TWO_PI) + star)[dark], atol=1e-9)
    # the final turn is never steeper than the approach angle
    both = light | dark
    assert np.all(plan.control_angle[both] <= delta + 1e-12)


def test_the_issue_counterexample_paper_goes_straight_shortest_turns_past_delta():
    l, th, d = 2.581894152746127, -0.9176279462588175, math.pi / 3
    paper = simulate(approach_angle=d, l=l, theta=th)
    short = simulate(approach_angle=d, l=l, theta=th, approach_rule="shortest")
    assert [a.value for a in paper.segments] == ["TURN_RIGHT", "GO_STRAIGHT", "TURN_LEFT"]
    assert [a.value for a in short.segments] == ["TURN_RIGHT", "TURN_LEFT"]
    # paper: straight along theta = -delta; closed form (second route: approach_length)
    straight = (paper.ts > paper.switch_times[0] + 1e-9) & (paper.ts < paper.switch_times[1])
    np.testing.assert_allclose(paper.ys[straight, 1], -d, atol=1e-12)
    assert paper.length == pytest.approx(hybrid_approach_path(l, th, d).length, abs=1e-12)
    assert paper.length == pytest.approx(float(_region_e_length(np.array(l), th, d)), abs=1e-12)
    # shortest: turns past -delta onto sigma_L = 0 (steeper than delta), then left
    star = math.acos(1 - (l + 1 - math.cos(th)) / 2)
    assert star > d and short.length == pytest.approx(th + 2 * star, abs=1e-12)
    assert short.length < paper.length
    assert paper.to_dict()["approach_rule"] == "paper"
    assert short.to_dict()["approach_rule"] == "shortest"


def test_shortest_departs_from_the_paper_on_a_share_of_states_at_pi_3():
    states = _states(400, seed=13)
    paper = plan_approach(states[:, 0], states[:, 1], math.pi / 3)
    short = plan_approach(states[:, 0], states[:, 1], math.pi / 3, rule="shortest")
    assert np.all(short.length <= paper.length + 1e-9)
    differ = short.length < paper.length - 1e-9
    assert 0 < differ.sum() < len(states)
    # where they differ the shortest plan ends on a Controlled circle steeper than delta
    assert np.all(short.control_angle[differ] > math.pi / 3 - 1e-12)


@pytest.mark.parametrize("rule", ["paper", "shortest"])
def test_every_state_has_a_finite_manoeuvre_ending_at_the_origin(rule):
    # a grid through l = 0, theta = -pi, the origin and the corners, plus the batch sampler
    g_l, g_th = np.meshgrid(np.linspace(-3, 3, 121), np.linspace(-math.pi, math.pi, 121))
    states = np.vstack([np.column_stack([g_l.ravel(), g_th.ravel()]),
                        sample_initial_states(2048, seed=2, domain_l=(-4, 4)),
                        [[0.0, 0.0], [1e-13, 1e-7], [0.0, 1e-7], [-1e-13, -1e-7]]])
    for d in (0.2, math.pi / 3, math.pi / 2, 2.8):
        p = plan_approach(states[:, 0], states[:, 1], d, rule=rule)
        bound = 2 * TWO_PI + (np.abs(states[:, 0]) + 4) / math.sin(d)
        assert np.all(np.isfinite(p.length)) and np.all(p.length <= bound)
        # integrate the three segments in closed form, independently of the library
        l, th = states[:, 0].copy(), states[:, 1].copy()
        for u, dur in ((p.turn_demand, p.turn_angle), (0 * p.turn_demand, p.straight_length),
                       (p.control_demand, p.control_angle)):
            th1 = th + u * dur
            l = np.where(u != 0, l - u * (np.cos(th1) - np.cos(th)), l + dur * np.sin(th))
            th = th1
        assert np.max(np.abs(l)) < 1e-9
        assert np.max(np.abs(np.remainder(th + math.pi, TWO_PI) - math.pi)) < 1e-9
    assert plan_approach(0.0, 0.0, 1.0).length == 0.0


@given(st.floats(0.05, math.pi - 0.05), st.floats(-6, 6).filter(lambda x: abs(x) > 1e-9),
       st.floats(-math.pi, math.pi, exclude_max=True))
def test_paper_rule_equals_the_independent_scalar_closed_form(delta, l, th):
    # approach_length.hybrid_approach_path is a separate scalar reading of the same partition
    ref = hybrid_approach_path(l, th, delta)
    assert ref is not None
    p = plan_approach(l, th, delta)
    assert float(p.length) == pytest.approx(ref.length, abs=1e-9)


def test_the_scalar_closed_form_always_applies_off_the_path():
    # proof sketch checked on samples: for l > 0 either sigma_P >= 0 (Turn Right reaches the
    # approach line before the corner) or sigma_P < 0 < sigma_R (light grey); l < 0 mirrors
    for l, th in _states(500, seed=14):
        for d in (0.4, math.pi / 3, 2.0):
            assert hybrid_approach_path(float(l), float(th), d) is not None


@pytest.mark.parametrize("rule", ["paper", "shortest"])
def test_sampled_mode_and_handover_take_the_rule(rule):
    states = _states(64, seed=15)
    b = simulate_batch(approach_angle=math.pi / 3, initial_states=states, mode="sampled",
                       approach_rule=rule)
    assert b.converged.all() and b.to_dict()["approach_rule"] == rule
    h = simulate_batch(approach_angle=math.pi / 3, delta="pi/2*tanh(l)", handover=0.5,
                       initial_states=states, approach_rule=rule)
    assert h.converged.all() and h.options["approach_rule"] == rule


def test_rule_validation_and_path_following_has_no_rule():
    with pytest.raises(InvalidArgument, match="rule"):
        plan_approach(1.0, 0.0, 1.0, rule="fastest")
    with pytest.raises(InvalidArgument, match="approach_rule"):
        simulate(approach_angle=1.0, l=1.0, theta=0.0, approach_rule="fastest")
    with pytest.raises(InvalidArgument, match="approach_rule"):
        simulate_batch(approach_angle=1.0, sample=4, approach_rule=None)
    assert simulate(delta="pi/2*tanh(l)", l=1.0, theta=0.0).to_dict()["approach_rule"] is None


def test_cli_approach_rule(capsys):
    args = ["simulate", "--approach-angle", str(math.pi / 3), "--l", "2.581894152746127",
            "--theta", "-0.9176279462588175", "--json"]
    assert cli_main(args) == 0
    paper = json.loads(capsys.readouterr().out)
    assert cli_main([*args, "--approach-rule", "shortest"]) == 0
    short = json.loads(capsys.readouterr().out)
    assert paper["approach_rule"] == "paper" and short["approach_rule"] == "shortest"
    assert paper["segments"] == ["TURN_RIGHT", "GO_STRAIGHT", "TURN_LEFT"]
    assert short["length"] < paper["length"]
    with pytest.raises(SystemExit):
        cli_main([*args, "--approach-rule", "fastest"])
