"""Benchmark of ``friwalk-verify check``: certified feasibility and the whole check.

Targets (issue 3): certified feasibility of ``pi/2 tanh(l)`` on [-30, 30] in under 2 s, the whole
``check`` with the default simulation sample in under 60 s.  The baseline, measured in the same
run, is dense sampling of the turn demand at 10^6 points with numpy: it gives an estimate, never
a certificate, so the ratio is the price of the certificate.
"""

from __future__ import annotations

import sys
import time
from typing import Any


def _best_of(fn: Any, repeat: int) -> tuple[float, Any]:
    best, value = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Run the benchmark, print a table and return the figures."""
    import numpy as np
    import sympy

    from friwalk_verify.certify.theorem.feasibility import certify_feasibility
    from friwalk_verify.check.verify import verify
    from friwalk_verify.derivations.feasibility import turn_demand_expression
    from friwalk_verify.model.symbols import l_symbol

    l = l_symbol()
    delta = sympy.pi / 2 * sympy.tanh(l)
    u = sympy.lambdify(l, turn_demand_expression(delta), "numpy")

    def sampled() -> float:
        xs = np.linspace(-30.0, 30.0, 1_000_000)
        return float(np.max(np.abs(u(xs))))

    t_base, sampled_max = _best_of(sampled, 3)
    t_cert, cert = _best_of(lambda: certify_feasibility(delta, (-30.0, 30.0)), 3)
    t_check, report = _best_of(lambda: verify("pi/2*tanh(l)"), 1)
    results = {
        "baseline_dense_sampling_1e6_s": t_base,
        "sampled_max": sampled_max,
        "certified_feasibility_s": t_cert,
        "certified_bound": cert.bound,
        "certified_vs_sampling_ratio": t_cert / t_base,
        "whole_check_s": t_check,
        "whole_check_vs_sampling_ratio": t_check / t_base,
        "verdict": report.verdict,
        "simulation_status": (None if report.simulation is None
                              else report.simulation.status.value),
        "stages_s": dict(report.elapsed),
        "targets_met": {"feasibility_under_2s": t_cert < 2.0, "check_under_60s": t_check < 60.0},
    }
    print(f"{'measurement':42s} {'seconds':>10s} {'x baseline':>11s}")
    print(f"{'dense sampling, 1e6 points (baseline)':42s} {t_base:10.4f} {1.0:11.1f}")
    print(f"{'certified feasibility, [-30, 30]':42s} {t_cert:10.4f} {t_cert / t_base:11.1f}")
    print(f"{'whole check (default simulation)':42s} {t_check:10.4f} {t_check / t_base:11.1f}")
    print(f"certified bound {cert.bound:.12g} >= sampled max {sampled_max:.12g}")
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
