"""delta synthesis by an LP (cvxpy): second routes for the LP, and the certified check."""

from __future__ import annotations

import importlib.util
import math

import numpy as np
import pytest
from scipy.optimize import linprog

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import turn_demand_on_manifold
from friwalk_verify.optimal.synthesis import SLACK, SynthesisSettings, _solve_lp, synthesize_delta

R = 0.3  # turning radius of the default WalkerParameters (m)


@pytest.fixture(scope="module")
def straight():
    return synthesize_delta(domain=(-5.0, 5.0), margin=0.1, verify=False)


def _scipy_lp(knots, c_min, limit, kappa):
    """The same LP by scipy's HiGHS interface, built independently (A_ub x <= b_ub)."""
    n, dx = knots.size, np.diff(knots)
    w = np.zeros(n)
    w[:-1] += dx / 2
    w[1:] += dx / 2
    rows, rhs = [], []
    for j in range(n - 1):
        mono = np.zeros(n)
        mono[j + 1], mono[j] = 1.0, -1.0  # c_{j+1} - c_j <= 0
        rows.append(mono)
        rhs.append(0.0)
        slope = np.zeros(n)
        slope[j] = 1.0 + kappa * dx[j] / (1.0 - kappa * knots[j + 1])
        slope[j + 1] = -1.0
        rows.append(slope)
        rhs.append(limit * dx[j])
    bounds = [(1.0, 1.0)] + [(c_min, None)] * (n - 1)
    res = linprog(w, A_ub=np.array(rows), b_ub=np.array(rhs), bounds=bounds, method="highs")
    assert res.status == 0
    return res.x, res.fun


@pytest.mark.parametrize("kappa", [0.0, 0.3])
def test_lp_agrees_with_scipy_highs(kappa):
    knots = 4.0 * np.linspace(0.0, 1.0, 31) ** 2
    status, c, obj = _solve_lp(knots, 0.0, 0.9, kappa, "CLARABEL")
    assert status == "optimal"
    c2, obj2 = _scipy_lp(knots, 0.0, 0.9, kappa)
    assert obj == pytest.approx(obj2, rel=1e-6, abs=1e-7)
    np.testing.assert_allclose(c, c2, atol=1e-5)


def test_straight_path_lp_is_the_pointwise_closed_form():
    # without curvature the fastest feasible c is c(x) = max(0, 1 - (1 - margin) x) pointwise
    knots = 5.0 * np.linspace(0.0, 1.0, 41) ** 2
    status, c, _ = _solve_lp(knots, 0.0, 0.9, 0.0, "HIGHS")
    assert status == "optimal"
    np.testing.assert_allclose(c, np.maximum(0.0, 1.0 - 0.9 * knots), atol=1e-9)


def test_exported_delta_is_odd_monotone_and_feasible_on_a_dense_grid(straight):
    assert straight.status == "optimal" and straight.text is not None
    af = ApproachFunction.parse(straight.text)
    ls = np.linspace(-5.0, 5.0, 40001)
    d, s = af.value(ls), af.slope(ls)
    np.testing.assert_allclose(d, -af.value(-ls), atol=1e-14)
    assert af.value(np.array([0.0]))[0] == 0.0
    assert np.all(np.diff(d) > 0.0)
    assert np.max(d) <= math.pi / 2 + 1e-12
    demand = np.abs(turn_demand_on_manifold(d, s))
    assert np.max(demand) <= 0.9 - SLACK + 1e-9
    # and it is a fast approach: the LP's own optimum is approached (tail gap + repair only)
    assert straight.objective <= straight.exported_objective <= 1.15 * straight.objective


def test_curvature_bound_is_respected_for_both_signs_of_kappa():
    res = synthesize_delta(domain=(-2.0, 2.0), margin=0.1, curvature=1.0, verify=False)
    assert res.status == "optimal"
    kappa = 1.0 * R
    af = ApproachFunction.parse(res.text)
    ls = np.linspace(-2.0, 2.0, 20001)
    d, s = af.value(ls), af.slope(ls)
    for k in (kappa, -kappa):
        assert np.max(np.abs(turn_demand_on_manifold(d, s, ls, k))) <= 0.9
    # the curvature costs approach angle
    flat = synthesize_delta(domain=(-2.0, 2.0), margin=0.1, verify=False)
    assert res.objective > flat.objective


def test_infeasible_problems_are_reported_not_answered():
    # kappa = K R = 0.9: even on the path the walker needs |u| = 0.9 > 1 - margin - slack
    res = synthesize_delta(domain=(-1.0, 1.0), margin=0.1, curvature=3.0, verify=False)
    assert res.status == "infeasible_at_origin" and res.text is None and not res.success
    # kappa slightly below the limit: feasible at 0 but not on the first piece -> LP infeasible
    res = synthesize_delta(domain=(-1.0, 1.0), margin=0.1, curvature=0.8999 / R, verify=False)
    assert res.status == "infeasible" and res.text is None
    assert res.to_dict()["delta"] is None


def test_bad_input():
    with pytest.raises(InvalidArgument, match="margin"):
        synthesize_delta(domain=(-1, 1), margin=1.0)
    with pytest.raises(InvalidArgument, match="domain"):
        synthesize_delta(domain=(1, -1), margin=0.1)
    with pytest.raises(InvalidArgument, match="knots"):
        SynthesisSettings(knots=1)


@pytest.mark.slow
@pytest.mark.skipif(
    importlib.util.find_spec("friwalk_verify.check.verify") is None,
    reason="friwalk_verify.check.verify (issue #3, the check engineer's verify) is not importable",
)
def test_synthesised_delta_passes_check_with_bound_at_most_0_9():
    res = synthesize_delta(domain=(-5.0, 5.0), margin=0.1, verify=True)
    assert res.report is not None
    d = res.report.to_dict()
    assert d["feasible"] is True
    assert d["turn_demand_bound"] <= 0.9
    assert res.verification.status.value == "proved", res.verification


def test_a_piece_the_repair_cannot_fix_is_a_failure(monkeypatch):
    # kappa / (1 - kappa x) > limit on [0, 1] even for a flat piece (delta = 0, cos = 1): the
    # sweep must report the piece, and synthesize_delta must not export a delta
    from friwalk_verify.optimal import synthesis

    knots = np.array([0.0, 0.5, 1.0])
    kappa, limit = 0.45, 0.6
    # by hand, the flat demand kappa / (1 - kappa x1): 0.581 < 0.6 on piece 0, 0.818 on piece 1
    assert kappa / (1 - kappa * 0.5) < limit < kappa / (1 - kappa * 1.0)
    _, bad = synthesis._repair_t(knots, np.array([1.0, 0.9, 0.8]), limit, kappa, 1.0)
    assert bad == [1]
    _, ok = synthesis._repair_t(knots, np.array([1.0, 0.9, 0.8]), 0.9, 0.1, 1.0)
    assert ok == []
    monkeypatch.setattr(synthesis, "_repair_t", lambda *a: (np.zeros(a[0].size), [3]))
    res = synthesize_delta(domain=(-5.0, 5.0), margin=0.1, verify=False)
    assert res.status == "infeasible_after_repair" and res.text is None and not res.success
