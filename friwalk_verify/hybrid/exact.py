r"""Exact (continuous-time) semantics, vectorised over a batch of initial states.

On a straight path every manoeuvre is an arc of radius ``R`` or a line (``kinematics.arc_flow``),
so between switches the trajectory is analytic:

* the **approach automaton** (constant ``delta``) is solved in closed form
  (:func:`~friwalk_verify.hybrid.approach_automaton.plan_approach`, guard rule ``"paper"`` or
  ``"shortest"``): it reaches the origin exactly;
* the **path-following law** (``delta(l)``, :mod:`~friwalk_verify.hybrid.law`) is solved in
  the Filippov sense: arcs at the turning limit and sliding stretches on ``M``.  On an arc of
  demand ``u`` the guard value ``a = u E`` (``E`` the unwrapped heading error) must stay in
  ``[-pi, 0)``; the arc ends where ``a`` reaches 0 (the manifold ``M``: slide where
  ``|u_eq| < 1``, else cross and switch to ``u = sign(u_eq)``) or falls below ``-pi`` (the
  anti-manifold ``A = {e = -pi}``, crossed only where ``|u_eq| > 1``: the wrapped error jumps
  and the law switches the turn).  The first guard crossing is bracketed on a grid of
  ``ARC_GRID`` points over one revolution (``a`` grows by ``2 pi`` per revolution, so one
  exists), skipping only points that a certified bound of ``|delta'|`` proves inside, and
  polished by safeguarded Newton to rounding (:mod:`~friwalk_verify.hybrid.arc_event`); the
  entry into the convergence ball is
  found in closed form from the arc's invariant (``sigma_R`` or ``sigma_L``).  On the manifold
  the motion is the Filippov sliding motion, timed by quadrature
  (:class:`~friwalk_verify.hybrid.path_following.ManifoldTable`).  The table covers
  ``|l| <= max |l0| + 4``; a slide that reaches its edge with time left goes on, on a table
  of extent ``|l|`` plus the time left (``|l'| <= 1``, so the run cannot leave it), up to
  ``|l| = MAX_EXTENT``: the continuation is the same sliding stretch (one segment, no switch).

**Converged** means: the state enters the ball ``max(|l|, |theta|) <= ball`` (default
``1e-3``), or, for the approach automaton, reaches the origin; ``time`` (= normalised arc length,
since ``|v| = 1`` in normalised units) is measured to that event.  Every trajectory stops after
``max_events`` switches (reported as ``zeno``) or at ``max_time``: the engine never hangs.
A grid cell can hide a pair of crossings closer than ``2 pi/ARC_GRID`` (a graze); the
independent ``solve_ivp`` cross-check in the tests is the guard against that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from friwalk_verify.conventions import ACTION_FROM_TURN_DEMAND, Action, wrap_angle
from friwalk_verify.hybrid.approach_automaton import plan_approach, plan_segments
from friwalk_verify.hybrid.arc_event import ARC_GRID, first_exit
from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.hybrid.law import (
    crossing_demand,
    equivalent_control,
    heading_error,
    held_demand,
)
from friwalk_verify.hybrid.modes import Mode
from friwalk_verify.hybrid.path_following import ManifoldTable
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import arc_flow, turn_demand_on_manifold
from friwalk_verify.outcomes import ArrayFields

__all__ = ["ExactBatch", "Segment", "approach_exact", "following_exact", "ARC_GRID"]

#: Rows per chunk of :func:`following_exact` (bounded working memory).
ROWS = 1 << 17
#: Rows per block of an arc step and of the slide kernel (each row's result depends on that row
#: alone): arrays of 256 KiB, small enough for their many elementwise passes to run from cache.
BLOCK = 1 << 15
#: Largest ``|l|`` a sliding stretch is followed to (the manifold table's size grows with it:
#: 40 nodes per unit of ``l``).  A slide that reaches it stops there, not converged.
MAX_EXTENT = 1e4
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, kw_only=True)
class Segment:
    """One manoeuvre of one trajectory: ``mode``, ``action``, start time/state, duration.

    ``demand`` is the turn demand of an arc (``-1, 0, +1``) or ``None`` for a sliding stretch.
    """

    mode: Mode
    action: Action
    t0: float
    duration: float
    l0: float
    theta0: float
    demand: int | None


@dataclass(frozen=True, kw_only=True, repr=False)
class ExactBatch(ArrayFields):
    """Per-trajectory outcomes of an exact run (arrays ``(N,)``)."""

    converged: np.ndarray
    time: np.ndarray
    switches: np.ndarray
    final: np.ndarray
    zeno: np.ndarray
    segments: list[list[Segment]] | None = field(default=None, repr=False)


def approach_exact(states: np.ndarray, approach_angle: float, *, record: bool = False,
                   rule: str = "paper", max_time: float = math.inf) -> ExactBatch:
    """The approach automaton from each state ``(N, 2)``: closed form, ends at the origin.

    ``rule`` is the guard rule of :func:`~.approach_automaton.plan_approach`.  A manoeuvre
    longer than ``max_time`` is cut there: not converged, ``time = inf``, ``final`` the state
    reached at ``max_time`` (the same time limit as :func:`following_exact`).
    """
    plan = plan_approach(states[:, 0], states[:, 1], approach_angle, rule=rule)
    n = len(states)
    length = np.broadcast_to(np.asarray(plan.length, dtype=float), (n,))
    converged = length <= max_time
    # the state at min(length, max_time): fly the three segments, each clipped to the budget
    l = states[:, 0].astype(float).copy()
    th = states[:, 1].astype(float).copy()
    left = np.full(n, float(max_time))
    flown = np.zeros(n, int)
    for u, dur in ((plan.turn_demand, plan.turn_angle),
                   (np.zeros_like(plan.turn_demand), plan.straight_length),
                   (plan.control_demand, plan.control_angle)):
        d = np.clip(np.broadcast_to(dur, (n,)), 0.0, np.maximum(left, 0.0))
        l, th = arc_flow(l, th, np.broadcast_to(u, (n,)), d)
        left = left - d
        flown += d > 0
    final = np.where(converged[:, None], 0.0, np.column_stack([l, wrap_angle(th)]))
    segs = None
    if record:
        segs = []
        for i in range(n):
            l0, th0, t = float(states[i, 0]), float(states[i, 1]), 0.0
            out = []
            for mode, action, seg_duration, demand in plan_segments(plan, i):
                span = min(float(seg_duration), max_time - t)
                if span <= 0:
                    break
                out.append(Segment(mode=mode, action=action, t0=t, duration=span, l0=l0,
                                   theta0=th0, demand=demand))
                l0, th0 = (float(x) for x in arc_flow(l0, th0, demand, span))
                t += span
            segs.append(out)
    return ExactBatch(converged=converged.copy(), time=np.where(converged, length, np.inf),
                      switches=np.maximum(flown - 1, 0), final=final,
                      zeno=np.zeros(n, bool), segments=segs)


def _ball_entry(l0: np.ndarray, th0: np.ndarray, u: np.ndarray, eps: float,
                cos_th0: np.ndarray) -> np.ndarray:
    """First time an arc with demand ``u`` enters ``max(|l|, |wrap theta|) <= eps`` (or inf).

    Along the arc ``l = c + u w`` with ``w = 1 - cos theta`` and ``c`` invariant; the entry is
    the first boundary point of the ball set, one of ``theta = +-eps`` or ``l = +-eps``.
    ``cos_th0`` is ``cos(th0)``.
    """
    w0 = 1.0 - cos_th0
    c = l0 - u * w0
    best = np.full(l0.shape, np.inf)
    # in the ball |theta| <= eps, so 1 - cos(theta) <= eps^2/2 and |c| <= eps + eps^2/2: only
    # those rows (few) can enter it
    rows = np.flatnonzero(np.abs(c) <= eps * (1.0 + eps) + 1e-15)
    if rows.size == 0:
        return best
    c, u, th0 = c[rows], u[rows], th0[rows]
    cands = [np.full(c.shape, eps), np.full(c.shape, -eps)]
    for sign in (1.0, -1.0):
        w = u * (sign * eps - c)
        ok = (w >= 0) & (w <= 1.0 - math.cos(min(eps, math.pi)))
        a = np.arccos(np.clip(1.0 - w, -1.0, 1.0))
        cands += [np.where(ok, a, np.nan), np.where(ok, -a, np.nan)]
    sub = np.full(c.shape, np.inf)
    for th in cands:
        l = c + u * (1.0 - np.cos(th))
        valid = np.isfinite(th) & (np.abs(th) <= eps * (1 + 1e-12)) & (
            np.abs(l) <= eps * (1 + 1e-12) + 1e-15)
        tau = np.mod(u * (th - th0), _TWO_PI)
        sub = np.where(valid, np.minimum(sub, tau), sub)
    best[rows] = sub
    return best


def _value(delta: ApproachFunction, x: np.ndarray) -> np.ndarray:
    """``delta(x)`` by the compiled closures of :mod:`~.hybrid.fast_delta` (hot path)."""
    return compiled(delta).value(x)


def following_exact(states: np.ndarray, delta: ApproachFunction, *, ball: float = 1e-3,
                    max_time: float | np.ndarray = 200.0, max_events: int = 64,
                    record: bool = False, table: ManifoldTable | None = None) -> ExactBatch:
    """The path-following law from each state ``(N, 2)``, exactly (see the module docstring).

    ``max_time`` is one time limit for all runs or one per run (shape ``(N,)``, clipped at 0).
    Batches above ``ROWS`` states run in chunks of ``ROWS`` (bounded memory) that share one
    manifold table, sized by the whole batch's reach; a run whose slide passes that table's edge
    continues on a wider table sized by its chunk's edge rows, so only such runs can differ
    in their last bits with the chunking.  The table's extent comes from the batch: a state's
    time can differ in its last bits (about 1e-15 relative) between batches of other reach.
    """
    n = len(states)
    budget = np.maximum(np.broadcast_to(np.asarray(max_time, dtype=float), (n,)), 0.0)
    if table is None:
        extent = float(np.max(np.abs(states[:, 0]), initial=0.0)) + 4.0
        table = ManifoldTable.cached(delta, ball=ball, extent=extent)
    if n > ROWS:
        parts = [following_exact(states[a:a + ROWS], delta, ball=ball,
                                 max_time=budget[a:a + ROWS], max_events=max_events,
                                 record=record, table=table) for a in range(0, n, ROWS)]
        joined = None if not record else [s for p in parts for s in (p.segments or [])]
        return ExactBatch(**{k: np.concatenate([getattr(p, k) for p in parts]) for k in
                             ("converged", "time", "switches", "final", "zeno")},
                          segments=joined)
    l = states[:, 0].astype(float).copy()
    th = wrap_angle(states[:, 1])
    t = np.zeros(n)
    switches = np.full(n, -1)
    events = np.zeros(n, int)
    converged = np.zeros(n, bool)
    done = np.zeros(n, bool)
    zeno = np.zeros(n, bool)
    sliding = np.zeros(n, bool)
    # demand of the current arc (+-1) and its guard value a0 = u E at the arc's start (law.py)
    u, a0, on_m = _start_rule(delta, l, th)
    inside = np.maximum(np.abs(l), np.abs(th)) <= ball
    converged |= inside
    done |= inside
    sliding |= on_m & ~done
    segs: list[list[Segment]] | None = [[] for _ in range(n)] if record else None
    further = np.zeros(n, bool)  # a slide continued past the table's edge: not a new event
    while True:
        active = np.flatnonzero(~done)
        if active.size == 0:
            break
        # integer indices throughout, not masks: numpy's boolean indexing is several times
        # slower (the same rows, in the same order)
        fresh = active[np.flatnonzero(~further[active])]
        over = events[fresh] >= max_events
        if over.any():
            stop = fresh[np.flatnonzero(over)]
            zeno[stop] = True
            done[stop] = True
            active = np.flatnonzero(~done)
            fresh = fresh[np.flatnonzero(~over)]
        events[fresh] += 1
        switches[fresh] += 1
        on_m = sliding[active]
        arc = active[np.flatnonzero(~on_m)]
        sl = active[np.flatnonzero(on_m)]
        # the steps are row-wise: in blocks of at most BLOCK rows, the same values
        for rows in _blocks(arc):
            _step_arc(delta, rows, l, th, t, u, a0, sliding, done, converged, ball, budget,
                      segs)
        if sl.size:
            # the slide itself by blocks; the rest at once (row-wise too since
            # ManifoldTable.position stops each row on its own bracket)
            slid = tuple(np.concatenate(p) for p in zip(
                *(table.slide(l[rows]) for rows in _blocks(sl)), strict=True))
            edge = _step_slide(delta, table, sl, l, th, t, u, a0, sliding, done, converged,
                               budget, segs, further[sl], slid)
            further[sl] = False
            if edge.size:
                further[edge] = True
                reach = float(np.max(np.abs(l[edge]) + (budget[edge] - t[edge]))) + 1.0
                table = ManifoldTable.cached(delta, ball=ball, extent=min(reach, MAX_EXTENT))
    final = np.column_stack([l, wrap_angle(th)])
    time = np.where(converged, t, np.inf)
    return ExactBatch(converged=converged, time=time, switches=np.maximum(switches, 0),
                      final=final, zeno=zeno, segments=segs)


def _blocks(idx: np.ndarray) -> list[np.ndarray]:
    """``idx`` in equal consecutive blocks of at most ``BLOCK`` rows (none tiny)."""
    count = -(-idx.size // BLOCK)
    if count <= 1:
        return [idx] if idx.size else []
    size = -(-idx.size // count)
    return [idx[b:b + size] for b in range(0, idx.size, size)]


def _log(segs, idx, mode, demand, t0, dur, l0, th0) -> None:
    if segs is None:
        return
    for j in range(len(idx)):
        d = None if demand is None else int(demand[j])
        action = Action.GO_STRAIGHT if d is None else ACTION_FROM_TURN_DEMAND[d]
        segs[idx[j]].append(Segment(mode=mode, action=action, t0=float(t0[j]),
                                    duration=float(dur[j]), l0=float(l0[j]),
                                    theta0=float(th0[j]), demand=d))


def _start_rule(delta: ApproachFunction, l: np.ndarray,
                th: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The law at ``tau = 0``: ``(u, a0, sliding)`` per state (:mod:`~.hybrid.law`).

    Off ``M`` and ``A``: ``u = -sign(e)``, ``a0 = u e``.  On ``M``: slide where ``|u_eq| < 1``,
    else leave with ``u = sign(u_eq)`` (``a0 = 0``).  On ``A`` (``e = -pi``): ``u = +1``,
    unless ``u_eq < -1``, where the flow crosses ``A`` at once and ``u = -1`` (``a0 = -pi``).
    """
    e = heading_error(delta, l, th)
    ueq = np.zeros(e.shape)  # needed on M and A only (e = 0, e = -pi)
    on = (e == 0) | (e == -math.pi)
    if on.any():
        ueq[on] = equivalent_control(delta, l[on])
    u = held_demand(e)
    a0 = u * e
    on_m = (e == 0) & (np.abs(ueq) < 1)
    leave = (e == 0) & ~on_m
    u = np.where(leave, crossing_demand(ueq), u)
    cross_a = (e == -math.pi) & (ueq < -1)
    u = np.where(cross_a, -1.0, u)
    a0 = np.where(leave, 0.0, np.where(cross_a | (e == -math.pi), -math.pi, a0))
    return u, a0, on_m


def _step_arc(delta, idx, l, th, t, u, a0, sliding, done, converged, ball, budget, segs):
    l0, th0, uu = l[idx], th[idx], u[idx].astype(float)
    tau_m, anti, c0 = first_exit(delta, l0, th0, uu, a0[idx])
    tau_b = _ball_entry(l0, th0, uu, ball, c0)
    tau_t = budget[idx] - t[idx]
    tau = np.minimum(np.minimum(tau_m, tau_b), tau_t)
    _log(segs, idx, Mode.TURNING, u[idx], t[idx], tau, l0, th0)
    th1 = th0 + uu * tau
    l1 = l0 - uu * (np.cos(th1) - c0)
    th1 = wrap_angle(th1)
    l[idx], th[idx], t[idx] = l1, th1, t[idx] + tau
    hit_ball = (tau_b <= tau_m) & (tau_b <= tau_t)
    timeout = (tau_t < np.minimum(tau_m, tau_b)) | ~np.isfinite(tau)
    hit = ~hit_ball & ~timeout
    converged[idx[np.flatnonzero(hit_ball)]] = True
    done[idx[np.flatnonzero(hit_ball | timeout)]] = True
    m = idx[np.flatnonzero(hit & ~anti)]
    if m.size:
        # put the state exactly on M and decide: slide (|u_eq| < 1) or cross (turn at limit)
        value, slope = compiled(delta).value_and_slope(l[m])
        th[m] = -value
        ueq = turn_demand_on_manifold(value, slope)  # = equivalent_control(delta, l[m])
        feasible = np.abs(ueq) < 1
        sliding[m[np.flatnonzero(feasible)]] = True
        infeasible = np.flatnonzero(~feasible)
        cross = m[infeasible]
        u[cross] = crossing_demand(ueq[infeasible])
        a0[cross] = 0.0
    x = idx[np.flatnonzero(hit & anti)]
    if x.size:
        # a transversal crossing of A: the wrapped error jumps by 2 pi, the law switches
        th[x] = wrap_angle(math.pi - _value(delta, l[x]))
        u[x] = -u[x]
        a0[x] = -math.pi


def _step_slide(delta, table, idx, l, th, t, u, a0, sliding, done, converged, budget, segs,
                further, slid):
    """Slide rows ``idx`` to their next stop; returns the rows that go on past the table.

    ``further`` marks rows whose slide continues one that reached the previous table's edge:
    their segment is extended, not a new one.  ``slid`` is ``table.slide(l[idx])``.
    """
    l0 = l[idx]
    l_end, dur, reason = slid
    tau_t = budget[idx] - t[idx]
    timeout = dur > tau_t
    if segs is not None:
        span = np.minimum(dur, tau_t)
        new = ~further
        _log(segs, idx[new], Mode.SLIDING, None, t[idx][new], span[new], l0[new],
             -_value(delta, l0[new]))
        for j in np.flatnonzero(further):
            last = segs[idx[j]][-1]
            segs[idx[j]][-1] = replace(last, duration=last.duration + float(span[j]))
    if timeout.any():  # the point on M reached at max_time (bisection on the sliding time)
        k = np.flatnonzero(timeout)
        l_end = l_end.copy()
        l_end[k] = table.position(l0[k], l_end[k], tau_t[k])
        dur = np.where(timeout, tau_t, dur)
    l[idx] = l_end
    th[idx] = -_value(delta, l_end)
    t[idx] = t[idx] + dur
    conv = (reason == 0) & ~timeout
    converged[idx[np.flatnonzero(conv)]] = True
    leave = (reason == 1) & ~timeout
    # the table's edge with time left: slide on (a larger table), unless at MAX_EXTENT
    on = (reason == 3) & ~timeout & (np.abs(l_end) < MAX_EXTENT)
    done[idx[np.flatnonzero(~leave & ~on)]] = True
    lv = idx[np.flatnonzero(leave)]
    sliding[lv] = False
    u[lv] = crossing_demand(equivalent_control(delta, l[lv]))
    a0[lv] = 0.0
    return idx[np.flatnonzero(on)]
