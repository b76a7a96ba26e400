"""``friwalk-verify robustness EXPR``: certified band of the sampled controller and its margins.

Exit status: 0 band proved at the given settings, 2 input error, 3 inconclusive.
"""

from __future__ import annotations

import argparse

from friwalk_verify.commands._arguments import add_band_settings

HELP = ("certified band of the sampled controller under delay, noise, speed and curvature, "
        "its certified margins and the observed failure beside each")


EPILOG = """\
exit status: 0 band proved at the given settings, 2 input error, 3 inconclusive (the band is
  not certified at these settings)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``robustness``."""
    parser.add_argument("expression", metavar="EXPR",
                        help="delta as an expression in l (= l~), e.g. 'pi/2*tanh(l)' (required; "
                        "grammar: friwalk-verify check --help)")
    add_band_settings(parser)
    parser.add_argument("--margins", default="delay,noise_l,noise_theta,rate,speed,curvature",
                        help="margins to search, comma separated, or 'none'; speed is the top "
                        "of the speed range (default delay,noise_l,noise_theta,rate,speed,"
                        "curvature)")
    parser.add_argument("--no-observed", action="store_true",
                        help="skip the observed failure (adversarial simulation) beside each "
                        "margin (default: search it)")
    parser.add_argument("--bisection-steps", type=int, default=3, metavar="K",
                        help="halvings of each margin bracket (default 3)")
    parser.add_argument("--no-curves", action="store_true",
                        help="skip the band-vs-rate and band-vs-delay points "
                        "(default: compute them)")
    parser.add_argument("--workers", type=int, default=2, metavar="N",
                        help="processes for the margins and curves; the output does not depend "
                        "on it (default 2)")
    parser.add_argument("--sample", type=int, default=200,
                        help="simulated starts per setting (default 200)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the simulations (default 0)")
    parser.add_argument("--json", action="store_true", help="print one JSON object (default: text)")
    parser.add_argument("--report", metavar="DIR", default=None,
                        help="write robustness.json, robustness.md and the figure to DIR "
                        "(default: none)")


def run(args: argparse.Namespace) -> int:
    """Run :func:`friwalk_verify.check.robustness.robustness` and print it."""
    from friwalk_verify.certify.band.step_map import BandSettings
    from friwalk_verify.check.robustness import robustness
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.outcomes import EXIT_INCONCLUSIVE, EXIT_OK

    if args.report:  # checked before the work, not after it
        from friwalk_verify._atomic import check_directory_target

        check_directory_target("--report", args.report)
    settings = BandSettings(rate=args.rate, speed=tuple(args.speed_range), delay=args.delay,
                            noise_l=args.noise_l, noise_theta=args.noise_theta,
                            curvature=args.curvature)
    names = () if args.margins.strip() == "none" else tuple(
        m.strip() for m in args.margins.split(","))
    if "" in names or len(set(names)) < len(names):  # '', 'delay,', 'delay,delay'
        raise InvalidArgument("--margins", args.margins, "distinct margin names, comma "
                              "separated, or 'none'")
    if args.seed < 0:
        raise InvalidArgument("seed", args.seed, "a non-negative integer")
    report = robustness(args.expression, settings, band_limit=args.band_limit, margins=names,
                        bisection_steps=args.bisection_steps, curves=not args.no_curves,
                        sample=args.sample, seed=args.seed, observed=not args.no_observed,
                        workers=args.workers)
    if args.report:
        from friwalk_verify.check.robustness_plot import write_robustness_report

        write_robustness_report(report, args.report)
    print(report.to_json() if args.json else report.to_markdown(), end="\n" if args.json else "")
    return EXIT_OK if report.status == "proved" else EXIT_INCONCLUSIVE
