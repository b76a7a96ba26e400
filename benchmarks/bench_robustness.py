"""Benchmark of ``friwalk-verify robustness 'pi/2*tanh(l)'``: the whole study (issue 20).

Target: the default study (certificate, six margins with their observed failures, the curves)
in at most 20 s on 2 cores (64 s before issue 20, 28 certificates).  The machine is shared, so
the figures are given three ways: wall time, CPU time (this process and its forked workers),
and the ratio to a baseline measured in the same run, one nominal band certificate (50 Hz,
0.5 m/s, no disturbance), which load slows alike.  The study runs once in one process (on an
idle machine wall ~ CPU) and once with 2 forked workers, as the CLI does (``--workers 2``).
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any


def _timed(fn: Any) -> tuple[float, float, Any]:
    """Wall and CPU seconds of ``fn()``: this process and its (forked, waited-for) children."""
    w0, t0 = time.perf_counter(), os.times()
    value = fn()
    t1 = os.times()
    cpu = (t1.user + t1.system + t1.children_user + t1.children_system
           - t0.user - t0.system - t0.children_user - t0.children_system)
    return time.perf_counter() - w0, cpu, value


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Run the benchmark, print a table and return the figures."""
    from friwalk_verify.certify.band.search import certify_band
    from friwalk_verify.certify.band.step_map import BandSettings
    from friwalk_verify.check.robustness import robustness
    from friwalk_verify.model.approach_function import ApproachFunction

    paper = ApproachFunction.parse("pi/2*tanh(l)")
    certify_band(paper, BandSettings())  # warm the caches (delta enclosure), as the CLI would
    base_wall, base_cpu, _ = _timed(lambda: certify_band(paper, BandSettings(rate=49.0)))
    wall, cpu, rep = _timed(lambda: robustness(paper))
    wall2, cpu2, rep2 = _timed(lambda: robustness(paper, workers=2))
    load = os.getloadavg()[0]
    same = {**rep.to_dict(), "elapsed_s": 0} == {**rep2.to_dict(), "elapsed_s": 0}
    results = {
        "baseline_one_certificate_wall_s": base_wall, "baseline_one_certificate_cpu_s": base_cpu,
        "robustness_wall_s": wall, "robustness_cpu_s": cpu,
        "robustness_2_workers_wall_s": wall2, "robustness_2_workers_cpu_s": cpu2,
        "robustness_vs_baseline_cpu": cpu / base_cpu, "certificates": rep.certificates,
        "same_report_with_2_workers": same, "load_average_1min": load,
        "targets_met": {"robustness_cpu_under_20s": cpu <= 20.0},
    }
    print(f"{'measurement':44s} {'wall s':>8s} {'cpu s':>8s} {'x baseline':>11s}")
    print(f"{'one nominal band certificate (baseline)':44s} {base_wall:8.2f} {base_cpu:8.2f} "
          f"{1.0:11.1f}")
    print(f"{'robustness pi/2*tanh(l), one process':44s} {wall:8.2f} {cpu:8.2f} "
          f"{cpu / base_cpu:11.1f}")
    print(f"{'robustness pi/2*tanh(l), 2 workers (CLI)':44s} {wall2:8.2f} {cpu2:8.2f} "
          f"{cpu2 / base_cpu:11.1f}")
    print(f"{rep.certificates} certificates; same report with 2 workers: {same}; load average "
          f"{load:.1f} on {os.cpu_count()} cores")
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
