"""Property test of the closed-loop certificate on designs with infeasible stretches (issue 18).

Hypothesis draws δ from a·tanh(b·l), a·atan(b·l) and the saturation ``Max(Min(k*l, s), -s)``,
optionally plus an offset ``c`` or ``c*tanh(l)``, and keeps those whose *certified*
feasibility (``certify/theorem/feasibility.py``) finds ``|u_eq| > 1`` somewhere of the reach
region.  Each verdict of :func:`certify_closed_loop` is checked by an independent route,
:mod:`benchmarks.filippov_reference` (``solve_ivp`` with events on ``e = 0``, ``e = ±π`` and the
end of sliding; no code of the engine):

* ``PROVED``: every start of a 7 x 7 grid of the domain converges;
* ``REFUTED``: the counterexample replays (an equilibrium: the sliding motion from ``l*`` stays
  within 1e-6 and the start does not converge; a periodic orbit: the start does not converge
  and stays bounded; leaves region: ``|l|`` grows past the region's edge).

The fraction of designs decided is printed (``pytest -s``) and is a Hypothesis ``event``
(``--hypothesis-show-statistics``); it is sampled evidence about the certificate's reach, not a
claim of the certificate.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, example, given, settings
from hypothesis import strategies as st

from benchmarks.filippov_reference import ScalarLaw, run, slide
from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop, reach_region
from friwalk_verify.certify.theorem.feasibility import certify_feasibility
from friwalk_verify.model.expression import parse_expression
from friwalk_verify.outcomes import Status

DOMAIN = (-2.0, 2.0)
EFFORT = 1000  # arc enclosures: pi/2*tanh(1.25*l) on [-2, 2] needs about 710
GRID = 7


def _number(lo: int, hi: int, scale: int = 100) -> st.SearchStrategy[float]:
    """Two-decimal numbers in ``[lo, hi] / scale`` (short, exactly printable designs)."""
    return st.integers(lo, hi).map(lambda n: n / scale)


@st.composite
def designs(draw: st.DrawFn) -> str:
    family = draw(st.sampled_from(["tanh", "atan", "saturation"]))
    if family == "tanh":
        base = f"{draw(_number(130, 250))}*tanh({draw(_number(150, 500))}*l)"
    elif family == "atan":
        base = f"{draw(_number(90, 190))}*atan({draw(_number(150, 500))}*l)"
    else:
        s = draw(_number(60, 150))
        base = f"Max(Min({draw(_number(200, 500))}*l, {s}), -{s})"
    offset = draw(st.sampled_from(["", "", "c", "c*tanh(l)"]))  # half without an offset
    if not offset:
        return base
    c = draw(_number(5, 30)) * draw(st.sampled_from([1, -1]))
    return f"{base} + ({c})" if offset == "c" else f"{base} + ({c})*tanh(l)"


def _has_infeasible_stretch(expr, region) -> bool:
    feas = certify_feasibility(expr, region)
    return feas.outcome.status is Status.REFUTED or bool(feas.infeasible_intervals)


def _grid() -> list[tuple[float, float]]:
    ls = np.linspace(DOMAIN[0], DOMAIN[1], GRID)
    ths = -math.pi + 2 * math.pi * np.arange(GRID) / GRID
    return [(float(a), float(b)) for a in ls for b in ths]


def _check_replay(law: ScalarLaw, counter, region) -> None:
    kind = counter["kind"]
    if kind == "equilibrium":
        a, b = counter["l"]
        l_star = 0.5 * (a + b)
        assert math.sin(law.value(a)) * math.sin(law.value(b)) <= 0.0, counter
        assert abs(law.ueq(l_star)) < 1.0, counter
        sol = slide(law, l_star, 20.0)
        drift = float(np.max(np.abs(sol.sol(np.linspace(0.0, 20.0, 401))[0] - l_star)))
        assert drift < 1e-6, (counter, drift)
        replay = run(law, l_star, counter["theta"], max_time=30.0)
        assert not replay.converged, (counter, replay)
    elif kind == "periodic orbit":
        replay = run(law, counter["l"], counter["theta"], max_time=100.0, max_events=150)
        assert not replay.converged and replay.why != "left", (counter, replay)
    elif kind == "leaves region":
        edge = max(-region[0], region[1])
        replay = run(law, counter["l"], counter["theta"], max_time=200.0, edge=edge + 0.5)
        assert replay.why == "left" and replay.max_abs_l > edge, (counter, replay)
    else:
        raise AssertionError(f"unknown counterexample kind {kind!r}")


@pytest.mark.slow
def test_verdicts_on_designs_with_infeasible_stretches_agree_with_an_independent_simulation(
) -> None:
    tally: Counter[str] = Counter()
    seen: list[tuple[str, str, str]] = []

    @settings(max_examples=15, derandomize=True, deadline=None, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    @given(text=designs())
    # two designs of the families whose verdicts are known, so that both branches of the second
    # route run whatever is drawn: proved (the transition graph, 710 arc enclosures on this
    # domain) and refuted (a periodic orbit through the exit points +-0.35080)
    @example(text="pi/2*tanh(1.25*l)")
    @example(text="2.5*tanh(5*l)")
    def check(text: str) -> None:
        expr = parse_expression(text)
        assume(_has_infeasible_stretch(expr, reach_region(DOMAIN)))
        cert = certify_closed_loop(expr, DOMAIN, effort=EFFORT, timeout=600.0)
        law = ScalarLaw(text)
        assert not cert.backstop, (text, cert.detail)  # the work budget, not the clock, stopped it
        if cert.status is Status.PROVED:
            failures = [(s, r) for s in _grid() if not (r := run(law, *s)).converged]
            assert not failures, (text, cert.detail, failures[:3])
        elif cert.status is Status.REFUTED:
            _check_replay(law, cert.counterexample, cert.region)
        how = (cert.counterexample or {}).get("kind", cert.detail.split(":")[0])
        tally[cert.status.value] += 1
        seen.append((text, cert.status.value, how))
        event(f"verdict: {cert.status.value}")

    check()
    total = sum(tally.values())
    decided = tally["proved"] + tally["refuted"]
    summary = (f"decided {decided} of {total} designs with infeasible stretches on {DOMAIN} "
               f"(effort {EFFORT}): {dict(tally)}")
    print("\n" + summary + "".join(f"\n  {s:10s} {h:16.16s} {t}" for t, s, h in seen))
    # both branches of the second route were exercised on the drawn designs
    assert total >= 10 and tally["proved"] >= 1 and tally["refuted"] >= 1, summary


def test_the_reference_integrator_slides_through_a_kink_at_the_closed_form_time() -> None:
    # δ = Max(Min(1.5 l, 0.5), -0.5): from l0 = 2 on M, l' = -sin 0.5 down to the kink
    # l1 = 1/3, then tan(1.5 l / 2) decays as exp(-1.5 τ) to the ball 1.5 l = 1e-4
    k, s, l0, ball = 1.5, 0.5, 2.0, 1e-4
    law = ScalarLaw(f"Max(Min({k}*l, {s}), -{s})")
    l1, lb = s / k, ball / k
    closed = (l0 - l1) / math.sin(s) + math.log(math.tan(k * l1 / 2) / math.tan(k * lb / 2)) / k
    result = run(law, l0, -s, ball=ball)
    assert result.converged and result.segments == 0
    assert result.time == pytest.approx(closed, rel=1e-7)
