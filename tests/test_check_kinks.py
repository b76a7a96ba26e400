"""Infeasible intervals of piecewise (Min/Max saturated) designs, against closed forms.

Regression test of issue 18 item 7: at a kink of ``delta`` the turn demand
``u_eq = delta' sin delta`` jumps, the level set left an endpoint ``~3e-8`` from the kink, and
the maximiser's point on the far side of it was listed as a degenerate interval ``(x, x)``; a
kink between two infeasible stretches split the list and marked it incomplete.  Each design
below is linear between its kinks, so ``|u_eq| = k |sin(k l + c)|`` there and every endpoint is
a kink or an ``asin`` in closed form.
"""

from __future__ import annotations

import math

import pytest

from friwalk_verify.certify.interval.level_set import level_set
from friwalk_verify.certify.theorem.feasibility import certify_feasibility
from friwalk_verify.model.approach_function import ApproachFunction

S3 = math.asin(1.0 / 3.0)  # 3 |sin x| > 1  <=>  |sin x| > 1/3

CASES = {
    # |l| < pi/6: u = 3 sin(3 l); saturated beyond (u = 0)
    "Min(Max(3*l, -pi/2), pi/2)": ((-math.pi / 6, -S3 / 3), (S3 / 3, math.pi / 6)),
    # |l| < 0.7: u = 2 sin(2 l) > 1 iff |l| > pi/12
    "Max(Min(2*l,1.4),-1.4)": ((-0.7, -math.pi / 12), (math.pi / 12, 0.7)),
    # |l| < 1: u = 1.5 sin(1.5 l) > 1 iff |l| > asin(2/3)/1.5
    "Min(Max(l, -1), 1)*1.5": ((-1.0, -math.asin(2 / 3) / 1.5), (math.asin(2 / 3) / 1.5, 1.0)),
    # an offset: 3 l + 0.1 on |l| < 0.5
    "Max(Min(3*l, 1.5), -1.5) + 0.1": ((-0.5, (-S3 - 0.1) / 3), ((S3 - 0.1) / 3, 0.5)),
    # slope 2 on [-1, 0.5], slope 3 on [0.5, 5/6]: both infeasible at the kink l = 0.5, so one
    # interval runs through it (|2 sin(2 l + 0.5)| > 1 iff |2 l + 0.5| > pi/6)
    "Max(Min(Max(3*l, 2*l + 0.5), 2.5), -1.5)": ((-1.0, (-math.pi / 6 - 0.5) / 2),
                                                 ((math.pi / 6 - 0.5) / 2, 2.5 / 3)),
}


@pytest.mark.parametrize("text", sorted(CASES))
def test_saturated_designs_have_exact_merged_intervals(text):
    cert = certify_feasibility(ApproachFunction.parse(text).expr, (-10.0, 10.0))
    want = CASES[text]
    got = cert.infeasible_intervals
    assert cert.intervals_decided and cert.undecided_intervals == ()
    assert all(b - a > 1e-3 for a, b in got)  # no degenerate point interval at a kink
    assert all(b0 < a1 for (_, b0), (a1, _) in zip(got, got[1:], strict=False))  # disjoint
    assert len(got) == len(want)
    for (a, b), (x, y) in zip(got, want, strict=True):
        assert abs(a - x) <= 1e-8 and abs(b - y) <= 1e-8, (text, (a, b), (x, y))
    assert cert.endpoint_tolerance <= 1e-8
    # the refuting point lies in the list (it is certified |u_eq| > 1)
    assert any(a <= cert.argmax <= b for a, b in got)


def test_a_jump_between_two_infeasible_runs_is_inside_one_interval():
    # g = 2 below x0, 3 above; a box around the jump encloses [0, 3] (as the Heaviside of a
    # kink's derivative does): it straddles the level and is never decided
    x0 = 2.0 / 3.0

    def g(a, b, prec):
        if a < x0 < b:
            return 0.0, 3.0
        return (2.0, 2.0) if b <= x0 else (3.0, 3.0)

    res = level_set(g, 0.0, 2.0, level=1.0, resolution=1e-9)
    assert res.intervals == ((0.0, 2.0),) and res.decided


def test_a_jump_across_the_level_is_an_endpoint_to_the_resolution():
    # g = 0.5 below x0 and 3 above it: the endpoint is x0 to half the resolution
    x0 = 1.0 / 3.0

    def g(a, b, prec):
        return (0.5 if a < x0 else 3.0), (3.0 if b > x0 else 0.5)

    res = level_set(g, 0.0, 2.0, level=1.0, resolution=1e-9)
    ((a, b),) = res.intervals
    assert abs(a - x0) <= 1e-9 and b == 2.0 and res.decided
