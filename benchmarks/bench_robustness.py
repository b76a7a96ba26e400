"""Benchmark of ``friwalk-verify robustness 'pi/2*tanh(l)'``: the whole study (issue 20).

Target: the default study (certificate, six margins with their observed failures, the curves)
in at most 20 s on 2 cores (64 s before issue 20, 28 certificates).  The machine is shared, so
the figures are given three ways: wall time, CPU time of this process (the study runs in one
process: on an idle machine wall ~ CPU), and the ratio to a baseline measured in the same run,
one nominal band certificate (50 Hz, 0.5 m/s, no disturbance), which load slows alike.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any


def _timed(fn: Any) -> tuple[float, float, Any]:
    w0, c0 = time.perf_counter(), time.process_time()
    value = fn()
    return time.perf_counter() - w0, time.process_time() - c0, value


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
    load = os.getloadavg()[0]
    results = {
        "baseline_one_certificate_wall_s": base_wall, "baseline_one_certificate_cpu_s": base_cpu,
        "robustness_wall_s": wall, "robustness_cpu_s": cpu,
        "robustness_vs_baseline_cpu": cpu / base_cpu, "certificates": rep.certificates,
        "load_average_1min": load,
        "targets_met": {"robustness_cpu_under_20s": cpu <= 20.0},
    }
    print(f"{'measurement':44s} {'wall s':>8s} {'cpu s':>8s} {'x baseline':>11s}")
    print(f"{'one nominal band certificate (baseline)':44s} {base_wall:8.2f} {base_cpu:8.2f} "
          f"{1.0:11.1f}")
    print(f"{'robustness pi/2*tanh(l), defaults':44s} {wall:8.2f} {cpu:8.2f} "
          f"{cpu / base_cpu:11.1f}")
    print(f"{rep.certificates} certificates; load average {load:.1f} on {os.cpu_count()} cores")
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
