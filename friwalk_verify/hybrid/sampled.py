r"""Sampled-data semantics: the controller at a fixed rate with zero-order hold (vectorised).

The walker's embedded controller samples ``(l, theta)`` every ``T_s = 1/f`` seconds and holds
one action until the next sample.  In normalised time the hold is ``h = |v| T_s / R`` (default
``f = 50 Hz``, ``v = 0.5 m/s``, ``R = 0.3 m``: ``h = 1/30``), and a held turn moves the heading by
exactly ``+-h``.  The plant between samples is integrated exactly (``kinematics.arc_flow``).

Controllers
-----------
* path-following law: the action whose predicted heading error after one hold,
  ``e + (u - u_eq) h``, is smallest, i.e. ``u = clip(round(u_eq - e/h), -1, 1)`` (``e``, ``u_eq``
  from :mod:`~friwalk_verify.hybrid.path_following`).  This is the paper's "switching
  continuously between the Turning State and the Go Straight".
* approach automaton: the first action of the exact plan (of the chosen guard rule) from the
  sampled state (:func:`~friwalk_verify.hybrid.approach_automaton.plan_approach`), skipping a
  segment shorter than ``h/2`` (the nearest achievable heading).

Because the heading moves in steps of ``h`` the loop cannot reach the origin; it ends in a band.

* **band** ``(l, theta)``: ``max |l|`` and ``max |theta|`` over the final window
  ``[T - W, T]`` (``W = window``, default 10), after the transient;
* **converged**: ``max(band) <= band_limit`` (default ``8 h``, a documented multiple of ``h``);
* **time**: the first sample after which ``max(|l|, |theta|) <= band_limit`` for good;
* **switches** and **switch_rate** (switches per unit normalised time in the final window);
  **chattering** when more than a quarter of the final-window samples switch.

The number of steps is fixed (``ceil(max_time/h)``), so the run never hangs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.conventions import wrap_angle
from friwalk_verify.hybrid.approach_automaton import plan_approach
from friwalk_verify.hybrid.path_following import equivalent_control, heading_error

__all__ = ["SampledBatch", "following_policy", "approach_policy", "sampled_run",
           "BAND_LIMIT_FACTOR"]

#: ``band_limit = BAND_LIMIT_FACTOR * h`` unless given.
BAND_LIMIT_FACTOR = 8.0

Policy = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True, kw_only=True)
class SampledBatch:
    """Per-trajectory outcomes of a sampled-data run (arrays ``(N,)`` unless noted)."""

    h: float
    converged: np.ndarray
    time: np.ndarray
    switches: np.ndarray
    final: np.ndarray
    band: np.ndarray  # (N, 2): max |l|, max |theta| over the final window
    switch_rate: np.ndarray
    chattering: np.ndarray
    ts: np.ndarray | None = field(default=None, repr=False)  # (K+1,) when recorded
    ys: np.ndarray | None = field(default=None, repr=False)  # (N, K+1, 2) when recorded
    us: np.ndarray | None = field(default=None, repr=False)  # (N, K) when recorded


def following_policy(delta: ApproachFunction, h: float) -> Policy:
    """The sampled path-following law ``u = clip(round(u_eq - e/h), -1, 1)``."""

    def policy(l: np.ndarray, th: np.ndarray) -> np.ndarray:
        e = heading_error(delta, l, th)
        return np.clip(np.rint(equivalent_control(delta, l) - e / h), -1, 1)

    return policy


def approach_policy(approach_angle: float, h: float, rule: str = "paper") -> Policy:
    """The sampled approach automaton: the first segment of the exact plan longer than ``h/2``.

    ``rule`` is the guard rule of :func:`~.approach_automaton.plan_approach`.
    """

    def policy(l: np.ndarray, th: np.ndarray) -> np.ndarray:
        p = plan_approach(l, th, approach_angle, rule=rule)
        return np.where(p.turn_angle >= h / 2, p.turn_demand,
                        np.where(p.straight_length > 0, 0,
                                 np.where(p.control_angle >= h / 2, p.control_demand, 0)))

    return policy


def sampled_run(states: np.ndarray, policy: Policy, *, h: float, max_time: float,
                window: float = 10.0, band_limit: float | None = None,
                record: bool = False) -> SampledBatch:
    """Run ``policy`` under zero-order hold ``h`` from each state ``(N, 2)`` for ``max_time``."""
    steps = int(math.ceil(max_time / h))
    window_steps = max(1, min(steps, int(round(window / h))))
    limit = BAND_LIMIT_FACTOR * h if band_limit is None else float(band_limit)
    n = len(states)
    l = states[:, 0].astype(float).copy()
    th = wrap_angle(states[:, 1])
    prev = np.full(n, np.nan)
    switches = np.zeros(n, int)
    late_switches = np.zeros(n, int)
    band = np.zeros((n, 2))
    last_out = np.where(np.maximum(np.abs(l), np.abs(th)) > limit, 0, -1)
    ys = us = None
    if record:
        ys = np.empty((n, steps + 1, 2))
        us = np.empty((n, steps))
        ys[:, 0, 0], ys[:, 0, 1] = l, th
    for k in range(steps):
        u = policy(l, th)
        changed = (u != prev) & ~np.isnan(prev)
        switches += changed
        late = k >= steps - window_steps
        if late:
            late_switches += changed
        prev = u
        th_new = th + u * h
        turning = u != 0
        l = np.where(turning, l - u * (np.cos(th_new) - np.cos(th)), l + h * np.sin(th))
        th = wrap_angle(th_new)
        if ys is not None and us is not None:
            ys[:, k + 1, 0], ys[:, k + 1, 1] = l, th
            us[:, k] = u
        if k + 1 >= steps - window_steps:
            np.maximum(band[:, 0], np.abs(l), out=band[:, 0])
            np.maximum(band[:, 1], np.abs(th), out=band[:, 1])
        outside = np.maximum(np.abs(l), np.abs(th)) > limit
        last_out = np.where(outside, k + 1, last_out)
    converged = band.max(axis=1) <= limit
    time = np.where(converged, (last_out + 1) * h, np.inf)
    time = np.where(last_out < 0, 0.0, time)
    rate = late_switches / (window_steps * h)
    return SampledBatch(
        h=h, converged=converged, time=time, switches=switches,
        final=np.column_stack([l, th]), band=band, switch_rate=rate,
        chattering=late_switches > window_steps / 4,
        ts=np.arange(steps + 1) * h if record else None, ys=ys, us=us)
