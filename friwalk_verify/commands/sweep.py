"""``friwalk-verify sweep``: a grid of δ family × controller settings × seeded states, on Dask.

::

    friwalk-verify sweep --config sweep.toml [--scheduler ADDRESS | --workers N] [--out DIR]
                         [--timeout S] [--json] [--no-progress]

With no ``--scheduler`` a local cluster of ``--workers`` processes (default: this machine's
cores) runs the sweep; ``--scheduler tcp://host:8786`` uses an existing cluster as it is.
Prints the per-cell table; with ``--out`` writes ``sweep.csv``, ``sweep.parquet``,
``sweep.png``/``.pdf`` and ``summary.json`` there and keeps every finished chunk, so that the
same command resumes an interrupted sweep.  A progress bar (tqdm, on stderr) is shown when
stdout is a terminal and ``CI`` is not set.

Exit status: 0 complete, 1 a chunk failed after its retries, 2 bad input (one line),
3 stopped by ``--timeout`` (the finished chunks are kept in ``--out``).
"""

from __future__ import annotations

import argparse
import sys

from friwalk_verify.commands._arguments import add_cluster, add_no_progress, show_progress

HELP = "run a sweep (delta family x controller settings x seeded states) on Dask"

EPILOG = """\
exit status: 0 complete, 1 the sweep failed, 2 input error, 3 stopped by --timeout (partial;
  rerun with the same --out to resume)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", metavar="FILE", required=True,
                        help="the sweep file (TOML; required)")
    add_cluster(parser)
    parser.add_argument("--out", metavar="DIR",
                        help="results directory (resumable; default: none, nothing written)")
    parser.add_argument("--timeout", type=float, metavar="S",
                        help="stop after S seconds, keeping the finished chunks (default: none)")
    parser.add_argument("--json", action="store_true",
                        help="print the summary as JSON (default: a table)")
    add_no_progress(parser)


def run(args: argparse.Namespace) -> int:
    import json

    from friwalk_verify.outcomes import EXIT_INCONCLUSIVE, EXIT_OK, EXIT_REFUTED
    from friwalk_verify.sweep.config import load_sweep
    from friwalk_verify.sweep.engine import SweepFailed
    from friwalk_verify.sweep.run import sweep

    config = load_sweep(args.config)
    if args.out:  # checked before the work, not after it
        from friwalk_verify._atomic import check_directory_target

        check_directory_target("--out", args.out)
    from friwalk_verify.commands._output import progress_bar

    bar = progress_bar(None, unit="chunk", show=show_progress(args, sys.stdout))
    progress = bar.update if bar is not None else None

    try:
        result = sweep(config, scheduler=args.scheduler, workers=args.workers, out=args.out,
                       timeout=args.timeout, progress=progress)
    except SweepFailed as exc:
        print(f"friwalk-verify sweep: failed: {exc}", file=sys.stderr)
        return EXIT_REFUTED
    finally:
        if bar is not None:
            bar.close()
    if args.json:
        print(json.dumps(result.to_dict(), indent=2, sort_keys=True))
    else:
        n = len(result.rows)
        engine = (f"{result.workers} worker{'s' * (result.workers != 1)}" if result.workers
                  else "read back in process")
        print(f"friwalk-verify sweep: {args.config} ({n} cell{'s' * (n != 1)}, "
              f"{config.count} states each, {config.mode} mode; {engine}, "
              f"{len(result.chunks_computed)} chunks "
              f"computed, {len(result.chunks_reused)} reused)")
        print(result.format_table())
        print("simulation statistics: sampled evidence"
              + ("; check columns: certificates of friwalk-verify check" if config.check
                 else ""))
        if args.out:
            print(f"wrote {args.out}/sweep.csv, sweep.parquet, sweep.png, summary.json")
    if not result.complete:
        done = len(result.chunks_computed) + len(result.chunks_reused)
        print(f"friwalk-verify sweep: stopped by --timeout after {done} of "
              f"{result.chunks_total} chunks" + (f"; rerun with --out {args.out} to resume"
                                                 if args.out else ""), file=sys.stderr)
        return EXIT_INCONCLUSIVE
    return EXIT_OK
