"""The ``friwalk-verify`` command: a thin dispatcher over the Python API.

Each subcommand lives in :mod:`friwalk_verify.commands` as a module exposing ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``.  A subcommand parses its arguments, calls one
library function and writes its report; heavy imports happen inside ``run``.

Exit status: ``0`` success / verified, ``1`` refuted or a required property failed, ``2`` input
error (argparse's own code too), ``3`` inconclusive.  Input errors print one line, no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from friwalk_verify.errors import InvalidArgument

__all__ = ["main", "COMMANDS", "EXIT_OK", "EXIT_REFUTED", "EXIT_INPUT_ERROR", "EXIT_INCONCLUSIVE"]

EXIT_OK = 0
EXIT_REFUTED = 1
EXIT_INPUT_ERROR = 2
EXIT_INCONCLUSIVE = 3

#: Subcommand name -> module under ``friwalk_verify.commands``.
COMMANDS: dict[str, str] = {
    "derive": "derive",
    "check": "check",
    "simulate": "simulate",
    "optimal": "optimal",
    "compare": "compare",
    "synthesize": "synthesize",
    "figures": "figures",
    "brakes": "brakes",
    "ci": "ci",
    "sweep": "sweep",
}


def _available() -> dict[str, object]:
    modules: dict[str, object] = {}
    for name, module in COMMANDS.items():
        try:
            modules[name] = importlib.import_module(f"friwalk_verify.commands.{module}")
        except ModuleNotFoundError as exc:  # a subcommand not built yet is simply absent
            if exc.name != f"friwalk_verify.commands.{module}":
                raise
    return modules


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with one subparser per available subcommand."""
    from friwalk_verify import __version__

    parser = argparse.ArgumentParser(
        prog="friwalk-verify",
        description="Machine-checked analysis of the FriWalk bang-bang path follower "
        "(Divan, Fontanelli, Palopoli).",
    )
    parser.add_argument("--version", action="version", version=f"friwalk-verify {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name, module in _available().items():
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)  # type: ignore[attr-defined]
        module.add_arguments(p)  # type: ignore[attr-defined]
        p.set_defaults(_run=module.run)  # type: ignore[attr-defined]
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args))
    except InvalidArgument as exc:
        print(f"friwalk-verify {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_INPUT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
