r"""Sampled-data semantics: the controller at a fixed rate with zero-order hold (vectorised).

The walker's embedded controller samples ``(l, theta)`` every ``T_s = 1/f`` seconds and holds
one action until the next sample.  In normalised time the hold is ``h = |v| T_s / R`` (default
``f = 50 Hz``, ``v = 0.5 m/s``, ``R = 0.3 m``: ``h = 1/30``), and a held turn moves the heading by
exactly ``+-h``.  The plant between samples is integrated exactly (``kinematics.arc_flow``).

Controllers
-----------
* path-following law: the law of :mod:`~friwalk_verify.hybrid.law` under zero-order hold,
  ``u_k = held_demand(e(l_k, theta_k))``: Turn Right where ``e > 0``, Turn Left where
  ``e < 0`` (and at ``e = -pi``), the action nearest to ``u_eq`` at ``e = 0`` exactly.  Near
  ``M`` it chatters between the two turns at the sample rate, the zero-order-hold realisation
  of the Filippov sliding motion; as ``h -> 0`` its trajectories converge to the exact ones.
  The ``"quantised"`` realisation (:func:`following_policy`) replaces the chatter near ``M``
  by the paper's Turning / Go Straight alternation.
* approach automaton: the first action of the exact plan (of the chosen guard rule) from the
  sampled state (:func:`~friwalk_verify.hybrid.approach_automaton.plan_approach`), skipping a
  segment shorter than ``h/2`` (the nearest achievable heading).

Because the heading moves in steps of ``h`` the loop cannot reach the origin; it ends in a band.

* **band** ``(l, theta)``: ``max |l|`` and ``max |theta|`` over the final window
  ``[T - W, T]`` (``W = window``, default 10), after the transient;
* **converged**: ``max(band) <= band_limit`` (default ``8 h``, a documented multiple of ``h``);
  for the path-following law the simulation front cuts the limit to half the distance of the
  nearest off-path equilibrium of the sliding motion (:func:`path_band_limit`), so that a run
  settled off the path is not converged;
* **time**: the first sample after which ``max(|l|, |theta|) <= band_limit`` for good (the
  run *enters the convergence set*);
* **switches**: the switches of the held action up to convergence, i.e. decided at samples
  up to the last one whose state lies outside the convergence set (for a run that does not
  converge: every switch up to the time limit).  The ZOH realisation of a sliding stretch
  outside the set chatters and each of its switches counts; the chattering *on the band*,
  after the entry, does not (it would grow with ``max_time``) and is reported as
* **switch_rate**: switches per unit normalised time ``tau`` in the final window (on the band
  for a converged run; times ``|v|/R`` per second); **chattering** when more than a quarter of
  the final-window samples switch.

The exact semantics (:mod:`~friwalk_verify.hybrid.exact`) count switching events up to the
convergence ball the same way (a Filippov sliding stretch there is one event), so in both
semantics ``switches`` does not depend on ``max_time`` once a run has converged.

The number of steps is fixed (``ceil(max_time/h)``), so the run never hangs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from friwalk_verify.conventions import wrap_angle
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.approach_automaton import plan_approach
from friwalk_verify.hybrid.law import equivalent_control, heading_error, held_demand
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.outcomes import ArrayFields

__all__ = ["SampledBatch", "following_policy", "approach_policy", "sampled_run",
           "path_band_limit", "BAND_LIMIT_FACTOR", "REALISATIONS", "EQUILIBRIUM_GRID"]

#: ``band_limit = BAND_LIMIT_FACTOR * h`` unless given.
BAND_LIMIT_FACTOR = 8.0
#: Nodes of the grid on ``[-2 limit, 2 limit]`` where :func:`path_band_limit` isolates the
#: equilibria of the sliding motion.
EQUILIBRIUM_GRID = 4001

Policy = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True, kw_only=True, repr=False)
class SampledBatch(ArrayFields):
    """Per-trajectory outcomes of a sampled-data run (arrays ``(N,)`` unless noted).

    ``switches`` counts up to convergence (every switch of a run that does not converge);
    ``switch_rate`` is per unit ``tau`` in the final window (module docstring).
    """

    h: float
    converged: np.ndarray
    time: np.ndarray
    switches: np.ndarray
    final: np.ndarray
    band: np.ndarray  # (N, 2): max |l|, max |theta| over the final window
    switch_rate: np.ndarray
    chattering: np.ndarray
    ts: np.ndarray | None = None  # (K+1,) when recorded
    ys: np.ndarray | None = None  # (N, K+1, 2) when recorded
    us: np.ndarray | None = None  # (N, K) when recorded


#: Zero-order-hold realisations of the law's sliding branch (:func:`following_policy`).
REALISATIONS = ("zoh", "quantised")


def following_policy(delta: ApproachFunction, h: float, *, realisation: str = "zoh") -> Policy:
    """The path-following law of :mod:`~.hybrid.law` under zero-order hold ``h``.

    ``realisation="zoh"`` (default) holds the law's value at the sample,
    :func:`~friwalk_verify.hybrid.law.held_demand`: the two turns chatter across ``M`` at the
    sample rate.  ``realisation="quantised"`` realises the sliding branch as the paper
    describes it ("switching continuously between the Turning State and the Go Straight"):
    the action whose one-hold prediction ``e + (u - u_eq) h`` is nearest 0,
    ``u = clip(rint(u_eq - e/h), -1, 1)``.  It equals the law wherever
    ``|e| >= (3/2 + |u_eq|) h`` (there ``rint`` saturates at ``-sign(e)``), so it differs
    only in a band of width ``O(h)`` around ``M`` and has the same limit as ``h -> 0``
    (``tests/test_sim_law.py``); it is a sampled realisation, not a second law.
    """
    if realisation not in REALISATIONS:
        raise InvalidArgument("realisation", realisation, "'zoh' or 'quantised'")
    if realisation == "quantised":

        def quantised(l: np.ndarray, th: np.ndarray) -> np.ndarray:
            e = heading_error(delta, l, th)
            return np.clip(np.rint(equivalent_control(delta, l) - e / h), -1, 1)

        return quantised

    def policy(l: np.ndarray, th: np.ndarray) -> np.ndarray:
        e = heading_error(delta, l, th)
        on = e == 0.0
        if not np.any(on):
            return np.where(e > 0.0, -1.0, 1.0)
        ueq = np.zeros_like(e)
        ueq[on] = equivalent_control(delta, l[on])
        return held_demand(e, ueq)

    policy.zoh_delta = delta  # type: ignore[attr-defined]  # sampled_run's fused kernel
    return policy


def path_band_limit(delta: ApproachFunction, limit: float, *, ball: float) -> float:
    r"""The convergence band tied to the path: ``min(limit, d/2)``, ``d`` from the equilibria.

    An equilibrium of the sliding motion :math:`\tilde l' = -\sin\delta(\tilde l)` is a
    root ``l*`` of ``sin delta`` (there ``u_eq = delta' sin delta = 0``: it is feasible); the
    state ``(l*, theta* = -delta(l*))`` is at rest on ``M``, and a sampled run that reaches it
    chatters there for good.  A band of ``O(h)`` around the origin can contain one
    (``pi/2*tanh(l)+0.3``: ``l* = -0.1934``, inside ``8 h = 0.267`` at 50 Hz) and would count a
    run settled off the path as converged.  So the band is cut to half the distance
    ``d = max(|l*|, |theta*|)`` of the nearest equilibrium with ``d > ball``:

    .. math:: \text{limit}_{\text{path}} = \min\bigl(\text{limit},\ \tfrac12
              \min_{d(l^*) > \text{ball}} d(l^*)\bigr),

    i.e. converged means settled nearer the path than any off-path equilibrium.  An
    equilibrium with ``d <= ball`` (the exact semantics' convergence ball) counts as the path,
    as it does in exact mode.  Only equilibria with ``|l*| < 2 limit`` can cut the band; they
    are isolated by sign changes of ``sin delta`` on ``EQUILIBRIUM_GRID`` nodes of
    ``[-2 limit, 2 limit]``, bisected to rounding.  Two roots in one cell, or a tangency, are not
    seen (the resolution of :class:`~.path_following.ManifoldTable` too).

    Examples
    --------
    >>> from friwalk_verify.model.approach_function import ApproachFunction
    >>> h = 1 / 30
    >>> path_band_limit(ApproachFunction.parse("pi/2*tanh(l)"), 8 * h, ball=1e-3) == 8 * h
    True
    >>> round(path_band_limit(ApproachFunction.parse("pi/2*tanh(l)+0.3"), 8 * h, ball=1e-3), 4)
    0.0967
    """
    from friwalk_verify.hybrid.fast_delta import compiled
    from friwalk_verify.hybrid.path_following import sign_change_roots

    value = compiled(delta).value
    grid = np.unique(np.concatenate([np.linspace(-2.0 * limit, 2.0 * limit, EQUILIBRIUM_GRID),
                                     [0.0]]))
    with np.errstate(invalid="ignore"):
        roots = sign_change_roots(lambda x: np.sin(value(x)), grid)
    if roots.size == 0:
        return float(limit)
    d = np.maximum(np.abs(roots), np.abs(wrap_angle(-value(roots))))
    off = d[d > ball]
    return float(min(limit, 0.5 * float(off.min()))) if off.size else float(limit)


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
    fused = getattr(policy, "zoh_delta", None)
    if fused is not None and not record:
        from friwalk_verify.hybrid.zoh_kernel import zoh_following

        out = zoh_following(states, fused, h=h, steps=steps, window_steps=window_steps,
                            limit=limit)
        return _summary(h, out["band"], out["last_out"], out["switches"],
                        out["entry_switches"], out["late_switches"], window_steps, limit,
                        out["final"])
    l = states[:, 0].astype(float).copy()
    th = wrap_angle(states[:, 1])
    prev = np.full(n, np.nan)
    switches = np.zeros(n, int)
    entry_switches = np.zeros(n, int)  # up to the last sample outside the convergence set
    late_switches = np.zeros(n, int)
    band = np.zeros((n, 2))
    outside = np.maximum(np.abs(l), np.abs(th)) > limit
    last_out = np.where(outside, 0, -1)
    ys = us = None
    if record:
        ys = np.empty((n, steps + 1, 2))
        us = np.empty((n, steps))
        ys[:, 0, 0], ys[:, 0, 1] = l, th
    for k in range(steps):
        u = policy(l, th)
        changed = (u != prev) & ~np.isnan(prev)
        switches += changed
        entry_switches = np.where(outside, switches, entry_switches)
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
    res = _summary(h, band, last_out, switches, entry_switches, late_switches, window_steps,
                   limit, np.column_stack([l, th]))
    if record:
        from dataclasses import replace

        res = replace(res, ts=np.arange(steps + 1) * h, ys=ys, us=us)
    return res


def _summary(h: float, band: np.ndarray, last_out: np.ndarray, switches: np.ndarray,
             entry_switches: np.ndarray, late_switches: np.ndarray, window_steps: int,
             limit: float, final: np.ndarray) -> SampledBatch:
    """Converged flags, times, switch counts and rates from a run's counters (module docstring).

    ``entry_switches`` counts the switches up to the last sample outside the convergence set
    (``last_out``): for a converged run, the switches before it enters the set for good; for
    the others every switch (``switches``) is reported.
    """
    converged = band.max(axis=1) <= limit
    time = np.where(converged, (last_out + 1) * h, np.inf)
    time = np.where(last_out < 0, 0.0, time)
    rate = late_switches / (window_steps * h)
    return SampledBatch(h=h, converged=converged, time=time,
                        switches=np.where(converged, entry_switches, switches), final=final,
                        band=band, switch_rate=rate, chattering=late_switches > window_steps / 4)
