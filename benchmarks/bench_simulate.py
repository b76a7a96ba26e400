"""Batch simulation against the careful per-trajectory ``solve_ivp`` baseline (issue #14).

The careful baseline (:mod:`benchmarks.baseline_solve_ivp`), ``RK45``, ``rtol = 1e-8``,
``atol = 1e-10``, no step limit:

* exact: one ``solve_ivp`` per mode segment (:func:`~benchmarks.baseline_solve_ivp.exact_run`):
  an arc with terminal events on the switching surfaces ``M`` and ``A`` and on the convergence
  box, then the sliding motion with terminal events on the box and on ``|u_eq| = 1``;
* ``delta``, ``delta'`` as scalar ``math`` functions (``baseline_solve_ivp.ScalarDelta``);
* sampled (50 Hz, ``h = 1/30``, 60 normalised time units): one ``solve_ivp`` per mode segment
  (:func:`~benchmarks.baseline_solve_ivp.sampled_segments`), and, as a second baseline, one per
  hold interval (:func:`~benchmarks.baseline_solve_ivp.sampled_run`).  Under the zero-order
  hold the law chatters on the manifold, so a segment is mostly one sample long and the
  per-interval baseline is the faster one: the headline ratio uses the **faster** baseline.

The baseline runs on an evenly spaced subsample of the ``N`` states (``--baseline-exact``,
``--baseline-sampled``) and its rate (trajectories per second) is scaled to ``N``: a ratio is
``batch rate / baseline rate``.  Three repeats are interleaved in one run (baseline exact,
batch exact, baseline sampled, batch sampled, ...) and the **median** ratio is reported.
Targets: exact >= 5000x (issue #19; 3000x in issue #14), sampled >= 150x (issue #14).

Run: ``python -m benchmarks.bench_simulate [--n N] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from benchmarks.baseline_solve_ivp import ScalarDelta, exact_run, sampled_run, sampled_segments
from friwalk_verify.hybrid.simulation import simulate_batch
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.sampling import sample_initial_states

CAREFUL = {"rtol": 1e-8, "atol": 1e-10}
H, T_MAX = 0.5 / 50 / 0.3, 60.0


def _rate(count: int, fn, cpu: list[float] | None = None) -> tuple[float, object]:
    """Runs per second of wall time; with ``cpu``, the rate by process CPU time is appended."""
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    if cpu is not None:
        cpu.append(count / (time.process_time() - c0))
    return count / (time.perf_counter() - t0), out


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(prog="bench_simulate")
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--baseline-exact", type=int, default=200)
    parser.add_argument("--baseline-sampled", type=int, default=3)
    args = parser.parse_args(argv)
    delta = paper_delta()
    scalar = ScalarDelta(delta)  # the baseline's delta: plain math functions
    states = sample_initial_states(args.n, seed=0, domain_l=(-10, 10))
    idx_e = np.linspace(0, args.n - 1, args.baseline_exact).astype(int)
    idx_s = np.linspace(0, args.n - 1, args.baseline_sampled + 2).astype(int)[1:-1]
    steps = int(np.ceil(T_MAX / H))
    # warm the caches the timed runs use, not timed: the compiled δ, the manifold table of this
    # batch's extent and the certified slope bounds (64 states built a table of another extent
    # and never took the Lipschitz path, so the first timed repeat paid the set-up)
    simulate_batch(delta=delta, initial_states=states)
    simulate_batch(delta=delta, initial_states=states, mode="sampled", max_time=T_MAX)
    [exact_run(scalar, *states[i], max_step=np.inf, **CAREFUL) for i in idx_e[:5]]
    rows: dict[str, list[float]] = {k: [] for k in (
        "base_exact", "batch_exact", "base_sampled_segment", "base_sampled_interval",
        "batch_sampled")}
    cpu: dict[str, list[float]] = {"base_exact": [], "batch_exact": []}
    batch = sbatch = None
    ref = None
    for _ in range(args.repeats):
        r, ref = _rate(len(idx_e), lambda: [exact_run(scalar, *states[i], max_step=np.inf,
                                                      **CAREFUL) for i in idx_e],
                       cpu["base_exact"])
        rows["base_exact"].append(r)
        r, batch = _rate(args.n, lambda: simulate_batch(delta=delta, initial_states=states),
                         cpu["batch_exact"])
        rows["batch_exact"].append(r)
        r, _ = _rate(len(idx_s), lambda: [sampled_segments(scalar, *states[i], h=H, steps=steps,
                                                           **CAREFUL) for i in idx_s])
        rows["base_sampled_segment"].append(r)
        r, _ = _rate(len(idx_s), lambda: [sampled_run(scalar, *states[i], h=H, steps=steps)
                                          for i in idx_s])
        rows["base_sampled_interval"].append(r)
        r, sbatch = _rate(args.n, lambda: simulate_batch(
            delta=delta, initial_states=states, mode="sampled", max_time=T_MAX))
        rows["batch_sampled"].append(r)
    ratios_exact = [b / a for a, b in zip(rows["base_exact"], rows["batch_exact"], strict=True)]
    # the same ratio by process CPU time: on a loaded machine the wall clock also counts the
    # time other jobs held the core, unevenly between the baseline and the batch
    ratios_cpu = [b / a for a, b in zip(cpu["base_exact"], cpu["batch_exact"], strict=True)]
    faster = [max(a, b) for a, b in zip(rows["base_sampled_segment"],
                                       rows["base_sampled_interval"], strict=True)]
    ratios_sampled = [b / a for a, b in zip(faster, rows["batch_sampled"], strict=True)]
    ratios_segment = [b / a for a, b in zip(rows["base_sampled_segment"],
                                            rows["batch_sampled"], strict=True)]
    # agreement on the exact subsample: converged flags, switches, times
    ref_t = np.array([x[0] for x in ref])
    ref_s = np.array([x[1] for x in ref])
    both = np.isfinite(ref_t) & np.isfinite(batch.time[idx_e])
    result = {
        "n": args.n, "repeats": args.repeats,
        "baseline": "solve_ivp RK45 rtol=1e-8 atol=1e-10, one call per mode segment; "
                    f"measured on {len(idx_e)} (exact) and {len(idx_s)} (sampled) states of "
                    "the N, rate scaled to N",
        "rates_traj_per_s": {k: [round(x, 3) for x in v] for k, v in rows.items()},
        "exact_ratio_median": statistics.median(ratios_exact),
        "exact_ratios": ratios_exact,
        "exact_ratio_cpu_median": statistics.median(ratios_cpu),
        "exact_ratios_cpu": ratios_cpu,
        "sampled_ratio_median": statistics.median(ratios_sampled),
        "sampled_ratio_vs_segment_baseline_median": statistics.median(ratios_segment),
        "exact_converged_fraction": batch.converged_fraction,
        "sampled_converged_fraction": sbatch.converged_fraction,
        "exact_vs_baseline": {
            "converged_mismatch": int(np.count_nonzero(np.isfinite(ref_t)
                                                       != batch.converged[idx_e])),
            "switch_mismatch": int(np.count_nonzero(ref_s != batch.switches[idx_e])),
            "max_abs_time_difference": float(np.max(np.abs(ref_t[both]
                                                           - batch.time[idx_e][both]),
                                                    initial=0.0))},
        "targets": {"exact": 5000, "sampled": 150},
    }
    print(f"N = {args.n}, {args.repeats} interleaved repeats (median ratio)")
    print(f"exact:   batch {statistics.median(rows['batch_exact']):10.0f} traj/s, careful "
          f"baseline {statistics.median(rows['base_exact']):8.1f} traj/s, ratio "
          f"{result['exact_ratio_median']:7.0f}x (target 5000x; per repeat "
          f"{', '.join(f'{r:.0f}x' for r in ratios_exact)})")
    print(f"exact by CPU time: ratio {result['exact_ratio_cpu_median']:7.0f}x (per repeat "
          f"{', '.join(f'{r:.0f}x' for r in ratios_cpu)})")
    print(f"sampled: batch {statistics.median(rows['batch_sampled']):10.0f} traj/s, baseline "
          f"per segment {statistics.median(rows['base_sampled_segment']):6.3f} / per interval "
          f"{statistics.median(rows['base_sampled_interval']):6.3f} traj/s, ratio vs the faster "
          f"{result['sampled_ratio_median']:7.0f}x (target 150x; vs per segment "
          f"{result['sampled_ratio_vs_segment_baseline_median']:.0f}x)")
    print(f"exact vs baseline on {len(idx_e)} states: {result['exact_vs_baseline']}")
    return result


if __name__ == "__main__":
    main()
