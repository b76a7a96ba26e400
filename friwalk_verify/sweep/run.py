r"""``sweep``: one sweep file in, one :class:`~friwalk_verify.sweep.result.SweepResult` out.

The verb validates its arguments, opens a Dask client (:func:`~.engine.open_client`: an
existing scheduler, or a local cluster of worker processes), runs the chunks
(:func:`~.engine.execute`) and, with ``out``, writes the table (``sweep.csv``, ``sweep.parquet``),
the figures (``sweep.png``/``.pdf``, when the sweep is complete) and ``summary.json`` beside
the stored chunks.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from friwalk_verify.budget import check_timeout
from friwalk_verify.errors import InvalidArgument, check_integer, check_progress
from friwalk_verify.sweep.config import SweepConfig, load_sweep
from friwalk_verify.sweep.engine import DEFAULT_RETRIES, execute, open_client
from friwalk_verify.sweep.result import SweepResult

__all__ = ["sweep", "write_outputs"]


def write_outputs(result: SweepResult, out: str | Path) -> tuple[Path, ...]:
    """Write the table, the figures (complete sweeps only) and ``summary.json`` into ``out``."""
    from friwalk_verify.sweep.store import atomic_write

    out = Path(out)
    paths = list(result.write_table(out))
    if result.complete and result.rows:
        from friwalk_verify.sweep.plot import write_figures

        paths += write_figures(result, out)
    text = json.dumps(result.to_dict(), indent=2, sort_keys=True) + "\n"
    paths.append(atomic_write(out / "summary.json", text.encode()))
    return tuple(paths)


def _all_stored(config: SweepConfig, out: str | Path) -> bool:
    """Whether ``out`` holds a file for every chunk (and check) of ``config``."""
    from friwalk_verify.sweep.engine import check_deltas
    from friwalk_verify.sweep.plan import tasks
    from friwalk_verify.sweep.store import ChunkStore

    store = ChunkStore(out, config)
    n_checks = len(check_deltas(config)) if config.check else 0
    return all(store.chunk_path(t.index).is_file() for t in tasks(config)) and all(
        store.check_path(i).is_file() for i in range(n_checks))


def sweep(config: SweepConfig | str | os.PathLike[str], *, scheduler: str | None = None,
          workers: int | None = None, client: Any = None, out: str | Path | None = None,
          timeout: float | None = None, progress: Callable[[int, int], None] | None = None,
          retries: int = DEFAULT_RETRIES) -> SweepResult:
    """Run a sweep on Dask and return its table of per-cell statistics.

    Parameters
    ----------
    config : SweepConfig or path
        A validated config, or the path of a sweep file (:func:`~.config.load_sweep`).
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``); the cluster is used as it
        is.
    workers : int, optional
        Worker processes of the local cluster started when no ``scheduler`` (or ``client``)
        is given (default: this machine's cores).
    client : distributed.Client, optional
        Use this client (neither ``scheduler`` nor ``workers`` then).
    out : path, optional
        Results directory: chunks are stored as they finish, so a rerun resumes (and a
        finished sweep is read back without starting a cluster); the table, figures and
        summary are written there.
    timeout : float, optional
        Seconds for the whole sweep; past it the result is ``complete=False``.
    progress : callable, optional
        ``progress(done, total)``.
    retries : int
        Retries of a chunk whose task raised.

    Returns
    -------
    SweepResult
        Sampled evidence (:attr:`~friwalk_verify.outcomes.Status.SAMPLED`); ``check`` columns
        carry the certificates of :func:`friwalk_verify.verify`.
    """
    if isinstance(config, str | os.PathLike):
        config = load_sweep(config)
    elif not isinstance(config, SweepConfig):
        raise InvalidArgument("config", config, "a SweepConfig or the path of a sweep file")
    check_timeout("timeout", timeout)
    check_integer("retries", retries, 0, 10)
    check_progress(progress)  # (a TypeError after the first chunk)
    if out is not None:  # checked before the work, not after it
        from friwalk_verify._atomic import check_directory_target

        check_directory_target("out", out)
    if client is not None and (scheduler is not None or workers is not None):
        raise InvalidArgument("client", client, "no scheduler or workers beside a client")
    if client is None and out is not None and _all_stored(config, out):
        # a finished sweep is read back here: no cluster to start
        result = execute(config, client=None, out=out, timeout=timeout, progress=progress,
                         retries=retries)
    elif client is not None:
        result = execute(config, client=client, out=out, timeout=timeout, progress=progress,
                         retries=retries)
    else:
        with open_client(scheduler=scheduler, workers=workers) as own:
            result = execute(config, client=own, out=out, timeout=timeout, progress=progress,
                             retries=retries)
    if out is not None:
        write_outputs(result, out)
    return result
