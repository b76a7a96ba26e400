"""``friwalk-verify check EXPR``: verify an approach function δ(l̃) and report.

Exit status: 0 verified, 1 refuted (or infeasible under ``--require-feasible``), 2 input error,
3 inconclusive.
"""

from __future__ import annotations

import argparse
import sys

DEFAULT_TIMEOUT = 120.0  # seconds
#: The library's messages name its parameters; the text output names this command's flags.
FLAGS = {"timeout=": "--timeout", "closed_loop_timeout=": "--closed-loop-timeout"}


def flags_for_parameters(text: str) -> str:
    """``text`` with each parameter of :data:`FLAGS` (``timeout=``) named by its flag.

    Examples
    --------
    >>> flags_for_parameters("ran out (raise timeout= to decide it; closed_loop_timeout= too)")
    'ran out (raise --timeout to decide it; --closed-loop-timeout too)'
    >>> flags_for_parameters("try more effort (effort=10000)")
    'try more effort (--effort 10000)'
    """
    import re

    text = re.sub(r"(?<![\w-])effort=(\d+)", r"--effort \1", text)  # effort=N: --effort N
    for parameter, flag in FLAGS.items():
        text = re.sub(rf"(?<![\w-]){re.escape(parameter)}", flag, text)
    return text


HELP = "verify an approach function delta(l~): theorem hypotheses, feasibility, Lyapunov"


def _epilog() -> str:
    import textwrap

    from friwalk_verify.model.expression import FUNCTIONS

    names = "\n            ".join(textwrap.wrap(", ".join(FUNCTIONS), 78))
    return f"""\
EXPR grammar (an allow-list; nothing is passed to eval or sympify):
  variable  l  (the normalised distance l~ = l/R, left of the path > 0)
  constants pi, E, decimal numbers (2, 0.9, 1e-3)
  operators + - * / ** and parentheses; powers are ** (not ^), exponents constant
  functions {names}
            (Min and Max take 2 to 16 arguments)
  e.g. 'pi/2*tanh(l)', '2*atan(l)', 'l/sqrt(1 + l**2)', 'pi/2*(2/(1 + exp(-2*l)) - 1)'
  An EXPR starting with '-' is a value, not an option:  friwalk-verify check '-pi/2*tanh(l)'

simulation evidence (sampled, never a proof): --sample initial states drawn with
  numpy.random.default_rng(--seed), uniform on l~ in [max(LO, -5), min(HI, 5)] (the domain
  itself when that is empty) x theta~ in [-pi, pi], simulated with simulate_batch(mode='exact')
  on a straight path.

exit status: 0 verified, 1 refuted (or infeasible under --require-feasible),
  2 input error, 3 inconclusive."""


EPILOG = _epilog()


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``check``."""
    parser.add_argument(
        "expression", metavar="EXPR",
        help="delta as an expression in l (= l~), e.g. 'pi/2*tanh(l)'; grammar below"
    )
    parser.add_argument(
        "--domain",
        nargs=2,
        type=float,
        metavar=("LO", "HI"),
        default=(-10.0, 10.0),
        help="interval of l~ = l/R on which every claim is made (default: -10 10)",
    )
    parser.add_argument(
        "--curvature",
        type=float,
        metavar="K",
        default=None,
        help="bound K on the path curvature |c| in 1/m; adds the worst case of the path term "
        "of u_eq over |c| <= K (default: none, a straight path)",
    )
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object instead of the table (default: off)")
    parser.add_argument("--report", metavar="DIR", default=None,
                        help="also write check.md, check.json and three figures into DIR "
                        "(default: none)")
    parser.add_argument("--format", choices=("png", "pdf", "svg"), default=None,
                        help="file format of the --report figures (default: png)")
    parser.add_argument(
        "--require-feasible", action="store_true",
        help="exit 1 unless the manifold is feasible (default: feasibility is reported only)"
    )
    parser.add_argument("--no-simulation", action="store_true",
                        help="skip the simulation evidence (default: simulate)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the simulation sample (default: 0)")
    parser.add_argument(
        "--sample", type=int, default=200,
        help="number of simulated initial states, 1 to 100000 (default: 200)"
    )
    parser.add_argument(
        "--closed-loop-timeout", type=float, default=60.0, metavar="S",
        help="wall-clock backstop in seconds for the box cover of the closed-loop certificate "
        "(used when the one-revolution lemma does not apply); the cover normally stops first on "
        "its work budget (--effort), the same on every machine, and the result says when the "
        "backstop fired instead (default: 60)"
    )
    parser.add_argument(
        "--effort", type=int, default=None, metavar="N",
        help="work budget of the closed-loop certificate's box cover, in arc enclosures, 1 to "
        "200000: the same answer on every machine, and more effort decides no fewer start "
        "boxes; an inconclusive answer says what effort to try (default: 2500)",
    )
    parser.add_argument(
        "--timeout", type=float, default=DEFAULT_TIMEOUT, metavar="S",
        help=f"time budget in seconds (default {DEFAULT_TIMEOUT:g}); obligations not decided "
        "by then are inconclusive (exit 3)",
    )


def run(args: argparse.Namespace) -> int:
    """Run ``check``; returns the exit status."""
    from friwalk_verify._atomic import check_directory_target
    from friwalk_verify.check.text_report import render_text
    from friwalk_verify.check.verify import verify
    from friwalk_verify.commands._output import progress_bar
    from friwalk_verify.outcomes import EXIT_REFUTED, Verdict

    if args.report:  # checked before the work, not after minutes of it
        check_directory_target("--report", args.report)
    elif args.format:
        from friwalk_verify.errors import InvalidArgument

        raise InvalidArgument("--format", args.format, "--report DIR as well (the figures' "
                              "format)")
    bar = None if args.json else progress_bar("closed-loop certificate")
    report = verify(
        args.expression,
        domain=tuple(args.domain),
        curvature=args.curvature,
        simulation=not args.no_simulation,
        seed=args.seed,
        sample=args.sample,
        closed_loop_timeout=args.closed_loop_timeout,
        effort=args.effort,
        progress=bar.update if bar is not None else None,
        timeout=args.timeout,
    )
    if bar is not None:
        bar.close()
    data = report.to_dict()
    if args.report:
        from pathlib import Path

        from friwalk_verify.check.plot import write_report

        write_report(report, Path(args.report), format=args.format or "png")
    if args.json:
        sys.stdout.write(report.to_json() + "\n")
    else:
        sys.stdout.write(flags_for_parameters(render_text(data)) + "\n")
        if args.report:
            sys.stdout.write(f"report written to {args.report}\n")
    code = Verdict(report.verdict).exit_code  # 0 verified, 1 refuted, 3 inconclusive
    if code != EXIT_REFUTED and args.require_feasible and not report.feasible:
        return EXIT_REFUTED
    return code
