"""The approach automaton's partition, certified (friwalk_verify.certify.approach.plans).

Second routes: the float automaton (:func:`friwalk_verify.hybrid.approach_automaton.plan_approach`)
at seeded random states of every decided box, flown by the exact segment flows; the plan's end
points by quadrature (inside :func:`endpoint_identities`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from friwalk_verify.certify.approach.cells import SHORTEST_PLANS, point_plans
from friwalk_verify.certify.approach.endpoints import EXTRA_PLANS, PLANS, endpoint_identities
from friwalk_verify.certify.approach.plans import certify_approach_plans
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.approach_automaton import plan_approach, plan_segments
from friwalk_verify.outcomes import Status

ANGLES = (math.pi / 3, math.pi / 2, 0.4, 2.5)


@pytest.fixture(scope="module")
def certificates():
    return {d: certify_approach_plans(d, (-10.0, 10.0)) for d in ANGLES}


@pytest.fixture(scope="module")
def shortest():
    return {d: certify_approach_plans(d, (-10.0, 10.0), rule="shortest") for d in ANGLES[:2]}


def _fly(l, th, segments):
    """Exact flows of l' = sin(theta), theta' = u along the float plan's segments."""
    for _, _, duration, u in segments:
        if u == 0:
            l += duration * math.sin(th)
        else:
            l, th = l - u * (math.cos(th + u * duration) - math.cos(th)), th + u * duration
    return l, th


@pytest.mark.parametrize("delta", ANGLES)
def test_proved_on_minus_ten_ten(certificates, delta):
    cert = certificates[delta]
    assert cert.status is Status.PROVED, cert.outcome.detail
    assert cert.boxes_undecided == 0 and cert.undecided == ()
    assert cert.boxes_decided == len(cert.leaves) > 1000
    assert cert.max_segments == 3
    assert cert.max_length_seen <= cert.max_length_bound <= cert.max_length_seen + 1e-3
    assert all(cert.plans_used[p] > 0 for p in PLANS)
    # the work, deterministic (not a wall-clock ceiling): 1297-1374 boxes measured
    assert cert.boxes_decided <= 2000
    d = cert.to_dict()
    assert d["outcome"]["status"] == "proved" and "leaves" not in d


def test_pi_over_three_is_fast_and_bounded(certificates):
    cert = certificates[math.pi / 3]
    # far from the path both E plans apply; the longer turn is bounded by 2 pi, so the
    # length is below 2 pi + (l_max + 1 + 1) / sin d + d; at l = 10 it is about 15.16
    assert cert.max_length_bound < 2 * math.pi + 12 / math.sin(math.pi / 3) + math.pi / 3
    assert 15.0 < cert.max_length_seen < 15.2
    assert abs(abs(cert.worst_state[0]) - 10.0) < 0.01


@pytest.mark.parametrize(("delta", "rule"), [*((d, "paper") for d in ANGLES),
                                             *((d, "shortest") for d in ANGLES[:2])])
def test_float_automaton_agrees_in_every_box(certificates, shortest, delta, rule):
    """Second route: seeded states in each decided box; float plan <= 3 segments, ends within
    1e-9 of the origin, length <= the box's certified bound and inside the point enclosure."""
    cert = (certificates if rule == "paper" else shortest)[delta]
    assert cert.status is Status.PROVED and cert.rule == rule
    rng = np.random.default_rng(11)
    boxes = np.array([b for b, _ in cert.leaves])
    bounds = np.array([u for _, u in cert.leaves])
    per_box = 3
    l = rng.uniform(boxes[:, 0, None], boxes[:, 1, None], (len(boxes), per_box)).ravel()
    th = rng.uniform(boxes[:, 2, None], boxes[:, 3, None], (len(boxes), per_box)).ravel()
    box_bound = np.repeat(bounds, per_box)
    far = np.hypot(l, th) > 1e-4          # the float rule switches to "shortest" at the origin
    plan = plan_approach(l, th, delta, rule=rule)
    assert np.all(plan.length <= box_bound + 1e-9)
    for i in np.flatnonzero(far)[::7]:
        segs = plan_segments(plan, int(i))
        assert len(segs) <= 3
        le, te = _fly(float(l[i]), float(th[i]), segs)
        assert abs(le) < 1e-9 and abs(math.remainder(te, 2 * math.pi)) < 1e-9
        cells = point_plans(float(l[i]), float(th[i]), delta, rule=rule)
        assert len(cells) == 1
        lo = min(v[0] for v in cells[0].values())
        hi = min(v[1] for v in cells[0].values())
        assert lo - 1e-9 <= float(plan.length[i]) <= hi + 1e-9


def test_shortest_rule_proved_and_never_longer(certificates, shortest):
    """The "shortest" extension is proved too, uses every one of its plans, and is never
    longer than the paper's rule at a box centre (its candidates include the paper's plans'
    targets)."""
    for d, cert in shortest.items():
        assert cert.status is Status.PROVED and cert.boxes_undecided == 0
        assert all(cert.plans_used[p] > 0 for p in SHORTEST_PLANS)
        assert cert.max_length_bound <= certificates[d].max_length_bound + 1e-9
    rng = np.random.default_rng(5)
    for _ in range(300):
        l, th = float(rng.uniform(-10, 10)), float(rng.uniform(-math.pi, math.pi))
        short = point_plans(l, th, math.pi / 3, rule="shortest")
        paper = point_plans(l, th, math.pi / 3)
        assert min(v[0] for v in short[0].values()) <= min(v[1] for v in paper[0].values())
    # the docstring's steep example: shortest 3.241 (R-L) where the paper flies 3.456 (R-S-L)
    s = min(v[1] for v in point_plans(2.5819, -0.9176, math.pi / 3, rule="shortest")[0].values())
    p = min(v[1] for v in point_plans(2.5819, -0.9176, math.pi / 3)[0].values())
    assert abs(s - 3.241) < 1e-3 and abs(p - 3.456) < 1e-3


def test_grey_band_anomaly_is_consistent(certificates):
    """(-0.916, -2) at pi/3 lies in light grey past the Controlled circle: the literal plan
    loops almost a full circle (5.73) where region E's plan would be 5.63."""
    delta = math.pi / 3
    cells = point_plans(-0.916, -2.0, delta)
    assert len(cells) == 1 and list(cells[0]) == ["light"]
    lo, hi = cells[0]["light"]
    plan = plan_approach(-0.916, -2.0, delta)
    assert lo - 1e-12 <= float(plan.length) <= hi + 1e-12
    assert abs(float(plan.length) - 5.7289) < 1e-3
    assert float(plan.turn_angle) > 4.0          # the near-full loop of the Turning state
    # region E's plan from the same state (Turn Left onto theta = +d, Straight, Controlled R)
    e_len = (delta + 2.0) + (-(-0.916 + 1 - 2 * math.cos(delta) + math.cos(-2.0))) / math.sin(
        delta) + delta
    assert abs(e_len - 5.63) < 0.01 and e_len < lo
    cert = certificates[delta]
    box_bound = next(u for b, u in cert.leaves if b[0] <= -0.916 <= b[1] and b[2] <= -2 <= b[3])
    assert box_bound >= hi


def test_endpoint_identities_symbolic_and_numeric():
    ids = endpoint_identities()
    assert [e.plan for e in ids] == [*PLANS, *EXTRA_PLANS, "gap"]
    assert all(e.symbolic for e in ids)
    assert all(e.residual < 1e-9 for e in ids)
    assert max(e.segments for e in ids) == 3


def test_bad_input_is_one_error_type():
    with pytest.raises(InvalidArgument, match="approach_angle"):
        certify_approach_plans(4.0)
    with pytest.raises(InvalidArgument, match="domain"):
        certify_approach_plans(1.0, (1.0, 1.0))
    with pytest.raises(InvalidArgument, match="rule"):
        certify_approach_plans(1.0, rule="fastest")
    with pytest.raises(InvalidArgument, match="grid"):
        certify_approach_plans(1.0, grid=(0, 3))
    with pytest.raises(InvalidArgument, match="theta"):
        point_plans(0.0, math.nan, 1.0)


def test_budget_exhausted_is_inconclusive_not_proved():
    cert = certify_approach_plans(math.pi / 3, (-1.0, 1.0), grid=(2, 2), max_boxes=3)
    assert cert.status is Status.INCONCLUSIVE
    assert cert.boxes_undecided > 0 and len(cert.undecided) == cert.boxes_undecided
