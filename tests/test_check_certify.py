"""Certified feasibility, hypotheses and Lyapunov certificates, each checked by a second route.

Second routes: scipy's bounded scalar optimiser and root finder on the closed-form turn demand
of ``pi/2 tanh(k l)``, dense numpy sampling, and the scaling identity u_k(l) = k u_1(k l).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq, minimize_scalar

from friwalk_verify.certify.theorem.feasibility import certify_feasibility
from friwalk_verify.certify.theorem.gain import largest_feasible_gain
from friwalk_verify.certify.theorem.hypotheses import check_hypotheses
from friwalk_verify.certify.theorem.lyapunov import certify_negative, lyapunov_outcomes
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.expression import parse_expression
from friwalk_verify.model.symbols import l_symbol
from friwalk_verify.outcomes import Status

L = l_symbol()
DOMAIN = (-10.0, 10.0)


def u_tanh(l: np.ndarray | float, k: float = 1.0) -> np.ndarray:
    """Closed form: u_eq of delta = pi/2 tanh(k l) is k pi/2 sech^2(k l) sin(pi/2 tanh(k l))."""
    t = np.tanh(k * np.asarray(l, dtype=float))
    return k * np.pi / 2 * (1 - t**2) * np.sin(np.pi / 2 * t)


def scipy_max(k: float = 1.0) -> tuple[float, float]:
    res = minimize_scalar(
        lambda x: -u_tanh(x, k), bounds=(0.0, 3.0), method="bounded", options={"xatol": 1e-12}
    )
    return float(-res.fun), float(res.x)


def test_paper_delta_is_feasible_with_a_tight_certified_bound() -> None:
    cert = certify_feasibility(sympy.pi / 2 * sympy.tanh(L), DOMAIN)
    true_max, argmax = scipy_max()
    assert cert.outcome.status is Status.PROVED
    assert cert.bound >= true_max >= cert.maximum - 1e-12
    assert cert.bound - true_max < 1e-6
    assert abs(abs(cert.argmax) - argmax) < 1e-3
    assert cert.bound == pytest.approx(0.8355, abs=1e-4) and abs(cert.argmax) == pytest.approx(
        0.58, abs=0.01
    )
    assert cert.infeasible_intervals == ()


def test_gain_125_is_infeasible_on_two_symmetric_intervals_with_accurate_endpoints() -> None:
    cert = certify_feasibility(sympy.pi / 2 * sympy.tanh(sympy.Rational(5, 4) * L), DOMAIN)
    assert cert.outcome.status is Status.REFUTED
    assert cert.outcome.counterexample["turn_demand"] > 1
    assert len(cert.infeasible_intervals) == 2
    (a0, b0), (a1, b1) = cert.infeasible_intervals
    assert a0 == pytest.approx(-b1, abs=1e-6) and b0 == pytest.approx(-a1, abs=1e-6)
    _, peak = scipy_max(1.25)
    lo = brentq(lambda x: u_tanh(x, 1.25) - 1, 0.0, peak, xtol=1e-14)
    hi = brentq(lambda x: u_tanh(x, 1.25) - 1, peak, 3.0, xtol=1e-14)
    assert abs(a1 - lo) < 1e-6 and abs(b1 - hi) < 1e-6
    assert a1 < 0.5 < b1


def test_largest_feasible_gain_matches_the_scaling_identity() -> None:
    gain = largest_feasible_gain(sympy.pi / 2 * sympy.tanh(L), DOMAIN)
    # u_k(l) = k u_1(k l), so k* = 1 / max u_1 (the maximiser lies inside k*·DOMAIN).
    k_star = 1.0 / scipy_max()[0]
    assert gain.outcome.status is Status.PROVED
    assert gain.k_feasible <= k_star <= gain.k_infeasible
    assert gain.k_infeasible - gain.k_feasible < 1e-6
    assert k_star == pytest.approx(1.197, abs=1e-3)


def test_curvature_term_is_the_worst_case_over_kappa() -> None:
    kappa = 0.03
    cert = certify_feasibility(sympy.pi / 2 * sympy.tanh(L), DOMAIN, kappa_max=kappa)
    l = np.linspace(*DOMAIN, 200_001)
    t = np.tanh(l)
    base = np.pi / 2 * (1 - t**2) * np.sin(np.pi / 2 * t)
    worst = max(
        np.max(np.abs(base + s * kappa * np.cos(np.pi / 2 * t) / (1 - s * kappa * l)))
        for s in (-1, 1)
    )
    assert cert.bound >= worst and cert.bound - worst < 1e-6
    with pytest.raises(InvalidArgument):
        certify_feasibility(sympy.pi / 2 * sympy.tanh(L), DOMAIN, kappa_max=0.2)


@settings(max_examples=15)
@given(
    family=st.sampled_from(["tanh", "atan", "sin"]),
    a=st.floats(0.1, 1.5),
    b=st.floats(0.1, 3.0),
    lo=st.floats(-12.0, -0.5),
    hi=st.floats(0.5, 12.0),
)
def test_certified_bound_is_never_below_a_dense_sampled_maximum(
    family: str, a: float, b: float, lo: float, hi: float
) -> None:
    ra, rb = sympy.Rational(a).limit_denominator(1000), sympy.Rational(b).limit_denominator(1000)
    expr = ra * getattr(sympy, family)(rb * L)
    cert = certify_feasibility(expr, (lo, hi))
    f = sympy.lambdify(L, sympy.diff(expr, L) * sympy.sin(expr), "numpy")
    xs = np.linspace(lo, hi, 100_001)
    sampled = float(np.max(np.abs(f(xs))))
    assert cert.bound >= sampled
    assert cert.bound - sampled < 1e-4 * max(1.0, sampled)  # sampling at step ~2e-4


def test_paper_hypotheses_corrected_and_printed_readings() -> None:
    out = check_hypotheses(sympy.pi / 2 * sympy.tanh(L), DOMAIN)
    for name in ("continuous", "bounded", "monotone", "sign"):
        assert out[name].status is Status.PROVED, (name, out[name])
    printed = out["printed_monotone"]
    assert printed.status is Status.REFUTED
    x = printed.counterexample["l"]
    assert x != 0 and -np.sign(x) * (np.pi / 2) * (1 - np.tanh(x) ** 2) < 0  # second route


def test_negated_paper_delta_is_refuted_with_true_counterexamples() -> None:
    out = check_hypotheses(-sympy.pi / 2 * sympy.tanh(L), DOMAIN)
    sign = out["sign"]
    assert sign.status is Status.REFUTED
    x = sign.counterexample["l"]
    assert x * (-np.pi / 2 * np.tanh(x)) <= 0
    assert out["monotone"].status is Status.REFUTED
    lyap = lyapunov_outcomes(-sympy.pi / 2 * sympy.tanh(L), DOMAIN)["manifold"]
    assert lyap.status is Status.REFUTED
    p = lyap.counterexample["point"]
    d = -np.pi / 2 * np.tanh(p)
    dd = -np.pi / 2 * (1 - np.tanh(p) ** 2)
    assert -np.sin(d) * (p + d * dd) > 0  # V' > 0 there, by the closed form


@pytest.mark.parametrize(
    ("text", "name", "status"),
    [
        ("sign(l)*(1 + Abs(l))", "continuous", Status.REFUTED),
        ("l**3", "bounded", Status.REFUTED),
        ("atan(l) + 0.1", "sign", Status.REFUTED),
        ("Max(Min(2*l, 1.5), -1.5)", "monotone", Status.PROVED),
        ("Max(Min(2*l, 1.5), -1.5)", "sign", Status.PROVED),
        ("-atan(l)", "monotone", Status.REFUTED),
        ("pi*l/10", "bounded", Status.REFUTED),  # |delta(10)| = pi exactly: decided by sympy
        ("sign(l)*acos(Max(1 - 0.9*Abs(l), 0.2))", "continuous", Status.PROVED),
        ("sign(l)*acos(Max(1 - 0.9*Abs(l), 0.2))", "sign", Status.PROVED),
    ],
)
def test_hypotheses_on_other_functions(text: str, name: str, status: Status) -> None:
    out = check_hypotheses(parse_expression(text), DOMAIN)[name]
    assert out.status is status, out
    if status is Status.REFUTED and name == "continuous":
        jump = out.counterexample
        assert abs(jump["l"]) < 1e-6 and jump["left_limit"] * jump["right_limit"] < 0


def test_lyapunov_certificates_for_the_paper_delta_cover_every_region() -> None:
    out = lyapunov_outcomes(sympy.pi / 2 * sympy.tanh(L), (-30.0, 30.0))
    assert set(out) == {"manifold", "sigma_R", "sigma_L"}
    for name, outcome in out.items():
        assert outcome.status is Status.PROVED, (name, outcome)
        assert outcome.margin is not None and outcome.margin > 0
    # Second route: sampled V' on the manifold is negative away from 0 (never the proof).
    l = np.linspace(-30, 30, 60_001)
    l = l[np.abs(l) > 1e-6]
    d = np.pi / 2 * np.tanh(l)
    dd = np.pi / 2 * (1 - np.tanh(l) ** 2)
    assert np.all(-np.sin(d) * (l + d * dd) < 0)


def test_certify_negative_refutes_a_function_positive_somewhere() -> None:
    theta = sympy.Symbol("theta", real=True)
    out = certify_negative(
        -(theta**2) + sympy.Rational(1, 5) * theta**4, theta, -3.0, 3.0, what="g"
    )
    assert out.status is Status.REFUTED
    p = out.counterexample["point"]
    assert -(p**2) + 0.2 * p**4 >= 0
    ok = certify_negative(-(theta**2) * (1 + theta**2), theta, -3.0, 3.0, what="g")
    assert ok.status is Status.PROVED
    assert math.isfinite(ok.margin)
