r"""The walker on a curved path: the Cartesian unicycle, with the controller seeing Frenet data.

As on the FriWalk, the plant is the unicycle (paper, eq. ``kin``) in the plane and the
controller only sees ``Path.project(x, y, theta) = (s, l, theta_tilde, c)`` at each sample
(sampled data, zero-order hold ``T_s = 1/f``).  The law is the one path-following law of
:mod:`~friwalk_verify.hybrid.law` held for one sample
(:func:`~friwalk_verify.hybrid.law.held_demand`), with the path term of the equivalent
control (used on ``e = 0`` exactly)

.. math:: u_{eq} = \delta'(\tilde l)\sin\delta(\tilde l)
          + \frac{\kappa\cos\delta(\tilde l)}{1-\kappa\tilde l},\qquad \kappa = c R,

and ``omega = u v / R``.  Between samples the unicycle
moves exactly on an arc or a line.  Within ``stop_margin`` of the path's end the controller
issues **Stop** (both wheels locked, eq. ``BangBangBrake``) and the walker stays there.
Forward motion (``v > 0``) only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from friwalk_verify.conventions import (
    WalkerParameters,
    normalise_curvature,
    normalise_distance,
    normalise_step,
)
from friwalk_verify.hybrid.law import heading_error, held_demand
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import turn_demand_on_manifold
from friwalk_verify.model.paths.path import Path
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["CurvedRun", "PathTrajectory", "curved_sampled", "summarise"]


@dataclass(frozen=True, kw_only=True, repr=False)
class CurvedRun(ArrayFields):
    """Arrays of a curved-path run: ``t (K+1,)`` s, ``poses (N, K+1, 3)``, ``frenet (N, K+1, 4)``
    ``(s, l, theta_tilde, c)``, ``us (N, K)`` turn demands (``nan`` = Stop), ``stopped (N,)``."""

    t: np.ndarray
    poses: np.ndarray
    frenet: np.ndarray
    us: np.ndarray
    stopped: np.ndarray
    h: float


def curved_sampled(path: Path, delta: ApproachFunction, poses: np.ndarray, *,
                   params: WalkerParameters, sample_rate: float, max_time: float,
                   stop_margin: float = 0.5) -> CurvedRun:
    """Simulate ``N`` walkers from ``poses (N, 3)`` for ``max_time`` seconds (vectorised)."""
    v, r = params.speed, params.turning_radius
    ts = 1.0 / sample_rate
    h = normalise_step(sample_rate, params)
    steps = int(math.ceil(max_time / ts))
    n = len(poses)
    x, y, th = (poses[:, k].astype(float).copy() for k in range(3))
    out_p = np.empty((n, steps + 1, 3))
    out_f = np.empty((n, steps + 1, 4))
    us = np.empty((n, steps))
    stopped = np.zeros(n, bool)
    s = None
    for k in range(steps + 1):
        s, l, tt, c = path.project(x, y, th, s_guess=s)
        out_p[:, k] = np.column_stack([x, y, th])
        out_f[:, k] = np.column_stack([s, l, tt, c])
        if k == steps:
            break
        stopped |= s >= path.length - stop_margin
        lt, kappa = normalise_distance(l, params), normalise_curvature(c, params)
        e = heading_error(delta, lt, tt)
        ueq = turn_demand_on_manifold(delta.value(lt), delta.slope(lt), lt, kappa)
        u = held_demand(e, ueq)
        us[:, k] = np.where(stopped, np.nan, u)
        omega = u * v / r
        th1 = th + omega * ts
        turning = u != 0
        safe = np.where(turning, omega, 1.0)
        x1 = np.where(turning, x + v / safe * (np.sin(th1) - np.sin(th)), x + v * ts * np.cos(th))
        y1 = np.where(turning, y - v / safe * (np.cos(th1) - np.cos(th)), y + v * ts * np.sin(th))
        x, y = np.where(stopped, x, x1), np.where(stopped, y, y1)
        th = np.where(stopped, th, th1)
    return CurvedRun(t=np.arange(steps + 1) * ts, poses=out_p, frenet=out_f, us=us,
                     stopped=stopped, h=h)


@dataclass(frozen=True, kw_only=True, repr=False)
class PathTrajectory(Serialised, ArrayFields):
    """One walker on a curved path (sampled data).  Times in s, poses in m/rad.

    ``band`` is ``(max |l_tilde|, max |theta_tilde|)`` over the final ``window`` seconds before
    the run ends or the walker stops; ``converged`` means ``max(band) <= band_limit``
    (``8 h`` by default, as on a straight path).  As there
    (:mod:`~friwalk_verify.hybrid.sampled`), ``switches`` counts the switches up to the last
    sample outside the set ``max(|l_tilde|, |theta_tilde|) <= band_limit`` (every switch of a
    run that does not converge), so it does not grow with the length of the path once the
    walker follows it; the chattering on the band is ``switch_rate``, switches **per second**
    in the final window.
    """

    t: np.ndarray
    poses: np.ndarray
    frenet: np.ndarray
    demands: np.ndarray
    converged: bool
    band: tuple[float, float]
    switches: int
    switch_rate: float
    stopped: bool
    stop_time: float | None
    h: float

    @property
    def final_pose(self) -> tuple[float, float, float]:
        """The last pose ``(x, y, psi)`` (m, m, rad)."""
        return tuple(float(v) for v in self.poses[-1])  # type: ignore[return-value]

    @property
    def _band_json(self) -> dict[str, float]:
        """``band`` as ``{"l": .., "theta": ..}`` (the ``band`` key of the JSON)."""
        return {"l": self.band[0], "theta": self.band[1]}

    #: The JSON summary (no arrays).
    JSON_FIELDS = ("converged", "_band_json", "switches", "switch_rate", "stopped", "stop_time",
                   "final_pose", "h")
    JSON_KEYS = {"_band_json": "band"}


def summarise(run: CurvedRun, params: WalkerParameters, *, window: float,
              band_limit: float | None) -> PathTrajectory:
    """Band, switches and Stop of the first walker of a :class:`CurvedRun`."""
    r = params.turning_radius
    us = run.us[0]
    moving = ~np.isnan(us)
    end = int(np.count_nonzero(moving))  # samples before Stop
    dt = run.t[1] - run.t[0]
    w = max(1, min(end, int(round(window / dt))))
    lt = run.frenet[0, :end + 1, 1] / r
    tt = run.frenet[0, :end + 1, 2]
    band = (float(np.max(np.abs(lt[-w:]))), float(np.max(np.abs(tt[-w:]))))
    u = us[:end]
    changes = np.diff(u) != 0  # changes[k - 1]: a switch at sample k
    limit = 8.0 * run.h if band_limit is None else band_limit
    stopped = bool(run.stopped[0])
    converged = bool(max(band) <= limit)
    outside = np.flatnonzero(np.maximum(np.abs(lt), np.abs(tt)) > limit)
    entry = int(outside[-1]) if outside.size else 0  # the last sample outside the set
    switches = int(np.count_nonzero(changes[:entry] if converged else changes))
    return PathTrajectory(
        t=run.t, poses=run.poses[0], frenet=run.frenet[0], demands=us,
        converged=converged, band=band, switches=switches,
        switch_rate=float(np.count_nonzero(changes[-w:]) / (w * dt)), stopped=stopped,
        stop_time=float(run.t[end]) if stopped else None, h=run.h)
