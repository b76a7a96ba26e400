r"""An independent simulation of the exact (Filippov) bang-bang law, for the soundness review.

Second route of ``tools/soundness_review.py``.  It shares no numerics with ``friwalk_verify``:
only the allow-list parser turns a design's text into sympy; δ, δ' are ``sympy.lambdify``
numpy functions, and nothing of ``hybrid/``, ``certify/`` or ``model/kinematics`` is imported.

Model (normalised Frenet model, paper eq. ``kin``; signs of docs/conventions.md)::

    l' = sin θ,   θ' = u - κ cos θ / (1 - κ l),   e = wrap(θ + δ(l)) ∈ [-π, π)
    u = -1 for 0 < e < π,   u = +1 for -π <= e < 0   (e = ±π turns left)
    on M (e = 0) with |u_eq| < 1: sliding, l' = -sin δ(l),
    u_eq = δ'(l) sin δ(l) + κ cos δ(l) / (1 - κ l).

* **Arcs.**  On the straight path (κ = 0) an arc of demand u is the circle
  θ(t) = θ0 + u t, l(t) = l0 - u (cos θ(t) - cos θ0), exact.  Its guard a(t) = u E(t)
  (E the error unwrapped along the arc) starts in [-π, 0) and leaves within one revolution
  (a(2π) = a(0) + 2π): a(t) is sampled at 4096 points of [0, 2π + 0.05], the first exit is
  bisected to machine precision, and a sampled near-graze (within 1e-3 of 0 or of -π) is
  refined on a 4001-point sub-grid.  With κ ≠ 0 the arc is integrated by
  ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-11, steps <= 0.01: a guard that dips across a
  surface for less than a step, as past a kink of a saturation, is missed) with terminal
  events a = 0 and a = -π, armed 1e-9 after a start on a surface.
* **Landing.**  On M with |u_eq| < 1: sliding.  On M or on the anti-manifold A with
  |u_eq| > 1: a transversal crossing, the demand flips (it must equal sign(u_eq): checked).
  A state on M within 1e-6 of |u_eq| = 1 is first moved 1e-7 along the sliding motion.
* **Sliding** is one-dimensional: the motion l' = -sin δ(l) is followed on a grid of step
  1e-4 of l to its first event (the ball |l| <= ball, an exit point |u_eq| = 1, a zero of
  sin δ, or the edge), located by bisection; its time is the quadrature
  ∫ dl / |sin δ(l)| (Simpson, 2001 points, in log|l| on one side of 0).  After an exit
  the arc starts 1e-7 further on.

A run ends ``ball`` (converged), ``equilibrium`` (slides onto a zero of sin δ off the path),
``edge`` (|l| past the edge), ``cycle`` (a sliding exit point, within 1e-6, met
again: a periodic orbit), ``segments`` (more than ``max_segments`` arcs and slides: a
periodic orbit or a chattering start) or ``horizon``.  Everything here is sampled evidence.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Law", "Runs", "simulate"]

TWO_PI = 2.0 * math.pi
K_ARC = 4096
NUDGE = 1e-7
STEP = 1e-4


class Law:
    """δ, δ' and u_eq of one design as vectorised numpy functions, for a constant κ."""

    def __init__(self, text: str, kappa: float = 0.0) -> None:
        import sympy

        from friwalk_verify.model.expression import parse_expression
        from friwalk_verify.model.symbols import l_symbol

        l = l_symbol()
        expr = parse_expression(text)
        self.text, self.kappa = text, float(kappa)
        self._value = sympy.lambdify(l, expr, "numpy")
        self._slope = sympy.lambdify(l, sympy.diff(expr, l), "numpy")

    def value(self, l: np.ndarray) -> np.ndarray:
        l = np.asarray(l, dtype=float)
        return np.asarray(self._value(l), dtype=float) + np.zeros_like(l)

    def slope(self, l: np.ndarray) -> np.ndarray:
        l = np.asarray(l, dtype=float)
        return np.asarray(self._slope(l), dtype=float) + np.zeros_like(l)

    def ueq(self, l: np.ndarray) -> np.ndarray:
        l = np.asarray(l, dtype=float)
        d = self.value(l)
        out = self.slope(l) * np.sin(d)
        if self.kappa:
            out = out + self.kappa * np.cos(d) / (1.0 - self.kappa * l)
        return out


def wrap(x: np.ndarray) -> np.ndarray:
    """Wrap to [-π, π)."""
    return np.mod(np.asarray(x, dtype=float) + math.pi, TWO_PI) - math.pi


@dataclass
class Runs:
    """Per start: ``why`` it ended, the time, the segments, the range of l and the last l;
    ``reach`` the time at which the last sliding motion began (for a converged run: the time
    to reach the manifold's basin of the origin for good); ``arcs`` the arcs followed (each
    ends at a switching event)."""

    why: np.ndarray
    time: np.ndarray
    segments: np.ndarray
    max_abs_l: np.ndarray
    l_max: np.ndarray
    l_min: np.ndarray
    reach: np.ndarray
    arcs: np.ndarray
    last_l: np.ndarray
    anomalies: dict[str, int] = field(default_factory=dict)


# ----------------------------------------------------------------------------- arcs
def _arc_guard(law: Law, l0, th0, e0, u, t):
    th = th0[:, None] + u[:, None] * t
    l = l0[:, None] - u[:, None] * (np.cos(th) - np.cos(th0)[:, None])
    a = u[:, None] * (e0[:, None] + u[:, None] * t + law.value(l) - law.value(l0)[:, None])
    return l, a


def _guard_at(law: Law, l0, th0, e0, u, t):
    """The guard of each arc at its own time ``t`` (elementwise)."""
    th = th0 + u * t
    l = l0 - u * (np.cos(th) - np.cos(th0))
    return u * (e0 + u * t + law.value(l) - law.value(l0))


def _arcs_straight(law: Law, l0, th0, e0, u):
    """First exit of each arc: (time, l at the exit, landed on M?, largest |l| on the arc)."""
    n = l0.size
    t = np.linspace(0.0, TWO_PI + 0.05, K_ARC)
    out_t, out_m, out_top, out_bot = np.empty(n), np.empty(n, bool), np.empty(n), np.empty(n)
    for s in range(0, n, 256):
        sl = slice(s, min(n, s + 256))
        L, A = _arc_guard(law, l0[sl], th0[sl], e0[sl], u[sl], t)
        bad = (A >= 0.0) | (A < -math.pi)
        bad[:, 0] = False
        first = np.argmax(bad, axis=1)
        assert np.all(bad[np.arange(first.size), first]), "an arc did not leave in 2π"
        lo, hi = t[first - 1], t[first]
        # a sampled near-graze before the first exit: refine on a sub-grid around it
        rows = np.arange(first.size)
        mask = np.arange(K_ARC)[None, :] < first[:, None]
        amax = np.where(mask, A, -np.inf)
        amin = np.where(mask, A, np.inf)
        near = (amax.max(axis=1) > -1e-3) | (amin.min(axis=1) < -math.pi + 1e-3)
        for r in np.flatnonzero(near):
            j = int(np.argmax(amax[r])) if amax[r].max() > -1e-3 else int(np.argmin(amin[r]))
            if j <= 2:
                continue  # the tangential start of an arc leaving a sliding exit point
            ts = np.linspace(t[max(j - 1, 0)], t[min(j + 1, K_ARC - 1)], 4001)[1:]
            pick = [int(r)]
            _, a_sub = _arc_guard(law, l0[sl][pick], th0[sl][pick], e0[sl][pick], u[sl][pick],
                                  ts)
            b = (a_sub[0] >= 0.0) | (a_sub[0] < -math.pi)
            if b.any() and ts[np.argmax(b)] < hi[r]:
                k = int(np.argmax(b))
                lo[r], hi[r] = (ts[k - 1] if k else t[max(j - 1, 0)]), ts[k]
        on_m = A[rows, first] >= 0.0
        for _ in range(60):  # bisection of the guard that fired
            mid = 0.5 * (lo + hi)
            am = _guard_at(law, l0[sl], th0[sl], e0[sl], u[sl], mid)
            past = np.where(on_m, am >= 0.0, am < -math.pi)
            hi, lo = np.where(past, mid, hi), np.where(past, lo, mid)
        top = np.where(mask, L, -np.inf).max(axis=1)
        bot = np.where(mask, L, np.inf).min(axis=1)
        out_t[sl], out_m[sl], out_top[sl], out_bot[sl] = hi, on_m, top, bot
    th_end = th0 + u * out_t
    l_end = l0 - u * (np.cos(th_end) - np.cos(th0))
    return out_t, l_end, out_m, np.maximum(out_top, l_end), np.minimum(out_bot, l_end)


def _arcs_curved(law: Law, l0, th0, e0, u):
    from scipy.integrate import solve_ivp

    k = law.kappa
    n = l0.size
    res = (np.empty(n), np.empty(n), np.empty(n, bool), np.empty(n), np.empty(n))
    for i in range(n):
        ui, d0 = float(u[i]), float(law.value(np.array(l0[i])))

        def rhs(_t, y, ui=ui):
            return [math.sin(y[1]), ui - k * math.cos(y[1]) / (1.0 - k * y[0])]

        def guard(y, i=i, ui=ui, d0=d0):
            return ui * (e0[i] + y[1] - th0[i] + float(law.value(np.array(y[0]))) - d0)

        ev_m = lambda _t, y: guard(y)  # noqa: E731
        ev_a = lambda _t, y: guard(y) + math.pi  # noqa: E731
        ev_m.terminal = ev_a.terminal = True
        ev_m.direction, ev_a.direction = 1.0, -1.0
        y0, t0 = [l0[i], th0[i]], 0.0
        if guard(y0) > -1e-12 or guard(y0) + math.pi < 1e-12:
            # the arc starts on a surface: leave it over 1e-9 before the events are armed
            # (else rounding at a near-tangent start re-lands at once, over and over)
            t0 = 1e-9
            y0 = solve_ivp(rhs, (0.0, t0), y0, method="DOP853", rtol=1e-12,
                           atol=1e-13).y[:, -1].tolist()
        sol = solve_ivp(rhs, (t0, 50.0), y0, method="DOP853", rtol=1e-11,
                        atol=1e-12, events=(ev_m, ev_a), max_step=0.01)
        hit = [len(x) > 0 for x in sol.t_events]
        assert any(hit), f"curved arc without a landing from {l0[i]}, {th0[i]}"
        which = 0 if hit[0] and (not hit[1] or sol.t_events[0][0] <= sol.t_events[1][0]) else 1
        res[0][i], res[1][i] = sol.t_events[which][0], sol.y_events[which][0][0]
        res[2][i], res[3][i] = which == 0, max(sol.y[0].max(), l0[i])
        res[4][i] = min(sol.y[0].min(), l0[i])
    return res


# ----------------------------------------------------------------------------- sliding
class _Slides:
    """The 1-D sliding motion l' = -sin δ(l) on [-edge, edge], events precomputed on a grid."""

    def __init__(self, law: Law, edge: float, ball: float) -> None:
        self.law, self.edge, self.ball = law, edge, ball
        g = np.arange(-edge, edge + STEP / 2, STEP)
        g = np.unique(np.concatenate([g, [-ball, ball, 0.0]]))
        s, q = np.sin(law.value(g)), law.ueq(g)
        self.g = g
        # the ball is an end only where the origin attracts on M (δ(0) = 0, l sin δ >= 0 and
        # |u_eq| < 1 on the ball, sampled); elsewhere sliding goes on through it
        inner = np.linspace(-ball, ball, 2001)
        self.origin_attracts = bool(
            abs(math.sin(float(law.value(np.array(0.0))))) < 1e-12
            and np.all(inner * np.sin(law.value(inner)) >= 0.0)
            and np.all(np.abs(law.ueq(inner)) < 1.0))
        in_ball = (np.abs(g) <= ball) & self.origin_attracts
        self.ev_ball = in_ball
        ev = (np.abs(q) >= 1.0) | in_ball | ~np.isfinite(q)
        flip = np.zeros(g.size, bool)
        flip[1:] = np.sign(s[1:]) != np.sign(s[:-1])
        self.ev_right = ev | flip          # event in (g[k-1], g[k]] moving right
        self.ev_left = ev.copy()
        self.ev_left[:-1] |= flip[1:]      # event in [g[k], g[k+1]) moving left
        idx = np.arange(g.size)
        big = g.size
        self.next_r = np.minimum.accumulate(np.where(self.ev_right, idx, big)[::-1])[::-1]
        self.next_l = np.maximum.accumulate(np.where(self.ev_left, idx, -1))

    def _bisect(self, f, a, b):
        fa = f(a)
        for _ in range(60):
            m = 0.5 * (a + b)
            same = np.sign(f(m)) == np.sign(fa)
            a, b = np.where(same, m, a), np.where(same, b, m)
            fa = np.where(same, f(m), fa)
        return a, b

    def run(self, l0: np.ndarray):
        """Per start on M: (why, l_end, time, exit demand); why in ball/exit/equilibrium/edge."""
        law, g, ball = self.law, self.g, self.ball
        s0 = np.sin(law.value(l0))
        d = -np.sign(s0)
        why = np.full(l0.size, "", dtype=object)
        l_end, u_exit = l0.copy(), np.zeros(l0.size)
        if self.origin_attracts:
            why[np.abs(l0) <= ball] = "ball"
        why[(why == "") & (s0 == 0.0)] = "equilibrium"
        go = why == ""
        i0 = np.searchsorted(g, l0)
        # first flagged cell in the direction of motion; a flag behind the start (a zero of
        # sin δ between the grid point and l0) locates nothing, and the search moves on
        pos = np.where(d > 0, i0, i0 - 1)
        cand = np.full((l0.size, 3), np.nan)  # ball, exit, zero: the first in the direction
        todo = go.copy()
        fq = lambda x: np.abs(law.ueq(x)) - 1.0  # noqa: E731
        fs = lambda x: np.sin(law.value(x))  # noqa: E731
        for _ in range(64):
            if not todo.any():
                break
            rows = np.flatnonzero(todo)
            dr = d[rows]
            k = np.where(dr > 0, self.next_r[np.clip(pos[rows], 0, g.size - 1)],
                         self.next_l[np.clip(pos[rows], 0, g.size - 1)])
            k = np.where((dr > 0) & (pos[rows] >= g.size), g.size, k)
            k = np.where((dr < 0) & (pos[rows] < 0), -1, k)
            off = (k >= g.size) | (k < 0)
            why[rows[off]] = "edge"
            l_end[rows[off]] = np.sign(dr[off]) * self.edge
            todo[rows[off]] = False
            rows, kk, dr = rows[~off], k[~off], dr[~off]
            lr = l0[rows]
            a = np.where(dr > 0, np.maximum(g[np.maximum(kk - 1, 0)], lr), g[kk])
            b = np.where(dr > 0, g[kk], np.minimum(g[np.minimum(kk + 1, g.size - 1)], lr))
            c3 = np.full((rows.size, 3), np.nan)
            if self.origin_attracts:
                nb = np.where(dr > 0, -ball, ball)
                c3[:, 0] = np.where((nb >= a) & (nb <= b), nb, np.nan)
            ex = (np.sign(fq(a)) != np.sign(fq(b))) | (fq(a) >= 0) | (fq(b) >= 0)
            if ex.any():
                x0, x1 = self._bisect(fq, a[ex], b[ex])
                c = np.where(dr[ex] > 0, x0, x1)   # the last feasible point
                c = np.where(np.abs(law.ueq(c)) >= 1.0, np.where(dr[ex] > 0, a[ex], b[ex]), c)
                c3[ex, 1] = c
            zs = np.sign(fs(a)) != np.sign(fs(b))
            if zs.any():
                x0, x1 = self._bisect(fs, a[zs], b[zs])
                c3[zs, 2] = 0.5 * (x0 + x1)
            found = np.any(np.isfinite(c3), axis=1)
            cand[rows[found]] = c3[found]
            todo[rows[found]] = False
            pos[rows[~found]] = np.where(dr[~found] > 0, kk[~found] + 1, kk[~found] - 1)
        assert not todo.any(), "a sliding event was not located"
        ev = go & (why == "")
        cand = cand[ev]
        kk = cand[:, 0]
        dist = np.abs(cand - l0[ev][:, None])
        dist[np.isnan(dist)] = np.inf
        pick = np.argmin(dist, axis=1)
        kinds = np.array(["ball", "exit", "equilibrium"], dtype=object)[pick]
        why[ev] = kinds
        l_end[ev] = cand[np.arange(kk.size), pick]
        ex_rows = np.flatnonzero(ev)[kinds == "exit"]
        if ex_rows.size:
            beyond = l_end[ex_rows] + d[ex_rows] * NUDGE
            l_end[ex_rows] = beyond
            u_exit[ex_rows] = np.sign(law.ueq(beyond))
        # the sliding time: ∫ dl / |sin δ| from l0 to the end (Simpson, 2001 points); in
        # s = log|l| (dl = l ds) when both ends lie on one side of 0, which resolves 1/l
        x = np.linspace(0.0, 1.0, 2001)
        w = np.ones(2001)
        w[1:-1:2], w[2:-1:2] = 4.0, 2.0
        with np.errstate(divide="ignore", invalid="ignore"):
            side = (l0 * l_end > 0.0)
            s0 = np.log(np.abs(np.where(side, l0, 1.0)))
            s1 = np.log(np.abs(np.where(side, l_end, 1.0)))
            lin = l0[:, None] + (l_end - l0)[:, None] * x[None, :]
            log = np.sign(l0)[:, None] * np.exp(s0[:, None] + (s1 - s0)[:, None] * x[None, :])
            path = np.where(side[:, None], log, lin)
            f = 1.0 / np.abs(np.sin(law.value(path)))
            f = np.where(side[:, None], f * np.abs(path), f)
            width = np.where(side, np.abs(s1 - s0), np.abs(l_end - l0))
            time = width / 6000.0 * (f * w).sum(axis=1)
        time[l_end == l0] = 0.0  # no motion (a start in the ball, or on a zero of sin δ)
        time[why == "equilibrium"] = np.inf
        return why, l_end, time, u_exit


# ----------------------------------------------------------------------------- runs
def simulate(law: Law, l0, th0, *, edge: float, ball: float = 1e-3, max_segments: int = 400,
             horizon: float = 1e4, ode: bool = False) -> Runs:
    """Follow the law from every start (arrays ``l0``, ``th0``) to one of the run's ends.

    ``ode``: integrate the arcs by solve_ivp even on the straight path (a cross-check of the
    closed-form circles)."""
    n = len(l0)
    l, th = np.asarray(l0, float).copy(), np.asarray(th0, float).copy()
    e = wrap(th + law.value(l))
    u = np.where(e > 0.0, -1.0, 1.0)
    mode = np.where(np.abs(e) < 1e-12, 1, 0)  # 0 arc, 1 on M (decide), 2 done
    e = np.where(mode == 1, 0.0, e)
    runs = Runs(why=np.full(n, "", dtype=object), time=np.zeros(n), segments=np.zeros(n, int),
                max_abs_l=np.abs(l), l_max=l.copy(), l_min=l.copy(), reach=np.zeros(n),
                arcs=np.zeros(n, int),
                last_l=l.copy())
    bad = {"A landing with |u_eq| < 1": 0, "flip disagrees with sign(u_eq)": 0,
           "arc shorter than 1e-9": 0, "nudged at the end of a sliding stretch": 0}
    slides = _Slides(law, edge, ball)
    exits: dict[int, list[float]] = {}
    arcs = _arcs_curved if law.kappa or ode else _arcs_straight
    while True:
        active = runs.why == ""
        over = active & ((runs.segments >= max_segments) | (runs.time > horizon))
        runs.why[over & (runs.segments >= max_segments)] = "segments"
        runs.why[over & (runs.why == "")] = "horizon"
        active &= ~over
        if not active.any():
            break
        # on M: slide where feasible, else cross
        on = np.flatnonzero(active & (mode == 1))
        if on.size:
            q = law.ueq(l[on])
            # at the very end of a sliding stretch (|u_eq| = 1 to 1e-6) the route moves on
            # NUDGE along the sliding motion, as after an exit: else rounding chatters there
            tip = np.abs(np.abs(q) - 1.0) < 1e-6
            if tip.any():
                at = on[tip]
                l[at] = l[at] - np.sign(np.sin(law.value(l[at]))) * NUDGE
                bad["nudged at the end of a sliding stretch"] += int(tip.sum())
                q = law.ueq(l[on])
            feas = np.abs(q) < 1.0
            sl = on[feas]
            if sl.size:
                why, le, tt, ux = slides.run(l[sl])
                runs.reach[sl] = runs.time[sl]  # the start of the last slide: M reached
                runs.time[sl] += tt
                runs.segments[sl] += 1
                runs.l_max[sl] = np.maximum(runs.l_max[sl], le)
                runs.l_min[sl] = np.minimum(runs.l_min[sl], le)
                l[sl] = le
                done = why != "exit"
                runs.why[sl[done]] = why[done]
                cont = sl[~done]
                # a repeated exit point: a periodic orbit
                for i, x in zip(cont, le[~done], strict=True):
                    if any(abs(x - y) < 1e-6 for y in exits.setdefault(int(i), [])):
                        runs.why[i] = "cycle"
                    exits[int(i)].append(float(x))
                th[cont], e[cont], u[cont], mode[cont] = -law.value(le[~done]), 0.0, ux[~done], 0
            cr = on[~feas]
            th[cr], e[cr], mode[cr] = -law.value(l[cr]), 0.0, 0
            u[cr] = np.sign(q[~feas])
        arc = np.flatnonzero((runs.why == "") & (mode == 0))
        if not arc.size and not np.any((runs.why == "") & (mode == 1)):
            continue
        if arc.size:
            t, le, on_m, top, bot = arcs(law, l[arc], th[arc], e[arc], u[arc])
            bad["arc shorter than 1e-9"] += int(np.sum(t < 1e-9))
            runs.time[arc] += t
            runs.segments[arc] += 1
            runs.arcs[arc] += 1
            runs.l_max[arc] = np.maximum(runs.l_max[arc], top)
            runs.l_min[arc] = np.minimum(runs.l_min[arc], bot)
            l[arc] = le
            out = np.abs(le) > edge
            runs.why[arc[out]] = "edge"
            m_rows, a_rows = arc[on_m & ~out], arc[~on_m & ~out]
            mode[m_rows] = 1
            if a_rows.size:  # the anti-manifold: a transversal crossing flips the demand
                q = law.ueq(l[a_rows])
                bad["A landing with |u_eq| < 1"] += int(np.sum(np.abs(q) < 1.0))
                bad["flip disagrees with sign(u_eq)"] += int(np.sum(np.sign(q) != -u[a_rows]))
                th[a_rows] = math.pi - law.value(l[a_rows])
                e[a_rows] = math.pi * u[a_rows]
                u[a_rows] = -u[a_rows]
            m_cross = m_rows[np.abs(law.ueq(l[m_rows])) >= 1.0]
            bad["flip disagrees with sign(u_eq)"] += int(
                np.sum(np.sign(law.ueq(l[m_cross])) != -u[m_cross]))
    runs.last_l = l
    runs.max_abs_l = np.maximum(np.abs(runs.l_max), np.abs(runs.l_min))
    runs.anomalies = bad
    return runs
