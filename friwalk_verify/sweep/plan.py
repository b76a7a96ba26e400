r"""The grid of a sweep and its chunks: cells, blocks of seeded initial states, tasks.

A sweep's grid is the Cartesian product of the δ parameters (in file order, the last varying
fastest), the controller rates and the speeds; each point is a :class:`Cell`.  Every cell sees
the same ``count`` initial states, cut into blocks of ``block`` states; a *chunk* is one
(cell, block) pair, numbered cell-major, ``index = cell * n_blocks + block``.

The states of block ``b`` are drawn from ``numpy.random.SeedSequence(seed, spawn_key=(b,))``:

.. math::

    \tilde l \sim U(l_{lo}, l_{hi}), \qquad \tilde\theta \sim U(\theta_{lo}, \theta_{hi}),

so a block's states depend only on the sweep seed and the block index, never on which worker
runs it, how many workers there are or in which order chunks finish.  All cells share them
(common random numbers: a difference between cells is the parameter's, not the sample's).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from friwalk_verify.sweep.config import SweepConfig, substitute

__all__ = ["Cell", "ChunkTask", "cells", "tasks", "block_states", "run_max_time", "n_blocks"]


@dataclass(frozen=True, kw_only=True)
class Cell:
    """One point of the grid.

    Attributes
    ----------
    index : int
    values : tuple of (str, float)
        The δ parameters of the cell.
    rate : float
        Controller rate in Hz (``nan`` in exact mode).
    speed : float
        Walking speed in m/s.
    delta : str
        The δ text with the parameter values substituted (input of the allow-list parser).
    """

    index: int
    values: tuple[tuple[str, float], ...]
    rate: float
    speed: float
    delta: str


@dataclass(frozen=True, kw_only=True)
class ChunkTask:
    """Everything a worker needs to run one chunk (plain values, cheap to pickle)."""

    digest: str
    index: int
    cell: int
    block: int
    start: int
    stop: int
    delta: str
    mode: str
    rate: float
    speed: float
    walker: dict[str, float]
    seed: int
    l_range: tuple[float, float]
    theta_range: tuple[float, float]
    max_time: float


def cells(config: SweepConfig) -> tuple[Cell, ...]:
    """The grid's cells in order (parameters, then rate, then speed; the last fastest).

    Examples
    --------
    >>> from friwalk_verify.sweep.config import loads_sweep
    >>> cfg = loads_sweep('delta = "k*tanh(l)"\\n[parameters]\\nk = [1, 1.5]\\n'
    ...                   '[controller]\\nspeed = [0.5, -0.5]\\n')
    >>> [(c.values, c.speed) for c in cells(cfg)][:2]
    [((('k', 1.0),), 0.5), ((('k', 1.0),), -0.5)]
    """
    names = [n for n, _ in config.parameters]
    out = []
    grid = itertools.product(itertools.product(*(v for _, v in config.parameters)),
                             config.rates, config.speeds)
    for i, (combo, rate, speed) in enumerate(grid):
        values = tuple(zip(names, combo, strict=True))
        out.append(Cell(index=i, values=values, rate=rate, speed=speed,
                        delta=substitute(config.delta, dict(values))))
    return tuple(out)


def n_blocks(config: SweepConfig) -> int:
    """Blocks per cell: ``ceil(count / block)``."""
    return -(-config.count // config.block)


def run_max_time(config: SweepConfig) -> float:
    """The normalised time limit of every run: ``max_time``, else 200 (exact) or
    ``40 + 2 max(|l_lo|, |l_hi|)`` (sampled; the simulator's default for the widest state)."""
    if config.max_time is not None:
        return config.max_time
    if config.mode == "exact":
        return 200.0
    return 40.0 + 2.0 * max(abs(config.l_range[0]), abs(config.l_range[1]))


def tasks(config: SweepConfig) -> tuple[ChunkTask, ...]:
    """Every chunk of the sweep, in index order."""
    nb = n_blocks(config)
    walker = {k: v for k, v in config.walker.to_dict().items() if k != "turning_radius"}
    limit = run_max_time(config)
    digest = config.digest()
    out = []
    for cell in cells(config):
        for b in range(nb):
            out.append(ChunkTask(
                digest=digest, index=cell.index * nb + b, cell=cell.index, block=b,
                start=b * config.block, stop=min((b + 1) * config.block, config.count),
                delta=cell.delta, mode=config.mode, rate=cell.rate, speed=cell.speed,
                walker={**walker, "speed": cell.speed}, seed=config.seed,
                l_range=config.l_range, theta_range=config.theta_range, max_time=limit))
    return tuple(out)


def block_states(task: ChunkTask) -> np.ndarray:
    """The ``(stop - start, 2)`` initial states of the task's block (see the module docstring).

    Examples
    --------
    >>> from friwalk_verify.sweep.config import loads_sweep
    >>> cfg = loads_sweep('delta = "k*tanh(l)"\\n[parameters]\\nk = [1, 1.5]\\n'
    ...                   '[states]\\ncount = 5\\nblock = 2\\n')
    >>> t = tasks(cfg)
    >>> len(t), [x.stop - x.start for x in t[:3]]
    (6, [2, 2, 1])
    >>> bool(np.array_equal(block_states(t[1]), block_states(t[4])))  # same block, other cell
    True
    """
    from friwalk_verify.model.sampling import sample_initial_states

    seed = np.random.SeedSequence(task.seed, spawn_key=(task.block,))
    return sample_initial_states(task.stop - task.start, seed=seed, domain_l=task.l_range,
                                 domain_theta=task.theta_range, design="uniform")
