r"""What a worker runs: one chunk of simulations, or the certificates of one δ.

:func:`run_chunk` simulates the block of initial states of a
:class:`~friwalk_verify.sweep.plan.ChunkTask` with the public
:func:`friwalk_verify.simulate_batch` and returns the per-run arrays as a :class:`ChunkResult`
(no statistics: those are taken over the whole cell, so that they do not depend on how the cell
is cut).  :func:`run_check` calls :func:`friwalk_verify.verify` without simulation.

Both are pure functions of their argument, so a chunk retried after a worker died gives the
same arrays.  Times are normalised (``tau = |v| t / R``); every simulation number is sampled
evidence, never a proof.
"""

from __future__ import annotations

import functools
import io
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.outcomes import ArrayFields
from friwalk_verify.sweep.plan import ChunkTask, block_states

__all__ = ["ChunkResult", "run_chunk", "run_check", "ARRAYS", "delta_of"]

#: The per-run arrays of a chunk, each of shape ``(n,)``.
ARRAYS = ("converged", "time", "switches", "band_l", "band_theta", "switch_rate")


@dataclass(frozen=True, kw_only=True, repr=False)
class ChunkResult(ArrayFields):
    """The runs of one chunk (arrays ``(n,)``; ``nan`` where a quantity does not apply).

    Attributes
    ----------
    digest : str
        The sweep's config digest (a stored chunk of another config is never reused).
    index, cell, block : int
    converged : ndarray of bool
    time : ndarray
        Normalised time to convergence (``inf`` if not converged).
    switches : ndarray of int
    band_l, band_theta : ndarray
        Sampled mode: the final-window band of each run (``nan`` in exact mode).
    switch_rate : ndarray
        Sampled mode: steady-state switches per unit normalised time (``nan`` in exact mode).
    """

    digest: str
    index: int
    cell: int
    block: int
    converged: np.ndarray
    time: np.ndarray
    switches: np.ndarray
    band_l: np.ndarray
    band_theta: np.ndarray
    switch_rate: np.ndarray

    @property
    def n(self) -> int:
        """Number of runs."""
        return int(self.converged.shape[0])

    def to_bytes(self) -> bytes:
        """The chunk as an ``.npz`` archive (what :class:`~.store.ChunkStore` writes)."""
        buf = io.BytesIO()
        meta = np.array([self.index, self.cell, self.block], dtype=np.int64)
        np.savez(buf, digest=np.array(self.digest), meta=meta,
                 **{k: getattr(self, k) for k in ARRAYS})
        return buf.getvalue()

    @classmethod
    def from_bytes(cls, data: bytes) -> ChunkResult:
        """Read :meth:`to_bytes` back (raises ``ValueError``/``KeyError`` on a damaged file)."""
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            index, cell, block = (int(x) for x in z["meta"])
            arrays = {k: np.array(z[k]) for k in ARRAYS}
            digest = str(z["digest"])
        n = arrays["converged"].shape
        if any(a.shape != n or a.ndim != 1 for a in arrays.values()):
            raise ValueError("chunk arrays of different shapes")
        return cls(digest=digest, index=index, cell=cell, block=block, **arrays)

    def same_runs(self, other: ChunkResult) -> bool:
        """Whether two results hold identical runs (bit for bit, ``nan`` equal to ``nan``)."""
        return all(np.array_equal(getattr(self, k), getattr(other, k), equal_nan=k != "converged")
                   for k in ARRAYS) and (self.index, self.digest) == (other.index, other.digest)


@functools.lru_cache(maxsize=64)
def delta_of(text: str) -> Any:
    from friwalk_verify.model.approach_function import ApproachFunction

    return ApproachFunction.parse(text)  # the allow-list parser; parsed once per worker


def run_chunk(task: ChunkTask) -> ChunkResult:
    """Simulate the chunk's block of states in the chunk's cell (see the module docstring)."""
    from friwalk_verify import simulate_batch
    from friwalk_verify.conventions import WalkerParameters

    states = block_states(task)
    sampled = task.mode == "sampled"
    batch = simulate_batch(delta=delta_of(task.delta), initial_states=states, mode=task.mode,
                           params=WalkerParameters(**task.walker),
                           sample_rate=task.rate if sampled else 50.0, max_time=task.max_time)
    n = batch.n
    nan = np.full(n, math.nan)
    band = np.asarray(batch.band, dtype=float) if sampled else np.column_stack([nan, nan])
    rate = np.asarray(batch.switch_rate, dtype=float) if sampled else nan
    return ChunkResult(digest=task.digest, index=task.index, cell=task.cell, block=task.block,
                       converged=np.asarray(batch.converged, dtype=bool),
                       time=np.asarray(batch.time, dtype=float),
                       switches=np.asarray(batch.switches, dtype=np.int64),
                       band_l=band[:, 0].copy(), band_theta=band[:, 1].copy(), switch_rate=rate)


def run_check(delta: str, domain: tuple[float, float], walker: dict[str, float]
              ) -> dict[str, Any]:
    """The certificates of ``check`` for one δ (no simulation, no gain bracket).

    Returns ``verdict`` (verified / refuted / inconclusive), ``feasible`` (``max |u_eq| <= 1``
    proved on ``domain``) and ``turn_demand_bound`` (the certified upper bound of
    ``max |u_eq|``).
    """
    from friwalk_verify import verify
    from friwalk_verify.conventions import WalkerParameters

    report = verify(delta_of(delta), domain=domain, params=WalkerParameters(**walker),
                    simulation=False, gain=False)
    return {"delta": delta, "verdict": report.verdict, "feasible": bool(report.feasible),
            "turn_demand_bound": float(report.turn_demand_bound)}
