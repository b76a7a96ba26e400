"""Sampled-data semantics: the ultimate band shrinks linearly with h (a convergence-order test)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks.baseline_solve_ivp import sampled_run as ivp_sampled
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.hybrid.simulation import simulate, simulate_batch
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.sampling import sample_initial_states


def _band(h_rate, states, **kw):
    b = simulate_batch(delta=paper_delta(), initial_states=states, mode="sampled",
                       sample_rate=h_rate, max_time=60.0, **kw)
    return b


def test_default_rate_is_fifty_hertz_and_heading_steps_are_h():
    tr = simulate(delta=paper_delta(), l=3.0, theta=0.0, mode="sampled")
    p = WalkerParameters()
    h = p.speed / 50.0 / p.turning_radius
    steps = np.diff(np.unwrap(tr.ys[:, 1]))
    assert np.allclose(np.diff(tr.ts), h)
    assert np.all(np.isclose(np.abs(steps), h) | np.isclose(steps, 0.0))


@pytest.mark.slow
def test_band_shrinks_linearly_with_h():
    states = sample_initial_states(1024, seed=5, domain_l=(-10, 10))
    rates = [25.0, 50.0, 100.0, 200.0]
    bands = []
    for f in rates:
        b = _band(f, states)
        assert b.converged_fraction == 1.0, f
        bands.append(b.band.max(axis=0))
    bands = np.array(bands)
    orders = np.log2(bands[:-1] / bands[1:])  # halving h halves the band: order 1
    assert np.all(np.abs(orders - 1.0) < 0.15), orders
    # a genuine band: the sampled loop does not reach the origin
    assert np.all(bands > 0)


def test_sampled_agrees_with_per_interval_solve_ivp():
    # the plant under zero-order hold integrated by solve_ivp, one interval at a time
    tr = simulate(delta=paper_delta(), l=2.0, theta=0.5, mode="sampled", max_time=4.0)
    h = tr.ts[1] - tr.ts[0]
    ref = ivp_sampled(paper_delta(), 2.0, 0.5, h=h, steps=len(tr.ts) - 1)
    ref[:, 1] = np.mod(ref[:, 1] + math.pi, 2 * math.pi) - math.pi
    np.testing.assert_allclose(tr.ys, ref, atol=1e-6)


def test_switch_rate_and_chattering_are_reported_and_bounded():
    b = simulate_batch(delta=paper_delta(), sample=64, seed=2, mode="sampled")
    h = 0.5 / 50 / 0.3
    # at most one switch per sample; some runs chatter, some rest in the dead zone (rate 0)
    assert np.all(b.switch_rate >= 0) and np.all(b.switch_rate <= 1 / h + 1e-9)
    assert np.any(b.switch_rate > 0)
    d = b.to_dict()
    assert set(d["band"]) == {"l", "theta"} and "switch_rate" in d


def test_approach_automaton_sampled_ends_in_a_band():
    for f in (50.0, 100.0):
        tr = simulate(approach_angle=math.pi / 3, l=6.0, theta=1.0, mode="sampled",
                      sample_rate=f)
        h = 0.5 / f / 0.3
        assert tr.converged and tr.band[1] <= 2 * h


@pytest.mark.slow
def test_approach_automaton_band_orders():
    # sampled approach automaton: the heading band is first order in h and the distance band
    # second order (an observed order, checked over three rates; not derived)
    states = sample_initial_states(48, seed=8, domain_l=(-8, 8))
    bands = []
    for f in (50.0, 100.0, 200.0):
        b = simulate_batch(approach_angle=math.pi / 3, initial_states=states, mode="sampled",
                           sample_rate=f, max_time=40.0)
        assert b.converged_fraction == 1.0
        bands.append(b.band.max(axis=0))
    orders = np.log2(np.array(bands[:-1]) / np.array(bands[1:]))
    assert np.all(np.abs(orders[:, 1] - 1.0) < 0.2) and np.all(np.abs(orders[:, 0] - 2.0) < 0.3)


def _switches_before_entry(tr, limit):
    """Second route: the switch instants of the trace up to the last sample outside the set."""
    outside = np.flatnonzero(np.max(np.abs(tr.ys), axis=1) > limit)
    last_out = outside[-1] if outside.size else -1
    return int(np.count_nonzero(tr.switch_times <= last_out * (tr.ts[1] - tr.ts[0]) + 1e-12))


def test_sampled_switches_count_to_convergence_not_the_chattering_on_the_band():
    h = 0.5 / 50 / 0.3
    runs = [simulate(delta=paper_delta(), l=5.0, theta=0.5, mode="sampled", max_time=t)
            for t in (25.0, 50.0)]
    for tr in runs:
        assert tr.converged and tr.switch_rate > 0  # it chatters on the band
        assert tr.switches == _switches_before_entry(tr, 8 * h)
        assert len(tr.switch_times) > tr.switches + 10 * 25  # the band's chatter, not counted
    assert runs[0].switches == runs[1].switches and runs[0].time == runs[1].time
    assert runs[0].switch_rate_per_second == pytest.approx(runs[0].switch_rate * 0.5 / 0.3)


def test_doubling_max_time_keeps_the_switch_count_of_converged_batch_runs():
    states = sample_initial_states(128, seed=3, domain_l=(-8, 8))
    short, long = (simulate_batch(delta=paper_delta(), initial_states=states, mode="sampled",
                                  max_time=t) for t in (40.0, 80.0))
    both = short.converged & long.converged
    assert both.mean() > 0.9 and np.any(short.switch_rate[both] > 0)
    np.testing.assert_array_equal(short.switches[both], long.switches[both])
    np.testing.assert_array_equal(short.time[both], long.time[both])
    d = long.to_dict()
    assert d["switch_rate_per_second"]["max"] == pytest.approx(d["switch_rate"]["max"] * 0.5 / 0.3)


@pytest.mark.parametrize("l0, sign", [(3.0, 1.0), (5.0, 1.0), (-4.0, -1.0)])
def test_a_start_on_the_approach_line_needs_exactly_one_switch(l0, sign):
    # closed form: from (l0, -sign delta0) the automaton goes straight to the corner
    # l = sign (1 - cos delta0) and turns into the origin on the Controlled circle: one switch,
    # time (|l0| - 1 + cos delta0)/sin delta0 + delta0 (exact).  Sampled, the run enters the set
    # max(|l|, |theta|) <= 8 h when the heading reaches 8 h (there |l| = 1 - cos 8h < 8 h),
    # delta0 - 8 h into the turn, up to a hold h late at the corner and a hold at the entry.
    d0, h = math.pi / 3, 0.5 / 50 / 0.3
    straight = (abs(l0) - 1 + math.cos(d0)) / math.sin(d0)
    exact = simulate(approach_angle=d0, l=l0, theta=-sign * d0)
    assert exact.switches == 1 and exact.time == pytest.approx(straight + d0, abs=1e-9)
    for t in (30.0, 60.0):
        tr = simulate(approach_angle=d0, l=l0, theta=-sign * d0, mode="sampled", max_time=t)
        assert tr.converged and tr.switches == 1
        entry = straight + d0 - 8 * h
        assert entry - 1e-9 <= tr.time <= entry + 2 * h + 1e-9
