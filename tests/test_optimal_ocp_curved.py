"""Curved-path OCP: reduces to the closed form on a line; matches a Cartesian brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from test_optimal_dubins_line import dubins_pose_lengths

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.paths import Arc, Clothoid, Line, Path
from friwalk_verify.optimal.dubins_line import dubins_to_line
from friwalk_verify.optimal.ocp import OcpSettings
from friwalk_verify.optimal.ocp_curved import solve_curved_approach_ocp

R = 0.3  # default turning radius (m)


def _brute_force(path: Path, pose: tuple[float, float, float]) -> float:
    """min over the end point s on the path of the point-to-point Dubins length (normalised)."""
    x0, y0, th0 = pose[0] / R, pose[1] / R, pose[2]

    def length(s: np.ndarray) -> np.ndarray:
        px, py, pth = path.pose(s)
        return dubins_pose_lengths(x0, y0, th0, px / R, py / R, pth)

    ss = np.linspace(0.0, path.length, 6001)
    values = length(ss)
    best = float(values.min())
    step = ss[1] - ss[0]
    for i in np.argsort(values)[:4]:
        res = minimize_scalar(lambda s: float(length(np.array([s]))[0]),
                              bounds=(max(ss[i] - step, 0.0), min(ss[i] + step, path.length)),
                              method="bounded", options={"xatol": 1e-10})
        best = min(best, float(res.fun))
    return best


def test_straight_path_equals_the_closed_form():
    path = Path((Line(60.0),), (-30.0, 0.0, 0.0))
    rng = np.random.default_rng(3)
    for _ in range(8):
        l, th = rng.uniform(-1.2, 1.2), rng.uniform(-math.pi, math.pi)  # metres, rad
        res = solve_curved_approach_ocp(path, (0.0, l, th))
        assert res.success, res.status
        assert res.length == pytest.approx(dubins_to_line(l / R, th).length, rel=1e-5)


@pytest.mark.parametrize("pose", [(6.0, 1.2, 0.3), (7.5, 2.0, 2.0), (9.0, 4.0, -0.5),
                                  (5.5, -0.6, 1.2)])
def test_line_arc_clothoid_path_matches_cartesian_brute_force(pose):
    path = Path((Line(5.0), Arc(5.0, math.pi / 2), Clothoid(3.0, 0.2, 0.0), Line(20.0)))
    res = solve_curved_approach_ocp(path, pose)
    assert res.success, (res.status, res.min_tube)
    brute = _brute_force(path, pose)
    assert res.length == pytest.approx(brute, rel=1e-3), (res.length, brute)
    # the solution ends on the path, aligned: its last Cartesian point is the path pose there
    px, py, _ = path.pose(res.ys[-1, 0] * R)
    assert np.hypot(res.xy[-1, 0] - px, res.xy[-1, 1] - py) < 1e-6


def test_failure_is_reported_with_ipopt_status():
    path = Path((Line(5.0), Arc(5.0, math.pi / 2), Line(20.0)))
    res = solve_curved_approach_ocp(path, (6.0, 1.2, 2.5), settings=OcpSettings(max_iter=1))
    assert not res.success and res.length is None
    assert res.status == res.return_status == "Maximum_Iterations_Exceeded"
    assert res.to_dict()["solver"]["iterations"] == 1


def test_bad_pose():
    path = Path((Line(5.0),))
    with pytest.raises(InvalidArgument, match="pose"):
        solve_curved_approach_ocp(path, (0.0, float("inf"), 0.0))
