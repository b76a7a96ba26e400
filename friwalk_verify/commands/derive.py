"""``friwalk-verify derive``: regenerate ``proofs/`` from the symbolic derivations, or check it."""

from __future__ import annotations

import argparse

HELP = ("regenerate proofs/ from the symbolic derivations and the closed-loop certificate "
        "(or --check it) and print the table")


EPILOG = """\
--check compares with the proofs/ of a friwalk-verify source checkout: run it from the checkout,
  or give the directory to compare with as --out DIR.
exit status: 0 written (or --check: matches), 1 --check found a difference, 2 input error."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``--out DIR`` (default ``proofs``) and ``--check``."""
    parser.add_argument(
        "--out",
        default=None,
        metavar="DIR",
        help="directory of the generated Markdown (default: proofs, only when run from the "
        "friwalk-verify checkout itself; elsewhere give DIR explicitly)",
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="do not write; exit 1 if DIR differs from a fresh regeneration or a status "
        "differs from the recorded one (default: regenerate DIR)",
    )


def run(args: argparse.Namespace) -> int:
    """Derive every obligation, print the table, then write or check ``args.out``."""
    from friwalk_verify.certify.closed_loop.obligation import all_obligations
    from friwalk_verify.derivations.proofs_io import check_proofs, write_proofs
    from friwalk_verify.derivations.render import render_table
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.outcomes import EXIT_OK, EXIT_REFUTED

    if args.out is not None and (not isinstance(args.out, str) or not args.out.strip()):
        raise InvalidArgument("--out", args.out, "a directory path")
    if args.check:  # reading only: the default is harmless anywhere, if it is there
        from pathlib import Path

        if args.out is None and not Path("proofs").is_dir():
            raise InvalidArgument(
                "--out", None, "a proofs/ directory to compare with (derive --check compares with "
                "the committed proofs/ of the friwalk-verify checkout, and there is none here): "
                "run it from the checkout, or give --out DIR")
        if args.out is not None and not Path(args.out).is_dir():  # was exit 1 after the work
            raise InvalidArgument("--out", args.out, "an existing directory to compare with")
        args.out = args.out or "proofs"
    else:  # checked before the work; the default only inside the checkout
        from friwalk_verify.commands._output import output_directory

        args.out = str(output_directory("--out", args.out, "proofs"))
    obligations = all_obligations()  # the derivations and the closed-loop certificate
    print(render_table(obligations))
    findings = sum(len(ob.findings) for ob in obligations)
    print(
        f"\n'refuted' = some statement printed in the paper does not hold ({findings} findings, "
        f"listed in {args.out}/README.md); it is not a failure of the toolkit."
    )
    if not args.check:
        write_proofs(args.out, obligations)
        print(f"\nwrote {len(obligations) + 1} files to {args.out}/")
        return EXIT_OK
    diffs = check_proofs(args.out, obligations)
    if diffs:
        print(f"\nderive --check: {len(diffs)} difference(s) against {args.out}/:")
        for line in diffs:
            print(f"  {line}")
        return EXIT_REFUTED
    print(f"\nderive --check: {args.out}/ matches a fresh regeneration; statuses as recorded.")
    return EXIT_OK
