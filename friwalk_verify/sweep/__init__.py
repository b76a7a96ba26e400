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
:func:`friwalk_verify.verify`), ``ci``'s TOML helpers; ``dask``/``distributed``, ``pyarrow``
and matplotlib only inside functions.  Not ``figures``, ``testing`` or ``commands``.
"""

from __future__ import annotations

import sys
import types
from typing import Any

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".config": ("SweepConfig", "load_sweep", "loads_sweep", "substitute"),
    ".plan": ("Cell", "ChunkTask", "cells", "tasks", "block_states"),
    ".chunk": ("ChunkResult", "run_chunk", "run_check"),
    ".store": ("ChunkStore",),
    ".engine": ("open_client", "SweepFailed", "execute"),
    ".result": ("SweepResult",),
    ".plot": ("plot_sweep", "write_figures"),
    ".run": ("sweep", "write_outputs"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)


class _CallableWing(types.ModuleType):
    """This package, callable as :func:`friwalk_verify.sweep.run.sweep`."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        from friwalk_verify.sweep.run import sweep

        return sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableWing
