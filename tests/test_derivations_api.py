"""The small reusable results of the derivations: turn demand and Lyapunov derivatives.

Each symbolic result is checked by a second, independent route: finite differences along a
numerically integrated trajectory that is held on the manifold by the derived control.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from friwalk_verify.derivations.feasibility import turn_demand_expression
from friwalk_verify.derivations.lyapunov import (
    controlled_branch_lyapunov_derivatives,
    manifold_lyapunov_derivative,
)
from friwalk_verify.derivations.symbols import delta_function
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.kinematics import frenet_rhs, turn_demand_on_manifold
from friwalk_verify.model.symbols import l_symbol, theta_symbol

L = l_symbol()
TH = theta_symbol()
KAPPA = sympy.Symbol("kappa", real=True)
PAPER = sympy.pi / 2 * sympy.tanh(L)


def test_turn_demand_closed_form_generic_delta() -> None:
    d = delta_function()
    expected = sympy.diff(d, L) * sympy.sin(d) + KAPPA * sympy.cos(d) / (1 - KAPPA * L)
    assert sympy.simplify(turn_demand_expression(d, KAPPA) - expected) == 0


def test_manifold_lyapunov_closed_form_generic_delta() -> None:
    d = delta_function()
    expected = -sympy.sin(d) * (L + d * sympy.diff(d, L))
    assert sympy.simplify(manifold_lyapunov_derivative(d) - expected) == 0
    # the equivalent control cancels the curvature
    assert sympy.simplify(manifold_lyapunov_derivative(d, KAPPA) - expected) == 0


def test_invalid_delta_is_rejected() -> None:
    with pytest.raises(InvalidArgument, match="delta_expr"):
        turn_demand_expression("pi/2*tanh(l)")
    with pytest.raises(InvalidArgument, match="delta_expr"):
        manifold_lyapunov_derivative(1.0)


def _hold_on_manifold(l0: float, kappa: float, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Integrate the Frenet model (kinematics.frenet_rhs) with u = the derived u_eq."""
    u_eq = sympy.lambdify(L, turn_demand_expression(PAPER, kappa), "numpy")
    delta = paper_delta()

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        dl, dth, _ = frenet_rhs(y[0], y[1], u_eq(y[0]), kappa)
        return [float(dl), float(dth)]

    y0 = [l0, -float(delta.value(l0))]
    ts = np.linspace(0.0, tau, 41)
    sol = solve_ivp(rhs, (0.0, tau), y0, t_eval=ts, rtol=1e-11, atol=1e-12)
    assert sol.success
    return ts, sol.y


@given(
    l0=st.floats(-3.0, 3.0).filter(lambda x: abs(x) > 0.05),
    kappa=st.sampled_from([0.0, 0.2, -0.3]),
)
def test_derived_control_keeps_walker_on_manifold_and_vdot_matches(l0: float, kappa: float) -> None:
    """Second route: integrate with u_eq and watch theta + delta(l) stay 0, and V decrease at
    the derived rate."""
    ts, (ls, ths) = _hold_on_manifold(l0, kappa, 0.5)
    if np.any(np.abs(1 - kappa * ls) < 0.2):  # stay clear of the path's centre of curvature
        return
    delta = paper_delta()
    assert np.max(np.abs(ths + delta.value(ls))) < 1e-8
    v = 0.5 * (ls**2 + ths**2)
    vdot_fd = np.gradient(v, ts, edge_order=2)
    vdot = sympy.lambdify(L, manifold_lyapunov_derivative(PAPER, kappa), "numpy")(ls)
    assert np.max(np.abs(vdot_fd[2:-2] - vdot[2:-2])) < 1e-4


@given(st.floats(-3.9, 3.9))  # the Frenet frame is singular at 1 - kappa l = 0 (l = 4 below)
def test_turn_demand_agrees_with_kinematics_helper(l0: float) -> None:
    """The derived expression and the numeric helper of kinematics.py (typed independently)."""
    for kappa in (0.0, 0.25):
        u = float(sympy.lambdify(L, turn_demand_expression(PAPER, kappa))(l0))
        d = paper_delta()
        ref = float(turn_demand_on_manifold(d.value(l0), d.slope(l0), l0, kappa))
        assert math.isclose(u, ref, rel_tol=1e-12, abs_tol=1e-12)


def test_controlled_branches_closed_form_and_sign() -> None:
    branches = controlled_branch_lyapunov_derivatives()
    assert set(branches) == {"sigma_R", "sigma_L"}
    assert sympy.simplify(branches["sigma_R"] - ((sympy.cos(TH) - 1) * sympy.sin(TH) - TH)) == 0
    assert sympy.simplify(branches["sigma_L"] - ((1 - sympy.cos(TH)) * sympy.sin(TH) + TH)) == 0
    grid = np.linspace(1e-6, math.pi - 1e-6, 2001)
    assert np.all(sympy.lambdify(TH, branches["sigma_R"])(grid) < 0)
    assert np.all(sympy.lambdify(TH, branches["sigma_L"])(-grid) < 0)


@given(st.floats(0.05, math.pi - 0.05), st.sampled_from(["sigma_R", "sigma_L"]))
def test_controlled_branch_vdot_matches_integrated_arc(theta0: float, branch: str) -> None:
    """Second route: ride the branch with the closed-form arc and differentiate V numerically."""
    from friwalk_verify.model.kinematics import arc_flow

    u, th0 = (-1, theta0) if branch == "sigma_R" else (+1, -theta0)
    l0 = math.cos(th0) - 1 if branch == "sigma_R" else 1 - math.cos(th0)
    h = 1e-5
    ls, ths = arc_flow(l0, th0, u, np.array([-h, h]))
    v = 0.5 * (ls**2 + ths**2)
    fd = (v[1] - v[0]) / (2 * h)
    exact = float(controlled_branch_lyapunov_derivatives()[branch].subs(TH, th0))
    assert math.isclose(fd, exact, abs_tol=1e-8)


def test_controlled_branch_table_matches_the_derived_branches() -> None:
    """The text table used by the certifier agrees with the branches solved from sigma = 0."""
    from friwalk_verify.derivations.lyapunov import CONTROLLED_BRANCHES, _branch_l

    for name, (u, l_text, (a, b)) in CONTROLLED_BRANCHES.items():
        expr = sympy.sympify(l_text, locals={"theta": TH})  # trusted constant text, test only
        assert sympy.simplify(expr - _branch_l(name)) == 0
        assert u == (-1 if name == "sigma_R" else 1)
        assert (a, b) == (("0", "pi") if name == "sigma_R" else ("-pi", "0"))


def test_bad_kappa_is_rejected() -> None:
    with pytest.raises(InvalidArgument, match="kappa"):
        turn_demand_expression(PAPER, "0.5")
    with pytest.raises(InvalidArgument, match="kappa"):
        manifold_lyapunov_derivative(PAPER, kappa=True)


def test_sign_machinery_is_not_trivially_true() -> None:
    """Negative controls: the symbolic sign decisions reject what is not negative."""
    from friwalk_verify.derivations.signs import (
        branch_vdot_negative,
        manifold_vdot_negative_under_h2_h4,
        sin_sign_on,
    )

    d = delta_function()
    vdot = manifold_lyapunov_derivative(d)
    assert manifold_vdot_negative_under_h2_h4(vdot)[0]
    assert not manifold_vdot_negative_under_h2_h4(-vdot)[0]
    assert not manifold_vdot_negative_under_h2_h4(-sympy.sin(d) * (L - d * sympy.diff(d, L)))[0]
    b = controlled_branch_lyapunov_derivatives()
    assert branch_vdot_negative(b["sigma_R"], TH, +1)
    assert not branch_vdot_negative(b["sigma_R"], TH, -1)
    assert not branch_vdot_negative(-b["sigma_L"], TH, -1)
    assert (sin_sign_on(0, sympy.pi), sin_sign_on(-sympy.pi, 0), sin_sign_on(0, 4)) == (1, -1, 0)
