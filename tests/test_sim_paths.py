"""Paths (lines, arcs, clothoids), the projection, and the walker on the paper's generic path."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.simulation import simulate_path
from friwalk_verify.model.paths import Arc, Clothoid, Line, Path, generic_path


def test_clothoid_position_matches_adaptive_quadrature():
    seg = Clothoid(3.0, 0.1, 0.9)
    for s in (0.5, 1.7, 3.0):
        ref_x = quad(lambda u: math.cos(seg.heading(np.array(u), 0.3)), 0, s, epsabs=1e-14)[0]
        ref_y = quad(lambda u: math.sin(seg.heading(np.array(u), 0.3)), 0, s, epsabs=1e-14)[0]
        x, y = seg.position(np.array(s), 0.0, 0.0, 0.3)
        assert abs(x - ref_x) < 1e-12 and abs(y - ref_y) < 1e-12


def test_tangent_is_continuous_at_joints_and_curvature_sign():
    p = generic_path()
    joints = np.cumsum([s.length for s in p.segments])[:-1]
    for s in joints:
        a = np.array(p.pose(s - 1e-7))
        b = np.array(p.pose(s + 1e-7))
        assert np.max(np.abs(a - b)) < 1e-6
    # the first arc turns left (c > 0), the second right (c < 0)
    c = p.curvature(np.linspace(0, p.length, 2000))
    assert c.max() == pytest.approx(1 / 3) and c.min() == pytest.approx(-1 / 2.5)


@given(st.floats(0.0, 1.0), st.floats(-1.5, 1.5), st.floats(-3.0, 3.0))
def test_projection_inverts_the_frenet_frame(frac, l, dth):
    p = generic_path()
    s = frac * p.length
    x, y, th = p.pose(s)
    px, py = x - l * np.sin(th), y + l * np.cos(th)   # l > 0 is on the left
    s1, l1, th1, c1 = p.project(px, py, th + dth)
    if 0.05 < s < p.length - 0.05:  # away from the ends, where the foot point is clamped
        assert float(s1) == pytest.approx(s, abs=1e-9)
        assert float(l1) == pytest.approx(l, abs=1e-9)
        assert float(th1) == pytest.approx(math.remainder(dth, 2 * math.pi), abs=1e-9)
        assert float(c1) == pytest.approx(float(p.curvature(s)), abs=1e-12)


def test_path_validation():
    with pytest.raises(InvalidArgument, match="radius"):
        Arc(-1.0, 1.0)
    with pytest.raises(InvalidArgument, match="segments"):
        Path(())
    with pytest.raises(InvalidArgument, match="length"):
        Line(0.0)


@pytest.mark.slow
def test_paper_example_on_the_generic_path():
    # (x, y, theta) = (1, 5, 0), delta = pi/2 tanh(l): reaches the path, follows it through both
    # arcs in a band of the size of the heading step, and stops at the path's end.
    r = simulate_path(delta="pi/2*tanh(l)")
    assert r.converged and r.stopped
    assert r.band[1] <= 2 * r.h
    on_path = np.abs(r.frenet[:, 1]) / 0.3 <= 8 * r.h
    first = int(np.argmax(on_path))
    assert np.all(on_path[first:])  # never leaves the band once reached, even on the arcs
    assert np.any(np.abs(r.frenet[first:, 3]) > 0.3)  # and the band includes curved stretches


def test_path_switches_count_to_the_band_not_the_chattering_on_it():
    # the walker is in the band for good well before 20 s; 10 s more of chattering on the band
    # must not change the count (it adds about 26 switches per second to the total)
    short, long = (simulate_path(delta="pi/2*tanh(l)", max_time=t) for t in (20.0, 30.0))
    assert short.converged and long.converged and long.switch_rate > 0
    assert short.switches == long.switches
    total = int(np.count_nonzero(np.diff(long.demands[~np.isnan(long.demands)]) != 0))
    assert total > long.switches + 10 * 20  # the chattering on the band, not counted
    lt = np.abs(long.frenet[:, 1]) / 0.3
    last_out = int(np.flatnonzero(np.maximum(lt, np.abs(long.frenet[:, 2])) > 8 * long.h)[-1])
    changes = np.flatnonzero(np.diff(long.demands) != 0) + 1  # the samples where u switches
    assert long.switches == int(np.count_nonzero(changes <= last_out))
