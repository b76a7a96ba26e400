r"""Hand-over from the approach automaton to the path-following law (paper, "Following the Path").

The paper switches "when it comes in proximity of the path" without saying when.  Here the
proximity condition is documented and exact:

    **hand over at the first instant the approach manoeuvre reaches** ``|l_tilde| <= d_h``
    (``d_h``, the hand-over distance, in normalised units; a state that starts within it is
    handed over at once).  There is no hand-back.

The approach manoeuvre ends at the origin, so the condition is always met.  The crossing time
is found on each analytic segment of the closed-form plan (grid bracket, then bisection).
"""

from __future__ import annotations

import numpy as np

from friwalk_verify.conventions import wrap_angle
from friwalk_verify.hybrid.approach_automaton import plan_approach

__all__ = ["handover_point"]


def handover_point(states: np.ndarray, approach_angle: float, distance: float,
                   rule: str = "paper") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where and when each approach manoeuvre first reaches ``|l| <= distance``.

    Returns
    -------
    (states_h, tau_h, segments_used) : (N, 2), (N,), (N,)
        The hand-over states, times, and how many plan segments were (partly) flown (0-3).
    """
    plan = plan_approach(states[:, 0], states[:, 1], approach_angle, rule=rule)
    l = states[:, 0].astype(float).copy()
    th = wrap_angle(states[:, 1])
    t = np.zeros(len(l))
    found = np.abs(l) <= distance
    used = np.zeros(len(l), int)
    segs = [(plan.turn_demand, plan.turn_angle), (np.zeros_like(plan.turn_demand),
                                                   plan.straight_length),
            (plan.control_demand, plan.control_angle)]
    for u, dur in segs:
        u = u.astype(float)

        def at(tau, l=l, th=th, u=u):
            th1 = th + u * tau
            return np.where(u != 0, l - u * (np.cos(th1) - np.cos(th)), l + tau * np.sin(th)), th1

        todo = ~found & (dur > 0)
        grid = np.linspace(0.0, 1.0, 65)[1:]
        lg, _ = at(dur[:, None] * grid[None, :], l[:, None], th[:, None], u[:, None])
        inside = np.abs(lg) <= distance
        hit = todo & inside.any(axis=1)
        k = np.argmax(inside, axis=1)
        hi = dur * grid[k]
        lo = np.where(k > 0, dur * grid[np.maximum(k - 1, 0)], 0.0)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            ok = np.abs(at(mid)[0]) <= distance
            hi = np.where(ok, mid, hi)
            lo = np.where(ok, lo, mid)
        tau = np.where(hit, hi, np.where(todo, dur, 0.0))
        l1, th1 = at(tau)
        used += todo
        l, th = np.where(found, l, l1), np.where(found, th, th1)
        t = t + np.where(found, 0.0, tau)
        found |= hit
    return np.column_stack([l, wrap_angle(th)]), t, used
