"""Scaling of ``friwalk-verify sweep`` with Dask workers on this machine: 1 against 2 workers.

The same sweep (``pi/2*tanh(k*l)``, 3 gains x 2 rates, sampled semantics, ``--count`` states
per cell in blocks of ``--block``) runs on a ``LocalCluster`` of 1 worker process and on one of
2, each started and warmed up (imports on every worker) before the clock starts; the baseline
is the same chunks run one after another in this process.  Reported: wall-clock seconds of
each, the speed-up ``t(1 worker) / t(2 workers)`` (median over ``--repeats`` interleaved
repeats) and whether the three tables are identical (they must be).  The machine's load
average is printed beside it: on a shared 2-core machine the ratio is bounded by what the
other processes leave.

The CPU seconds the worker processes used during the run (``getrusage`` on each worker), as a
share of the wall time x workers, say whether the cores were the workers' or were taken by
other processes; the task stream gives the chunks each worker ran.

Run: ``python -m benchmarks.bench_sweep [--count N] [--block B] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import time

from friwalk_verify.sweep.config import loads_sweep
from friwalk_verify.sweep.engine import execute

SWEEP = """\
delta = "pi/2*tanh(k*l)"
[parameters]
k = [0.5, 1.0, 1.5]
[controller]
rate = [20.0, 50.0]
speed = 0.5
[states]
count = {count}
block = {block}
l_range = [-10.0, 10.0]
seed = 0
"""


def _cpu_seconds() -> float:
    """User + system CPU seconds of the calling (worker) process."""
    import resource

    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _cluster(n: int):
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.ERROR)
    client = Client(cluster)
    warm = loads_sweep(SWEEP.format(count=2 * n, block=1))
    execute(warm, client=client)  # every worker imports numpy, sympy and the simulator
    return cluster, client


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(prog="bench_sweep")
    parser.add_argument("--count", type=int, default=4000)
    parser.add_argument("--block", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    cfg = loads_sweep(SWEEP.format(count=args.count, block=args.block))
    t0 = time.perf_counter()
    serial = execute(cfg, client=None)
    t_serial = time.perf_counter() - t0
    clusters = {n: _cluster(n) for n in (1, 2)}
    from distributed import get_task_stream

    times: dict[int, list[float]] = {1: [], 2: []}
    cpu: dict[int, list[float]] = {1: [], 2: []}  # CPU seconds of the worker processes
    spread: dict[int, dict[str, int]] = {}
    tables = {}
    try:
        for _ in range(args.repeats):
            for n, (_, client) in clusters.items():
                cpu0 = sum(client.run(_cpu_seconds).values())
                with get_task_stream(client) as stream:
                    t0 = time.perf_counter()
                    result = execute(cfg, client=client)
                    wall = time.perf_counter() - t0
                times[n].append(wall)
                cpu[n].append(sum(client.run(_cpu_seconds).values()) - cpu0)
                spread[n] = {}
                for task in stream.data:
                    spread[n][task["worker"]] = spread[n].get(task["worker"], 0) + 1
                tables[n] = result.rows
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()
    t1, t2 = statistics.median(times[1]), statistics.median(times[2])
    identical = tables[1] == tables[2] == serial.rows
    out = {
        "cells": len(serial.rows), "states_per_cell": args.count, "chunks": serial.chunks_total,
        "in_process_s": t_serial, "one_worker_s": t1, "two_workers_s": t2,
        "speedup_two_over_one": t1 / t2, "repeats": args.repeats,
        "tables_identical": identical,
        "worker_cpu_s": {n: statistics.median(c) for n, c in cpu.items()},
        "chunks_per_worker_2": sorted(spread[2].values()), "cpu_count": os.cpu_count(),
        "load_average_1min": os.getloadavg()[0],
    }
    print(f"sweep: {out['cells']} cells x {args.count} states = "
          f"{out['cells'] * args.count} sampled runs in {out['chunks']} chunks")
    print(f"{'engine':12} {'seconds':>9}")
    print(f"{'in process':12} {t_serial:9.2f}")
    c = out["worker_cpu_s"]
    print(f"{'1 worker':12} {t1:9.2f}   worker CPU {c[1]:.2f} s = {c[1] / t1:.0%} of 1 core")
    print(f"{'2 workers':12} {t2:9.2f}   worker CPU {c[2]:.2f} s = {c[2] / t2 / 2:.0%} of 2 "
          f"cores; chunks per worker {out['chunks_per_worker_2']}")
    print(f"speed-up 2 vs 1 workers: {t1 / t2:.2f}x (median of {args.repeats}); tables "
          f"identical: {identical}; load average {out['load_average_1min']:.1f} on "
          f"{os.cpu_count()} cores")
    return out


if __name__ == "__main__":
    main()
