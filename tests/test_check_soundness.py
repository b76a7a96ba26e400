"""Regression tests for the soundness bugs of issue 11 §3 (certification side).

Each test failed before its fix.  Expected values come from a second route: a closed form
derived by hand and evaluated with mpmath, never from a run of the certifier itself.
"""

from __future__ import annotations

import json
import math

import mpmath
import pytest
import sympy

from friwalk_verify.certify.interval.branch_and_bound import maximise, signed
from friwalk_verify.certify.interval.counterexample import PointValue, evaluate_at
from friwalk_verify.certify.interval.enclosure import RealFunction, box, compile_enclosure
from friwalk_verify.certify.theorem import feasibility as feasibility_module
from friwalk_verify.certify.theorem.feasibility import certify_feasibility
from friwalk_verify.cli import main
from friwalk_verify.model.expression import parse_expression
from friwalk_verify.model.symbols import l_symbol
from friwalk_verify.outcomes import Status

L = l_symbol()
SINGULAR = "1 + 0.5*l*(l**2+l**4)**(-1/2)"  # = 1 + 1/(2 sqrt(1 + l^2)) for l > 0; 0/0 at l = 0


def _singular_sup() -> tuple[float, float]:
    """Second route: sup |u_eq| on (0, 2] for SINGULAR from its hand-derived closed form.

    For l > 0, delta = 1 + 1/(2 sqrt(1 + l^2)), delta' = -l / (2 (1 + l^2)^(3/2)) and
    u_eq = delta' sin(delta); the maximiser solves d|u_eq|/dl = 0 (mpmath, 30 digits).
    """
    mpmath.mp.dps = 30

    def u(x):
        return x / (2 * (1 + x**2) ** 1.5) * mpmath.sin(1 + 1 / (2 * mpmath.sqrt(1 + x**2)))

    x = mpmath.findroot(lambda x: mpmath.diff(u, x), 0.7)
    assert 0 < x < 2 and u(x) > u(mpmath.mpf(2)) and u(x) > u(mpmath.mpf("1e-3"))
    return float(x), float(u(x))


def test_a_zero_base_with_a_negative_exponent_is_undefined_not_infinite() -> None:
    pole = compile_enclosure(parse_expression("(l**2 + l**4)**(-1/2)"), L)
    assert not pole(0.0).defined  # was the interval [inf, inf]
    near = pole(box(0.0, 0.5))
    assert near.defined and near.lo > 0 and not near.hi.is_finite()  # a one-sided bound
    product = compile_enclosure(parse_expression("l*(l**2 + l**4)**(-1/2)"), L)
    assert not product(0.0).defined  # 0 * inf was taken as 0 at the point


def test_a_point_where_the_function_is_undefined_gives_no_lower_bound() -> None:
    fn = RealFunction.build(parse_expression("(l**2 + l**4)**(-1/2)"), L)
    best = maximise(signed(fn), 0.0, 1.0)
    assert math.isfinite(best.lower) and best.argmax > 0.0  # was inf, "attained" at l = 0
    x = best.argmax
    assert best.lower <= 1 / (x * math.sqrt(1 + x * x)) * (1 + 1e-12)  # true value there
    assert 0.0 in best.unevaluated and best.upper == math.inf  # unbounded: no upper bound


def test_singular_delta_is_not_falsely_refuted_and_the_undefined_point_is_named() -> None:
    cert = certify_feasibility(parse_expression(SINGULAR), (0.0, 2.0))
    where, sup = _singular_sup()
    assert cert.outcome.status is Status.PROVED  # was REFUTED, "|u_eq| = inf > 1 at l = 0"
    assert sup <= cert.bound <= sup + 1e-6
    assert cert.argmax == pytest.approx(where, abs=1e-3)
    assert cert.undefined_at == (0.0,)
    assert evaluate_at(parse_expression(SINGULAR), L, 0.0).defined is False  # 0/0 indeed
    assert cert.outcome.scope == "l in [0, 2] \\ {0}"


def test_singular_delta_cli_reports_undefined_not_a_bound(capsys) -> None:
    code = main(["check", "--json", "--no-simulation", "--domain", "0", "2", "--", SINGULAR])
    data = json.loads(capsys.readouterr().out)
    assert data["feasibility"]["status"] == "proved"
    assert data["feasible"] is True
    assert data["turn_demand_undefined_at"] == [0.0]
    assert data["turn_demand_bound"] == pytest.approx(_singular_sup()[1], abs=1e-6)
    # delta itself is undefined at l = 0: continuity is refuted there, a true counterexample
    assert data["hypotheses"]["continuous"]["status"] == "refuted"
    assert data["hypotheses"]["continuous"]["counterexample"]["l"] == 0.0
    # the verdict rests on the closed loop, which needs a continuous delta: not decided
    assert data["closed_loop"]["status"] == "inconclusive"
    assert "continuous" in data["closed_loop"]["detail"]
    assert code == 3


def test_a_refutation_needs_the_independent_evaluation(monkeypatch) -> None:
    infeasible = sympy.pi / 2 * sympy.tanh(sympy.Rational(5, 4) * L)  # max |u_eq| ~ 1.04 > 1
    assert certify_feasibility(infeasible, (-10.0, 10.0)).outcome.status is Status.REFUTED

    def unconfirmed(expr, var, x):
        return PointValue(x=x, value=None, text="not decided", defined=None)

    monkeypatch.setattr(feasibility_module, "evaluate_at", unconfirmed)
    cert = certify_feasibility(infeasible, (-10.0, 10.0))
    assert cert.outcome.status is Status.INCONCLUSIVE
    assert "independent evaluation does not confirm" in cert.outcome.detail


def test_a_refuted_feasibility_lists_a_spike_narrower_than_the_resolution() -> None:
    # u_eq = 10 sech(y)^2 sin(1 + 1e-9 tanh y), y = 1e10 (l - 1): |u_eq| > 1 iff
    # cosh(y)^2 < 10 sin(1 + 1e-9 tanh y), i.e. |l - 1| < ~1.7275e-10 (mpmath below).
    cert = certify_feasibility(parse_expression("1 + 1e-9*tanh(1e10*(l-1))"), (0.0, 2.0))
    assert cert.outcome.status is Status.REFUTED
    assert cert.intervals_decided  # the list is complete...
    ((a, b),) = cert.infeasible_intervals  # ...and not empty (it was, for a refuted claim)
    mpmath.mp.dps = 40
    edge = mpmath.findroot(
        lambda y: (
            10 * mpmath.sech(y) ** 2 * mpmath.sin(1 + mpmath.mpf("1e-9") * mpmath.tanh(y)) - 1
        ),
        1.7,
    )
    half = float(edge) * 1e-10
    assert a == pytest.approx(1 - half, abs=2 * cert.endpoint_tolerance + 1e-15)
    assert b == pytest.approx(1 + half, abs=2 * cert.endpoint_tolerance + 1e-15)


def test_a_refuted_feasibility_never_has_an_empty_list(monkeypatch) -> None:
    """When the level set cannot resolve a crossing, the refuting point is still listed and
    the list is marked incomplete, in JSON and Markdown."""
    from friwalk_verify.certify.interval import level_set as level_module
    from friwalk_verify.check.verify import verify

    real = level_module.level_set

    def coarse(objective, lo, hi, **kw):  # a level set that resolves nothing
        result = real(objective, lo, hi, **{**kw, "max_boxes": 3})
        return level_module.LevelSet(
            intervals=(),
            tolerance=result.tolerance,
            decided=False,
            boxes=result.boxes,
            undecided=((lo, hi),),
        )

    monkeypatch.setattr(feasibility_module, "level_set", coarse)
    report = verify("pi/2*tanh(5/4*l)", simulation=False, gain=False)
    data = report.to_dict()
    assert data["feasibility"]["status"] == "refuted"
    assert data["infeasible_intervals"]  # the refuting point at least
    assert data["infeasible_intervals_complete"] is False
    assert "**incomplete**" in report.to_markdown()


def test_every_proved_claim_names_its_set() -> None:
    from friwalk_verify.check.verify import verify

    report = verify("pi/2*tanh(l)", simulation=False, gain=False)
    data = report.to_dict()
    rows = {**data["hypotheses"], **data["lyapunov"], "feasible": data["feasibility"]}
    for name, row in rows.items():
        assert row["status"] == "proved", name
        assert row["scope"].startswith(("l in [-10, 10]", "theta in [")), (name, row["scope"])
    assert data["lyapunov"]["manifold"]["scope"] == (
        "l in [-10, 10] \\ {0} (next to 0 by the Taylor argument of certify/interval/origin.py)"
    )
    assert data["hypotheses"]["continuous"]["scope"] == "l in [-10, 10]"
    markdown = report.to_markdown()
    assert "whole domain" not in markdown + report.to_json()
    assert "| l in [-10, 10] \\ {0} (next to 0 by the Taylor argument" in markdown


def test_continuity_needs_every_subexpression_defined_not_only_the_whole() -> None:
    """Min(2, 1/(l - 1)) encloses finitely on [1, 3] although 1/(l - 1) has a pole at 1."""
    from friwalk_verify.certify.theorem.hypotheses import check_continuous

    expr = parse_expression("1 + Min(1/(l-1), 2)")
    assert evaluate_at(expr, L, 1.0).defined is False  # second route: exact substitution
    out = check_continuous(expr, L, 1.0, 3.0)
    assert out.status is Status.REFUTED  # was PROVED
    assert out.counterexample["l"] == 1.0
    assert check_continuous(expr, L, 1.5, 3.0).status is Status.PROVED
