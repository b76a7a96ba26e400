r"""The observed failure beside each certified margin: an adversary's search (sampled evidence).

A margin says "certified up to ``a``; not certified at ``b``": at ``b`` the proof gave up, which
does not mean the loop breaks there.  :func:`observed_failure` searches, beyond ``a``, the
smallest disturbance at which an adversarial simulated trajectory
(:func:`~friwalk_verify.hybrid.adversary.adversarial_band`: decision-edge and pumping noise,
both full delay queues, speed switching per sub-step, the path bending away) ends outside the
band limit: a scan of ``grid`` values from ``a`` to the search end, then ``steps`` bisections
between the last value that held and the first that failed.  The result is **sampled
evidence** of a failure; the values below it are not proved safe by it.

Margins and their direction: ``delay`` (s), ``noise_l`` (m), ``noise_theta`` (rad),
``curvature`` (1/m) and ``speed`` (the top of the speed range, m/s) fail upwards; ``rate``
(Hz) fails downwards (the scan is geometric).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from friwalk_verify.certify.band.step_map import BandSettings
from friwalk_verify.hybrid.adversary import POLICIES, AdversaryRun, adversarial_band
from friwalk_verify.hybrid.disturbed import Disturbances
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.outcomes import Status

__all__ = ["observed_failure", "with_value", "ADVERSARY"]

#: How the adversary plays, in words (the JSON's ``adversary``).
ADVERSARY = ("per sample, the command the noise box allows that pumps (keeps the previous turn) "
             "or pushes away from the path, or a seeded random one; both full delay queues; "
             "top speed while heading away, bottom speed while heading back; the path bending "
             f"away (policies {', '.join(POLICIES)})")


def with_value(base: BandSettings, name: str, value: float) -> BandSettings:
    """``base`` with margin ``name`` set to ``value`` (``speed``: the top of the range)."""
    if name == "speed":
        return dataclasses.replace(base, speed=(min(base.speed[0], value), value))
    changes: dict[str, Any] = {name: value}
    return dataclasses.replace(base, **changes)


def _disturbances(s: BandSettings, name: str, value: float, seed: int) -> Disturbances:
    """The simulator's settings with ``name = value`` (beyond the certificate's own limits)."""
    changed = (min(s.speed[0], value), value) if name == "speed" else value
    return Disturbances.of(s, **{name: changed}, seed=seed, params=s.params)


def observed_failure(delta: ApproachFunction, base: BandSettings, name: str, *,
                     start: float, end: float, limit: tuple[float, float],
                     starts: np.ndarray, seed: int, grid: int = 5, steps: int = 3,
                     duration: float = 8.0, tail: float = 3.0) -> dict[str, Any]:
    """Smallest disturbance ``name`` in ``(start, end]`` at which the adversary breaks the band.

    ``limit`` is the band limit (normalised ``l``, rad); ``starts`` the initial states.
    Returns plain values: ``failure`` (``None``: none observed up to ``end``), ``holds_at``
    (the largest value scanned at which every adversarial tail stayed inside), the band at the
    failure, the number of adversarial runs and trajectories.
    """
    R = base.params.turning_radius
    runs = trajectories = 0

    def play(value: float) -> AdversaryRun:
        nonlocal runs, trajectories
        run = adversarial_band(delta, _disturbances(base, name, value, seed), starts,
                               duration=duration, tail=tail)
        runs += 1
        trajectories += run.runs
        return run

    if name == "rate":
        values = [float(start * (end / start) ** (k / grid)) for k in range(1, grid + 1)]
    else:
        values = [float(start + (end - start) * k / grid) for k in range(1, grid + 1)]
    good, bad, at_bad = start, None, None
    for v in values:
        run = play(v)
        if run.leaves(limit):
            bad, at_bad = v, run
            break
        good = v
    if bad is not None:
        for _ in range(steps):
            mid = float(np.sqrt(good * bad)) if name == "rate" else 0.5 * (good + bad)
            run = play(mid)
            if run.leaves(limit):
                bad, at_bad = mid, run
            else:
                good = mid
    band = None if at_bad is None else {
        "l": at_bad.band_l, "l_m": at_bad.band_l * R, "theta": at_bad.band_theta,
        "worst_policy": at_bad.worst_policy}
    return {"status": Status.SAMPLED.value, "failure": bad, "holds_at": good, "search_end": end,
            "band_at_failure": band, "runs": runs, "trajectories": trajectories,
            "duration_s": duration, "tail_s": tail, "adversary": ADVERSARY}
