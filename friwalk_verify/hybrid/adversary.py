r"""An adversary for the disturbed sampled path follower: the observed failure beside a margin.

:func:`~.disturbed.simulate_disturbed` draws its disturbances (or takes the noise of one fixed
sign); a certificate covers every disturbance in the bounds.  Between the two, this module
*plays* the disturbances against the controller, within the same bounds, to find how large a
disturbance really breaks the loop.  The result is **sampled evidence** of a failure (a
trajectory that leaves the band limit), never a proof that smaller disturbances are safe.

The adversary, per sample:

* **measurement error** ``|n_l| <= N_l``, ``|n_theta| <= N_theta``: the law decides on a
  measured state in the noise box; a command is *allowed* when some corner of the box gives
  it (``e > 0`` at a corner allows Turn Right, ``e < 0`` Turn Left).  Where both are allowed
  the policy chooses: ``late`` keeps the previous command (every switch delayed to the edge of
  the noise band: the oscillation is pumped), ``away`` turns away from the path (the state is
  pushed to the decision edge), ``edge_pump`` does ``away`` for the first 40 % of the run and
  ``late`` after, ``random`` picks one (seeded);
* **input delay** ``d``: the command acts from ``t_k + d`` (the queue of pending commands, as
  in :mod:`.disturbed`); each start is run with the queue full of Turn Left and full of Turn
  Right;
* **speed** in ``[v_lo, v_hi]``, chosen per sub-step of the delay split: ``v_hi`` while the
  walker heads away from the path (``l theta > 0``), ``v_lo`` while it heads back (random for
  ``random``);
* **path curvature** ``|c| <= K``: ``c = -K sign(l)`` (the path bends away from the walker),
  random sign for ``random``; integrated as in :mod:`.disturbed`.

The band is measured over the tail window at the samples and at the sub-step ends of the delay
split.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from friwalk_verify.conventions import wrap_angle
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.disturbed import Disturbances, arc_step
from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["AdversaryRun", "adversarial_band", "POLICIES"]

#: The adversary's policies where the noise allows both turns (see the module docstring).
POLICIES = ("late", "away", "edge_pump", "random")


@dataclass(frozen=True, kw_only=True)
class AdversaryRun:
    """Tail band of the adversarial runs (sampled evidence, normalised units).

    Attributes
    ----------
    band_l, band_theta : float
        Largest ``|l_tilde|`` and ``|theta_tilde|`` over the tail window, every start, queue and
        policy (at the samples and the sub-step ends of the delay split).
    worst_policy : str
        The policy that gave the largest ``|l_tilde|``.
    by_policy : dict
        Policy -> ``(band_l, band_theta)``.
    runs : int
        Trajectories simulated.
    """

    band_l: float
    band_theta: float
    worst_policy: str
    by_policy: dict[str, tuple[float, float]]
    runs: int

    def leaves(self, limit: tuple[float, float]) -> bool:
        """Some tail leaves ``|l_tilde| <= limit[0]``, ``|theta_tilde| <= limit[1]``."""
        return bool(self.band_l > limit[0] or self.band_theta > limit[1])


def _allowed(delta: ApproachFunction, l: np.ndarray, th: np.ndarray, nl: float,
             nth: float) -> tuple[np.ndarray, np.ndarray]:
    """``(right, left)``: Turn Right / Turn Left is commanded at some corner of the noise box."""
    right = np.zeros(len(l), bool)
    left = np.zeros(len(l), bool)
    value = compiled(delta).value
    for sl in ((-1.0, 1.0) if nl else (0.0,)):
        d = value(l + sl * nl)
        for st in ((-1.0, 1.0) if nth else (0.0,)):
            e = wrap_angle(th + st * nth + d)
            right |= e > 0
            left |= e <= 0
    return right, left


def _run(delta: ApproachFunction, l: np.ndarray, th: np.ndarray, queue0: np.ndarray,
         code: np.ndarray, dist: Disturbances, steps: int, tail: int,
         rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Tail band per row; row ``r`` plays policy ``POLICIES[code[r]]``."""
    R = dist.params.turning_radius
    T = 1.0 / dist.rate
    m = int(math.floor(dist.delay / T + 1e-12))
    rho = dist.delay / T - m
    n = len(l)
    queue = np.repeat(queue0[None, :], m + 2, axis=0)
    nl, nth = dist.noise_l / R, dist.noise_theta
    h_lo, h_hi = (v * T / R for v in dist.speed)
    K = dist.curvature * R
    rand = code == POLICIES.index("random")
    late_rows = code == POLICIES.index("late")
    pump_rows = code == POLICIES.index("edge_pump")
    prev = queue0.copy()
    band_l = np.zeros(n)
    band_th = np.zeros(n)
    for k in range(steps):
        right, left = _allowed(delta, l, th, nl, nth)
        keep = late_rows | (pump_rows & (k >= 0.4 * steps))
        coin = np.where(rng.uniform(size=n) < 0.5, 1.0, -1.0)
        pick = np.where(keep, prev, np.where(rand, coin, np.where(l >= 0, 1.0, -1.0)))
        u = np.where(right & left, pick, np.where(right, -1.0, 1.0))
        prev = u
        queue = np.roll(queue, 1, axis=0)
        queue[0] = u
        late = k >= steps - tail
        for uu, f in ((queue[m + 1], rho), (queue[m], 1.0 - rho)):
            if f <= 0:
                continue
            h = np.where(rand, rng.uniform(h_lo, h_hi, n), np.where(l * th > 0, h_hi, h_lo))
            kappa = None
            if K:
                kappa = np.where(rand, rng.choice((-K, K), n),
                                 -K * np.where(l >= 0, 1.0, -1.0))
            l, th = arc_step(l, th, uu, f * h, kappa)
            if late:
                np.maximum(band_l, np.abs(l), out=band_l)
                np.maximum(band_th, np.abs(wrap_angle(th)), out=band_th)
        th = wrap_angle(th)
        lost = ~np.isfinite(l) | (np.abs(l) * K >= 0.9)  # left the curved path's Frenet tube
        if lost.any():
            band_l[lost] = band_th[lost] = math.inf
            l, th = np.where(lost, 0.0, l), np.where(lost, 0.0, th)
    return band_l, band_th


def adversarial_band(delta: ApproachFunction, dist: Disturbances, starts: np.ndarray, *,
                     duration: float = 12.0, tail: float = 4.0,
                     policies: tuple[str, ...] = POLICIES) -> AdversaryRun:
    """Play the adversary from each start ``(N, 2)`` (normalised) for ``duration`` s.

    ``dist.seed`` seeds the ``random`` policy; ``dist.noise_model`` is not used (the adversary
    chooses).  Returns the tail band over ``tail`` s (sampled evidence).
    """
    starts = np.asarray(starts, dtype=float)
    if starts.ndim != 2 or starts.shape[1] != 2 or not np.all(np.isfinite(starts)):
        raise InvalidArgument("starts", starts.shape, "a finite (N, 2) array of (l, theta)")
    for p in policies:
        if p not in POLICIES:
            raise InvalidArgument("policies", p, f"one of {POLICIES}")
    if not 0 < tail <= duration <= 600:
        raise InvalidArgument("duration", (duration, tail), "0 < tail <= duration <= 600 s")
    steps = int(math.ceil(duration * dist.rate))
    tail_steps = max(1, min(steps, int(round(tail * dist.rate))))
    codes = np.array([POLICIES.index(p) for p in policies])
    reps = 2 * len(starts)
    code = np.repeat(codes, reps)
    l0 = np.tile(starts[:, 0], 2 * len(codes))
    th0 = np.tile(starts[:, 1], 2 * len(codes))
    q0 = np.tile(np.repeat([1.0, -1.0], len(starts)), len(codes))
    rng = np.random.default_rng(dist.seed)
    bl, bt = _run(delta, l0, th0, q0, code, dist, steps, tail_steps, rng)
    by_policy = {p: (float(bl[code == c].max()), float(bt[code == c].max()))
                 for p, c in zip(policies, codes, strict=True)}
    worst = max(by_policy, key=lambda p: by_policy[p][0])
    return AdversaryRun(band_l=float(bl.max()), band_theta=float(bt.max()), worst_policy=worst,
                        by_policy=by_policy, runs=len(l0))
