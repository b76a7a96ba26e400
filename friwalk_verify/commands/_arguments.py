"""Options that several subcommands share, declared once: the band settings, the cluster, the
progress bar.

Each ``add_*`` adds its options to a subcommand's parser with one wording and one default, so
that ``design`` and ``robustness`` (or ``design`` and ``sweep``, ``ci`` and ``sweep``) cannot
drift apart.  Only :mod:`argparse` and :mod:`os` are imported here: the CLI stays cheap.
"""

from __future__ import annotations

import argparse
import os
from typing import IO

__all__ = ["add_band_settings", "add_cluster", "add_no_progress", "show_progress"]

#: The options of :class:`~friwalk_verify.certify.band.step_map.BandSettings` and the band
#: limit: ``(flag, type, default, metavar, help)``; ``--speed-range`` takes two values.
BAND_OPTIONS: tuple[tuple[str, type, object, str | tuple[str, str], str], ...] = (
    ("--rate", float, 50.0, "HZ", "controller rate in Hz (default 50)"),
    ("--delay", float, 0.0, "S", "input delay in s: a command acts S after its sample "
     "(default 0)"),
    ("--noise-l", float, 0.0, "M", "bound of the measurement error on l, m (default 0)"),
    ("--noise-theta", float, 0.0, "RAD", "bound of the measurement error on the heading, rad "
     "(default 0)"),
    ("--speed-range", float, (0.5, 0.5), ("LO", "HI"), "walking speed range in m/s "
     "(default 0.5 0.5)"),
    ("--curvature", float, 0.0, "K", "bound on the path curvature |c| in 1/m (default 0)"),
    ("--band-limit", float, 0.02, "M", "how far from the path the walker may stray once on it, "
     "m (default 0.02)"),
)


def add_band_settings(parser: argparse.ArgumentParser) -> None:
    """``--rate``, ``--delay``, ``--noise-l``, ``--noise-theta``, ``--speed-range``,
    ``--curvature`` and ``--band-limit`` (:data:`BAND_OPTIONS`)."""
    for flag, kind, default, metavar, text in BAND_OPTIONS:
        parser.add_argument(flag, type=kind, default=default, metavar=metavar, help=text,
                            nargs=2 if isinstance(metavar, tuple) else None)


def add_cluster(parser: argparse.ArgumentParser) -> argparse._MutuallyExclusiveGroup:
    """``--scheduler ADDRESS`` or ``--workers N`` (one of them at most); returns the group, to
    which a subcommand may add a third way."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a running Dask scheduler, e.g. tcp://host:8786 (default: a local "
                       "cluster)")
    where.add_argument("--workers", type=int, metavar="N",
                       help="worker processes of the local cluster (default: the cores)")
    return where


def add_no_progress(parser: argparse.ArgumentParser) -> None:
    """``--no-progress`` (see :func:`show_progress`)."""
    parser.add_argument("--no-progress", action="store_true",
                        help="never show a progress bar (default: shown on a terminal unless CI "
                        "is set)")


def show_progress(args: argparse.Namespace, stream: IO[str]) -> bool:
    """Whether to draw a progress bar: not ``--no-progress``, not under CI (the ``CI``
    variable set, other than to 0, false or no) and ``stream`` a terminal."""
    in_ci = os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")
    return not args.no_progress and not in_ci and stream.isatty()
