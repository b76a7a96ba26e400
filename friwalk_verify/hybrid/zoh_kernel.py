r"""The fused batch kernel of the path-following law under zero-order hold (no recording).

The same computation as the generic loop of :func:`~friwalk_verify.hybrid.sampled.sampled_run`
with :func:`~friwalk_verify.hybrid.sampled.following_policy` (``realisation="zoh"``), arranged
for speed:

* ``(cos theta, sin theta)`` is carried and rotated by the held turn,
  ``(c, s) <- (c cos h - u s sin h, s cos h + u c sin h)``, so a step needs no trigonometry:
  ``l <- l + s sin h + u c (1 - cos h)`` for a turn (``kinematics.arc_flow`` expanded),
  ``l <- l + h s`` straight; the only transcendental left is ``delta(l)`` in the law;
* wrapping is a compare-and-shift (``theta + u h`` and ``theta + delta`` leave ``[-pi, pi)``
  by less than ``2 pi``), no ``np.mod``; no ``np.where`` evaluates two branches;
* temporaries are preallocated and reused (``out=``).

Rounding differs from the generic loop (the recurrences round differently); the decisions
``sign(e)`` agree unless ``|e|`` is within rounding of 0 at a sample.  The test suite checks
converged flags, switch counts and times against the generic loop on a fixed set of ``delta``.
"""

from __future__ import annotations

import math

import numpy as np

from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.hybrid.law import equivalent_control
from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["zoh_following"]

_TWO_PI = 2.0 * math.pi


def _wrap(a: np.ndarray, tmp: np.ndarray, mask: np.ndarray) -> None:
    """Wrap ``a`` in place from ``[-3 pi, 3 pi)`` to ``[-pi, pi)`` without ``np.mod``."""
    np.greater_equal(a, math.pi, out=mask)
    np.multiply(mask, _TWO_PI, out=tmp)
    a -= tmp
    np.less(a, -math.pi, out=mask)
    np.multiply(mask, _TWO_PI, out=tmp)
    a += tmp


def zoh_following(states: np.ndarray, delta: ApproachFunction, *, h: float, steps: int,
                  window_steps: int, limit: float) -> dict[str, np.ndarray]:
    """``switches, entry_switches, late_switches, band (N, 2), last_out, final (N, 2)``.

    ``switches`` counts every switch of the run; ``entry_switches`` those decided at samples
    up to the last one whose state lies outside the set ``max(|l|, |theta|) <= limit``
    (sample ``last_out``), i.e. before the run enters the set for good; ``late_switches``
    those in the final window.
    """
    value = compiled(delta).value
    n = len(states)
    l = states[:, 0].astype(float).copy()
    th = np.mod(states[:, 1] + math.pi, _TWO_PI) - math.pi  # conventions.wrap_angle
    c, s = np.cos(th), np.sin(th)
    ch, sh, vh = math.cos(h), math.sin(h), 1.0 - math.cos(h)
    prev = np.zeros(n)
    switches = np.zeros(n, np.int64)  # all so far
    to_entry = np.zeros(n, np.int64)  # up to the last sample outside the set
    late_switches = np.zeros(n, np.int64)
    band = np.zeros((n, 2))
    outside = np.maximum(np.abs(l), np.abs(th)) > limit  # the state at the current sample
    last_out = np.where(outside, 0, -1)
    e = np.empty(n)
    u = np.empty(n)
    t1 = np.empty(n)
    t2 = np.empty(n)
    mask = np.empty(n, dtype=bool)
    first_late = steps - window_steps
    for k in range(steps):
        np.add(th, value(l), out=e)  # in [-2 pi, 2 pi): theta wrapped, |delta| < pi
        _wrap(e, t1, mask)
        np.greater(e, 0.0, out=mask)
        np.subtract(1.0, 2.0 * mask, out=u)  # -1 where e > 0, else +1
        on = e == 0.0
        if on.any():  # on M exactly: the action nearest u_eq (law.held_demand)
            u[on] = np.rint(np.clip(equivalent_control(delta, l[on]), -1, 1))
        if k > 0:
            np.not_equal(u, prev, out=mask)
            switches += mask
            if k >= first_late:
                late_switches += mask
            np.copyto(to_entry, switches, where=outside)
        prev, u = u, prev
        i = np.flatnonzero(prev == 0.0) if on.any() else None
        if i is not None:  # Go Straight rows: l <- l + h s, heading kept (restored below)
            keep = (l[i] + h * s[i], c[i].copy(), s[i].copy())
        # a turn: l <- l + s sin h + u c (1 - cos h);  (c, s) rotated by u h
        np.multiply(prev, c, out=t1)
        t1 *= vh
        l += t1
        np.multiply(s, sh, out=t2)
        l += t2
        np.multiply(prev, sh, out=t2)  # u sin h
        np.multiply(c, t2, out=t1)  # u c sin h
        np.multiply(s, t2, out=t2)  # u s sin h
        c *= ch
        c -= t2
        s *= ch
        s += t1
        np.multiply(prev, h, out=t1)
        th += t1
        _wrap(th, t1, mask)
        if i is not None:
            l[i], c[i], s[i] = keep
        if k + 1 >= first_late:
            np.maximum(band[:, 0], np.abs(l), out=band[:, 0])
            np.maximum(band[:, 1], np.abs(th), out=band[:, 1])
        np.abs(l, out=t1)
        np.abs(th, out=t2)
        np.maximum(t1, t2, out=t1)
        np.greater(t1, limit, out=outside)
        np.copyto(last_out, k + 1, where=outside)
    final = np.column_stack([l, th])
    return {"switches": switches, "entry_switches": to_entry, "late_switches": late_switches,
            "band": band, "last_out": last_out, "final": final}
