"""Batch simulation against the per-trajectory ``solve_ivp`` baseline, measured in the same run.

* exact mode: ``simulate_batch(delta=pi/2 tanh(l), mode="exact")`` at ``N = 100,000`` vs
  :func:`benchmarks.baseline_solve_ivp.exact_time` on a small subset (per-trajectory rate);
* sampled mode (50 Hz, ``h = 1/30``, 60 normalised time units): batch at ``N = 100,000`` vs
  :func:`benchmarks.baseline_solve_ivp.sampled_run` (one ``solve_ivp`` per hold interval);
* peak memory of each batch run by ``tracemalloc`` (numpy reports its buffers to it), and
  the whole process's peak resident set (``resource.getrusage``) as a second route.

Targets (issue #4): exact >= 1000x, sampled >= 50x the baseline's trajectories per second,
peak memory < 1 GiB.  Run: ``python -m benchmarks.bench_simulate [--n N]``.
"""

from __future__ import annotations

import argparse
import resource
import time
import tracemalloc

import numpy as np

from benchmarks.baseline_solve_ivp import exact_time, sampled_run
from friwalk_verify.hybrid.simulation import simulate_batch
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.sampling import sample_initial_states


def _timed(fn):
    tracemalloc.start()
    t0 = time.perf_counter()
    out = fn()
    dt = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return out, dt, peak


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(prog="bench_simulate")
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--baseline-exact", type=int, default=40)
    parser.add_argument("--baseline-sampled", type=int, default=2)
    args = parser.parse_args(argv)
    delta = paper_delta()
    states = sample_initial_states(args.n, seed=0, domain_l=(-10, 10))
    sub = states[np.linspace(0, args.n - 1, args.baseline_exact).astype(int)]

    t0 = time.perf_counter()
    ref = np.array([exact_time(delta, *s) for s in sub])
    base_exact = len(sub) / (time.perf_counter() - t0)
    batch, dt, peak_exact = _timed(lambda: simulate_batch(delta=delta, initial_states=states))
    rate_exact = args.n / dt
    # the two implementations agree on the subset (same states, same definition of converged)
    idx = np.linspace(0, args.n - 1, args.baseline_exact).astype(int)
    finite = np.isfinite(batch.time[idx]), np.isfinite(ref)
    # a run converged by one implementation only is a disagreement, not a NaN difference
    converged_mismatch = int(np.count_nonzero(finite[0] != finite[1]))
    both = finite[0] & finite[1]
    agree = float(np.max(np.abs(batch.time[idx][both] - ref[both]), initial=0.0))

    h, tmax = 0.5 / 50 / 0.3, 60.0
    steps = int(np.ceil(tmax / h))
    t0 = time.perf_counter()
    for s in sub[: args.baseline_sampled]:
        sampled_run(delta, *s, h=h, steps=steps)
    base_sampled = args.baseline_sampled / (time.perf_counter() - t0)
    sbatch, dts, peak_sampled = _timed(lambda: simulate_batch(
        delta=delta, initial_states=states, mode="sampled", max_time=tmax))
    rate_sampled = args.n / dts

    result = {
        "n": args.n,
        "exact": {"baseline_traj_per_s": base_exact, "batch_traj_per_s": rate_exact,
                  "ratio": rate_exact / base_exact, "seconds": dt,
                  "peak_memory_mib": peak_exact / 2**20,
                  "converged_fraction": batch.converged_fraction,
                  "max_abs_time_difference_vs_baseline": agree,
                  "converged_mismatch_vs_baseline": converged_mismatch},
        "sampled": {"baseline_traj_per_s": base_sampled, "batch_traj_per_s": rate_sampled,
                    "ratio": rate_sampled / base_sampled, "seconds": dts,
                    "peak_memory_mib": peak_sampled / 2**20,
                    "converged_fraction": sampled_fraction(sbatch)},
    }
    # second route for memory: the process's peak resident set (Linux: KiB)
    result["max_rss_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{'mode':8} {'baseline/s':>12} {'batch/s':>12} {'ratio':>9} {'peak MiB':>9}")
    for mode in ("exact", "sampled"):
        r = result[mode]
        print(f"{mode:8} {r['baseline_traj_per_s']:12.2f} {r['batch_traj_per_s']:12.0f} "
              f"{r['ratio']:9.0f} {r['peak_memory_mib']:9.1f}")
    print(f"exact: N = {args.n}, converged {batch.converged_fraction:.6f}, "
          f"max |time - baseline| on {len(sub)} states = {agree:.2e} "
          f"({converged_mismatch} converged by one only); "
          f"process peak RSS {result['max_rss_mib']:.0f} MiB")
    return result


def sampled_fraction(batch) -> float:
    """Converged fraction of a sampled batch (band within 8 h)."""
    return float(batch.converged_fraction)


if __name__ == "__main__":
    main()
