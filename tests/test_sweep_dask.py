"""The sweep on a real ``distributed.LocalCluster`` of worker processes.

* 1 and 2 workers give the same table (and the same as the chunks run in this process);
* a worker that dies in the middle of a chunk loses nothing and duplicates nothing;
* a sweep resumed on its ``--out`` directory computes only the missing chunks, counted twice:
  by the result and by a log that the chunk function itself writes on the workers;
* ``--scheduler ADDRESS`` uses an existing cluster and leaves it as it was;
* the clusters leave no worker process behind.
"""

from __future__ import annotations

import logging
import os
import signal
import sys
import uuid
from pathlib import Path

import cloudpickle
import pytest

from friwalk_verify.sweep.chunk import run_chunk
from friwalk_verify.sweep.config import loads_sweep
from friwalk_verify.sweep.engine import execute
from friwalk_verify.sweep.plan import ChunkTask

pytestmark = pytest.mark.slow

# the wrappers below travel to the workers by value (this module is not importable there)
cloudpickle.register_pickle_by_value(sys.modules[__name__])

SWEEP = """\
delta = "pi/2*tanh(k*l)"
[parameters]
k = [0.7, 1.3]
[controller]
rate = 20.0
speed = 0.5
[states]
count = 40
block = 10
l_range = [-2.0, 2.0]
seed = 11
"""


def _cluster(n: int):
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.ERROR)
    return cluster, Client(cluster)


def _close(cluster, client) -> None:
    import psutil

    pids = list(client.run(os.getpid).values())
    client.close()
    cluster.close()
    assert not [p for p in pids if psutil.pid_exists(p) and
                psutil.Process(p).status() != psutil.STATUS_ZOMBIE]


@pytest.fixture(scope="module")
def two():
    cluster, client = _cluster(2)
    yield client
    _close(cluster, client)


@pytest.fixture(scope="module")
def reference():
    """The sweep's chunks run one by one in this process."""
    return execute(loads_sweep(SWEEP), client=None)


def _logged(log: Path, kill_at: int | None = None):
    """``run_chunk`` that records every call in ``log``; at chunk ``kill_at`` it kills its own
    worker process the first time (a marker file makes it once)."""

    def chunk(task: ChunkTask):
        (log / f"{task.index:03d}-{uuid.uuid4().hex}").touch()
        marker = log.parent / "killed"
        if task.index == kill_at and not marker.exists():
            marker.touch()
            os.kill(os.getpid(), signal.SIGKILL)
        return run_chunk(task)

    return chunk


def _calls(log: Path) -> list[int]:
    return sorted(int(p.name[:3]) for p in log.iterdir())


def test_one_and_two_workers_give_the_same_table(two, reference) -> None:
    import psutil

    from friwalk_verify.sweep.engine import open_client

    cfg = loads_sweep(SWEEP)
    with open_client(workers=1) as one:  # the sweep's own local cluster
        pids = list(one.run(os.getpid).values())
        single = execute(cfg, client=one)
    assert not [p for p in pids if psutil.pid_exists(p) and
                psutil.Process(p).status() != psutil.STATUS_ZOMBIE]
    double = execute(cfg, client=two)
    assert (single.workers, double.workers) == (1, 2)
    assert single.complete and double.complete and len(double.rows) == 2
    assert single.rows == double.rows == reference.rows  # == on floats: bit for bit
    assert single.to_csv() == double.to_csv()


def test_a_killed_worker_loses_nothing_and_duplicates_nothing(two, reference, tmp_path) -> None:
    log = tmp_path / "calls"
    log.mkdir()
    result = execute(loads_sweep(SWEEP), client=two, out=tmp_path / "out",
                     chunk_function=_logged(log, kill_at=3))
    assert (tmp_path / "killed").exists()  # the worker did die
    calls = _calls(log)
    assert calls.count(3) >= 2  # chunk 3 started on the dead worker, then again
    assert sorted(set(calls)) == list(range(8))
    assert result.complete and result.chunks_computed == tuple(range(8))
    assert result.rows == reference.rows
    assert [r["n"] for r in result.records()] == [40, 40]


def test_a_resumed_sweep_computes_only_the_missing_chunks(two, reference, tmp_path) -> None:
    out = tmp_path / "out"
    log = tmp_path / "calls"
    log.mkdir()
    first = execute(loads_sweep(SWEEP), client=two, out=out, chunk_function=_logged(log))
    assert first.chunks_computed == tuple(range(8)) and _calls(log) == list(range(8))
    # an interruption: two chunks never written, one cut short, a temporary file left behind
    chunks = out / "chunks"
    (chunks / "chunk-000001.npz").unlink()
    (chunks / "chunk-000006.npz").unlink()
    data = (chunks / "chunk-000004.npz").read_bytes()
    (chunks / "chunk-000004.npz").write_bytes(data[: len(data) // 2])
    (chunks / ".chunk-000005.npz.tmp-1").write_bytes(data[:10])
    for p in log.iterdir():
        p.unlink()
    second = execute(loads_sweep(SWEEP), client=two, out=out, chunk_function=_logged(log))
    assert second.chunks_computed == (1, 4, 6) and _calls(log) == [1, 4, 6]
    assert second.chunks_reused == (0, 2, 3, 5, 7)
    assert second.rows == first.rows == reference.rows


def test_cli_sweep_on_an_existing_scheduler_leaves_it_as_it_is(two, tmp_path, capsys) -> None:
    from friwalk_verify.cli import main

    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP)
    out = tmp_path / "out"
    address = two.scheduler.address
    # the killed-worker test before this one leaves the nanny restarting a worker: wait for it,
    # or "before" holds one worker and the restarted one appears during the sweep
    two.wait_for_workers(2, timeout=120)
    before = sorted(two.scheduler_info()["workers"])
    assert main(["sweep", "--config", str(path), "--scheduler", address, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "(2 cells, 40 states each, sampled mode; 2 workers, 8 chunks computed" in text
    assert sorted(two.scheduler_info()["workers"]) == before  # same cluster, same workers
    assert two.submit(sum, [1, 2]).result() == 3
    names = {p.name for p in out.iterdir()}
    assert {"sweep.csv", "sweep.parquet", "sweep.png", "sweep.pdf", "summary.json",
            "manifest.json", "chunks"} <= names
    ref = execute(loads_sweep(SWEEP), client=None)
    assert (out / "sweep.csv").read_text() == ref.to_csv()
    # the same command again reuses every chunk
    assert main(["sweep", "--config", str(path), "--scheduler", address, "--out", str(out)]) == 0
    assert "read back in process, 0 chunks computed, 8 reused" in capsys.readouterr().out
