r"""The uncooperative user (the paper's future work): how the convergence statistics degrade.

The kinematic abstraction gives the controller authority only while a brake is engaged: a
locked wheel forces the circle of radius ``R`` whatever the user does.  During **Go Straight**
both brakes are free and the walker goes where the user steers.  Two behaviours:

* **steers against Go Straight** (``"against"``): in each Go-Straight sample, with probability
  ``p``, the user turns at the limit *away* from the path (``u = sign(l_tilde)``), else complies;
  ``"drift"``: the same but always to the left (``u = +1``), a user with a one-sided bias;
* **slows and stops** (``"slow"``): the user walks at a fraction ``s`` of the speed ``v`` and
  stops for ``stop_fraction`` of the time.  In normalised units the geometry does not depend on
  speed, so slowing acts through the sampled hold ``h = s |v| T_s / R`` (finer in distance; the
  law keeps its nominal ``h`` and the convergence band keeps its nominal limit ``8 h``) and
  through time: ``t = tau R / (s |v|) / (1 - stop_fraction)`` seconds.  Standing still changes
  nothing else: under the kinematic abstraction a stopped walker's state is frozen.

Everything runs on the toolkit's sampled semantics (:mod:`friwalk_verify.hybrid.sampled`: the
sampled path-following law in its quantised realisation, the one that commands Go Straight on
the manifold, zero-order hold, exact arcs between samples) over a deterministic
batch of initial states (:func:`friwalk_verify.model.sampling.sample_initial_states`); the user's
choices come from ``numpy.random.default_rng(seed)``.  The statistics are sampled evidence.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.conventions import WalkerParameters, normalise_step
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction, check_approach_function
from friwalk_verify.outcomes import Serialised, Status

__all__ = ["UncooperativeRow", "UncooperativeStudy", "uncooperative_policy",
           "uncooperative_study", "BEHAVIOURS"]

#: The user behaviours of the study.
BEHAVIOURS = ("against", "drift", "slow")


def uncooperative_policy(
    policy: Any, *, behaviour: str, probability: float, seed: int
) -> Any:
    """Wrap a sampled policy ``(l, theta) -> u``: the user overrides Go Straight (``u = 0``).

    With probability ``probability`` per Go-Straight sample the user turns at the limit, away
    from the path (``"against"``: ``u = sign(l)``, ``+1`` at ``l = 0``) or to the left
    (``"drift"``: ``u = +1``).  Braked samples (``u = +-1``) are untouched: a locked wheel wins.
    """
    if behaviour not in ("against", "drift"):
        raise InvalidArgument("behaviour", behaviour, "'against' or 'drift'")
    rng = np.random.default_rng(seed)

    def wrapped(l: np.ndarray, th: np.ndarray) -> np.ndarray:
        u = np.asarray(policy(l, th), dtype=float)
        defy = (u == 0) & (rng.random(u.shape) < probability)
        away = np.where(l >= 0, 1.0, -1.0) if behaviour == "against" else np.ones(u.shape)
        return np.where(defy, away, u)

    return wrapped


@dataclass(frozen=True, kw_only=True)
class UncooperativeRow(Serialised):
    """Statistics of one behaviour at one level over the batch.

    Attributes
    ----------
    behaviour : str
        ``"against"``, ``"drift"`` or ``"slow"``.
    level : float
        The probability ``p`` (against, drift) or the speed fraction ``s`` (slow).
    converged_fraction : float
        Runs whose final band is within the sampled semantics' limit.
    mean_time, max_time : float
        Normalised time (= distance) to convergence over converged runs (``nan`` if none).
    mean_seconds : float
        Mean time to convergence in s (``slow`` accounts for speed and stops).
    band : (float, float)
        Largest final band ``(|l|, |theta|)`` over the batch.
    switch_rate : float
        Mean switches per unit normalised time in the final window.
    """

    behaviour: str
    level: float
    converged_fraction: float
    mean_time: float
    max_time: float
    mean_seconds: float
    band: tuple[float, float]
    switch_rate: float


@dataclass(frozen=True, kw_only=True)
class UncooperativeStudy(Serialised):
    """How convergence degrades with an uncooperative user (sampled evidence)."""

    JSON_FIELDS = ("status", "delta", "n", "seed", "sample_rate", "stop_fraction", "rows")

    delta: str
    n: int
    seed: int
    sample_rate: float
    stop_fraction: float
    rows: tuple[UncooperativeRow, ...]
    status: Status = Status.SAMPLED

    def row(self, behaviour: str, level: float) -> UncooperativeRow:
        """The row of ``behaviour`` at ``level``."""
        for r in self.rows:
            if r.behaviour == behaviour and r.level == level:
                return r
        raise InvalidArgument("level", (behaviour, level), "a behaviour/level of the study")

    def to_markdown(self) -> str:
        """A table rendered from :meth:`to_dict`."""
        d = self.to_dict()
        lines = [f"Uncooperative user ({d['status']}), delta = {self.delta}, {self.n} starts, "
                 f"seed {self.seed}, {self.sample_rate:g} Hz", "",
                 "| behaviour | level | converged | mean tau | mean time (s) | band l | band theta "
                 "| switch rate |", "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
        for r in d["rows"]:
            mt = "—" if r["mean_time"] is None else f"{r['mean_time']:.2f}"
            ms = "—" if r["mean_seconds"] is None else f"{r['mean_seconds']:.1f}"
            lines.append(f"| {r['behaviour']} | {r['level']:g} | {r['converged_fraction']:.3f} "
                         f"| {mt} | {ms} | {r['band'][0]:.3f} | {r['band'][1]:.3f} "
                         f"| {r['switch_rate']:.2f} |")
        return "\n".join(lines) + "\n"


def _row(behaviour: str, level: float, res: Any, seconds_per_tau: float) -> UncooperativeRow:
    conv = np.asarray(res.converged, dtype=bool)
    t = np.asarray(res.time)[conv]
    mean_t = float(np.mean(t)) if t.size else math.nan
    return UncooperativeRow(
        behaviour=behaviour, level=float(level), converged_fraction=float(np.mean(conv)),
        mean_time=mean_t, max_time=float(np.max(t)) if t.size else math.nan,
        mean_seconds=mean_t * seconds_per_tau,
        band=(float(np.max(res.band[:, 0])), float(np.max(res.band[:, 1]))),
        switch_rate=float(np.mean(res.switch_rate)),
    )


def uncooperative_study(
    delta: ApproachFunction | str | None = None,
    *,
    probabilities: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0),
    speed_fractions: tuple[float, ...] = (1.0, 0.5, 0.25),
    stop_fraction: float = 0.2,
    n: int = 64,
    seed: int = 0,
    domain_l: tuple[float, float] = (-5.0, 5.0),
    sample_rate: float = 50.0,
    max_time: float = 60.0,
    params: WalkerParameters | None = None,
) -> UncooperativeStudy:
    """Run every behaviour over ``n`` deterministic starts (see the module docstring).

    Parameters
    ----------
    delta : ApproachFunction or str, optional
        Defaults to the paper's ``pi/2 tanh(l)``.
    probabilities : tuple of float
        Levels ``p`` in ``[0, 1]`` for ``"against"`` and ``"drift"``.
    speed_fractions : tuple of float
        Levels ``s`` in ``(0, 1]`` for ``"slow"``.
    stop_fraction : float
        Fraction of the time the slow user stands still, in ``[0, 1)``.
    """
    from friwalk_verify.hybrid.sampled import BAND_LIMIT_FACTOR, following_policy, sampled_run
    from friwalk_verify.model.canned import paper_delta
    from friwalk_verify.model.sampling import sample_initial_states

    fn = paper_delta() if delta is None else check_approach_function(delta)
    params = params or WalkerParameters()
    if any(not (isinstance(p, int | float) and 0.0 <= p <= 1.0) for p in probabilities):
        raise InvalidArgument("probabilities", probabilities, "numbers in [0, 1]")
    if any(not (isinstance(s, int | float) and 0.0 < s <= 1.0) for s in speed_fractions):
        raise InvalidArgument("speed_fractions", speed_fractions, "numbers in (0, 1]")
    if not (isinstance(stop_fraction, int | float) and 0.0 <= stop_fraction < 1.0):
        raise InvalidArgument("stop_fraction", stop_fraction, "a number in [0, 1)")
    if not (isinstance(sample_rate, int | float) and sample_rate > 0.0):
        raise InvalidArgument("sample_rate", sample_rate, "a positive rate in Hz")
    states = sample_initial_states(n, seed=seed, domain_l=domain_l)
    speed = abs(params.speed)
    big_r = params.turning_radius
    h = normalise_step(sample_rate, params)
    base = following_policy(fn, h, realisation="quantised")  # it commands Go Straight
    limit = BAND_LIMIT_FACTOR * h  # the nominal band limit for every level, slow ones included
    rows: list[UncooperativeRow] = []
    for behaviour in ("against", "drift"):
        for k, p in enumerate(probabilities):
            policy = uncooperative_policy(base, behaviour=behaviour, probability=p,
                                          seed=seed + 1000 * k + (0 if behaviour == "against"
                                                                  else 1))
            res = sampled_run(states, policy, h=h, max_time=max_time, band_limit=limit)
            rows.append(_row(behaviour, p, res, big_r / speed))
    for s in speed_fractions:
        res = sampled_run(states, base, h=s * h, max_time=max_time, band_limit=limit)
        rows.append(_row("slow", s, res, big_r / (s * speed) / (1.0 - stop_fraction)))
    return UncooperativeStudy(delta=fn.text, n=n, seed=seed, sample_rate=float(sample_rate),
                              stop_fraction=float(stop_fraction), rows=tuple(rows))
