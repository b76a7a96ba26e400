"""Benchmark of the closed-loop certificate against issue 18's speed targets.

Targets: each design named in the issue (``pi/2*tanh(2*l)``, ``pi/2*tanh(1.25*l)``,
``pi/2*tanh(l)+0.1``) decided by ``friwalk-verify check --no-simulation`` (domain [-10, 10])
in at most 20 s on 2 cores, and the paper's δ ``check 'pi/2*tanh(l)'`` (with its default
simulation) end to end in at most 3 s.  Every ``check`` runs as a fresh process, as a user
runs it (imports included); its wall time and CPU time (``getrusage`` of the child) are
reported, with the load average: on a shared machine the wall time is what the other
processes leave, the CPU time is the run's own.

The baseline, measured in the same run for each design, is sampled evidence a user could get
instead of a certificate: the independent ``solve_ivp`` simulation
(:mod:`benchmarks.filippov_reference`) of a 7 x 7 grid of starts on the domain.  The ratio
``check / baseline`` is the price of the certificate over 49 simulated starts.  (The previous
engine, 6703478, left both tanh designs inconclusive after about 50 s and missed the
equilibrium of the offset design (issue 18), so it is no baseline for the time to a verdict.)

Run: ``python -m benchmarks.bench_closed_loop [--repeats R]`` (best of R, default 1).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

NAMED = ("pi/2*tanh(2*l)", "pi/2*tanh(1.25*l)", "pi/2*tanh(l)+0.1")
PAPER = "pi/2*tanh(l)"
EXPECTED = {"pi/2*tanh(2*l)": "proved", "pi/2*tanh(1.25*l)": "proved",
            "pi/2*tanh(l)+0.1": "refuted", PAPER: "proved"}
NAMED_TARGET_S, PAPER_TARGET_S = 20.0, 3.0


def _cli() -> str:
    exe = Path(sys.executable).with_name("friwalk-verify")
    return str(exe) if exe.exists() else "friwalk-verify"


def _check(design: str, *extra: str) -> dict[str, Any]:
    """One ``check --json`` in a fresh process: wall, CPU, exit code, the closed-loop status."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    proc = subprocess.run([_cli(), "check", "--json", *extra, "--", design],
                          capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    try:
        report = json.loads(proc.stdout)
    except json.JSONDecodeError:
        report = {}
    closed = report.get("closed_loop") or {}
    return {"wall_s": wall, "cpu_s": cpu, "load_1min": load, "exit": proc.returncode,
            "closed_loop": closed.get("status"), "how": closed.get("detail", "")[:60],
            "evaluations": closed.get("evaluations")}


def _baseline(design: str, domain: tuple[float, float] = (-10.0, 10.0)) -> tuple[float, int]:
    """Seconds (CPU of this process) and converged count of the 7 x 7 reference grid."""
    import numpy as np

    from benchmarks.filippov_reference import ScalarLaw, run

    t0 = time.process_time()
    law = ScalarLaw(design)
    ls = np.linspace(domain[0], domain[1], 7)
    ths = -math.pi + 2 * math.pi * np.arange(7) / 7
    converged = sum(run(law, float(a), float(b), max_events=200).converged
                    for a in ls for b in ths)
    return time.process_time() - t0, converged


def _best(runs: list[dict[str, Any]]) -> dict[str, Any]:
    return min(runs, key=lambda r: r["wall_s"])


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Run the benchmark, print a table and return the figures."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.bench_closed_loop")
    parser.add_argument("--repeats", type=int, default=1)
    args = parser.parse_args(argv or [])
    print(f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f} at the start")
    print(f"{'run':44s} {'verdict':>10s} {'wall s':>8s} {'CPU s':>7s} {'load':>5s} "
          f"{'base s':>7s} {'x base':>7s} {'target':>7s}")
    rows: dict[str, Any] = {}
    cases = [(d, ("--no-simulation",), NAMED_TARGET_S) for d in NAMED]
    cases.append((PAPER, (), PAPER_TARGET_S))
    for design, extra, target in cases:
        base_s, base_conv = _baseline(design)
        run = _best([_check(design, *extra) for _ in range(max(1, args.repeats))])
        name = f"check {' '.join(extra)} '{design}'".replace("  ", " ")
        met = run["wall_s"] <= target and run["closed_loop"] == EXPECTED[design]
        rows[design] = {**run, "baseline_grid_cpu_s": base_s, "baseline_grid_converged": base_conv,
                        "ratio_wall_to_baseline": run["wall_s"] / base_s, "target_s": target,
                        "target_met": met, "expected": EXPECTED[design]}
        print(f"{name:44s} {run['closed_loop'] or '?':>10s} {run['wall_s']:8.2f} "
              f"{run['cpu_s']:7.2f} {run['load_1min']:5.1f} {base_s:7.2f} "
              f"{run['wall_s'] / base_s:7.1f} {'met' if met else 'MISSED':>7s}", flush=True)
    print("baseline: independent solve_ivp simulation of 7 x 7 starts on [-10, 10] (sampled "
          "evidence; CPU s of this process)")
    return {"runs": rows, "all_targets_met": all(r["target_met"] for r in rows.values())}


if __name__ == "__main__":
    main(sys.argv[1:])
