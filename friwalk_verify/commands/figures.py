"""``friwalk-verify figures``: regenerate the paper's figures as PNG and PDF (issue 6)."""

from __future__ import annotations

import argparse

HELP = "regenerate the paper's figures (PNG and PDF, byte-identical on re-run)"


def _epilog() -> str:
    import textwrap

    from friwalk_verify.figures import EXTRA_FIGURES, FIGURES

    names = ("figure names: " + ", ".join(FIGURES) + " (the paper's); "
             + ", ".join(EXTRA_FIGURES) + " (not in the paper)")
    return ("\n".join(textwrap.wrap(names, 90, subsequent_indent="  "))
            + "\nexit status: 0 written, 2 input error.")


EPILOG = _epilog()


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``--out DIR`` and an optional list of figure names."""
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="output directory (default: figures, only when run from the "
                        "friwalk-verify checkout itself; elsewhere give DIR explicitly)")
    parser.add_argument("names", nargs="*", metavar="NAME",
                        help="figures to draw (default: all; names below), e.g. rf Boundaries")


def run(args: argparse.Namespace) -> int:
    """Write the figures; returns the exit status (0)."""
    from friwalk_verify.commands._output import output_directory
    from friwalk_verify.figures import make_figures

    out = output_directory("--out", args.out, "figures")  # before the work, not after it
    written = make_figures(out, args.names or None)
    for name, (png, pdf) in written.items():
        print(f"{name}: {png} {pdf}")
    return 0
