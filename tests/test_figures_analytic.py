"""Figures computed from the conventions alone: rf, PhasePortTurning, Boundaries."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from friwalk_verify.figures.partition import boundary_partition, dark_region, light_region
from friwalk_verify.figures.rf import frames_figure, project_on_circle
from friwalk_verify.figures.turning import turning_portrait
from friwalk_verify.model.boundary_functions import (
    sigma_left,
    sigma_negative,
    sigma_positive,
    sigma_right,
)
from friwalk_verify.model.kinematics import arc_flow


def test_rf_frenet_coordinates_reconstruct_the_pose() -> None:
    f = frames_figure()
    x, y, theta = f.pose
    n = np.array([-math.sin(f.theta_d), math.cos(f.theta_d)])  # Frenet Y: left of travel
    np.testing.assert_allclose(np.array(f.foot) + f.l * n, (x, y), atol=1e-12)
    assert f.l > 0.0  # inside the left-turning circle = left of the path
    assert f.theta_tilde == pytest.approx(theta - f.theta_d)


@given(st.floats(0.05, 1.0), st.floats(-2.0, 2.0), st.floats(-1.2, 1.2))
def test_rf_projection_obeys_l_dot_equals_sin_theta_tilde(s: float, l: float, th: float) -> None:
    radius = 6.0
    theta_d = s / radius * 4.0
    foot = np.array([radius * math.sin(theta_d), radius * (1.0 - math.cos(theta_d))])
    q = foot + l * np.array([-math.sin(theta_d), math.cos(theta_d)])
    heading = theta_d + th
    h = 1e-6
    _, l0, _, tt = project_on_circle(q[0], q[1], heading, radius)
    _, l1, _, _ = project_on_circle(q[0] + h * math.cos(heading), q[1] + h * math.sin(heading),
                                    heading, radius)
    assert l0 == pytest.approx(l, abs=1e-12)
    assert (l1 - l0) / h == pytest.approx(math.sin(tt), abs=1e-5)


def test_turning_curves_keep_their_first_integral() -> None:
    f = turning_portrait()
    assert f.levels == (-4.0, -2.0, 0.0, 2.0, 4.0)
    for level, right, left in zip(f.levels, f.right, f.left, strict=True):
        np.testing.assert_allclose(sigma_right(right[:, 0], right[:, 1]), level, atol=1e-9)
        np.testing.assert_allclose(sigma_left(left[:, 0], left[:, 1]), level, atol=1e-9)
        # each curve sweeps the whole circle of headings and passes through (level, 0)
        assert np.ptp(right[:, 1]) > 2 * math.pi - 0.02
        assert np.min(np.hypot(right[:, 0] - level, right[:, 1])) < 1e-9
    # Straight line: theta = -delta on the left (l > 0), +delta on the right
    (l_pos, l_neg) = f.straight
    assert np.all(l_pos[:, 0] >= 0) and np.all(l_pos[:, 1] == -f.delta)
    assert np.all(l_neg[:, 0] <= 0) and np.all(l_neg[:, 1] == f.delta)


def test_boundary_zero_sets_are_zeros_and_pass_the_corners() -> None:
    f = boundary_partition()
    d = f.delta
    assert d == pytest.approx(math.pi / 3)
    zs, th = f.zero_sets, f.theta
    np.testing.assert_allclose(sigma_right(zs["sigma_R"], th), 0.0, atol=1e-12)
    np.testing.assert_allclose(sigma_left(zs["sigma_L"], th), 0.0, atol=1e-12)
    np.testing.assert_allclose(sigma_negative(zs["sigma_N"], th, d), 0.0, atol=1e-12)
    np.testing.assert_allclose(sigma_positive(zs["sigma_P"], th, d), 0.0, atol=1e-12)
    for sign in (1.0, -1.0):
        assert sigma_negative(math.cos(d) - 1.0, sign * d, d) == pytest.approx(0.0, abs=1e-12)
        assert sigma_positive(1.0 - math.cos(d), sign * d, d) == pytest.approx(0.0, abs=1e-12)
    assert f.light.any() and f.dark.any()
    both = f.light & f.dark  # the regions only touch, at the origin (their common corner)
    np.testing.assert_allclose(f.grid_l[both], 0.0, atol=1e-12)
    np.testing.assert_allclose(f.grid_theta[both], 0.0, atol=1e-12)
    # approach lines start at the corners
    np.testing.assert_allclose(f.approach_lines[0][0], (1.0 - math.cos(d), -d))


@given(st.floats(-4.0, 4.0), st.floats(-math.pi, math.pi))
def test_partition_regions_mirror_each_other(l: float, th: float) -> None:
    d = math.pi / 3
    assert bool(light_region(l, th, d)) == bool(dark_region(-l, -th, d))


@given(st.floats(-2.0, 0.0), st.floats(-math.pi / 3, math.pi))
def test_light_region_turn_right_meets_sigma_l_within_the_approach_angle(c: float,
                                                                        th0: float) -> None:
    d = math.pi / 3
    l0 = math.cos(th0) + c  # on the Turn Right arc sigma_R = c + 1
    if not light_region(l0, th0, d):
        return
    # follow Turn Right with the closed-form flow until sigma_L = 0 (second route: arc_flow)
    tau = np.linspace(0.0, th0 + d + 1e-9, 20001)
    l, th = arc_flow(l0, th0, -1, tau)
    hit = np.nonzero(sigma_left(l, th) <= 1e-12)[0]
    hit = hit[th[hit] <= 1e-9]
    assert hit.size, "Turn Right from the light region must reach sigma_L = 0"
    assert -d - 1e-6 <= th[hit[0]] <= 1e-6


def test_rf_projection_agrees_with_the_path_package() -> None:
    # second route: the toolkit's Path.project on the same left arc
    paths = pytest.importorskip("friwalk_verify.model.paths")
    f = frames_figure()
    s, l, tt, c = paths.Path((paths.Arc(f.radius, 1.15),)).project(*f.pose)
    assert (float(s), float(l), float(tt)) == pytest.approx((f.s, f.l, f.theta_tilde), abs=1e-9)
    assert float(c) == pytest.approx(1.0 / f.radius)
