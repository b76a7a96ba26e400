"""The sampled bang-bang law on the dynamic model versus the kinematic closed loop."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("friwalk_verify.hybrid.sampled", reason="needs friwalk_verify.hybrid.sampled")

from friwalk_verify.brakes import BrakeModel  # noqa: E402
from friwalk_verify.brakes.closed_loop import closed_loop_comparison  # noqa: E402
from friwalk_verify.brakes.push import WalkingPush  # noqa: E402
from friwalk_verify.conventions import WalkerParameters  # noqa: E402

P = WalkerParameters()


def _run(b: float, **kw):
    p = dataclasses.replace(P, max_brake_friction=b)
    return closed_loop_comparison(BrakeModel(params=p), WalkingPush.for_walker(p),
                                  start=(1.5, 0.0), length=8.0, window=2.0, **kw)


@pytest.fixture(scope="module")
def runs():
    return {b: _run(b) for b in (0.3, 3.0, 300.0)}


def test_more_brake_authority_tracks_the_kinematic_loop_better(runs) -> None:
    errors = [runs[b].max_l_error for b in (0.3, 3.0, 300.0)]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.02  # a near-ideal brake: only the speed/sampling mismatch remains


def test_both_loops_start_together_and_end_near_the_path(runs) -> None:
    for r in runs.values():
        np.testing.assert_allclose(r.dynamic[0], r.kinematic[0], atol=1e-12)
        assert r.sigma[-1] >= 8.0
        assert r.final_band_kinematic < 0.05
    assert runs[300.0].final_band_dynamic < 0.05


def test_kinematic_reference_is_the_public_sampled_simulation(runs) -> None:
    # second route: the public sampled engine, called directly with the quantised realisation
    from friwalk_verify.hybrid.sampled import following_policy, sampled_run
    from friwalk_verify.model.canned import paper_delta

    r = runs[3.0]
    h = P.speed / 50.0 / P.turning_radius
    run = sampled_run(np.array([[1.5, 0.0]]), following_policy(paper_delta(), h,
                                                               realisation="quantised"),
                      h=h, max_time=float(r.sigma[-1]) + 1.0, record=True)
    l_ref = np.interp(r.sigma, run.ts, run.ys[0, :, 0])
    np.testing.assert_allclose(r.kinematic[:, 0], l_ref, atol=1e-9)


def test_walking_user_keeps_moving(runs) -> None:
    for r in runs.values():
        assert 0.05 < r.mean_speed <= P.speed + 1e-9


def test_adapting_the_hold_to_the_measured_speed_tightens_the_band() -> None:
    p = dataclasses.replace(P, max_brake_friction=30.0)
    kw = dict(start=(1.0, 0.0), length=5.0, window=1.5)
    nominal = closed_loop_comparison(BrakeModel(params=p), WalkingPush.for_walker(p), **kw)
    adapted = closed_loop_comparison(BrakeModel(params=p), WalkingPush.for_walker(p),
                                     adapt_hold=True, **kw)
    assert adapted.final_band_dynamic < nominal.final_band_dynamic
    assert adapted.mean_speed < nominal.mean_speed  # finer holds brake more often
