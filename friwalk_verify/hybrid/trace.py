"""Turn an engine's recorded segments into a plottable trace ``(ts, ys, actions, modes, starts)``.

Exact mode samples every analytic segment (arcs by ``kinematics.arc_flow``, sliding stretches
parametrised by ``l`` and timed by quadrature); sampled mode returns the sample instants and
the run-length encoded held actions.  Headings in ``ys`` are wrapped to ``[-pi, pi)``.
"""

from __future__ import annotations

import numpy as np

from friwalk_verify.conventions import ACTION_FROM_TURN_DEMAND, Action, wrap_angle
from friwalk_verify.hybrid.approach_automaton import plan_approach, plan_segments
from friwalk_verify.hybrid.exact import Segment
from friwalk_verify.hybrid.modes import Mode
from friwalk_verify.model.kinematics import arc_flow

__all__ = ["trace_exact", "trace_sampled"]



def _approach_prefix(state, angle, t_h, rule="paper") -> list[Segment]:
    """The approach automaton's segments from ``state``, cut at time ``t_h``."""
    plan = plan_approach(state[0], state[1], angle, rule=rule)
    out, t, (l, th) = [], 0.0, (float(state[0]), float(state[1]))
    for mode, action, dur, u in plan_segments(plan, 0):
        if t >= t_h:
            break
        d = min(dur, t_h - t)
        if d > 0:
            out.append(Segment(mode=mode, action=action, t0=t, duration=d, l0=l, theta0=th,
                               demand=u))
        l, th = (float(x) for x in arc_flow(l, th, u, d))
        t += d
    return out


def trace_exact(res, state, angle, fn, d_h, hand, eps, pps, rule="paper"):
    """``(ts, ys, actions, modes, starts)`` of one exact run (batch of one)."""
    segs: list[Segment] = list(res.segments[0])
    if hand is not None:
        t_h = float(hand[0][0])
        prefix = _approach_prefix(state, angle, t_h, rule)
        segs = prefix + [Segment(mode=s.mode, action=s.action, t0=s.t0 + t_h,
                                 duration=s.duration, l0=s.l0, theta0=s.theta0, demand=s.demand)
                         for s in segs]
    ts, ys = [np.array([0.0])], [np.array([[float(state[0]), float(state[1])]])]
    table = None
    for j, s in enumerate(segs):
        if s.demand is None:
            from friwalk_verify.hybrid.path_following import ManifoldTable

            l_end = segs[j + 1].l0 if j + 1 < len(segs) else float(res.final[0, 0])
            reach = max(abs(s.l0), abs(l_end), 1.0) + 4.0  # a slide may go outward
            if table is None or table.extent < reach:
                table = ManifoldTable.build(fn, ball=eps, extent=reach)
            tt, ll = table.times_along(s.l0, l_end, pps)
            ts.append(s.t0 + tt[1:])
            ys.append(np.column_stack([ll[1:], -fn.value(ll[1:])]))
        else:
            tau = np.linspace(0.0, s.duration, pps)[1:]
            ll, th = arc_flow(s.l0, s.theta0, s.demand, tau)
            ts.append(s.t0 + tau)
            ys.append(np.column_stack([ll, wrap_angle(th)]))
    t_all, y_all = np.concatenate(ts), np.vstack(ys)
    if segs and segs[-1].demand is None:
        y_all[-1] = res.final[0]
    return (t_all, y_all, [s.action for s in segs], [s.mode for s in segs],
            [s.t0 for s in segs])


def trace_sampled(res):
    """``(ts, ys, actions, modes, starts)`` of one sampled run (batch of one)."""
    us = res.us[0].astype(int)
    change = np.flatnonzero(np.diff(us) != 0) + 1
    starts = np.concatenate([[0], change])
    actions = [ACTION_FROM_TURN_DEMAND[int(us[i])] for i in starts]
    modes = [Mode.STRAIGHT if a is Action.GO_STRAIGHT else Mode.TURNING for a in actions]
    return res.ts, res.ys[0], actions, modes, list(starts * res.h)


