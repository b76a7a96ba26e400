"""The path strategy: lines, arcs and clothoids with bounded, continuous curvature."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.paths import Path
from friwalk_verify.testing import strategies as fst


def boundaries(path: Path) -> np.ndarray:
    return np.cumsum([seg.length for seg in path.segments])[:-1]


@settings(max_examples=25)
@given(fst.paths(max_pieces=3, max_curvature=0.5))
def test_curvature_is_bounded_and_continuous_and_heading_is_continuous(path: Path) -> None:
    s = np.linspace(0.0, path.length, 2001)
    assert np.all(np.abs(path.curvature(s)) <= 0.5 + 1e-12)
    kinds = {("line" if seg.c0 == seg.c1 == 0 else "arc" if seg.c0 == seg.c1 else "clothoid")
             for seg in path.segments}
    assert kinds <= {"line", "arc", "clothoid"}
    for a, b in zip(path.segments, path.segments[1:], strict=False):
        assert a.c1 == b.c0  # continuous curvature (clothoids inserted)
    eps = 1e-7
    for edge in boundaries(path):
        before, after = path.pose(edge - eps), path.pose(edge + eps)
        assert math.hypot(float(after[0] - before[0]), float(after[1] - before[1])) < 1e-6
        assert abs(float(after[2] - before[2])) < 1e-6  # tangent continuous


@settings(max_examples=15)
@given(fst.paths(max_pieces=2, max_curvature=1.0, continuous=False))
def test_points_on_the_path_project_to_zero_distance(path: Path) -> None:
    assert all(seg.c0 == seg.c1 for seg in path.segments)  # no clothoids when not continuous
    s = np.linspace(0.0, path.length, 7)
    x, y, _ = path.pose(s)
    s_hat, l, _, _ = path.project(x, y, 0.0)
    assert np.all(np.abs(l) < 1e-6)
    xh, yh, _ = path.pose(s_hat)
    assert np.allclose(xh, x, atol=1e-6) and np.allclose(yh, y, atol=1e-6)


@pytest.mark.parametrize("kw", [{"max_pieces": 0}, {"max_curvature": 0.0},
                                {"max_curvature": math.inf}])
def test_bad_path_strategy_arguments(kw: dict) -> None:
    with pytest.raises(InvalidArgument):
        fst.paths(**kw)
