"""``friwalk-verify schema NAME``: print the JSON Schema of one output, as installed."""

from __future__ import annotations

import argparse

from friwalk_verify.outcomes import SCHEMA_NAMES

HELP = "print the JSON Schema of the --json output of check, ci, design, robustness or simulate"

EPILOG = f"""\
schema names: {', '.join(SCHEMA_NAMES)} (the outputs of check --json, ci --json FILE,
  design --json, robustness --json and simulate --json; draft 2020-12, the files
  friwalk_verify/schemas/NAME.json of the package)
e.g. friwalk-verify schema check > check.schema.json

exit status: 0 printed, 2 input error (an unknown NAME)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """One positional ``NAME`` (argparse refuses an unknown one: exit 2, one line)."""
    parser.add_argument("name", metavar="NAME", choices=SCHEMA_NAMES,
                        help=f"one of {', '.join(SCHEMA_NAMES)}")


def run(args: argparse.Namespace) -> int:
    """Print the schema's text; returns the exit status (0)."""
    from friwalk_verify.outcomes import EXIT_OK, json_schema

    print(json_schema(args.name), end="")
    return EXIT_OK
