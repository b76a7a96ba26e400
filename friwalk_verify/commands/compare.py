"""``friwalk-verify compare``: hybrid approach length / optimal length vs the approach angle."""

from __future__ import annotations

import argparse
import json

HELP = "hybrid approach length vs the optimum over seeded states, for a set of approach angles"

EPILOG = """\
units are normalised: l~ = l/R, theta~ in rad (uniform in [-pi, pi]), lengths in units of R.
exit status: 0 sampled evidence, 1 refuted (a counterexample is printed), 2 input error."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the comparison."""
    parser.add_argument("--sample", type=int, default=200, metavar="N",
                        help="number of seeded states (default 200)")
    parser.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    parser.add_argument("--delta-values", nargs="+", metavar="DELTA",
                        default=["pi/6", "pi/4", "pi/3", "5*pi/12", "pi/2", "7*pi/12", "2*pi/3"],
                        help="constant approach angles in rad, numbers or expressions such as "
                        "pi/3 (default pi/6 ... 2*pi/3)")
    parser.add_argument("--l-range", type=float, nargs=2, default=(2.0, 6.0), metavar=("LO", "HI"),
                        help="|l~| range of the states (default 2 6; random side)")
    parser.add_argument("--hybrid", choices=("auto", "simulate", "closed-form"), default="auto",
                        help="source of the hybrid length (default auto: the simulator, checked "
                        "against the closed form)")
    parser.add_argument("--json", action="store_true", help="print JSON (default: a table)")
    parser.add_argument("--plot", metavar="DIR",
                        help="write optimal-ratio.png and optimal-paths.png into DIR "
                        "(default: none)")
    parser.add_argument("--example", type=float, nargs=2, default=(3.0, 0.8),
                        metavar=("L", "THETA"),
                        help="state of optimal-paths.png (default 3 0.8)")


def _angle(text: str) -> float:
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.model.expression import parse_expression

    expr = parse_expression(text)
    if expr.free_symbols:
        raise InvalidArgument("--delta-values", text, "a constant angle in rad, e.g. pi/3")
    return float(expr)


def run(args: argparse.Namespace) -> int:
    """Compare, print the table (or JSON), optionally plot; exit 1 if a check is refuted."""
    from friwalk_verify._atomic import check_directory_target
    from friwalk_verify._format import human_mapping
    from friwalk_verify.model.sampling import sample_initial_states
    from friwalk_verify.optimal.compare import compare_approach
    from friwalk_verify.outcomes import EXIT_OK, EXIT_REFUTED

    if args.plot:  # checked before the work, not after it
        check_directory_target("--plot", args.plot)
    deltas = [_angle(t) for t in args.delta_values]
    states = sample_initial_states(args.sample, seed=args.seed,
                                   domain_l=tuple(args.l_range), design="two_sided")
    result = compare_approach(states, deltas, hybrid=args.hybrid, seed=args.seed)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2, sort_keys=True))
    else:
        print(result.table())
        print()
        for name in ("balluchi", "routes"):
            o = getattr(result, name)
            print(f"{name}: {o.status.value}: {o.detail}")
            if o.counterexample:
                print(f"  counterexample: {human_mapping(o.counterexample)}")
    if args.plot:
        from friwalk_verify.optimal.compare import example_paths
        from friwalk_verify.optimal.plot import write_comparison_figures

        l0, th0 = args.example
        write_comparison_figures(result, example_paths(l0, th0, deltas), args.plot,
                                 example=(l0, th0))
    refuted = any(getattr(result, n).status.value == "refuted" for n in ("balluchi", "routes"))
    return EXIT_REFUTED if refuted else EXIT_OK
