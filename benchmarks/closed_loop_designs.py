"""The closed-loop certificate on designs with infeasible stretches, against simulation (issue 18).

For each design: the certified feasibility on the reach region (where ``|u_eq| > 1``), the
verdict of :func:`~friwalk_verify.certify.closed_loop.certificate.certify_closed_loop` at the
default effort, its CPU and wall time (the load average is printed: the machine is shared), how
it was decided (the lemma, the transition graph, or which refutation), and whether a simulation
of a 7 x 7 grid of starts on the domain agrees.  Two simulations, both sampled evidence:
the independent ``solve_ivp`` integrator :mod:`benchmarks.filippov_reference` (the judge) and the
package's exact engine (``simulate_batch(mode="exact")``, shown for comparison).

Agreement: ``PROVED`` and every start converges; ``REFUTED`` and the counterexample replays
(:func:`benchmarks.filippov_reference.replay`); ``INCONCLUSIVE`` agrees with nothing (``-``).

Run ``python -m benchmarks.closed_loop_designs [--domain L] [--effort N] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from typing import Any

DESIGNS = (
    "pi/2*tanh(2*l)",
    "pi/2*tanh(1.25*l)",
    "pi/2*tanh(3*l)",
    "2*tanh(2*l)",
    "1.5*tanh(4*l)",
    "2.8*tanh(3*l)",
    "2.5*tanh(5*l)",
    "2*atan(3*l)",
    "1.2*atan(5*l)",
    "1.8*atan(2*l)",
    "Max(Min(3*l, 1.4), -1.4)",
    "Max(Min(2*l, 1), -1)",
    "Max(Min(5*l, 1.2), -1.2)",
    "Max(Min(4*l, pi/2), -pi/2)",
    "pi/2*tanh(l)+0.1",
    "pi/2*tanh(2*l)+0.1",
    "pi/2*tanh(2*l)-0.2*tanh(l)",
    "pi/2*tanh(2*l)+0.3*tanh(l)",
    "2*atan(3*l)+0.1*tanh(l)",
    "1.5*atan(4*l)-0.15",
    "Max(Min(3*l, 1.4), -1.4)+0.05",
    "-pi/2*tanh(2*l)",
    "3*tanh(2*l)",
)


def _grid(domain: tuple[float, float], n: int = 7) -> list[tuple[float, float]]:
    import numpy as np

    ls = np.linspace(domain[0], domain[1], n)
    ths = -math.pi + 2 * math.pi * np.arange(n) / n
    return [(float(a), float(b)) for a in ls for b in ths]


def _how(cert: Any) -> str:
    if cert.counterexample:
        kind = cert.counterexample["kind"]
        stability = cert.counterexample.get("stability")
        return f"{kind} ({stability})" if stability else kind
    if cert.status.value == "proved":
        return cert.detail.split(":")[0]
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(cert.reasons.items()))
    return ("backstop; " if cert.backstop else "") + (reasons or cert.detail[:40])


def measure(text: str, domain: tuple[float, float], effort: int | None) -> dict[str, Any]:
    """One row of the table."""
    import numpy as np

    from benchmarks.filippov_reference import ScalarLaw, replay, run
    from friwalk_verify import simulate_batch
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop, reach_region
    from friwalk_verify.certify.theorem.feasibility import certify_feasibility
    from friwalk_verify.model.expression import parse_expression

    expr = parse_expression(text)
    region = reach_region(domain)
    feas = certify_feasibility(expr, region)
    load = os.getloadavg()[0]
    c0, w0 = time.process_time(), time.perf_counter()
    options = {} if effort is None else {"effort": effort}
    cert = certify_closed_loop(expr, domain, **options)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    law = ScalarLaw(text)
    starts = _grid(domain)
    runs = [run(law, *s, max_events=200) for s in starts]
    converged = sum(r.converged for r in runs)
    engine = simulate_batch(delta=text, initial_states=np.array(starts), mode="exact",
                            max_time=200.0, max_events=200)
    status = cert.status.value
    if status == "proved":
        agrees = "yes" if converged == len(starts) else "NO"
    elif status == "refuted":
        why = replay(law, cert.counterexample, cert.region)
        agrees = "yes" if why is None else f"NO: {why}"
    else:
        agrees = "-"
    return {
        "design": text,
        "infeasible": [list(iv) for iv in feas.infeasible_intervals],
        "feasibility": feas.outcome.status.value,
        "verdict": status,
        "how": _how(cert),
        "evaluations": cert.evaluations,
        "effort": cert.effort,
        "backstop": cert.backstop,
        "cpu_s": cpu,
        "wall_s": wall,
        "load_1min": load,
        "grid_converged": converged,
        "grid_size": len(starts),
        "engine_converged": int(np.sum(engine.converged)),
        "agrees": agrees,
    }


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Print the table (Markdown) and return its rows and the summary."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.closed_loop_designs")
    parser.add_argument("--domain", type=float, default=10.0, help="domain [-L, L] (10)")
    parser.add_argument("--effort", type=int, default=None, help="work budget (the default)")
    parser.add_argument("--json", default=None, help="also write the rows to this file")
    parser.add_argument("designs", nargs="*", help="designs (default: the built-in list)")
    args = parser.parse_args(argv)
    domain = (-args.domain, args.domain)
    print(f"domain [{domain[0]:g}, {domain[1]:g}] x [-pi, pi), {os.cpu_count()} cores, load "
          f"{os.getloadavg()[0]:.1f} at the start", flush=True)
    print("| design | infeasible on R (count) | verdict | how | enclosures | CPU s | wall s | "
          "load | grid conv. (ref / engine) | agrees |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for text in args.designs or DESIGNS:
        row = measure(text, domain, args.effort)
        rows.append(row)
        print(f"| `{text}` | {len(row['infeasible'])} | {row['verdict']} | {row['how']} | "
              f"{row['evaluations']} | {row['cpu_s']:.1f} | {row['wall_s']:.1f} | "
              f"{row['load_1min']:.1f} | {row['grid_converged']} / {row['engine_converged']} of "
              f"{row['grid_size']} | {row['agrees']} |", flush=True)
    stretchy = [r for r in rows if r["infeasible"]]
    converging = [r for r in stretchy if r["grid_converged"] == r["grid_size"]]
    verified = [r for r in converging if r["verdict"] == "proved"]
    summary = {
        "designs_with_infeasible_stretches": len(stretchy),
        "converging_by_simulation": len(converging),
        "verified_of_converging": len(verified),
        "decided": sum(r["verdict"] != "inconclusive" for r in stretchy),
        "disagreements": [r["design"] for r in rows if r["agrees"].startswith("NO")],
    }
    print(f"\n{len(stretchy)} designs with infeasible stretches; {len(converging)} converge from "
          f"every grid start (sampled evidence); {len(verified)} of them verified; "
          f"{summary['decided']} decided; disagreements: {summary['disagreements'] or 'none'}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"rows": rows, "summary": summary}, fh, indent=2)
    return {"rows": rows, "summary": summary}


if __name__ == "__main__":
    main(sys.argv[1:])
    sys.exit(0)
