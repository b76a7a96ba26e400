"""The closed-form Dubins-to-line optimum, cross-checked by a second, independent route.

Second route: the classical *point-to-point* Dubins words (LSL, RSR, LSR, RSL, RLR, LRL; Shkel &
Lumelsky's formulas, written here and not in the package) from the Cartesian pose
``(0, l, theta)`` to ``(x, 0, 0)``, each word's end pose re-integrated and rejected if it misses,
then minimised over the free end point ``x`` (dense grid, then a bounded scalar refinement).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.optimal.dubins_line import candidate_paths, dubins_to_line

TWO_PI = 2.0 * math.pi


def _mod(a: np.ndarray) -> np.ndarray:
    return np.mod(a, TWO_PI)


def _pose_after(x, y, th, word, params):
    """Integrate a Cartesian Dubins word exactly (unit radius)."""
    for letter, t in zip(word, params, strict=False):
        if letter == "S":
            x, y = x + t * np.cos(th), y + t * np.sin(th)
        else:
            u = 1.0 if letter == "L" else -1.0
            x = x + (np.sin(th + u * t) - np.sin(th)) / u
            y = y - (np.cos(th + u * t) - np.cos(th)) / u
            th = th + u * t
    return x, y, th


def dubins_pose_lengths(x0, y0, th0, x1, y1, th1) -> np.ndarray:
    """Shortest verified unit-radius Dubins word length between poses (arrays broadcast)."""
    x1, y1, th1 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x1, y1, th1)))
    dx, dy = x1 - x0, y1 - y0
    d = np.hypot(dx, dy)
    phi = np.arctan2(dy, dx)
    a, b = _mod(th0 - phi), _mod(th1 - phi)
    sa, sb, ca, cb = np.sin(a), np.sin(b), np.cos(a), np.cos(b)
    cab = np.cos(a - b)
    best = np.full(x1.shape, np.inf)
    words = {}
    with np.errstate(invalid="ignore"):
        p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb)
        t1 = np.arctan2(cb - ca, d + sa - sb)
        words["LSL"] = (_mod(t1 - a), np.sqrt(p2), _mod(b - t1), p2 >= 0)
        p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa)
        t1 = np.arctan2(ca - cb, d - sa + sb)
        words["RSR"] = (_mod(a - t1), np.sqrt(p2), _mod(t1 - b), p2 >= 0)
        p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb)
        p = np.sqrt(p2)
        t2 = np.arctan2(-ca - cb, d + sa + sb) - np.arctan2(-2.0, p)
        words["LSR"] = (_mod(t2 - a), p, _mod(t2 - b), p2 >= 0)
        p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb)
        p = np.sqrt(p2)
        t2 = np.arctan2(ca + cb, d - sa - sb) - np.arctan2(2.0, p)
        words["RSL"] = (_mod(a - t2), p, _mod(b - t2), p2 >= 0)
        c = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8
        ph = np.arctan2(ca - cb, d - sa + sb)
        p = _mod(TWO_PI - np.arccos(np.clip(c, -1, 1)))
        t = _mod(a - ph + _mod(p / 2))
        words["RLR"] = (t, p, _mod(a - b - t + p), np.abs(c) <= 1)
        c = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8
        ph = np.arctan2(ca - cb, d + sa - sb)
        p = _mod(TWO_PI - np.arccos(np.clip(c, -1, 1)))
        t = _mod(-a - ph + p / 2)
        words["LRL"] = (t, p, _mod(b - a - t + p), np.abs(c) <= 1)
    for word, (t, p, q, ok) in words.items():
        xe, ye, the = _pose_after(np.full(x1.shape, float(x0)), np.full(x1.shape, float(y0)),
                                  float(th0), word, (t, p, q))
        err = np.hypot(xe - x1, ye - y1) + np.abs(np.angle(np.exp(1j * (the - th1))))
        good = ok & (err < 1e-7)
        best = np.where(good, np.minimum(best, t + p + q), best)
    return best


def dubins_point_lengths(l: float, theta: float, xs: np.ndarray) -> np.ndarray:
    """Shortest verified Dubins word length from ``(0, l, theta)`` to ``(x, 0, 0)`` for each x."""
    return dubins_pose_lengths(0.0, l, theta, xs, 0.0, 0.0)


def brute_force_length(l: float, theta: float) -> float:
    """Minimise the point-to-point Dubins length over the end point on the path."""
    span = abs(l) + 8.0
    xs = np.linspace(-span, span, 8001)
    lengths = dubins_point_lengths(l, theta, xs)
    best = float(lengths.min())
    step = xs[1] - xs[0]
    for i in np.argsort(lengths)[:5]:
        res = minimize_scalar(
            lambda x: float(dubins_point_lengths(l, theta, np.array([x]))[0]),
            bounds=(xs[i] - step, xs[i] + step),
            method="bounded",
            options={"xatol": 1e-10},
        )
        best = min(best, float(res.fun))
    return best


def _states(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-4.0, 4.0, n), rng.uniform(-math.pi, math.pi, n)])


def test_far_parallel_state_matches_hand_derivation():
    # Turn right a quarter circle, go straight l - 2, turn left a quarter circle.
    for l in (2.5, 3.5, 7.0):
        p = dubins_to_line(l, 0.0)
        assert p.word == "RSL"
        assert p.length == pytest.approx(l - 2.0 + math.pi, abs=1e-12)


def test_on_the_path_aligned_is_zero_length():
    assert dubins_to_line(0.0, 0.0).length == 0.0


def test_mirror_symmetry():
    # (l, theta) -> (-l, -theta) swaps left and right turns; lengths are equal.
    for l, th in _states(50, 3):
        mirrored = dubins_to_line(-l, -th).length
        assert dubins_to_line(l, th).length == pytest.approx(mirrored, abs=1e-9)


def test_candidates_end_on_the_path_by_exact_flow():
    for l, th in _states(30, 4):
        for path in candidate_paths(l, th):
            l_end, th_end = path.end_state()
            assert abs(l_end) < 1e-9
            assert abs(math.remainder(th_end, TWO_PI)) < 1e-9
            ys = path.sample(np.linspace(0.0, path.length, 7))
            assert ys[0] == pytest.approx([path.l, path.theta])
            assert ys[-1, 0] == pytest.approx(0.0, abs=1e-9)


def test_closed_form_equals_brute_force_over_end_point():
    states = _states(120, 2026)
    # include the awkward ones: on the path, heading backwards, on a boundary curve
    extra = np.array([[0.0, -math.pi], [0.0, 3.0], [0.5, 0.0], [1.0, -math.pi / 2], [0.2, 2.5]])
    for l, th in np.vstack([states, extra]):
        closed = dubins_to_line(l, th).length
        brute = brute_force_length(l, th)
        # the brute force is an upper bound on the optimum; the closed form must not exceed it
        # and must be attained by a verified word, so it cannot be below it either
        assert closed == pytest.approx(brute, rel=1e-7, abs=1e-7), (l, th, closed, brute)


def test_bad_input_names_the_argument():
    with pytest.raises(InvalidArgument, match="theta"):
        dubins_to_line(1.0, float("nan"))
    with pytest.raises(InvalidArgument, match="l="):
        dubins_to_line("1", 0.0)  # type: ignore[arg-type]
