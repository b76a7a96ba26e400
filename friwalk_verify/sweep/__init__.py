"""The sweep wing: grids of δ families × controller settings × seeded states, on Dask.

* :mod:`.config` -- the sweep file (TOML), validated with ``file:line`` errors;
* :mod:`.plan` -- the grid's cells, its chunks (cell, block of states) and their seeds;
* :mod:`.chunk` -- what a worker runs (one chunk of simulations, or one δ's certificates);
* :mod:`.store` -- the resumable ``--out`` directory (manifest, one atomic file per chunk);
* :mod:`.engine` -- the Dask client or local cluster, submission, retries, collection;
* :mod:`.result` -- the per-cell statistics table (CSV, Parquet);
* :mod:`.plot` -- the figures (they take a result, compute nothing);
* :mod:`.run` -- :func:`sweep`, the verb.

The package object is itself callable, ``friwalk_verify.sweep(config, ...)`` being
:func:`.run.sweep`, so that the verb and the wing may share the name ``sweep``.

Layer 8, beside ``ci`` and ``figures``.  May import: ground floor, ``model``, ``hybrid`` and
``check`` (through the public :func:`friwalk_verify.simulate_batch` and
:func:`friwalk_verify.verify`); ``dask``/``distributed``, ``pyarrow`` and matplotlib only
inside functions.  Not ``ci`` (the TOML reading both share is the ground floor's
:mod:`friwalk_verify.toml_config`), ``figures``, ``testing`` or ``commands``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import callable_wing, lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".config": ("SweepConfig", "load_sweep", "loads_sweep", "substitute"),
    ".plan": ("Cell", "ChunkTask", "cells", "tasks", "block_states"),
    ".chunk": ("ChunkResult", "run_chunk", "run_check"),
    ".store": ("ChunkStore",),
    ".engine": ("open_client", "SweepFailed", "execute"),
    ".result": ("SweepResult",),
    ".plot": ("plot_sweep", "write_figures"),
    ".run": ("sweep", "write_outputs"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .chunk import ChunkResult as ChunkResult
    from .chunk import run_check as run_check
    from .chunk import run_chunk as run_chunk
    from .config import SweepConfig as SweepConfig
    from .config import load_sweep as load_sweep
    from .config import loads_sweep as loads_sweep
    from .config import substitute as substitute
    from .engine import SweepFailed as SweepFailed
    from .engine import execute as execute
    from .engine import open_client as open_client
    from .plan import Cell as Cell
    from .plan import ChunkTask as ChunkTask
    from .plan import block_states as block_states
    from .plan import cells as cells
    from .plan import tasks as tasks
    from .plot import plot_sweep as plot_sweep
    from .plot import write_figures as write_figures
    from .result import SweepResult as SweepResult
    from .run import sweep as sweep
    from .run import write_outputs as write_outputs
    from .store import ChunkStore as ChunkStore


callable_wing(__name__, "sweep")
