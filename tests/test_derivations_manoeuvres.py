"""Obligations c-manoeuvres and d-boundaries, second route: first integrals and boundary
functions evaluated along scipy-integrated manoeuvres; the numeric boundary module against the
derived expressions at Hypothesis points."""

from __future__ import annotations

import math

import numpy as np
import sympy
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from friwalk_verify.conventions import TURN_DEMAND, Action
from friwalk_verify.derivations import boundaries, manoeuvres
from friwalk_verify.model import boundary_functions as numeric
from friwalk_verify.model.kinematics import arc_flow
from friwalk_verify.model.symbols import delta_symbol, l_symbol, theta_symbol
from friwalk_verify.outcomes import Status

L, TH, D = l_symbol(), theta_symbol(), delta_symbol()
states = st.tuples(st.floats(-4.0, 4.0), st.floats(-math.pi, math.pi))
actions = st.sampled_from(list(manoeuvres.MOVING_ACTIONS))
deltas = st.floats(0.05, math.pi - 0.05)


def integrate(l0: float, th0: float, u: float, tau: float = 4.0, n: int = 41) -> np.ndarray:
    sol = solve_ivp(lambda t, y: [math.sin(y[1]), u], (0.0, tau), [l0, th0],
                    t_eval=np.linspace(0.0, tau, n), rtol=1e-11, atol=1e-12)
    assert sol.success
    return sol.y


@given(states, actions)
def test_first_integrals_constant_along_integrated_manoeuvres(state, action: Action) -> None:
    ls, ths = integrate(*state, TURN_DEMAND[action])
    h = sympy.lambdify((L, TH), manoeuvres.first_integral(action), "numpy")
    values = np.broadcast_to(h(ls, ths), ls.shape)
    assert np.ptp(values) < 1e-8


@given(states, actions)
def test_first_integral_is_not_trivially_constant(state, action: Action) -> None:
    """The first integral of one manoeuvre drifts along another one (the test can fail)."""
    other = {Action.TURN_RIGHT: Action.TURN_LEFT, Action.TURN_LEFT: Action.TURN_RIGHT,
             Action.GO_STRAIGHT: Action.TURN_LEFT}[action]
    ls, ths = integrate(*state, TURN_DEMAND[other])
    h = sympy.lambdify((L, TH), manoeuvres.first_integral(action), "numpy")
    assert np.ptp(np.broadcast_to(h(ls, ths), ls.shape)) > 1e-3


@given(states, actions, st.floats(0.0, 5.0))
def test_arc_flow_matches_integration(state, action: Action, tau: float) -> None:
    ls, ths = integrate(*state, TURN_DEMAND[action], tau=max(tau, 1e-9), n=2)
    l_c, th_c = arc_flow(state[0], state[1], TURN_DEMAND[action], tau)
    assert abs(float(l_c) - ls[-1]) < 1e-8 and abs(float(th_c) - ths[-1]) < 1e-8


_NUMERIC = {
    "sigma_R": lambda l, t, d: numeric.sigma_right(l, t),
    "sigma_L": lambda l, t, d: numeric.sigma_left(l, t),
    "sigma_N": numeric.sigma_negative,
    "sigma_P": numeric.sigma_positive,
}


_DERIVED = {k: sympy.lambdify((L, TH, D), e, "math")
            for k, e in boundaries.derived_boundaries().items()}


@given(states, deltas, st.sampled_from(sorted(_NUMERIC)))
def test_numeric_boundaries_match_derived(state, delta: float, name: str) -> None:
    f = _DERIVED[name]
    assert math.isclose(float(_NUMERIC[name](*state, delta)), f(*state, delta), abs_tol=1e-12)


@given(states, deltas, st.sampled_from(sorted(_NUMERIC)))
def test_boundaries_constant_along_their_manoeuvre(state, delta: float, name: str) -> None:
    action = boundaries.CONSERVED_BY[name]
    ls, ths = integrate(*state, TURN_DEMAND[action])
    assert np.ptp(_NUMERIC[name](ls, ths, delta)) < 1e-8


@given(deltas)
def test_corner_points_numerically(delta: float) -> None:
    c = math.cos(delta)
    assert abs(numeric.sigma_right(c - 1, delta)) < 1e-12
    assert abs(numeric.sigma_left(1 - c, -delta)) < 1e-12
    for sign in (1, -1):
        assert abs(numeric.sigma_negative(c - 1, sign * delta, delta)) < 1e-12
        assert abs(numeric.sigma_positive(1 - c, sign * delta, delta)) < 1e-12


@given(st.floats(0.1, math.pi - 0.1), st.sampled_from(["sigma_R", "sigma_L"]))
def test_controlled_branch_reaches_the_origin(theta0: float, branch: str) -> None:
    """Start on a Controlled branch; the branch's turn brings the walker to (0, 0)."""
    if branch == "sigma_R":
        l0, th0, u = math.cos(theta0) - 1, theta0, -1
    else:
        l0, th0, u = 1 - math.cos(theta0), -theta0, 1
    ls, ths = integrate(l0, th0, u, tau=theta0, n=2)
    assert abs(ls[-1]) < 1e-8 and abs(ths[-1]) < 1e-8


def test_trajectory_e_as_printed_moves_away_and_conventions_reach_the_branch() -> None:
    delta = math.pi / 3
    ls, _ = integrate(2.0, +delta, 0.0, tau=1.0)  # printed: straight at +delta, left of path
    assert np.all(np.diff(ls) > 0)
    ls, ths = integrate(2.0, -delta, 0.0, tau=10.0, n=2001)  # conventions: at -delta
    hit = np.argmax(numeric.sigma_left(ls, ths) <= 0)
    assert hit > 0 and abs(ls[hit] - (1 - math.cos(delta))) < 0.01


def test_obligation_statuses() -> None:
    c = manoeuvres.derive()
    assert [r.status for r in c.results] == [Status.PROVED] * 3
    d = boundaries.derive()
    assert [r.status for r in d.results] == [Status.PROVED, Status.PROVED, Status.PROVED,
                                             Status.SAMPLED, Status.REFUTED]


@given(states, st.floats(-0.5, 0.5).filter(lambda k: abs(k) > 0.05))
def test_turn_right_integral_drifts_on_a_curved_path_at_the_derived_rate(state, kappa) -> None:
    """c.3: along Turn Right on a path of curvature kappa, d/dtau (l - cos theta) is
    -kappa sin(theta) cos(theta) / (1 - kappa l), by finite differences of an integration."""
    l0, th0 = state
    if abs(1 - kappa * l0) < 0.3:
        return
    h = 1e-5
    sol = solve_ivp(lambda t, y: [math.sin(y[1]), -1 - kappa * math.cos(y[1]) / (1 - kappa * y[0])],
                    (0.0, 2 * h), [l0, th0], t_eval=[0.0, h, 2 * h], rtol=1e-12, atol=1e-13)
    ls, ths = sol.y
    h_vals = ls - np.cos(ths)
    fd = (h_vals[2] - h_vals[0]) / (2 * h)
    exact = -kappa * math.sin(ths[1]) * math.cos(ths[1]) / (1 - kappa * ls[1])
    assert math.isclose(fd, exact, abs_tol=1e-6)
