r"""The sampled path follower with explicit disturbances, in physical units (vectorised).

The law is the one path-following law held for one sample (:func:`~.law.held_demand`, paper,
"Following the Path"; the sampled semantics is its zero-order hold):

.. math:: e = \operatorname{wrap}(\tilde\theta_m + \delta(\tilde l_m)),\qquad
          u = -1 \text{ if } e > 0,\quad u = +1 \text{ if } e < 0,

(on ``M``, ``e = 0``, the action nearest ``u_eq``) taken on the **measured** state
``(l_m, theta_m) = (l + n_l, theta + n_theta)``.  Disturbances
(:class:`Disturbances`):

* ``delay`` (s): the command decided at sample ``k`` acts from ``t_k + d`` (the previous
  commands act before);
* measurement error ``|n_l| <= noise_l`` (m), ``|n_theta| <= noise_theta`` (rad): model
  ``"worst"`` takes the bound with the sign that pushes ``e`` towards the other side of the
  switching line (``n = -sign(e) N``; for an increasing ``delta`` this is the adversarial
  choice per sample), ``"random"`` draws it uniformly (seeded);
* ``speed`` in ``[v_lo, v_hi]`` (m/s), drawn per sample (seeded), or ``v_hi`` when equal;
* path curvature ``|c| <= K`` (1/m): a piecewise-constant ``c`` drawn per sample (seeded);
  the Frenet model (eq. ``kin``) is then integrated by RK4 (8 sub-steps a sample); on a
  straight path the closed-form arcs are used.

Outcomes are **sampled evidence**: bands over the tail, switches per second and per metre, and
brake lock commands per second (each switch locks the other wheel).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from friwalk_verify.conventions import WalkerParameters, wrap_angle
from friwalk_verify.errors import InvalidArgument, check_finite, check_integer
from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.hybrid.law import equivalent_control, heading_error, held_demand
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.controller_settings import ControllerSettings
from friwalk_verify.model.kinematics import frenet_rhs
from friwalk_verify.outcomes import ArrayFields

__all__ = ["Disturbances", "DisturbedRun", "simulate_disturbed", "arc_step"]

_NOISE_MODELS = ("worst", "random")


@dataclass(frozen=True, kw_only=True)
class Disturbances(ControllerSettings):
    """Controller rate and disturbances of a disturbed sampled run (physical units).

    Attributes
    ----------
    rate, speed, delay, noise_l, noise_theta, curvature
        Inherited (:class:`~friwalk_verify.model.controller_settings.ControllerSettings`);
        a run may go beyond a band certificate's limits, so only signs and order are checked.
    noise_model : str
        ``"worst"`` or ``"random"``.
    seed : int
        Seed of every random draw.
    params : WalkerParameters
        Gives ``R``; its ``speed`` is not used (``speed`` above is).
    """

    noise_model: str = "worst"
    seed: int = 0
    params: WalkerParameters = field(default_factory=WalkerParameters)

    def __post_init__(self) -> None:
        for name in ("rate", "delay", "noise_l", "noise_theta", "curvature"):
            value = check_finite(name, getattr(self, name))
            if value < 0 or (name == "rate" and value == 0):
                raise InvalidArgument(name, value, "a non-negative number (rate > 0)")
        if len(self.speed) != 2 or not 0 < self.speed[0] <= self.speed[1]:
            raise InvalidArgument("speed", self.speed, "0 < v_lo <= v_hi in m/s")
        if self.noise_model not in _NOISE_MODELS:
            raise InvalidArgument("noise_model", self.noise_model, f"one of {_NOISE_MODELS}")
        check_integer("seed", self.seed, 0, expected="a non-negative integer")

    @classmethod
    def of(cls, settings: ControllerSettings, **changes: Any) -> Disturbances:
        """The simulator's settings of ``settings`` (a band certificate's, say), with ``changes``
        (``noise_model``, ``seed``, ``params`` or any of the six settings).

        Examples
        --------
        >>> Disturbances.of(ControllerSettings(rate=20.0), seed=3).rate
        20.0
        """
        return cls(**{**settings.controller_settings(), **changes})


@dataclass(frozen=True, kw_only=True, repr=False)
class DisturbedRun(ArrayFields):
    """Per-trajectory outcomes (arrays ``(N,)`` unless noted); sampled evidence.

    Attributes
    ----------
    band : ndarray (N, 2)
        ``max |l_tilde|``, ``max |theta_tilde|`` at the samples of the tail window.
    switch_rate_s, switch_rate_m, brake_rate_s : ndarray (N,)
        Switches per second, per metre walked, brake lock commands per second (tail window).
    ys : ndarray (N, K+1, 2) or None
        The sampled states when recorded.
    """

    disturbances: Disturbances
    steps: int
    tail_steps: int
    band: np.ndarray
    switch_rate_s: np.ndarray
    switch_rate_m: np.ndarray
    brake_rate_s: np.ndarray
    ys: np.ndarray | None = None


def arc_step(l: np.ndarray, th: np.ndarray, u: np.ndarray, s: np.ndarray,
             kappa: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Advance by a normalised time ``s`` with demand ``u`` (closed form, or RK4 with curvature)."""
    if kappa is None:
        return l + 2 * np.sin(s / 2) * np.sin(th + u * s / 2), th + u * s
    n = 8
    ds = s / n
    for _ in range(n):
        k1 = frenet_rhs(l, th, u, kappa)
        k2 = frenet_rhs(l + ds / 2 * k1[0], th + ds / 2 * k1[1], u, kappa)
        k3 = frenet_rhs(l + ds / 2 * k2[0], th + ds / 2 * k2[1], u, kappa)
        k4 = frenet_rhs(l + ds * k3[0], th + ds * k3[1], u, kappa)
        l = l + ds / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        th = th + ds / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return l, th


def simulate_disturbed(delta: ApproachFunction, states: np.ndarray, dist: Disturbances, *,
                       duration: float = 20.0, tail: float = 5.0,
                       record: bool = False) -> DisturbedRun:
    """Run the disturbed sampled law from each state ``(N, 2)`` (normalised) for ``duration`` s.

    The pending commands at the start are ``+1`` (turn left); ``tail`` (s) is the final window
    over which band and rates are measured.
    """
    states = np.asarray(states, dtype=float)
    if states.ndim != 2 or states.shape[1] != 2 or not np.all(np.isfinite(states)):
        raise InvalidArgument("states", states.shape, "a finite (N, 2) array of (l, theta)")
    duration = check_finite("duration", duration)
    if not 0 < tail <= duration <= 3600:
        raise InvalidArgument("duration", (duration, tail), "0 < tail <= duration <= 3600 s")
    rng = np.random.default_rng(dist.seed)
    R = dist.params.turning_radius
    T = 1.0 / dist.rate
    steps = int(math.ceil(duration / T))
    if steps * len(states) > 5e7:
        raise InvalidArgument("duration", duration, "at most 5e7 trajectory samples in all")
    tail_steps = max(1, min(steps, int(round(tail / T))))
    m = int(math.floor(dist.delay / T + 1e-12))
    rho = dist.delay / T - m
    n = len(states)
    l, th = states[:, 0].copy(), wrap_angle(states[:, 1])
    queue = np.ones((m + 2, n))
    band = np.zeros((n, 2))
    switches = np.zeros(n)
    metres = np.zeros(n)
    prev = np.full(n, np.nan)
    nl, nth = dist.noise_l / R, dist.noise_theta
    ys = np.empty((n, steps + 1, 2)) if record else None
    if ys is not None:
        ys[:, 0, 0], ys[:, 0, 1] = l, th
    for k in range(steps):
        e_true = wrap_angle(th + compiled(delta).value(l))
        if dist.noise_model == "worst":
            sgn = np.where(e_true > 0, -1.0, 1.0)
            lm, thm = l + sgn * nl, th + sgn * nth
        else:
            lm = l + rng.uniform(-nl, nl, n) if nl else l
            thm = th + rng.uniform(-nth, nth, n) if nth else th
        u = held_demand(heading_error(delta, lm, thm), equivalent_control(delta, lm))
        queue = np.roll(queue, 1, axis=0)
        queue[0] = u
        a, b = queue[m + 1], queue[m]
        v = (np.full(n, dist.speed[1]) if dist.speed[0] == dist.speed[1]
             else rng.uniform(dist.speed[0], dist.speed[1], n))
        h = v * T / R
        kappa = rng.uniform(-1, 1, n) * dist.curvature * R if dist.curvature else None
        late = k >= steps - tail_steps
        for uu, s in ((a, rho * h), (b, (1 - rho) * h)):
            if late:
                switches += (uu != prev) & ~np.isnan(prev) & (s > 0)
            prev = np.where(s > 0, uu, prev)
            l, th = arc_step(l, th, uu, s, kappa)
        th = wrap_angle(th)
        if late:
            metres += v * T
            np.maximum(band[:, 0], np.abs(l), out=band[:, 0])
            np.maximum(band[:, 1], np.abs(th), out=band[:, 1])
        if ys is not None:
            ys[:, k + 1, 0], ys[:, k + 1, 1] = l, th
    seconds = tail_steps * T
    return DisturbedRun(disturbances=dist, steps=steps, tail_steps=tail_steps, band=band,
                        switch_rate_s=switches / seconds, switch_rate_m=switches / metres,
                        brake_rate_s=switches / seconds, ys=ys)
