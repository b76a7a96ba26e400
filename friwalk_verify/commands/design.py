"""``friwalk-verify design [FAMILY]``: the best certified member of a δ family for a walker.

::

    friwalk-verify design tanh --delay 0.05 --band-limit 0.02 [--report DIR] [--json]
    friwalk-verify design 'a*atan(b*l)' --param a=0.6:1 --param b=0.5:2

Exit status: 0 a member satisfies the requirements, 1 none does (the closest member and what it
misses are printed), 2 input error (one line).
"""

from __future__ import annotations

import argparse
import sys

from friwalk_verify.commands._arguments import add_band_settings, add_cluster

HELP = ("the best member of a delta family whose closed loop and band are certified for the "
        "walker's requirements")

EPILOG = """\
families: tanh (a*tanh(b*l)), atan (a*atan(b*l)), saturation (Max(-a, Min(a, b*l))), or an
  expression in l with one or two parameters given by --param NAME=LO:HI (constant
  expressions, e.g. --param a=1:pi/2); --param also narrows a built-in family's ranges.
exit status: 0 a member satisfies the requirements, 1 no member does (closest printed),
  2 input error."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``design``."""
    parser.add_argument("family", nargs="?", default="tanh", metavar="FAMILY",
                        help="tanh, atan, saturation, or an expression in l and named "
                        "parameters (default tanh)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=LO:HI",
                        help="a parameter's range (repeatable; required for an expression)")
    parser.add_argument("--radius", type=float, default=0.3, metavar="M",
                        help="turning radius R in m (default 0.3)")
    add_band_settings(parser)
    parser.add_argument("--domain", type=float, nargs=2, default=(-10.0, 10.0),
                        metavar=("LO", "HI"), help="starts l~ in [LO, HI] (normalised), every "
                        "heading (default -10 10)")
    parser.add_argument("--objective", choices=("ball_time", "band"), default="ball_time",
                        help="minimise the certified time to the ball (default) or the band")
    parser.add_argument("--grid", type=int, nargs="+", default=None, metavar="N",
                        help="grid points per parameter (default 3 4)")
    parser.add_argument("--reference", default="pi/2*tanh(l)", metavar="EXPR",
                        help="a delta certified the same way, for comparison "
                        "(default pi/2*tanh(l); 'none' for none)")
    parser.add_argument("--effort", type=int, default=None, metavar="N",
                        help="work budget of the closed-loop certificate's box cover per "
                        "member, in arc enclosures as for check --effort, 0 to 100000 (0: "
                        "the one-revolution lemma only; default 100)")
    parser.add_argument("--all-bands", action="store_true",
                        help="certify the band of every proved member (default: only of those "
                        "that could be chosen)")
    where = add_cluster(parser)
    where.add_argument("--in-process", action="store_true",
                       help="no cluster: certify here, one member after the other (small "
                       "searches; default: a local cluster)")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object (default: the text summary)")
    parser.add_argument("--report", metavar="DIR", default=None,
                        help="write design.json, design.md, design.png and friwalk.toml to DIR "
                        "(default: none)")


def parse_param(text: str) -> tuple[str, tuple[str, str]]:
    """``"a=1:pi/2"`` -> ``("a", ("1", "pi/2"))`` (the ends are read later by the parser)."""
    from friwalk_verify.errors import InvalidArgument

    name, eq, rest = text.partition("=")
    lo, colon, hi = rest.partition(":")
    if not eq or not colon or not name.strip() or not lo.strip() or not hi.strip():
        raise InvalidArgument("--param", text, "NAME=LO:HI, e.g. a=1:pi/2")
    return name.strip(), (lo.strip(), hi.strip())


def run(args: argparse.Namespace) -> int:
    """Run :func:`friwalk_verify.design.run.design` and print its result."""
    from friwalk_verify.design.requirements import DesignRequirements
    from friwalk_verify.design.run import DEFAULT_EFFORT, design
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.outcomes import EXIT_OK, EXIT_REFUTED

    if args.report:
        from friwalk_verify._atomic import check_directory_target

        check_directory_target("--report", args.report)
    params: dict[str, tuple[str, str]] = {}
    for text in args.param:
        name, rng = parse_param(text)
        if name in params:
            raise InvalidArgument("--param", text, f"one range per parameter ({name} twice)")
        params[name] = rng
    req = DesignRequirements(turning_radius=args.radius, speed=tuple(args.speed_range),
                             rate=args.rate, delay=args.delay, noise_l=args.noise_l,
                             noise_theta=args.noise_theta, curvature=args.curvature,
                             band_limit=args.band_limit, domain=tuple(args.domain))
    grid = tuple(args.grid) if args.grid else None
    result = design(args.family, req, parameters=params or None, objective=args.objective,
                    grid=grid,
                    reference=None if args.reference.strip() == "none" else args.reference,
                    effort=(DEFAULT_EFFORT if args.effort is None
                                       else args.effort),
                    all_bands=args.all_bands, scheduler=args.scheduler, workers=args.workers,
                    in_process=args.in_process)
    if args.report:
        from friwalk_verify.design.plot import write_design_report

        write_design_report(result, args.report)
    if args.json:
        print(result.to_json(), end="")
    else:
        print(result.to_markdown())
        print(result.toml_fragment(), end="")
    if result.best is None:
        print(f"friwalk-verify design: {result.note()}", file=sys.stderr)
        return EXIT_REFUTED
    return EXIT_OK
