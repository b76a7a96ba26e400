r"""Running a sweep on dask.distributed: the cluster, the chunks in flight, resumption.

* :func:`open_client` -- with ``scheduler="tcp://host:8786"`` a client of that existing cluster
  (which is left as it is); otherwise a ``LocalCluster`` of ``workers`` processes (default:
  this machine's cores), one thread each, closed on exit.
* :func:`execute` -- submits every chunk not already stored in ``out``, each with
  ``retries=`` (a chunk whose task raised is run again; a chunk whose worker *died* is
  rescheduled by the scheduler, up to its ``allowed-failures``), collects results as they
  finish, stores each one atomically, and builds the table.  Results are keyed by chunk index:
  a chunk is taken once, and a second result for the same index is an error, so nothing is
  lost or counted twice.  Because a chunk is a pure function of its task, a retried chunk gives
  the same arrays, and the table does not depend on the number of workers.

Every sweep ends: ``timeout`` (s) bounds the whole run; chunks still in flight are cancelled,
finished ones are kept in ``out`` for the next run, and the result says ``complete=False``.
"""

from __future__ import annotations

import logging
import os
import time
import uuid
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from friwalk_verify.budget import check_timeout
from friwalk_verify.errors import InvalidArgument, check_integer
from friwalk_verify.sweep.chunk import ChunkResult, run_check, run_chunk
from friwalk_verify.sweep.config import SweepConfig
from friwalk_verify.sweep.plan import ChunkTask, cells, n_blocks, tasks
from friwalk_verify.sweep.result import (
    SweepResult,
    cell_row,
    check_columns,
    columns,
    turn_demand_max,
)
from friwalk_verify.sweep.store import ChunkStore

__all__ = [
    "open_client", "execute", "SweepFailed", "DEFAULT_RETRIES", "MAX_WORKERS", "check_deltas",
]

#: Retries of a chunk whose task raised (a worker that dies is handled by the scheduler).
DEFAULT_RETRIES = 2
MAX_WORKERS = 512


class SweepFailed(RuntimeError):
    """A chunk failed after its retries, or a worker returned something it should not have."""


def check_workers(workers: Any) -> int:
    """``workers`` as an integer in ``[1, MAX_WORKERS]`` or :class:`InvalidArgument`."""
    return check_integer("workers", workers, 1, MAX_WORKERS)


@contextmanager
def open_client(*, scheduler: str | None = None, workers: int | None = None,
                connect_timeout: float = 30.0) -> Iterator[Any]:
    """A ``distributed.Client`` for the sweep (see the module docstring).

    Raises
    ------
    InvalidArgument
        Both ``scheduler`` and ``workers``, a bad ``workers``, or a scheduler that cannot be
        reached within ``connect_timeout`` seconds.
    """
    from distributed import Client, LocalCluster

    if scheduler is not None and workers is not None:
        raise InvalidArgument("scheduler/workers", (scheduler, workers),
                              "at most one of them (an existing cluster has its own workers)")
    if scheduler is not None:
        if not isinstance(scheduler, str) or "://" not in scheduler:
            raise InvalidArgument("scheduler", scheduler, "an address like tcp://host:8786")
        try:
            client = Client(scheduler, timeout=connect_timeout)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InvalidArgument("scheduler", scheduler,
                                  f"the address of a running Dask scheduler ({exc})") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = check_workers(workers if workers is not None else (os.cpu_count() or 1))
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.ERROR)
    try:
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


def check_deltas(config: SweepConfig) -> list[str]:
    """The distinct δ texts of the grid, in cell order."""
    return list(dict.fromkeys(c.delta for c in cells(config)))


_Job = tuple[str, int, Callable[..., Any], tuple[Any, ...]]


def _in_process(jobs: list[_Job], deadline: float | None) -> Iterator[tuple[str, int, Any]]:
    """Run the jobs here, in order (no client): for tests and small sweeps."""
    for kind, i, fn, args in jobs:
        if deadline is not None and time.perf_counter() > deadline:
            return
        try:
            value = fn(*args)
        except Exception as exc:  # reported as a failed chunk, like on a cluster
            value = exc
        yield kind, i, value


def _on_cluster(client: Any, jobs: list[_Job], retries: int, deadline: float | None
                ) -> Iterator[tuple[str, int, Any]]:
    """Submit the jobs with ``retries=``; yield each result (or its exception) as it finishes.

    On ``deadline`` (or when the consumer stops early) the unfinished futures are cancelled.
    """
    from distributed import as_completed

    run_id = uuid.uuid4().hex[:8]
    futures = {client.submit(fn, *args, key=f"friwalk-sweep-{kind}-{i}-{run_id}",
                             retries=retries, pure=False): (kind, i)
               for kind, i, fn, args in jobs}
    finished = set()
    remaining = None if deadline is None else max(deadline - time.perf_counter(), 0.0)
    try:
        for fut in as_completed(list(futures), timeout=remaining):
            finished.add(fut)
            kind, i = futures[fut]
            # result() waits: a finished future whose worker died before the result was fetched
            # goes back to pending and is recomputed (its status is then not "finished", and
            # exception() would return None for it)
            try:
                value = fut.result()
            except Exception as exc:  # the task's own failure, after its retries
                value = exc
            yield kind, i, value
    except TimeoutError:
        return
    finally:
        pending = [f for f in futures if f not in finished]
        if pending:
            client.cancel(pending)


class _Collector:
    """Chunks by cell: a cell's statistics are taken, and its arrays dropped, once it is whole
    (so the client holds the runs of unfinished cells only).  A chunk index seen twice is an
    error: nothing is counted twice."""

    def __init__(self, config: SweepConfig, demand: dict[str, float]) -> None:
        self.config, self.demand = config, demand
        self.cells = cells(config)
        self.blocks = n_blocks(config)
        self.seen: set[int] = set()
        self.pending: dict[int, dict[int, ChunkResult]] = {}
        self.rows: dict[int, tuple[Any, ...]] = {}

    def add(self, chunk: ChunkResult) -> None:
        if chunk.index in self.seen:
            raise SweepFailed(f"chunk {chunk.index} returned twice")
        self.seen.add(chunk.index)
        parts = self.pending.setdefault(chunk.cell, {})
        parts[chunk.block] = chunk
        if len(parts) == self.blocks:
            cell = self.cells[chunk.cell]
            self.rows[cell.index] = cell_row(cell, [parts[b] for b in range(self.blocks)],
                                             self.config, self.demand[cell.delta])
            del self.pending[chunk.cell]


def execute(config: SweepConfig, *, client: Any, out: str | Path | None = None,
            timeout: float | None = None,
            progress: Callable[[int, int], None] | None = None,
            retries: int = DEFAULT_RETRIES,
            chunk_function: Callable[[ChunkTask], ChunkResult] = run_chunk) -> SweepResult:
    """Run the chunks of ``config`` missing from ``out`` on ``client``; return the table.

    Parameters
    ----------
    config : SweepConfig
    client : distributed.Client or None
        ``None`` runs the chunks in this process, one after the other.
    out : path, optional
        Results directory (:class:`~friwalk_verify.sweep.store.ChunkStore`); a rerun on the
        same directory computes only the chunks not yet stored.
    timeout : float, optional
        Seconds for the whole call.
    progress : callable, optional
        ``progress(done, total)`` once before the first job and after each finished chunk or
        check (``done`` counts the chunks and checks read back from ``out`` too).
    retries : int
        ``retries=`` of every submitted task.
    chunk_function : callable
        What runs a chunk (:func:`~friwalk_verify.sweep.chunk.run_chunk`; tests wrap it).
    """
    start = time.perf_counter()
    timeout = check_timeout("timeout", timeout)
    plan = tasks(config)
    by_index = {t.index: t for t in plan}
    deltas = check_deltas(config)
    table = _Collector(config, {d: turn_demand_max(d, config.l_range) for d in deltas})
    store = ChunkStore(out, config) if out is not None else None
    if store is not None:
        for t in plan:  # cell by cell, so that whole cells are reduced and dropped as we go
            stored = store.load_chunk(t.index)
            if stored is not None and stored.n == t.stop - t.start:
                table.add(stored)
    reused = tuple(sorted(table.seen))
    checks: dict[int, dict[str, Any]] = {}
    if config.check and store is not None:
        for i, d in enumerate(deltas):
            found = store.load_check(i, d)
            if found is not None:
                checks[i] = found
    walker = {k: v for k, v in config.walker.to_dict().items() if k != "turning_radius"}
    jobs: list[_Job] = [("chunk", t.index, chunk_function, (t,)) for t in plan
                        if t.index not in table.seen]
    if config.check:
        jobs += [("check", i, run_check, (d, config.l_range, walker))
                 for i, d in enumerate(deltas) if i not in checks]
    total = len(plan) + (len(deltas) if config.check else 0)
    computed: list[int] = []
    workers = 0 if client is None else len(client.scheduler_info().get("workers", {}))
    deadline = None if timeout is None else start + timeout
    if progress is not None:
        progress(len(table.seen) + len(checks), total)
    results = (_in_process(jobs, deadline) if client is None
               else _on_cluster(client, jobs, retries, deadline))
    for kind, i, value in results:
        if isinstance(value, BaseException):
            what = f"chunk {i} (cell {by_index[i].cell}, block {by_index[i].block})" \
                if kind == "chunk" else f"check of delta {deltas[i]!r}"
            raise SweepFailed(f"{what} failed after {retries} retries: {value!r}")
        if kind == "check":
            checks[i] = value
            if store is not None:
                store.save_check(i, value)
        else:
            t = by_index[i]
            if value.index != i or value.digest != t.digest or value.n != t.stop - t.start:
                raise SweepFailed(f"chunk {i} returned chunk {value.index} "
                                  f"({value.n} runs, expected {t.stop - t.start})")
            if store is not None:
                store.save_chunk(value)
            table.add(value)
            computed.append(i)
        if progress is not None:
            progress(len(table.seen) + len(checks), total)
    rows = []
    for cell in cells(config):
        row = table.rows.get(cell.index)
        if row is None:
            continue
        if config.check:
            found = checks.get(deltas.index(cell.delta))
            if found is None:
                continue
            row += check_columns(found)
        rows.append(row)
    complete = len(table.seen) == len(plan) and (not config.check or len(checks) == len(deltas))
    return SweepResult(config=config, columns=columns(config), rows=tuple(rows),
                       complete=complete, chunks_total=len(plan),
                       chunks_computed=tuple(sorted(computed)), chunks_reused=reused,
                       workers=workers, elapsed=time.perf_counter() - start,
                       out=None if out is None else Path(out))
