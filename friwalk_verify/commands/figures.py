"""``friwalk-verify figures``: regenerate the paper's figures as PNG and PDF (issue 6)."""

from __future__ import annotations

import argparse
import sys

HELP = "regenerate the paper's figures (PNG and PDF, byte-identical on re-run)"


def _epilog() -> str:
    from friwalk_verify.figures import EXTRA_FIGURES, FIGURES

    import textwrap

    names = ("figure names: " + ", ".join(FIGURES) + " (the paper's); "
             + ", ".join(EXTRA_FIGURES) + " (not in the paper)")
    return ("\n".join(textwrap.wrap(names, 90, subsequent_indent="  "))
            + "\nexit status: 0 written, 1 some figure pending on a module not built, "
            "2 input error.")


EPILOG = _epilog()


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``--out DIR`` and an optional list of figure names."""
    parser.add_argument("--out", default="figures", metavar="DIR",
                        help="output directory (default: figures)")
    parser.add_argument("names", nargs="*", metavar="NAME",
                        help="figures to draw (default: all; names below), e.g. rf Boundaries")


def run(args: argparse.Namespace) -> int:
    """Write the figures; exit 1 if any is pending on a module not built yet."""
    from friwalk_verify.figures import make_figures, pending_figures

    written = make_figures(args.out, args.names or None, skip_pending=True)
    for name, (png, pdf) in written.items():
        print(f"{name}: {png} {pdf}")
    pending = {k: v for k, v in pending_figures().items() if not args.names or k in args.names}
    for name, module in pending.items():
        print(f"{name}: pending (needs {module})", file=sys.stderr)
    return 1 if pending else 0
