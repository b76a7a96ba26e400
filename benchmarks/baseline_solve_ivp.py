"""The baseline a user would otherwise write: one ``scipy.integrate.solve_ivp`` run per trajectory.

Exact semantics: integrate the arc ``l' = sin theta, theta' = u`` with terminal events on the
manifold ``M`` (``theta + delta(l) = 2 pi k``), the anti-manifold ``A``
(``theta + delta(l) = 2 pi k - u pi``, crossed where ``|u_eq| > 1``: the law switches the turn)
and on the ball, then the sliding motion
``l' = -sin delta(l)`` with a terminal event on the ball (``rtol=1e-10``, ``atol=1e-12``).
The exact-mode tests use the same function, tighter and with a dense scan for the ball, as
their reference independent of :mod:`friwalk_verify`.
Sampled-data semantics: one ``solve_ivp`` per hold interval (zero-order hold).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

__all__ = ["exact_time", "exact_run", "sampled_run", "sampled_segments", "ScalarDelta"]

RTOL, ATOL = 1e-10, 1e-12


class ScalarDelta:
    """``delta`` as a careful user would code it for ``solve_ivp``: scalar ``math`` functions.

    ``sympy.lambdify(..., "math")`` of the (trusted, canned) expression and of its derivative;
    per-call cost is that of plain Python arithmetic, not of a numpy array round trip.
    """

    def __init__(self, delta) -> None:
        import sympy

        from friwalk_verify.model.approach_function import l_symbol

        l = l_symbol()
        self.value = sympy.lambdify(l, delta.expr, "math")
        self.slope = sympy.lambdify(l, sympy.diff(delta.expr, l), "math")


def exact_time(delta, l0: float, th0: float, **options) -> float:
    """Time to enter ``max(|l|, |theta|) <= ball`` under the path-following law (inf if not)."""
    return exact_run(delta, l0, th0, **options)[0]


def exact_run(delta, l0: float, th0: float, *, ball: float = 1e-3, max_time: float = 200.0,
              max_events: int = 64, rtol: float = RTOL, atol: float = ATOL,
              scan_ball: bool = False, max_step: float = 0.05) -> tuple[float, int]:
    """``(time, switches)``: the time to enter ``max(|l|, |theta|) <= ball`` (inf if not) and
    the number of segments (arcs and sliding stretches) minus one.

    On an arc the ball is found by a terminal ``solve_ivp`` event (the default), or, with
    ``scan_ball=True``, by scanning the dense output every ``ball / 8`` and root-finding the
    entry with ``brentq`` (slower, but it cannot step over a ball crossed inside one step; the
    independent reference of ``tests/test_sim_following.py``).
    """
    value, slope = delta.value, delta.slope
    t, l, th = 0.0, float(l0), float(th0)
    sb = math.sin(ball / 2)

    def in_ball(_t, y):
        return max(abs(y[0]) - ball, abs(math.sin(y[1] / 2)) - sb)

    in_ball.terminal = True
    in_ball.direction = -1
    crossed_anti, u = False, 1.0
    segments = 0
    for _ in range(max_events):
        if max(abs(l), abs(math.remainder(th, 2 * math.pi))) <= ball:
            return t, max(segments - 1, 0)
        e = math.remainder(th + float(value(l)), 2 * math.pi)
        ueq = float(slope(l)) * math.sin(float(value(l)))
        if abs(e) < 1e-9 and abs(ueq) < 1 and not crossed_anti:
            def edge(_t, y):
                return max(abs(y[0]), abs(float(value(y[0])))) - ball

            edge.terminal = True

            def leave(_t, y):  # the manifold stops being feasible: |u_eq| = 1
                return abs(float(slope(y[0])) * math.sin(float(value(y[0])))) - 1.0

            leave.terminal = True
            segments += 1
            sol = solve_ivp(lambda _t, y: [-math.sin(float(value(y[0])))], (t, max_time), [l],
                            events=[edge, leave], rtol=rtol, atol=atol)
            if sol.t_events[0].size:
                return float(sol.t_events[0][0]), max(segments - 1, 0)
            if not sol.t_events[1].size:
                return math.inf, max(segments - 1, 0)
            t, l = float(sol.t_events[1][0]), float(sol.y_events[1][0][0])
            th = -float(value(l))
            e, ueq = 0.0, float(slope(l)) * math.sin(float(value(l)))
            crossed_anti = False
        if crossed_anti:  # the law switches the turn after a transversal crossing of A
            u = -u
        elif abs(e) < 1e-9:  # leaving M at an infeasible point: turn at the limit
            u = 1.0 if ueq > 0 else -1.0
        elif abs(e) > math.pi - 1e-12:  # on A: turn left, unless A is crossed at once
            u = 1.0 if ueq >= -1 else -1.0
        else:
            u = -1.0 if e > 0 else 1.0

        def arc(_t, y, u=u):
            return [math.sin(y[1]), u]

        # on an arc of demand u the unwrapped error E stays between M (E = 2 pi k) and
        # A (E = 2 pi k - u pi); M is reached moving in the direction u, A in the direction -u
        k = round((th + float(value(l)) + u * math.pi / 2) / (2 * math.pi))

        def hit(_t, y, k=k):
            return y[1] + float(value(y[0])) - 2 * math.pi * k

        def anti(_t, y, k=k, u=u):
            return y[1] + float(value(y[0])) - 2 * math.pi * k + u * math.pi

        hit.terminal = anti.terminal = True
        hit.direction, anti.direction = u, -u
        span = (t, t + 2 * math.pi + 0.2)
        segments += 1
        if scan_ball:
            sol = solve_ivp(arc, span, [l, th], events=[hit, anti], rtol=rtol, atol=atol,
                            max_step=max_step, dense_output=True)
            # the ball can be crossed inside one step: scan the dense output finely
            grid = np.arange(t, float(sol.t[-1]), ball / 8)
            if grid.size:
                y = sol.sol(grid)
                inside = np.maximum(np.abs(y[0]), np.abs(np.sin(y[1] / 2)) - sb + ball) <= ball
                if inside.any():
                    j = int(np.argmax(inside))
                    if j == 0:
                        return float(grid[0]), max(segments - 1, 0)
                    return brentq(lambda s, sol=sol: in_ball(s, sol.sol(s)), grid[j - 1],
                                  grid[j], xtol=1e-14), max(segments - 1, 0)
        else:
            sol = solve_ivp(arc, span, [l, th], events=[hit, anti, in_ball], rtol=rtol,
                            atol=atol, max_step=max_step)
            first = min((float(sol.t_events[j][0]) for j in (0, 1) if sol.t_events[j].size),
                        default=math.inf)
            if sol.t_events[2].size and sol.t_events[2][0] <= first:
                return float(sol.t_events[2][0]), max(segments - 1, 0)
        crossed_anti = bool(sol.t_events[1].size) and (
            not sol.t_events[0].size or sol.t_events[1][0] < sol.t_events[0][0])
        j = 1 if crossed_anti else 0
        if not sol.t_events[j].size:
            return math.inf, max(segments - 1, 0)
        t = float(sol.t_events[j][0])
        l = float(sol.y_events[j][0][0])
        th = float(sol.y_events[j][0][1])
        if not crossed_anti:
            th = -float(value(l))
    return math.inf, max(segments - 1, 0)


def sampled_run(delta, l0: float, th0: float, *, h: float, steps: int) -> np.ndarray:
    """States after each of ``steps`` zero-order-hold intervals of length ``h`` (shape (K+1, 2))."""
    out = np.empty((steps + 1, 2))
    y = np.array([l0, th0], dtype=float)
    out[0] = y
    for k in range(steps):
        l, th = y
        e = (th + float(delta.value(l)) + math.pi) % (2 * math.pi) - math.pi
        if e != 0.0:
            u = -1.0 if e > 0 else 1.0  # the law (friwalk_verify.hybrid.law), held for h
        else:
            ueq = float(delta.slope(l)) * math.sin(float(delta.value(l)))
            u = float(np.rint(np.clip(ueq, -1, 1)))
        sol = solve_ivp(lambda _t, z, u=u: [math.sin(z[1]), u], (0.0, h), y, rtol=1e-8,
                        atol=1e-10)
        y = sol.y[:, -1]
        out[k + 1] = y
    return out


def _law(delta, l: float, th: float) -> float:
    """The held action of the law (``friwalk_verify.hybrid.law``), from a scalar state."""
    e = (th + float(delta.value(l)) + math.pi) % (2 * math.pi) - math.pi
    if e != 0.0:
        return -1.0 if e > 0 else 1.0
    ueq = float(delta.slope(l)) * math.sin(float(delta.value(l)))
    return float(np.rint(np.clip(ueq, -1, 1)))


def sampled_segments(delta, l0: float, th0: float, *, h: float, steps: int,
                     rtol: float = 1e-8, atol: float = 1e-10) -> tuple[np.ndarray, int]:
    """The careful zero-order-hold baseline: one ``solve_ivp`` per mode segment.

    A mode segment is a run of samples with the same held action.  From a sample, the held
    arc is integrated with the sample instants as ``t_eval`` and a terminal event on the
    switching surfaces ``sin(theta + delta(l)) = 0`` (``M`` and ``A``): the action can only
    change at the first sample after a crossing, reached by one more short ``solve_ivp``.
    Returns the states at every sample ``(K+1, 2)`` and the number of ``solve_ivp`` calls.
    """
    out = np.empty((steps + 1, 2))
    out[0] = (l0, th0)
    y = np.array([l0, th0], dtype=float)
    k, calls = 0, 0
    value = delta.value

    def surface(_t, z):
        return math.sin(z[1] + float(value(z[0])))

    surface.terminal = True
    while k < steps:
        u = _law(delta, float(y[0]), float(y[1]))

        def flow(_t, z, u=u):
            return [math.sin(z[1]), u]

        t_eval = h * np.arange(k + 1, steps + 1)
        sol = solve_ivp(flow, (h * k, h * steps), y, t_eval=t_eval, events=[surface],
                        rtol=rtol, atol=atol)
        calls += 1
        ys = np.asarray(sol.y, dtype=float).reshape(2, -1)
        got = ys.shape[1]
        out[k + 1:k + 1 + got] = ys.T
        k += got
        if k >= steps:
            break
        if sol.t_events[0].size:  # crossed: the held arc continues to the next sample
            tail = solve_ivp(flow, (float(sol.t_events[0][0]), h * (k + 1)),
                             sol.y_events[0][0], rtol=rtol, atol=atol)
            calls += 1
            k += 1
            out[k] = tail.y[:, -1]
        y = out[k].copy()
    return out, calls
