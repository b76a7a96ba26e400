"""Obligation e-lyapunov, second route: V differentiated numerically along integrated
trajectories, and the paper's claims evaluated on simulated motion."""

from __future__ import annotations

import math

import numpy as np
import sympy
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from friwalk_verify.conventions import TURN_DEMAND, Action
from friwalk_verify.derivations import lyapunov
from friwalk_verify.model.symbols import l_symbol, theta_symbol
from friwalk_verify.outcomes import Status

L, TH = l_symbol(), theta_symbol()
VDOT = {a: sympy.lambdify((L, TH), lyapunov.lyapunov_derivative(u), "math")
        for a, u in TURN_DEMAND.items()}


def v_along(l0: float, th0: float, u: float, tau: float, n: int = 201):
    ts = np.linspace(0.0, tau, n)
    sol = solve_ivp(lambda t, y: [math.sin(y[1]), u], (0.0, tau), [l0, th0], t_eval=ts,
                    rtol=1e-12, atol=1e-12)
    return ts, sol.y, 0.5 * (sol.y[0] ** 2 + sol.y[1] ** 2)


@given(st.floats(-3, 3), st.floats(-3, 3), st.sampled_from(list(TURN_DEMAND)))
def test_vdot_closed_form_matches_finite_differences(l0: float, th0: float,
                                                     action: Action) -> None:
    h = 1e-5
    _, _, v = v_along(l0, th0, TURN_DEMAND[action], 2 * h, n=3)
    fd = (v[2] - v[0]) / (2 * h)
    # value at the mid point (tau = h) of the closed form
    _, y, _ = v_along(l0, th0, TURN_DEMAND[action], h, n=2)
    assert math.isclose(fd, VDOT[action](y[0][-1], y[1][-1]), abs_tol=1e-6)


def test_turning_state_counterexample_increases_v() -> None:
    _, _, v = v_along(2.0, 0.5, -1, 0.05, n=6)  # Turn Right from (2, 1/2)
    assert np.all(np.diff(v) > 0)


@given(st.floats(0.1, math.pi - 0.1), st.floats(0.2, 4.0), st.sampled_from([1, -1]))
def test_straight_state_on_approach_line_decreases_v(delta: float, l_abs: float,
                                                     side: int) -> None:
    l0 = side * l_abs
    tau = 0.9 * l_abs / math.sin(delta)  # stay on the same side of the path
    _, y, v = v_along(l0, -side * delta, 0, tau)
    assert np.all(np.diff(v) < 0)
    assert np.all(np.sign(y[0]) == side)


@given(st.floats(0.05, math.pi - 0.05), st.sampled_from(["sigma_R", "sigma_L"]))
def test_controlled_branch_decreases_v(theta0: float, branch: str) -> None:
    if branch == "sigma_R":
        l0, th0, u = math.cos(theta0) - 1, theta0, -1
    else:
        l0, th0, u = 1 - math.cos(theta0), -theta0, 1
    _, _, v = v_along(l0, th0, u, 0.999 * theta0, n=50)
    assert np.all(np.diff(v) < 0)


def test_obligation_statuses() -> None:
    ob = lyapunov.derive()
    assert ob.id == "e-lyapunov"
    got = {r.id: r.status for r in ob.results}
    assert got == {"e.1": Status.PROVED, "e.2": Status.PROVED, "e.3": Status.PROVED,
                   "e.4": Status.REFUTED, "e.5": Status.PROVED, "e.6": Status.REFUTED}
    assert all(ob.result(i).paper_statement for i in ("e.4", "e.6"))
