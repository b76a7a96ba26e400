"""The optimal reference: one warm-started OCP solve, and a 200-state comparison.

* **solve**: median wall time of one straight-path OCP solve warm-started from the closed form,
  over seeded states, against the same solve **cold-started** (straight-line guess) on the same
  states in the same run (ratio = cold / warm); target: warm median < 1 s.
* **comparison**: a 200-state comparison (hybrid length for 7 approach angles from the simulator
  if available, closed-form optimum, and the warm-started OCP cross-check of every state),
  against the closed-form-only comparison in the same run (ratio = full / closed form);
  target < 2 min.

Run: ``python -m benchmarks.bench_optimal [--states N] [--solves N]``.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from friwalk_verify.model.sampling import sample_initial_states
from friwalk_verify.optimal.compare import compare_approach
from friwalk_verify.optimal.ocp import solve_approach_ocp
from friwalk_verify.optimal.ocp_check import ocp_cross_check

DELTAS = [math.pi / 6, math.pi / 4, math.pi / 3, 5 * math.pi / 12, math.pi / 2,
          7 * math.pi / 12, 2 * math.pi / 3]


def _solve_times(states: np.ndarray, warm_start: str) -> tuple[np.ndarray, int]:
    times, ok = [], 0
    for l, th in states:
        t0 = time.perf_counter()
        res = solve_approach_ocp(float(l), float(th), warm_start=warm_start)
        times.append(time.perf_counter() - t0)
        ok += res.success
    return np.array(times), ok


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(prog="bench_optimal")
    parser.add_argument("--solves", type=int, default=40, help="states for the solve timing")
    parser.add_argument("--states", type=int, default=200, help="states of the comparison")
    args = parser.parse_args(argv)

    states = sample_initial_states(args.solves, seed=1, domain_l=(0.0, 4.0), design="two_sided")
    t0 = time.perf_counter()
    solve_approach_ocp(1.0, 0.5)  # builds and caches the warm NLP (reported separately)
    solve_approach_ocp(1.0, 0.5, warm_start="cold")
    build = time.perf_counter() - t0
    warm, warm_ok = _solve_times(states, "dubins")
    cold, cold_ok = _solve_times(states, "cold")

    comp_states = sample_initial_states(args.states, seed=0, domain_l=(2.0, 6.0),
                                        design="two_sided")
    t0 = time.perf_counter()
    compare_approach(comp_states, DELTAS, hybrid="closed-form")
    base = time.perf_counter() - t0
    t0 = time.perf_counter()
    full = compare_approach(comp_states, DELTAS, hybrid="auto")
    check = ocp_cross_check(comp_states)
    full_time = time.perf_counter() - t0

    out = {
        "solver_build_seconds": build,
        "warm_median_seconds": float(np.median(warm)),
        "cold_median_seconds": float(np.median(cold)),
        "cold_over_warm": float(np.median(cold) / np.median(warm)),
        "warm_converged": f"{warm_ok}/{len(states)}",
        "cold_converged": f"{cold_ok}/{len(states)}",
        "comparison_states": args.states,
        "comparison_hybrid_source": full.hybrid_source,
        "comparison_seconds": full_time,
        "closed_form_only_seconds": base,
        "full_over_closed_form": full_time / base,
        "ocp_max_relative_error": check.to_dict()["max_relative_error"],
        "targets": {"warm_median_seconds": 1.0, "comparison_seconds": 120.0},
        "meets_targets": bool(np.median(warm) < 1.0 and full_time < 120.0),
    }
    print(f"OCP solve, warm (closed form): median {out['warm_median_seconds'] * 1e3:.1f} ms "
          f"({out['warm_converged']} converged); cold: median "
          f"{out['cold_median_seconds'] * 1e3:.1f} ms ({out['cold_converged']}); "
          f"cold/warm = {out['cold_over_warm']:.2f}; NLP build {build:.2f} s")
    print(f"{args.states}-state comparison ({full.hybrid_source} + OCP cross-check): "
          f"{full_time:.2f} s; closed-form only {base:.3f} s; "
          f"ratio {out['full_over_closed_form']:.1f}; targets met: {out['meets_targets']}")
    return out


if __name__ == "__main__":
    main()
