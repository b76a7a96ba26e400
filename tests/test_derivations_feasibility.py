"""Obligation f-feasibility, second route: the maximum turn demand of the paper's example by
scipy (root of du/dl and dense sampling), and trajectories held on the manifold."""

from __future__ import annotations

import math

import numpy as np
import sympy
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from friwalk_verify.derivations import feasibility
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.kinematics import frenet_rhs, turn_demand_on_manifold
from friwalk_verify.outcomes import Status

DELTA = paper_delta()


def u_num(l: np.ndarray) -> np.ndarray:
    return turn_demand_on_manifold(DELTA.value(l), DELTA.slope(l))


def test_maximum_by_scipy_root_and_dense_sampling() -> None:
    """Independent of sympy: brentq on a central-difference derivative, and a dense grid."""
    def du(l: float) -> float:
        h = 1e-6
        return float((u_num(np.array(l + h)) - u_num(np.array(l - h))) / (2 * h))

    l_star = brentq(du, 0.3, 1.0, xtol=1e-12)
    grid = np.linspace(-8, 8, 1_600_001)
    u = np.abs(u_num(grid))
    i = int(np.argmax(u))
    m = feasibility.paper_maximum()
    assert abs(abs(grid[i]) - l_star) < 2e-5
    assert abs(u[i] - float(u_num(np.array(l_star)))) < 1e-9
    assert abs(m["l_root"] - l_star) < 1e-6 and abs(m["u_root"] - u[i]) < 1e-9
    assert round(m["u_root"], 4) == 0.8355 and round(m["l_root"], 4) == 0.5836
    # the symbolic bound of f.4 holds and is not tight
    assert u.max() <= math.pi**2 / (6 * math.sqrt(3))
    # k_max: the scaled function is feasible just below and infeasible just above
    for k, feasible in ((0.999 * m["k_max"], True), (1.001 * m["k_max"], False)):
        uk = k * u_num(k * grid)
        assert bool(np.max(np.abs(uk)) <= 1.0) is feasible


@given(st.floats(-3.0, 3.0).filter(lambda x: abs(x) > 0.05))
def test_delta_dot_on_manifold_is_minus_u_eq(l0: float) -> None:
    """f.2 numerically: along a trajectory held on the manifold, R/v d delta/dt = -u_eq."""
    u_eq = sympy.lambdify(feasibility.l_symbol(),
                          feasibility.turn_demand_expression(sympy.pi / 2 * sympy.tanh(
                              feasibility.l_symbol())), "math")
    sol = solve_ivp(lambda t, y: [math.sin(y[1]), u_eq(y[0])], (0.0, 0.2),
                    [l0, -float(DELTA.value(l0))], dense_output=True, rtol=1e-12, atol=1e-12)
    h = 1e-5
    t = 0.1
    d_dot = (DELTA.value(sol.sol(t + h)[0]) - DELTA.value(sol.sol(t - h)[0])) / (2 * h)
    assert math.isclose(float(d_dot), -u_eq(sol.sol(t)[0]), abs_tol=1e-6)


def test_curved_counterexample_saturated_walker_leaves_manifold() -> None:
    """f.3: on kappa = 0.9 at l = 0.3, holding the manifold needs |u| > 1 although the
    straight-path condition holds; a walker saturated at |u| <= 1 leaves the manifold."""
    kappa, l0 = 0.9, 0.3
    u_req = float(turn_demand_on_manifold(DELTA.value(l0), DELTA.slope(l0), l0, kappa))
    straight = float(abs(DELTA.slope(l0) * np.sin(DELTA.value(l0))))
    assert straight <= 1.0 < u_req
    y0 = [l0, -float(DELTA.value(l0))]

    def rhs(t: float, y: np.ndarray) -> list[float]:
        dl, dth, _ = frenet_rhs(y[0], y[1], 1.0, kappa)  # the most the walker can turn left
        return [float(dl), float(dth)]

    sol = solve_ivp(rhs, (0.0, 0.3), y0, rtol=1e-10, atol=1e-12)
    l_end, th_end = sol.y[:, -1]
    assert th_end + float(DELTA.value(l_end)) < -1e-3  # fell behind the manifold


def test_obligation_statuses() -> None:
    ob = feasibility.derive()
    assert [r.status for r in ob.results] == [Status.PROVED, Status.PROVED, Status.REFUTED,
                                              Status.PROVED, Status.SAMPLED]


def test_f3_without_a_counterexample_at_the_witness_is_inconclusive_not_proved(
    monkeypatch,
) -> None:
    """One state that is not a counterexample proves nothing about sufficiency."""
    monkeypatch.setitem(feasibility.CURVED_COUNTEREXAMPLE, "kappa", sympy.Integer(0))
    f3 = feasibility.derive().result("f.3")
    assert f3.status is Status.INCONCLUSIVE and f3.why and not f3.counterexample
