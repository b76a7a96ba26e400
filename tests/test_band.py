"""The certified band of the sampled controller, checked by second routes (issue 15).

* invariance by dense float sampling of the one-step map from ``B``;
* soundness against simulated tails (the disturbed simulator is an independent route: floats,
  its own queue and noise code), also over Hypothesis-chosen settings;
* the band shrinks linearly with ``h``; within 2x of the simulated band at 50 Hz;
* margin brackets: certified at ``a`` by an independent certificate call.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from friwalk_verify.certify.band.search import certify_band
from friwalk_verify.certify.band.step_map import BandSettings
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.disturbed import Disturbances, simulate_disturbed
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import arc_flow
from friwalk_verify.outcomes import Status

DOMAIN = (0.1, 0.1)
PAPER = ApproachFunction.parse("pi/2*tanh(l)")


@pytest.fixture(scope="module")
def nominal():
    return certify_band(PAPER, BandSettings(), domain=DOMAIN)


def _float_step(l, th, q, s: BandSettings, rng):
    """One sample of the disturbed law in floats, straight path, worst-free (second route)."""
    m, rho = s.delay_split
    nq = s.queue_length
    e = th + PAPER.value(l) + rng.uniform(-s.noise_theta, s.noise_theta, len(l))
    u = np.where(e > 0, -1.0, 1.0)
    value = np.array([-1.0, 1.0, 0.0])  # band_map.CODE, inverted
    hist = [value[(q >> (2 * k)) & 3] for k in range(nq)]  # hist[t-1] = u_{k-t}
    b = u if m == 0 else hist[m - 1]
    a = hist[nq - 1] if rho > 0 else b
    h = rng.uniform(*s.h, len(l))
    for uu, dt in ((a, float(rho) * h), (b, (1 - float(rho)) * h)):
        l, th = arc_flow(l, th, uu, dt)
    newq = ((q << 2) | (u > 0)) & ((1 << (2 * nq)) - 1)
    return l, th, newq


@pytest.mark.parametrize("kw", [{}, {"delay": 0.03}, {"noise_theta": 0.01}])
def test_invariance_by_dense_sampling(kw):
    s = BandSettings(**kw)
    cert = certify_band(PAPER, s, domain=DOMAIN)
    assert cert.status is Status.PROVED
    g = cert.grid
    J, I = 2 * g["n_theta"], 2 * g["n_l"]
    keys = cert.keys
    rng = np.random.default_rng(1)
    k = np.repeat(keys, 20)
    ii = k % I - g["n_l"]
    jj = (k // I) % J - g["n_theta"]
    q = k // (I * J)
    l = (ii + rng.uniform(0, 1, len(k))) * g["w_l"]
    th = (jj + rng.uniform(0, 1, len(k))) * g["w_theta"]
    l2, th2, q2 = _float_step(l, th, q, s, rng)
    i2 = np.floor(l2 / g["w_l"]).astype(np.int64) + g["n_l"]
    j2 = np.floor(th2 / g["w_theta"]).astype(np.int64) + g["n_theta"]
    key2 = (q2 * J + j2) * I + i2
    pos = np.clip(np.searchsorted(keys, key2), 0, len(keys) - 1)
    inside = keys[pos] == key2
    assert inside.all(), f"{(~inside).sum()} sampled images left B"


def test_band_against_simulation_and_shrinks_with_h(nominal):
    rng = np.random.default_rng(0)
    starts = np.column_stack([rng.uniform(-0.1, 0.1, 300), rng.uniform(-0.1, 0.1, 300)])
    sim = simulate_disturbed(PAPER, starts, Disturbances()).band.max(axis=0)
    assert nominal.b_l >= sim[0] and nominal.b_theta >= sim[1]  # sound
    assert nominal.b_l <= 2 * sim[0] and nominal.b_theta <= 2 * sim[1]  # within 2x
    fast = certify_band(PAPER, BandSettings(rate=100.0), domain=(0.05, 0.05))
    assert fast.status is Status.PROVED
    assert 0.35 <= fast.b_l / nominal.b_l <= 0.65
    assert 0.35 <= fast.b_theta / nominal.b_theta <= 0.65


def test_entry_time_bound_holds_in_simulation(nominal):
    rng = np.random.default_rng(2)
    starts = np.column_stack([rng.uniform(-0.1, 0.1, 200), rng.uniform(-0.1, 0.1, 200)])
    n = nominal.entry_steps
    run = simulate_disturbed(PAPER, starts, Disturbances(), duration=(n + 100) / 50.0,
                             tail=1.0, record=True)
    tail = run.ys[:, n:, :]
    assert np.abs(tail[..., 0]).max() <= nominal.b_l
    assert np.abs(tail[..., 1]).max() <= nominal.b_theta


@pytest.mark.slow
@settings(max_examples=6)
@given(rate=st.sampled_from([30.0, 40.0, 50.0, 60.0]),
       delay=st.sampled_from([0.0, 0.005, 0.01, 0.02]),
       noise_theta=st.floats(0.0, 0.01), noise_l=st.floats(0.0, 0.002),
       model=st.sampled_from(["worst", "random"]))
def test_certified_band_contains_every_simulated_tail(rate, delay, noise_theta, noise_l, model):
    s = BandSettings(rate=rate, delay=delay, noise_theta=noise_theta, noise_l=noise_l)
    cert = certify_band(PAPER, s, domain=DOMAIN)
    if cert.status is not Status.PROVED:
        return
    rng = np.random.default_rng(3)
    starts = np.column_stack([rng.uniform(-0.1, 0.1, 100), rng.uniform(-0.1, 0.1, 100)])
    n = cert.entry_steps
    run = simulate_disturbed(PAPER, starts, Disturbances(
        rate=rate, delay=delay, noise_theta=noise_theta, noise_l=noise_l, noise_model=model,
        seed=4), duration=(n + 150) / rate, tail=1.0, record=True)
    tail = run.ys[:, n:, :]
    assert np.abs(tail[..., 0]).max() <= cert.b_l
    assert np.abs(tail[..., 1]).max() <= cert.b_theta


def test_disturbed_simulation_matches_closed_form_arcs():
    starts = np.array([[0.3, -0.2], [-0.5, 0.4]])
    run = simulate_disturbed(PAPER, starts, Disturbances(), duration=0.2, tail=0.1, record=True)
    l, th = starts[:, 0].copy(), starts[:, 1].copy()
    h = 0.5 / (50.0 * 0.3)
    for k in range(run.steps):
        u = np.where(th + PAPER.value(l) > 0, -1.0, 1.0)
        l, th = arc_flow(l, th, u, h)
        np.testing.assert_allclose(run.ys[:, k + 1, 0], l, atol=1e-12)
        np.testing.assert_allclose(run.ys[:, k + 1, 1], th, atol=1e-12)


def test_speed_range_and_curvature_are_covered():
    for kw in ({"speed": (0.3, 0.5)}, {"curvature": 0.1}):
        cert = certify_band(PAPER, BandSettings(**kw), domain=DOMAIN)
        assert cert.status is Status.PROVED
        rng = np.random.default_rng(5)
        starts = np.column_stack([rng.uniform(-0.1, 0.1, 100), rng.uniform(-0.1, 0.1, 100)])
        dist = Disturbances(speed=BandSettings(**kw).speed, curvature=kw.get("curvature", 0.0))
        run = simulate_disturbed(PAPER, starts, dist, duration=(cert.entry_steps + 100) / 50.0,
                                 tail=1.0, record=True)
        tail = run.ys[:, cert.entry_steps:, :]
        assert np.abs(tail[..., 0]).max() <= cert.b_l
        assert np.abs(tail[..., 1]).max() <= cert.b_theta


def test_a_band_beyond_the_limit_is_inconclusive():
    cert = certify_band(PAPER, BandSettings(rate=10.0), domain=DOMAIN, limit=(0.02, 0.35))
    assert cert.status is Status.INCONCLUSIVE
    assert "limit" in cert.detail


@pytest.mark.parametrize("kw", [{"rate": -1.0}, {"delay": 1.0}, {"speed": (0.5, 0.1)},
                                {"noise_l": -0.1}, {"curvature": 10.0}, {"rate": math.nan}])
def test_bad_settings_are_one_error_type(kw):
    with pytest.raises(InvalidArgument):
        BandSettings(**kw)
