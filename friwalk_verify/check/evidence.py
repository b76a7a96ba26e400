"""The simulation evidence of ``check`` (the ``simulation`` object): sampled, never a proof.

:func:`simulation_evidence` runs :func:`friwalk_verify.hybrid.simulation.simulate_batch` from
seeded initial states and returns a :class:`SimulationEvidence`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.outcomes import Serialised, Status

__all__ = ["SimulationEvidence", "simulation_evidence", "METHOD"]

#: How the evidence is obtained.
METHOD = "simulate_batch(mode='exact'), seeded uniform initial states"


@dataclass(frozen=True, kw_only=True)
class SimulationEvidence(Serialised):
    """Convergence over seeded initial states (the ``simulation`` object of ``check``).

    Attributes
    ----------
    status : Status
        ``SAMPLED`` (evidence, never a proof), or ``NOT_RUN`` (``detail`` says why; the fields
        below are then ``None`` and left out of the JSON).
    method : str
        How it was obtained.
    n, seed : int or None
        Number of initial states and the seed of their draw.
    initial_l, initial_theta : (float, float) or None
        The ranges the initial states were drawn from (uniform).
    converged_fraction : float or None
        Fraction of the runs that converged.
    not_converged : int or None
        Number of runs that did not.
    counterexamples : tuple of (l, theta) or None
        The first 20 initial states that did not converge.
    detail : str
        One sentence of what was sampled.
    """

    status: Status
    method: str
    n: int | None = None
    seed: int | None = None
    initial_l: tuple[float, float] | None = None
    initial_theta: tuple[float, float] | None = None
    converged_fraction: float | None = None
    not_converged: int | None = None
    counterexamples: tuple[tuple[float, float], ...] | None = None
    detail: str = ""

    JSON_OPTIONAL = frozenset({"n", "seed", "initial_l", "initial_theta", "converged_fraction",
                               "not_converged", "counterexamples"})


def simulation_evidence(
    delta: ApproachFunction,
    domain: tuple[float, float],
    params: WalkerParameters,
    seed: int,
    sample: int,
) -> SimulationEvidence:
    """Convergence over ``sample`` seeded initial states (sampled evidence, never a proof)."""
    from friwalk_verify.hybrid.simulation import simulate_batch
    from friwalk_verify.model.sampling import sample_initial_states

    lo, hi = max(domain[0], -5.0), min(domain[1], 5.0)
    if lo >= hi:  # a domain beyond |l| = 5: sample the domain itself
        lo, hi = domain
    states = sample_initial_states(sample, seed=seed, domain_l=(lo, hi), design="uniform")
    try:
        result = simulate_batch(delta=delta, initial_states=states, mode="exact", params=params)
    except Exception as exc:  # a simulator failure is reported, never hidden or turned into data
        return SimulationEvidence(status=Status.NOT_RUN, method=METHOD,
                                  detail=f"simulate_batch failed: {type(exc).__name__}: {exc}")
    counter = np.asarray(result.counterexamples, dtype=float).reshape(-1, 2)
    fraction = float(result.converged_fraction)
    return SimulationEvidence(
        status=Status.SAMPLED, method=METHOD, n=int(result.n), seed=seed, initial_l=(lo, hi),
        initial_theta=(-math.pi, math.pi), converged_fraction=fraction,
        not_converged=int(len(counter)),
        counterexamples=tuple((float(a), float(b)) for a, b in counter[:20]),
        detail=f"{fraction:.1%} of {int(result.n)} seeded initial states converged"
        " (straight path)"
        + (f"; {len(counter)} did not (first ones listed)" if len(counter) else ""),
    )
