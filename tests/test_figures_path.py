"""Figures PathVehicle and Errors: the walker on the generic path from (1, 5, 0)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("friwalk_verify.hybrid.curved", reason="needs friwalk_verify.hybrid.curved")

from friwalk_verify.conventions import WalkerParameters  # noqa: E402
from friwalk_verify.figures.path_run import path_run  # noqa: E402
from friwalk_verify.model.paths import generic_path  # noqa: E402


@pytest.fixture(scope="module")
def run():
    return path_run()


def test_starts_at_the_papers_pose_and_ends_stopped_on_the_path(run) -> None:
    path = generic_path()
    np.testing.assert_allclose(run.poses[0], (1.0, 5.0, 0.0))
    assert run.trajectory.converged and run.trajectory.stopped
    # the circled final pose is on the path (within the final band) near its end
    s, l, tt, _ = path.project(*run.final_pose)
    big_r = WalkerParameters().turning_radius
    assert abs(float(l)) <= run.trajectory.band[0] * big_r + 1e-12
    assert abs(float(l)) < 0.01 and abs(float(tt)) < 0.05
    assert float(s) > path.length - 1.0


def test_errors_are_the_projection_of_the_poses(run) -> None:
    # second route: project every recorded pose afresh (global search, no warm start)
    path = generic_path()
    idx = np.arange(0, len(run.t), 97)
    _, l, tt, _ = path.project(run.poses[idx, 0], run.poses[idx, 1], run.poses[idx, 2])
    np.testing.assert_allclose(run.l[idx], l, atol=1e-6)
    np.testing.assert_allclose(np.sin(run.theta_tilde[idx] - tt), 0.0, atol=1e-6)
    # l starts at 5 m (left of the first straight) and decreases to ~0
    assert run.l[0] == pytest.approx(5.0)
    assert np.max(np.abs(run.l[run.t > 30.0])) < 0.02
    assert np.all(np.diff(run.t) > 0)
