"""Must hold: with delta = pi/2 the approach automaton is the Dubins-to-line optimum.

``rule="shortest"`` equals the optimum on every sampled state; ``rule="paper"`` (the default,
the paper's partition read literally) equals it except where the optimum's final turn exceeds
pi, a finding about the paper's claim (see the second test).

The reference is computed here, independently of the library: the six closed-form Dubins words
(LSL, RSR, LSR, RSL, RLR, LRL; Shkel & Lumelsky 2001) from the pose ``(0, l, theta)`` to the pose
``(x_f, 0, 0)`` with unit turning radius, each checked by integrating its three segments, and the
shortest minimised over the free end point ``x_f`` on the line (a dense grid, then repeated
local grids around the best points, down to ~1e-12 in ``x_f``; no smoothness is assumed since
the length jumps where a word stops existing).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from scipy.stats import qmc

from friwalk_verify.hybrid.approach_automaton import plan_approach
from friwalk_verify.hybrid.simulation import simulate, simulate_batch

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


def dubins_length_to(l, theta, xf, *, final_arc=False):
    """Shortest valid Dubins word from (0, l, theta) to (xf, 0, 0), vectorised over xf.

    With ``final_arc`` also the length of that word's last non-empty arc (its final turn).
    """
    xf = np.asarray(xf, dtype=float)
    best = np.full(xf.shape, np.inf)
    last = np.full(xf.shape, np.nan)
    for name, (t, p, q, ok) in dubins_words(0.0, l, theta, xf, 0.0, 0.0).items():
        x, y, th = 0.0 * xf, l + 0.0 * xf, theta + 0.0 * xf
        arcs = np.zeros(xf.shape)
        for kind, s in zip(_KINDS[name], (t, p, q), strict=True):
            s = np.nan_to_num(s)
            x, y, th = _advance(x, y, th, kind, s)
            if kind != 0:  # the last non-empty arc so far (a line does not reset it)
                arcs = np.where(s > 1e-9, s, arcs)
        hit = ok & (np.hypot(x - xf, y) < 1e-9) & (np.abs(np.sin((th - 0.0) / 2)) < 1e-9)
        better = hit & (t + p + q < best)
        best = np.where(better, t + p + q, best)
        last = np.where(better, arcs, last)
    return (best, last) if final_arc else best


def dubins_to_line(l, theta, *, final_arc=False):
    """Minimum over the end point x_f of the Dubins length to the line (free end point).

    The length is discontinuous in x_f where a word stops existing, so the search is a dense
    grid followed by repeated local grids around the best points (no smoothness assumed).
    With ``final_arc`` also the final turn (rad) of the minimising word.
    """
    span = abs(l) + 6.0
    centres = np.array([0.0])
    step = span
    best, arc = np.inf, math.nan
    for _ in range(6):
        grid = (centres[:, None] + np.linspace(-step, step, 401)[None, :]).ravel()
        values, arcs = dubins_length_to(l, theta, grid, final_arc=True)
        order = np.argsort(values)[:8]
        if values[order[0]] < best:
            best, arc = float(values[order[0]]), float(arcs[order[0]])
        centres, step = grid[order], 2.0 * step / 400
    return (best, arc) if final_arc else best


def _sample_states(n, seed):
    pts = qmc.Sobol(d=2, scramble=True, seed=seed).random(n)
    return np.column_stack([-6 + 12 * pts[:, 0], -math.pi + TWO_PI * pts[:, 1]])


def test_reference_words_reach_goal():
    # the reference itself: e.g. from (0, 2, -pi/2) the optimum is S 1 + L pi/2 (x_f = 1)
    assert dubins_to_line(2.0, -math.pi / 2) == pytest.approx(1 + math.pi / 2, abs=1e-9)
    assert dubins_to_line(0.0, 0.0) == pytest.approx(0.0, abs=1e-9)


_EXTRA = [[0.0, 0.0], [5.0, 0.0], [-5.0, math.pi / 2], [0.5, -2.0], [1.0, -math.pi / 2],
          [-1.0, math.pi / 2], [0.3, math.pi - 1e-3], [-0.839, -2.191]]


@functools.lru_cache(maxsize=1)
def _reference():
    """The sampled states and, for each, the independent optimum and its final turn."""
    states = np.vstack([_sample_states(256, seed=4), _EXTRA])
    ref = np.array([dubins_to_line(float(l), float(th), final_arc=True) for l, th in states])
    return states, ref[:, 0], ref[:, 1]


@pytest.mark.slow
def test_shortest_rule_at_half_pi_is_dubins_optimal():
    states, optimum, _ = _reference()
    lengths = plan_approach(states[:, 0], states[:, 1], math.pi / 2, rule="shortest").length
    bad = [(float(l), float(th), float(got), float(ref))
           for (l, th), got, ref in zip(states, lengths, optimum, strict=True)
           if abs(got - ref) > 1e-6]
    assert not bad, bad
    # the simulator (exact mode) reports the same lengths
    batch = simulate_batch(approach_angle=math.pi / 2, initial_states=states,
                           approach_rule="shortest")
    np.testing.assert_allclose(batch.length, lengths, rtol=0, atol=1e-12)


@pytest.mark.slow
def test_paper_rule_at_half_pi_is_optimal_except_where_the_optimum_turns_past_pi():
    """FINDING (the paper's claim after Balluchi et al., refuted near the path).

    With the paper's partition read literally (Controlled branches = the half circles, final
    turns <= pi) the delta = pi/2 approach is the Dubins-to-line optimum on every sampled state
    *except* those whose optimum ends with a turn of more than pi, which the half-circle
    Controlled branches cannot fly.  Each disagreeing state is checked for exactly that, and
    the paper's manoeuvre is never shorter than the optimum.  Counterexample (asserted below):
    from (l, theta) = (-0.839, -2.191) the paper's automaton is in the light-grey band
    (sigma_R > 0 > sigma_P) and flies TURN_RIGHT 4.983 rad then Controlled TURN_LEFT 0.891 rad
    (5.8735), while the optimum (4.9092) ends with a turn of 4.50 rad > pi.  The count of such
    states is printed (``pytest -s``), not asserted.
    """
    states, optimum, final_turn = _reference()
    lengths = plan_approach(states[:, 0], states[:, 1], math.pi / 2).length
    agree = np.abs(lengths - optimum) <= 1e-6
    assert np.all(lengths >= optimum - 1e-6)  # never below the optimum (reference to 1e-6)
    for (l, th), got, ref, arc in zip(states[~agree], lengths[~agree], optimum[~agree],
                                      final_turn[~agree], strict=True):
        assert arc > math.pi + 1e-6, (l, th, got, ref, arc)  # the characterisation
    assert agree.sum() > 0.8 * len(states)  # optimal away from the path, as claimed
    l0, th0 = _EXTRA[-1]
    tr = simulate(approach_angle=math.pi / 2, l=l0, theta=th0)
    k = len(states) - 1
    assert not agree[k] and tr.length == pytest.approx(lengths[k], abs=1e-12)
    assert [a.value for a in tr.segments] == ["TURN_RIGHT", "TURN_LEFT"]
    print(f"\npaper rule at delta = pi/2: {int((~agree).sum())} of {len(states)} sampled states "
          f"are not minimum-length (every one: optimum's final turn > pi); e.g. from "
          f"({l0}, {th0}): {[a.value for a in tr.segments]} at switch times "
          f"{tr.switch_times.tolist()}, length {tr.length:.6f} vs optimum {optimum[k]:.6f} "
          f"(final turn {final_turn[k]:.4f} rad)")
