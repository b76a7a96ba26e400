"""Sampled-data semantics: the ultimate band shrinks linearly with h (a convergence-order test)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks.baseline_solve_ivp import sampled_run as ivp_sampled
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.model.sampling import sample_initial_states
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.hybrid.simulation import simulate, simulate_batch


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
