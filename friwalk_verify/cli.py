"""The ``friwalk-verify`` command: a thin dispatcher over the Python API.

Each subcommand lives in :mod:`friwalk_verify.commands` as a module exposing ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``.  A subcommand parses its arguments, calls one
library function and writes its report; heavy imports happen inside ``run``.

Exit status (the codes live in :mod:`friwalk_verify.outcomes`): ``0`` success / verified, ``1``
refuted or a required property failed, ``2`` input error (argparse's own code too), ``3``
inconclusive (also: the time budget ran out), ``70`` internal error (a bug: an unexpected
exception; never ``1``, which means "refuted"), ``130`` interrupted (SIGINT), ``141`` the
reader of stdout went away (a closed pipe, ``| head -1``; nothing more is printed).  Every
failure prints one line on stderr, no traceback (set ``FRIWALK_VERIFY_TRACEBACK=1`` to see the
traceback of an internal error).

Values that look like negative numbers or expressions (``--domain -1e3 1``, ``--domain -inf inf``,
``check '-pi/2*tanh(l)'``) are taken as values, not options: no ``--`` is needed.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import NoReturn

from friwalk_verify.commands import (
    brakes,
    check,
    ci,
    compare,
    derive,
    design,
    figures,
    optimal,
    robustness,
    schema,
    simulate,
    sweep,
    synthesize,
)
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import (
    EXIT_BROKEN_PIPE,
    EXIT_INCONCLUSIVE,
    EXIT_INPUT_ERROR,
    EXIT_INTERNAL_ERROR,
    EXIT_INTERRUPTED,
)

__all__ = ["main", "build_parser", "COMMANDS"]

#: An argument starting with "-" that is a value, not an option: a number (``-1e3``, ``-.5``,
#: ``-inf``, ``-nan``), or an expression (``-pi/2*tanh(l)``, ``-l``, ``-(l)``).
_VALUE_LIKE = re.compile(
    r"^-(?:[0-9.(]|(?i:inf|infinity|nan)$|(?:l|pi|E)$|[A-Za-z_][A-Za-z_0-9]*\s*[-+*/(])"
)


class _Parser(argparse.ArgumentParser):
    """argparse with negative numbers and leading-minus expressions as values, one-line errors."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self._negative_number_matcher = _VALUE_LIKE

    def error(self, message: str) -> NoReturn:
        """One line on stderr, exit 2 (argparse prints the usage block first; we point to it)."""
        self.exit(
            EXIT_INPUT_ERROR, f"{self.prog}: error: {message} (see {self.prog} --help)\n"
        )

#: Subcommand name -> its module under ``friwalk_verify.commands`` (in ``--help`` order).
COMMANDS: dict[str, ModuleType] = {
    "derive": derive,
    "check": check,
    "simulate": simulate,
    "optimal": optimal,
    "compare": compare,
    "synthesize": synthesize,
    "figures": figures,
    "brakes": brakes,
    "ci": ci,
    "sweep": sweep,
    "robustness": robustness,
    "design": design,
    "schema": schema,
}


#: The exit statuses every subcommand can return besides its own (end of each ``--help``).
_EVERY_COMMAND = ("any command: 70 internal error (a bug of friwalk-verify: please report it), "
                  "130 interrupted (Ctrl-C).")


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with one subparser per subcommand."""
    from friwalk_verify import __version__

    parser = _Parser(
        prog="friwalk-verify",
        description="Machine-checked analysis of the FriWalk bang-bang path follower "
        "(Divan, Fontanelli, Palopoli).",
    )
    parser.add_argument("--version", action="version", version=f"friwalk-verify {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, module in COMMANDS.items():
        p = sub.add_parser(name, help=module.HELP, description=module.HELP,
                           epilog=getattr(module, "EPILOG", "") + "\n" + _EVERY_COMMAND,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def _one_line(text: str, limit: int = 400) -> str:
    line = " ".join(str(text).split())
    return line if len(line) <= limit else line[: limit - 3] + "..."


def _silence_stdout() -> None:
    """Point stdout at ``/dev/null``, so that the interpreter's final flush of a closed pipe
    prints no second error."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # pragma: no cover - stdout without a file descriptor
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status (see the module docstring).

    Input errors (:class:`~friwalk_verify.errors.InvalidArgument`) exit 2; an exhausted time
    budget exits 3 (inconclusive); SIGINT exits 130; any other exception is a bug of this tool
    and exits 70 with one line.  Never a traceback, never exit 1 for a crash.
    """
    from friwalk_verify.budget import Budget, BudgetExhausted, backstop, check_timeout

    prog = "friwalk-verify"
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        prog = f"friwalk-verify {args.command}"
        # the backstop of a subcommand with --timeout: whatever runs past the deadline (plus a
        # grace period) ends as "inconclusive", exit 3; the verbs check the budget themselves
        budget = Budget.start(check_timeout("--timeout", getattr(args, "timeout", None)))
        with backstop(budget):
            status = int(args._run(args))
        sys.stdout.flush()  # a closed pipe is found here, not at the interpreter's exit
        return status
    except InvalidArgument as exc:
        print(f"{prog}: error: {_one_line(str(exc))}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except BudgetExhausted as exc:
        print(f"{prog}: inconclusive: {_one_line(str(exc))}; nothing written", file=sys.stderr)
        return EXIT_INCONCLUSIVE
    except KeyboardInterrupt:
        print(f"{prog}: interrupted; no partial output written", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader of stdout is gone (``| head -1``): not a bug
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    except MemoryError:
        print(f"{prog}: error: out of memory (a size limit is missing: please report)",
              file=sys.stderr)
        return EXIT_INTERNAL_ERROR
    except Exception as exc:  # noqa: BLE001 - the last guard: a bug is reported, never "refuted"
        if os.environ.get("FRIWALK_VERIFY_TRACEBACK"):
            raise
        print(f"{prog}: internal error: {type(exc).__name__}: {_one_line(str(exc), 300)} "
              "(a bug in friwalk-verify; please report it with the command line)",
              file=sys.stderr)
        return EXIT_INTERNAL_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
