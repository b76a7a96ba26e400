"""``friwalk-verify brakes``: how much brake the kinematic abstraction needs (issue 6)."""

from __future__ import annotations

import argparse
import json

HELP = "measure when the brakes make the walker turn at radius R (dynamic-model study)"


EPILOG = "exit status: 0 the study ran (its findings are in the tables), 2 input error."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the study."""
    parser.add_argument("--json", action="store_true",
                        help="print the study as JSON (default: Markdown tables)")
    parser.add_argument("--tolerance", type=float, default=0.01,
                        help="relative turning-radius tolerance |rho/R - 1| (default 0.01)")
    parser.add_argument("--max-lock-time", type=float, default=0.2,
                        help="longest accepted time to lock, s (default 0.2)")
    parser.add_argument("--b-max", type=float, nargs="+", default=[0.3, 1.0, 3.0, 10.0, 30.0],
                        metavar="B", help="grid of b_max values, N·m·s/rad (default 0.3 1 3 10 30)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the noisy push (default 0)")
    parser.add_argument("--no-closed-loop", action="store_true",
                        help="skip the closed-loop tracking comparison (faster; default: run it)")
    parser.add_argument("--bisection-steps", type=int, default=12, metavar="K",
                        help="halvings of the b_max bracket in the simulated search (default 12)")


def run(args: argparse.Namespace) -> int:
    """Run :func:`friwalk_verify.brakes.abstraction_study` and print it."""
    from friwalk_verify.brakes import abstraction_study

    study = abstraction_study(
        brake_frictions=tuple(args.b_max),
        tolerance=args.tolerance,
        max_lock_time=args.max_lock_time,
        seed=args.seed,
        bisection_steps=args.bisection_steps,
        closed_loop=not args.no_closed_loop,
    )
    if args.json:
        print(json.dumps(study.to_dict(), indent=2, sort_keys=True))
    else:
        print(study.to_markdown(), end="")
    return 0
