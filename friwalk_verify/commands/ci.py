"""``friwalk-verify ci``: check every δ candidate of a project file; exit 1 when one fails.

The config is ``--config FILE``, else ``friwalk.toml``, else the ``[tool.friwalk-verify]`` table
of ``pyproject.toml``, in the current directory.  Prints one table (candidate × property, with
the measured value, the bound and how it was obtained), optionally writes JUnit XML, and shows a
progress bar on stderr unless ``CI`` is set or stderr is not a terminal.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import IO, Any

from friwalk_verify.commands._arguments import add_no_progress, show_progress

DEFAULT_TIMEOUT = 600.0  # seconds, the whole run

HELP = "check the delta candidates of a project file (friwalk.toml / pyproject.toml) for CI"


def _epilog() -> str:
    from dataclasses import fields

    from friwalk_verify.conventions import WalkerParameters

    walker = ", ".join(f.name for f in fields(WalkerParameters))
    return f"""\
project file keys (friwalk.toml at the top level, or [tool.friwalk-verify] in pyproject.toml):
  seed = 0                  default seed of the sampled properties (default 0)
  samples = 64              default sample size of the sampled properties (default 64)
  [walker]                  any of: {walker}
  [[candidate]]             one table per delta candidate:
    name = "paper"          letters, digits, _ . + - (required)
    delta = "pi/2*tanh(l)"  delta(l~), grammar of friwalk-verify check --help (required)
    domain = [-10, 10]      l~ interval of the claims (default [-10, 10])
    curvature = 0.2         path curvature bound |c| <= K in 1/m (default: none)
    expect = "pass"         or "fail": must fail some property (strict xfail; default pass)
    require.verified = true                 check's verdict is verified: the closed-loop
                                            certificate proves every start converges
    require.feasible = true                 |u_eq| <= 1 proved on the domain
    require.turn_demand_margin = 0.1        or {{ min = 0.1 }}: 1 - max |u_eq| >= 0.1
    require.converged_fraction = {{ min, samples, seed, l_range, theta_range }}
    require.switching_rate = {{ max, sample_rate, samples, seed, l_range, theta_range }}
                                            brake switches per second at sample_rate Hz
    require.length_ratio = {{ max, samples, seed, l_range, theta_range }}
    require.band_within = {{ max, rate }}   certified band |l| <= max (m) at rate Hz, also
                                            between samples
    require.tolerates_delay = {{ min, rate, band_limit }}   band certified with this delay (s)
    require.min_rate = {{ max, band_limit }}   band certified at this rate (Hz)
    require.tolerates_speed = {{ min, rate, band_limit }}   band certified for every speed up
                                            to min (m/s), free within a sample
    require.tolerates_curvature = {{ min, rate, band_limit }}   band certified on every path
                                            with |c| <= min (1/m)
  (l_range defaults to domain, theta_range to [-pi, pi], sample_rate to 50 Hz)

exit status: 0 every required property holds (or an expected failure failed), 1 a property
  failed, an expected failure passed or a property could not be evaluated, 2 input error,
  3 undecided: every failure is inconclusive (a budget ran out, --timeout included)."""


EPILOG = _epilog()

_MARK = {"passed": "PASS", "failed": "FAIL", "xfailed": "XFAIL", "xpassed": "XPASS",
         "error": "ERROR"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="project file (default: ./friwalk.toml, else ./pyproject.toml)")
    parser.add_argument("--junit", metavar="FILE", default=None,
                        help="also write JUnit XML, one test case per candidate x property "
                        "(default: none)")
    parser.add_argument("--json", metavar="FILE", default=None,
                        help="also write the results as JSON (default: none)")
    add_no_progress(parser)
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT, metavar="S",
                        help=f"time budget of the whole run in seconds (default "
                        f"{DEFAULT_TIMEOUT:g}); a property's own 'timeout' in the project file "
                        "narrows it; undecided properties are inconclusive (exit 3 if nothing "
                        "failed)")


#: Seconds a run must have lasted before the progress bar appears (short runs stay quiet).
PROGRESS_DELAY = 0.5


class _Progress:
    """A one-line progress bar on a terminal for runs longer than :data:`PROGRESS_DELAY`."""

    def __init__(self, total: int, stream: IO[str], enabled: bool) -> None:
        self.total, self.done, self.stream, self.enabled = total, 0, stream, enabled
        self.start, self.drawn = time.monotonic(), False

    def __call__(self, label: str) -> None:
        self.done += 1
        if not self.enabled or time.monotonic() - self.start < PROGRESS_DELAY:
            return
        self.drawn = True
        width = 24
        filled = round(width * self.done / max(self.total, 1))
        bar = "#" * filled + "." * (width - filled)
        self.stream.write(f"\r[{bar}] {self.done}/{self.total} {label[:40]:<40}")
        self.stream.flush()

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\r" + " " * 80 + "\r")
            self.stream.flush()


def format_table(result: Any) -> str:
    """The candidate × property table of a :class:`~friwalk_verify.ci.properties.ProjectResult`."""
    header = ("candidate", "property", "measured", "required", "obtained", "result")
    rows = [header]
    for c in result.candidates:
        for p in c.properties:
            rows.append((c.name + (" (expect fail)" if c.expect == "fail" else ""), p.name,
                         p.measured_text, p.bound, p.status.value, _MARK[p.outcome]))
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip()
             for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    notes = [f"  {p.candidate}.{p.name}: {p.detail}" for p in result.properties
             if p.outcome in ("failed", "xpassed", "error", "xfailed") and p.detail]
    if notes:
        lines += ["", "details:"] + notes
    return "\n".join(lines)


def _summary(result: Any) -> str:
    counts: dict[str, int] = {}
    for p in result.properties:
        counts[p.outcome] = counts.get(p.outcome, 0) + 1
    parts = [f"{counts[k]} {k}" for k in _MARK if counts.get(k)]
    bad = [c.name for c in result.candidates if not c.ok]
    verdict = "OK" if result.ok else f"FAILED (candidates: {', '.join(bad)})"
    return f"{', '.join(parts)}: {verdict}"


def run(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from friwalk_verify._atomic import check_file_target, write_text
    from friwalk_verify.ci.config import find_project_file, load_project
    from friwalk_verify.ci.junit import write_junit
    from friwalk_verify.ci.properties import evaluate_project
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.outcomes import EXIT_INCONCLUSIVE, EXIT_OK, EXIT_REFUTED, Status

    for flag, target in (("--junit", args.junit), ("--json", args.json)):
        if target is not None:  # checked before the work, not after it
            check_file_target(flag, target)
    if args.junit and args.json and Path(args.junit).resolve() == Path(args.json).resolve():
        raise InvalidArgument("--json", args.json, "a file other than --junit's (the second "
                              "would overwrite the first)")
    path = Path(args.config) if args.config else find_project_file(Path("."))
    config = load_project(path)
    total = sum(len(c.requirements) for c in config.candidates)
    show = show_progress(args, sys.stderr)
    progress = _Progress(total, sys.stderr, show)
    try:
        result = evaluate_project(config, progress=progress, timeout=args.timeout)
    finally:
        progress.close()
    n = len(config.candidates)
    print(f"friwalk-verify ci: {path} ({n} candidate{'s' * (n != 1)}, "
          f"{total} propert{'ies' if total != 1 else 'y'})")
    print(format_table(result))
    print(_summary(result))
    if args.junit:
        print(f"wrote {write_junit(result, args.junit)}")
    if args.json:
        write_text(Path(args.json), json.dumps(result.to_dict(), indent=2) + "\n")
        print(f"wrote {args.json}")
    if not result.ok:
        undecided = all(p.outcome == "error" and p.status is Status.INCONCLUSIVE
                        for p in result.properties if p.outcome in ("failed", "xpassed", "error"))
        return EXIT_INCONCLUSIVE if undecided else EXIT_REFUTED
    return EXIT_OK
