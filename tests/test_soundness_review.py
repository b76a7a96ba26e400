"""The soundness review's second route (tools/soundness_route.py) and its judgements.

The route is checked against closed forms and a second integrator before it judges any verdict:
circle arcs against solve_ivp of l' = sin θ, θ' = u; the sliding time against the closed form of
δ = atan(l); and the judgements must be able to fail (a fabricated counterexample does not
replay).  Small efforts, a few designs: a few seconds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tools.soundness_review import designs, replays, review, starts
from tools.soundness_route import Law, _arcs_curved, _arcs_straight, simulate, wrap


def test_circle_arcs_land_where_solve_ivp_lands() -> None:
    law = Law("pi/2*tanh(2*l)")
    rng = np.random.default_rng(7)
    l0, th0 = rng.uniform(-3, 3, 6), rng.uniform(-math.pi, math.pi, 6)
    e0 = wrap(th0 + law.value(l0))
    u = np.where(e0 > 0, -1.0, 1.0)
    t_a, l_a, m_a, *_ = _arcs_straight(law, l0, th0, e0, u)
    t_b, l_b, m_b, *_ = _arcs_curved(law, l0, th0, e0, u)  # κ = 0: solve_ivp of the same law
    assert np.array_equal(m_a, m_b)
    np.testing.assert_allclose(t_a, t_b, atol=1e-8)
    np.testing.assert_allclose(l_a, l_b, atol=1e-8)


def test_sliding_time_matches_the_closed_form_of_atan() -> None:
    # δ = atan(l): sliding l' = -l/sqrt(1 + l²), so τ(l0 -> ε) = F(l0) - F(ε) with
    # F(l) = sqrt(1 + l²) + log(l / (1 + sqrt(1 + l²)))  (dF/dl = sqrt(1 + l²)/l)
    def big_f(x: float) -> float:
        return math.sqrt(1 + x * x) + math.log(x / (1 + math.sqrt(1 + x * x)))

    law = Law("atan(l)")
    r = simulate(law, np.array([3.0]), -law.value(np.array([3.0])), edge=6.0)
    assert r.why[0] == "ball" and r.segments[0] == 1
    assert r.time[0] == pytest.approx(big_f(3.0) - big_f(1e-3), rel=1e-7)


def test_a_start_at_the_origin_has_converged_at_time_zero() -> None:
    r = simulate(Law("pi/2*tanh(l)"), np.array([0.0]), np.array([0.0]), edge=3.0)
    assert r.why[0] == "ball" and r.time[0] == 0.0


def test_a_start_at_the_end_of_a_sliding_stretch_does_not_chatter() -> None:
    # 2.95 l / sqrt(1 + 4.06 l²) (verified by the transition graph) has |u_eq| = 1 at
    # l ≈ 0.13628 and slides towards the path there; the route once chattered in arcs of
    # 1e-21 at that point and gave up after 400 of them
    law = Law("2.95*l/sqrt(1 + 4.06*l**2)")
    l0 = np.array([0.13628005319806633] * 2)  # two starts of the dense attack that chattered
    th0 = np.array([-0.38767573464444727, -0.3876757336444472])  # on M, and 1e-9 above it
    assert abs(float(law.ueq(l0[:1])[0]) - 1.0) < 1e-8
    r = simulate(law, l0, th0, edge=15.0)
    assert list(r.why) == ["ball"] * 2 and r.segments.max() <= 3


def test_the_route_sees_the_three_ways_not_to_converge() -> None:
    ends, last = {}, {}
    for text in ("pi/2*tanh(l) + 0.1", "-pi/2*tanh(2*l)", "2.5*tanh(5*l)"):
        law = Law(text)
        l0, th0 = starts(law, (-3.0, 3.0), seed=1, dense=False)
        r = simulate(law, l0, th0, edge=8.0)
        ends[text], last[text] = set(r.why), r.last_l[r.why == "equilibrium"]
    assert ends["pi/2*tanh(l) + 0.1"] == {"equilibrium"}
    np.testing.assert_allclose(last["pi/2*tanh(l) + 0.1"], math.atanh(-0.2 / math.pi),
                               atol=1e-9)
    # the destabilising design: every start leaves, but those put on M at l = 0 exactly,
    # the unstable equilibrium at the origin
    assert ends["-pi/2*tanh(2*l)"] == {"edge", "equilibrium"}
    assert np.all(last["-pi/2*tanh(2*l)"] == 0.0)
    assert "cycle" in ends["2.5*tanh(5*l)"]


def test_a_fabricated_counterexample_does_not_replay() -> None:
    region = (-12.0, 12.0)
    ok, _ = replays("pi/2*tanh(l)", {"kind": "equilibrium", "l": [0.5, 0.5]}, region)
    assert not ok
    ok, _ = replays("pi/2*tanh(l)", {"kind": "periodic orbit", "l": 1.0, "theta": 0.0}, region)
    assert not ok
    ok, _ = replays("pi/2*tanh(l)", {"kind": "leaves region", "l": 1.0, "theta": 0.0,
                                     "time_bound": 50.0}, region)
    assert not ok


def test_review_agrees_on_a_verified_design() -> None:
    d = {"family": "test", "text": "pi/2*tanh(l)", "domain": (-3.0, 3.0), "curvature": None}
    rec = review(d, effort=300, seed=3)
    assert rec["status"] == "proved" and rec["converged"] == rec["starts"] > 1000
    assert rec["agree"] is True
    assert rec["worst_reach"] <= rec["reaching_time_bound"]
    assert rec["ode_cross_check"] == "40 of 40"


def test_a_certified_periodic_orbit_replays() -> None:
    from friwalk_verify import verify

    cl = verify("2.5*tanh(5*l)", domain=(-3.0, 3.0), simulation=False, gain=False,
                effort=100).to_dict()["closed_loop"]
    assert cl["status"] == "refuted" and cl["counterexample"]["kind"] == "periodic orbit"
    ok, why = replays("2.5*tanh(5*l)", cl["counterexample"], tuple(cl["region"]))
    assert ok, why


def test_the_designs_are_seeded_and_varied() -> None:
    ds = designs(2025)
    assert ds == designs(2025) and ds != designs(2026) and len(ds) >= 40
    assert len({d["family"] for d in ds}) >= 10
    assert sum(d["curvature"] is not None for d in ds) >= 3
    assert len({tuple(d["domain"]) for d in ds}) >= 4
    # some push past the turning limit: max |u_eq| > 1 on the domain (sampled)
    infeasible = 0
    for d in ds[:12]:
        law = Law(d["text"])
        grid = np.linspace(d["domain"][0], d["domain"][1], 20001)
        infeasible += bool(np.max(np.abs(law.ueq(grid))) > 1.0)
    assert infeasible >= 3
