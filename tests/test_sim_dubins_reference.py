"""Must hold: with delta = pi/2 the approach automaton is the Dubins-to-line optimum.

The reference is computed here, independently of the library: the six closed-form Dubins words
(LSL, RSR, LSR, RSL, RLR, LRL; Shkel & Lumelsky 2001) from the pose ``(0, l, theta)`` to the pose
``(x_f, 0, 0)`` with unit turning radius, each checked by integrating its three segments, and the
shortest minimised over the free end point ``x_f`` on the line (a dense grid, then repeated
local grids around the best points, down to ~1e-12 in ``x_f``; no smoothness is assumed since
the length jumps where a word stops existing).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import qmc

from friwalk_verify.hybrid.approach_automaton import plan_approach

TWO_PI = 2.0 * math.pi


def _mod(a):
    return np.mod(a, TWO_PI)


def dubins_words(x0, y0, th0, x1, y1, th1):
    """Lengths (t, p, q, kinds) of the six Dubins words, NaN where a word does not exist."""
    dx, dy = x1 - x0, y1 - y0
    d = np.hypot(dx, dy)
    phi = np.arctan2(dy, dx)
    a, b = _mod(th0 - phi), _mod(th1 - phi)
    sa, sb, ca, cb, cab = np.sin(a), np.sin(b), np.cos(a), np.cos(b), np.cos(a - b)
    words = {}
    with np.errstate(invalid="ignore"):
        p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb)
        ang = np.arctan2(cb - ca, d + sa - sb)
        words["LSL"] = (_mod(-a + ang), np.sqrt(p2), _mod(b - ang), p2 >= 0)
        p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa)
        ang = np.arctan2(ca - cb, d - sa + sb)
        words["RSR"] = (_mod(a - ang), np.sqrt(p2), _mod(-b + ang), p2 >= 0)
        p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb)
        p = np.sqrt(p2)
        ang = np.arctan2(-ca - cb, d + sa + sb) - np.arctan2(-2.0, p)
        words["LSR"] = (_mod(-a + ang), p, _mod(-_mod(b) + ang), p2 >= 0)
        p2 = d * d - 2 + 2 * cab - 2 * d * (sa + sb)
        p = np.sqrt(p2)
        ang = np.arctan2(ca + cb, d - sa - sb) - np.arctan2(2.0, p)
        words["RSL"] = (_mod(a - ang), p, _mod(b - ang), p2 >= 0)
        tmp = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8
        p = _mod(TWO_PI - np.arccos(tmp))
        t = _mod(a - np.arctan2(ca - cb, d - sa + sb) + p / 2)
        words["RLR"] = (t, p, _mod(a - b - t + p), np.abs(tmp) <= 1)
        tmp = (6 - d * d + 2 * cab + 2 * d * (-sa + sb)) / 8
        p = _mod(TWO_PI - np.arccos(tmp))
        t = _mod(-a - np.arctan2(ca - cb, d + sa - sb) + p / 2)
        words["LRL"] = (t, p, _mod(b - a - t + p), np.abs(tmp) <= 1)
    return words


_KINDS = {"LSL": (1, 0, 1), "RSR": (-1, 0, -1), "LSR": (1, 0, -1), "RSL": (-1, 0, 1),
          "RLR": (-1, 1, -1), "LRL": (1, -1, 1)}


def _advance(x, y, th, kind, s):
    if kind == 0:
        return x + s * np.cos(th), y + s * np.sin(th), th
    th1 = th + kind * s
    return x + (np.sin(th1) - np.sin(th)) / kind, y - (np.cos(th1) - np.cos(th)) / kind, th1


def dubins_length_to(l, theta, xf):
    """Shortest valid Dubins word from (0, l, theta) to (xf, 0, 0), vectorised over xf."""
    xf = np.asarray(xf, dtype=float)
    best = np.full(xf.shape, np.inf)
    for name, (t, p, q, ok) in dubins_words(0.0, l, theta, xf, 0.0, 0.0).items():
        x, y, th = 0.0 * xf, l + 0.0 * xf, theta + 0.0 * xf
        for kind, s in zip(_KINDS[name], (t, p, q), strict=True):
            x, y, th = _advance(x, y, th, kind, np.nan_to_num(s))
        hit = ok & (np.hypot(x - xf, y) < 1e-9) & (np.abs(np.sin((th - 0.0) / 2)) < 1e-9)
        best = np.where(hit, np.minimum(best, t + p + q), best)
    return best


def dubins_to_line(l, theta):
    """Minimum over the end point x_f of the Dubins length to the line (free end point).

    The length is discontinuous in x_f where a word stops existing, so the search is a dense
    grid followed by repeated local grids around the best points (no smoothness assumed).
    """
    span = abs(l) + 6.0
    centres = np.array([0.0])
    step = span
    best = np.inf
    for _ in range(6):
        grid = (centres[:, None] + np.linspace(-step, step, 401)[None, :]).ravel()
        values = dubins_length_to(l, theta, grid)
        order = np.argsort(values)[:8]
        best = min(best, float(values[order[0]]))
        centres, step = grid[order], 2.0 * step / 400
    return best


def _sample_states(n, seed):
    pts = qmc.Sobol(d=2, scramble=True, seed=seed).random(n)
    return np.column_stack([-6 + 12 * pts[:, 0], -math.pi + TWO_PI * pts[:, 1]])


def test_reference_words_reach_goal():
    # the reference itself: e.g. from (0, 2, -pi/2) the optimum is S 1 + L pi/2 (x_f = 1)
    assert dubins_to_line(2.0, -math.pi / 2) == pytest.approx(1 + math.pi / 2, abs=1e-9)
    assert dubins_to_line(0.0, 0.0) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.slow
def test_delta_half_pi_is_dubins_optimal():
    states = np.vstack([_sample_states(256, seed=4),
                        [[0.0, 0.0], [5.0, 0.0], [-5.0, math.pi / 2], [0.5, -2.0],
                         [1.0, -math.pi / 2], [-1.0, math.pi / 2], [0.3, math.pi - 1e-3]]])
    lengths = plan_approach(states[:, 0], states[:, 1], math.pi / 2).length
    bad = []
    for (l, th), got in zip(states, lengths, strict=True):
        ref = dubins_to_line(float(l), float(th))
        if abs(got - ref) > 1e-6:
            bad.append((float(l), float(th), float(got), ref))
    assert not bad, bad
