"""``friwalk-verify synthesize``: the fastest feasible delta(l~) by a linear program, verified."""

from __future__ import annotations

import argparse
import json

HELP = "synthesise a feasible, fastest approach function by an LP (cvxpy) and verify it"

EPILOG = """\
exit status: 0 synthesised and certified, 1 the LP (or its export) failed, 2 input error,
  3 synthesised but not certified."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the synthesis."""
    parser.add_argument("--domain", type=float, nargs=2, default=(-5.0, 5.0), metavar=("LO", "HI"),
                        help="interval of l~ on which feasibility is required (default -5 5)")
    parser.add_argument("--margin", type=float, default=0.1,
                        help="feasibility margin: |u_eq| <= 1 - margin (default 0.1)")
    parser.add_argument("--curvature", type=float, default=0.0, metavar="K",
                        help="path curvature bound |c| <= K in 1/m, as for check (default 0)")
    parser.add_argument("--knots", type=int, default=31,
                        help="LP knots on [0, max|l~|] (default 31)")
    parser.add_argument("--no-verify", action="store_true",
                        help="skip the certified check of the result "
                        "(not recommended; default: check)")
    parser.add_argument("--out", metavar="DIR", required=True,
                        help="write delta.txt, synthesis.json and verification.{json,md} here "
                        "(required)")
    parser.add_argument("--json", action="store_true",
                        help="print the synthesis as JSON (default: text)")


def run(args: argparse.Namespace) -> int:
    """Synthesise, verify, write files; exit 0 certified, 1 LP failed, 3 not certified."""
    from friwalk_verify._atomic import check_directory_target, write_directory
    from friwalk_verify.optimal.synthesis import SynthesisSettings, synthesize_delta
    from friwalk_verify.outcomes import EXIT_INCONCLUSIVE, EXIT_OK, EXIT_REFUTED

    out = check_directory_target("--out", args.out)  # before the work, not after it
    result = synthesize_delta(
        domain=tuple(args.domain),
        margin=args.margin,
        curvature=args.curvature,
        settings=SynthesisSettings(knots=args.knots),
        verify=not args.no_verify,
    )
    summary = result.to_dict()
    files = {"synthesis.json": (json.dumps(summary, indent=2, sort_keys=True) + "\n").encode()}
    if result.text is not None:
        files["delta.txt"] = (result.text + "\n").encode()
    if result.report is not None:
        files["verification.json"] = (result.report.to_json() + "\n").encode()
        files["verification.md"] = result.report.to_markdown().encode()
    # one unit, synthesis.json last; a file of an earlier run must not outlive a failure (no
    # stale delta mistaken for this one)
    write_directory(out, files, manifest="synthesis.json",
                    stale=("delta.txt", "verification.json", "verification.md"))
    if args.json:
        print(json.dumps(summary, indent=2, sort_keys=True))
    else:
        print(f"LP status: {result.status}")
        if result.text is not None:
            print(f"delta(l) = {result.text}")
            print(f"objective sum w c: LP {result.objective:.6f}, exported "
                  f"{result.exported_objective:.6f}; sampled max |u_eq| "
                  f"{result.max_sampled_turn_demand:.9f}")
        v = result.verification
        print(f"verification: {v.status.value}: {v.detail}")
        print(f"wrote {out}")
    if result.status != "optimal":
        return EXIT_REFUTED
    return EXIT_OK if result.verification.status.value == "proved" else EXIT_INCONCLUSIVE
