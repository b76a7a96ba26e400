"""Obligation g-theorem-1, second route: hypotheses sampled on grids, random admissible and
inadmissible approach functions, and trajectories held on the manifold."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from friwalk_verify.derivations import theorem
from friwalk_verify.outcomes import Status

GRID = np.concatenate([-np.geomspace(6.0, 1e-4, 3000), np.geomspace(1e-4, 6.0, 3000)])


def family(kind: str, a: float, k: float):
    """Admissible (H1-H4) approach functions: value and slope."""
    if kind == "tanh":
        return (lambda l: a * np.tanh(k * l)), (lambda l: a * k / np.cosh(k * l) ** 2)
    if kind == "atan":
        return (lambda l: a * 2 / math.pi * np.arctan(k * l),
                lambda l: a * 2 / math.pi * k / (1 + (k * l) ** 2))
    return (lambda l: a * k * l / np.sqrt(1 + (k * l) ** 2),
            lambda l: a * k / (1 + (k * l) ** 2) ** 1.5)


admissible = st.tuples(st.sampled_from(["tanh", "atan", "alg"]), st.floats(0.05, 3.1),
                       st.floats(0.1, 5.0))


def vdot_manifold(d: np.ndarray, dp: np.ndarray, l: np.ndarray) -> np.ndarray:
    return -np.sin(d) * (l + d * dp)


@given(admissible)
def test_admissible_delta_has_negative_vdot_and_negation_positive(params) -> None:
    f, fp = family(*params)
    d, dp = f(GRID), fp(GRID)
    assert np.all(np.abs(d) < math.pi) and np.all(dp >= 0) and np.all(GRID * d > 0)
    assert np.all(vdot_manifold(d, dp, GRID) < 0)
    assert np.all(vdot_manifold(-d, -dp, GRID) > 0)


@given(admissible, st.floats(0.3, 4.0), st.sampled_from([1, -1]))
def test_v_decreases_along_simulated_manifold(params, l_abs: float, side: int) -> None:
    """Hold the walker on theta = -delta(l) with u = delta' sin(delta) and watch V."""
    f, fp = family(*params)

    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [math.sin(y[1]), float(fp(y[0]) * math.sin(f(y[0])))]

    l0 = side * l_abs
    sol = solve_ivp(rhs, (0.0, 2.0), [l0, -float(f(l0))], t_eval=np.linspace(0, 2, 41),
                    rtol=1e-11, atol=1e-13)
    ls, ths = sol.y
    # the manifold is not attracting under u_eq alone: the transverse error e = theta + delta
    # obeys e' ~ delta' cos(delta) e, so integration error grows at up to exp(a k t)
    assert np.max(np.abs(ths + f(ls))) < 1e-5
    v = 0.5 * (ls**2 + ths**2)
    assert np.all(np.diff(v) < 0)


def test_printed_hypotheses_fail_for_common_candidates() -> None:
    """Every sign-correct candidate violates the printed monotonicity clause P3."""
    for params in (("tanh", math.pi / 2, 1.0), ("atan", 1.0, 2.0), ("alg", 2.0, 0.5)):
        f, fp = family(*params)
        assert np.all(GRID * f(GRID) > 0)  # P4 holds
        assert np.any(-np.sign(GRID) * fp(GRID) < 0)  # P3 fails


@given(st.floats(-3.0, 3.0), st.lists(st.floats(0.0, 1.0), min_size=20, max_size=20),
       st.lists(st.floats(0.0, 1.0), min_size=20, max_size=20))
def test_any_function_with_printed_monotonicity_violates_sign(c: float, dec_right: list,
                                                               dec_left: list) -> None:
    """Random continuous piecewise-linear delta satisfying P3 (|delta| never increasing
    away from 0 in the printed sense): P4 fails at some knot."""
    right = c - np.cumsum(dec_right)  # non-increasing for l > 0
    left = c - np.cumsum(dec_left)  # non-decreasing for l < 0, read leftwards
    knots = np.concatenate([-np.arange(20, 0, -1) * 0.1, [0.0], np.arange(1, 21) * 0.1])
    values = np.concatenate([left[::-1], [c], right])
    # the linear pieces next to 0 are in the function; test P4 at their mid points too
    mids = 0.5 * (knots[:-1] + knots[1:])
    mid_values = 0.5 * (values[:-1] + values[1:])
    ls = np.concatenate([knots, mids])
    ds = np.concatenate([values, mid_values])
    nonzero = ls != 0
    assert np.any(ls[nonzero] * ds[nonzero] <= 0)


def test_paper_example_against_printed_and_corrected_hypotheses() -> None:
    f, fp = family("tanh", math.pi / 2, 1.0)
    h = 1e-6
    slope_fd = (f(1 + h) - f(1 - h)) / (2 * h)
    assert math.isclose(slope_fd, fp(1.0), rel_tol=1e-8)
    assert -slope_fd < 0  # P3 fails at l = 1
    verdict = theorem.example_hypotheses(theorem.sympy.pi / 2 * theorem.sympy.tanh(
        theorem.l_symbol()))
    assert verdict == {"continuous": True, "bounded": True, "monotone": True, "sign": True}


def test_convergence_on_manifold_without_monotonicity_while_v_increases() -> None:
    """g.6: H1, H2, H4 but not H3: l still converges on the manifold, yet V' > 0 somewhere."""
    def f(l):
        return 3 * l * np.exp(-2 * l**2) + 0.05 * np.tanh(l)

    def fp(l):
        return 3 * np.exp(-2 * l**2) * (1 - 4 * l**2) + 0.05 / np.cosh(l) ** 2

    assert np.all(np.abs(f(GRID)) < math.pi) and np.all(GRID * f(GRID) > 0)
    assert np.any(fp(GRID) < 0)  # H3 fails
    assert vdot_manifold(f(0.8), fp(0.8), 0.8) > 0  # the paper's V increases there
    sol = solve_ivp(lambda t, y: [-math.sin(f(y[0]))], (0.0, 60.0), [2.0],
                    t_eval=np.linspace(0, 60, 601), rtol=1e-10, atol=1e-12)
    assert np.all(np.diff(np.abs(sol.y[0])) <= 1e-10) and abs(sol.y[0][-1]) < 1e-3


def test_obligation_statuses() -> None:
    ob = theorem.derive()
    got = {r.id: r.status for r in ob.results}
    assert got == {"g.1": Status.ARGUED, "g.2": Status.REFUTED, "g.3": Status.PROVED,
                   "g.4": Status.PROVED, "g.5": Status.PROVED, "g.6": Status.ARGUED,
                   "g.7": Status.INCONCLUSIVE}
    assert set(theorem.CORRECTED_HYPOTHESES) == {"continuous", "bounded", "monotone", "sign"}


def test_paper_example_satisfies_corrected_hypotheses_on_a_grid() -> None:
    f, fp = family("tanh", math.pi / 2, 1.0)
    d, dp = f(GRID), fp(GRID)
    assert np.all(np.abs(d) < math.pi / 2)  # H2 with room
    assert np.all(dp > 0)  # H3
    assert np.all(GRID * d > 0)  # H4
    assert np.all(GRID * -d < 0)  # the negation fails H4
