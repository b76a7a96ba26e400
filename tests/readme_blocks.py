"""Execute the console blocks of README.md and docs/*.md and compare their output.

Usage (from the repository root)::

    python -m tests.readme_blocks README.md docs/*.md            # compare; exit 1 on a mismatch
    python -m tests.readme_blocks --update README.md docs/*.md   # rewrite expected outputs
    make readme                                                   # the same as --update

``tests/test_readme_blocks.py`` runs the comparison (never the update) in ``make test``.

What is executed
----------------
* Every fenced block whose info string is ``console``.  A line starting with ``$ `` is a
  command (continued on the next lines while its quotes are open or it ends in ``\\``); the
  lines up to the next command are its expected output (stdout and stderr together, as a
  terminal shows them).  Each command runs in ``bash`` in the block's working directory;
  ``echo $?`` sees the previous command's exit status.
* Every fenced ``python`` block whose first line starts with ``>>>`` runs as a doctest.
* A block preceded by ``<!-- readme-test: file NAME -->`` is written to ``NAME`` in the
  working directory instead (a configuration file or a test module the next blocks use).

Where
-----
Commands never run in the checkout: each Markdown file gets a scratch copy of the repository's
tracked files (``workdir repo``, the default), so following the README leaves nothing behind.
``<!-- readme-test: workdir NAME -->`` before a block switches it and the blocks after it to an
empty scratch directory ``NAME`` (a user's own project; ``workdir repo`` switches back).
``friwalk-verify`` and ``python`` are the interpreter's (``sys.executable``) and the package is
the checkout's (``PYTHONPATH``).

Directives
----------
``<!-- readme-test: skip REASON -->`` before a block leaves it unexecuted; the reason is
reported.  Used only where running the block is impossible inside the suite (``make test``
itself, benchmark timings).

``<!-- readme-test: long REASON -->`` marks a block that takes minutes (a study, a synthesis
and its certification, all figures).  ``make test`` lists it as not run; ``--long`` runs it too
(``make readme`` is ``--update --long``).  Keep such blocks few: the budget of the blocks
``make test`` runs is about 90 s.

Normalisation (applied to the expected and the actual text alike)
----------------------------------------------------------------
* trailing whitespace of each line and trailing blank lines are dropped;
* the scratch directory's path is replaced by ``.``;
* a duration ``in 17.74s`` (pytest's, also ``in 286.1s (0:04:46)``) or ``in 54.7 s`` reads
  ``in <T>s``.

Comparison
----------
Text that is not a number is compared exactly.  A number (``-12``, ``4.909237235811231``,
``-2.22e-16``; not digits inside a word such as ``x2``) matches a number in the same place
whose value is within the tolerance :data:`REL_TOL` = 1e-9 relative, or :data:`ABS_TOL` = 1e-12
absolute near zero: ``|a - b| <= max(REL_TOL * max(|a|, |b|), ABS_TOL)``.  The last digits
of a float depend on the CPU's vector instructions and on numpy's dispatch, so
``4.909237235811231`` matches ``4.90923723581123`` and ``-2.22e-16`` matches ``4.44e-16``,
while a count or a value off in its 9th significant digit does not.  The doctest blocks use
the same rule (after doctest's own comparison fails).

A line ``...`` alone in the expected output matches any number of lines (zero included);
``...`` inside a line matches any text within that line.
``--update`` keeps a block that matches as it is, and otherwise writes the full actual output
(dropping its ``...`` lines, which it reports: elide again with a pipe such as ``| tail -5``).
"""

from __future__ import annotations

import argparse
import doctest
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FENCE = re.compile(r"^(?P<indent>\s*)```(?P<info>[\w-]*)\s*$")
DIRECTIVE = re.compile(r"^\s*<!--\s*readme-test:\s*(?P<verb>\w+)\s*(?P<arg>.*?)\s*-->\s*$")
ELLIPSIS = "..."
TIMING = re.compile(r" in \d+(?:\.\d+)? ?s\b(?: \(\d+:\d\d:\d\d\))?")
#: A number as the comparison reads it: not part of a word (``x2``) or a dotted version.
NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w.]*\d)(?![A-Za-z_])")
REL_TOL = 1e-9   # relative tolerance of a number in an expected output
ABS_TOL = 1e-12  # absolute floor of it, near zero
COMMAND_TIMEOUT = 900.0  # seconds per command; on timeout the whole process group is killed


@dataclass(frozen=True, kw_only=True)
class Command:
    """One ``$ command`` of a console block and the line range of its expected output."""

    text: str
    expected: tuple[str, ...]
    out_start: int  # index into the file's lines of the first expected-output line
    out_end: int    # one past the last


@dataclass(frozen=True, kw_only=True)
class Block:
    """One fenced block: its kind, position, body lines and directives."""

    path: Path
    line: int  # 1-based line of the opening fence
    info: str
    indent: str
    body: tuple[str, ...]
    body_start: int  # index into the file's lines
    directives: tuple[tuple[str, str], ...] = ()

    def directive(self, verb: str) -> str | None:
        for v, arg in self.directives:
            if v == verb:
                return arg
        return None

    @property
    def label(self) -> str:
        return f"{self.path.name}:{self.line}"


@dataclass(kw_only=True)
class Outcome:
    """What running one file's blocks found."""

    path: Path
    mismatches: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    ran: int = 0
    seconds: dict[str, float] = field(default_factory=dict)
    replacements: list[tuple[int, int, list[str]]] = field(default_factory=list)
    lost_ellipses: list[str] = field(default_factory=list)
    timed_out: bool = False


def parse_blocks(path: Path) -> list[Block]:
    """The fenced blocks of a Markdown file, with the directives written just before each."""
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks: list[Block] = []
    pending: list[tuple[str, str]] = []
    i = 0
    while i < len(lines):
        d = DIRECTIVE.match(lines[i])
        if d:
            pending.append((d["verb"], d["arg"]))
            i += 1
            continue
        m = FENCE.match(lines[i])
        if not m:
            if lines[i].strip():
                pending = []
            i += 1
            continue
        indent, info = m["indent"], m["info"]
        j = i + 1
        while j < len(lines) and lines[j].strip() != "```":
            j += 1
        body = tuple(ln[len(indent):] if ln.startswith(indent) else ln.lstrip()
                     for ln in lines[i + 1:j])
        blocks.append(Block(path=path, line=i + 1, info=info, indent=indent, body=body,
                            body_start=i + 1, directives=tuple(pending)))
        pending = []
        i = j + 1
    return blocks


def _complete(command: str) -> bool:
    if command.endswith("\\"):
        return False
    try:
        shlex.split(command, comments=True)
    except ValueError:
        return False
    return True


def parse_commands(block: Block) -> list[Command]:
    """Split a console block into commands and their expected outputs."""
    commands: list[Command] = []
    body = block.body
    i = 0
    while i < len(body):
        if not body[i].startswith("$ "):
            raise ValueError(f"{block.label}: output before the first '$ ' command: {body[i]!r}")
        text = body[i][2:]
        i += 1
        while not _complete(text) and i < len(body):
            text += "\n" + body[i]
            i += 1
        start = i
        while i < len(body) and not body[i].startswith("$ "):
            i += 1
        commands.append(Command(text=text, expected=body[start:i],
                                out_start=block.body_start + start,
                                out_end=block.body_start + i))
    return commands


def normalise(text: str, workdir: Path | None = None) -> list[str]:
    """The documented normalisation: see the module docstring."""
    if workdir is not None:
        text = text.replace(str(workdir.resolve()), ".").replace(str(workdir), ".")
    text = TIMING.sub(" in <T>s", text)
    out = [ln.rstrip() for ln in text.splitlines()]
    while out and not out[-1]:
        out.pop()
    return out


def numbers_match(a: float, b: float) -> bool:
    """The documented numeric tolerance: see the module docstring."""
    return abs(a - b) <= max(REL_TOL * max(abs(a), abs(b)), ABS_TOL)


def _pattern(expected: str) -> tuple[str, list[float]]:
    """A regex for ``expected``: text escaped, ``...`` any text, each number a group."""
    parts: list[str] = []
    values: list[float] = []
    for k, segment in enumerate(expected.split(ELLIPSIS)):
        if k:
            parts.append(".*")
        pos = 0
        for m in NUMBER.finditer(segment):
            parts.append(re.escape(segment[pos:m.start()]) + f"({NUMBER.pattern})")
            values.append(float(m.group()))
            pos = m.end()
        parts.append(re.escape(segment[pos:]))
    return "".join(parts), values


def _line_matches(expected: str, actual: str) -> bool:
    if expected == actual:
        return True
    pattern, values = _pattern(expected)
    m = re.fullmatch(pattern, actual)
    if m is None:
        return False
    return all(numbers_match(v, float(g)) for v, g in zip(values, m.groups(), strict=True))


def matches(expected: list[str], actual: list[str]) -> bool:
    """Line-by-line equality where an expected ``...`` line matches any run of lines."""
    memo: dict[tuple[int, int], bool] = {}

    def go(i: int, j: int) -> bool:
        key = (i, j)
        if key in memo:
            return memo[key]
        if i == len(expected):
            res = j == len(actual)
        elif expected[i] == ELLIPSIS:
            res = any(go(i + 1, k) for k in range(j, len(actual) + 1))
        else:
            res = j < len(actual) and _line_matches(expected[i], actual[j]) and go(i + 1, j + 1)
        memo[key] = res
        return res

    return go(0, 0)


def _environment() -> dict[str, str]:
    env = dict(os.environ)
    bindir = str(Path(sys.executable).parent)
    env["PATH"] = bindir + os.pathsep + env.get("PATH", "")
    env["PYTHONPATH"] = str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH")
                                     else "")
    env["MPLBACKEND"] = "Agg"
    env["COLUMNS"] = "100"
    for var in ("CI", "PYTEST_ADDOPTS", "PYTEST_CURRENT_TEST", "FORCE_COLOR"):
        env.pop(var, None)
    return env


def _copy_repository(dest: Path) -> None:
    try:
        files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, check=True,
                               capture_output=True).stdout.decode().split("\0")
    except (OSError, subprocess.CalledProcessError):
        files = []
    files = [f for f in files if f and (ROOT / f).is_file()]
    if not files:  # not a git checkout: copy everything but caches and the venv
        shutil.copytree(ROOT, dest, dirs_exist_ok=True, ignore=shutil.ignore_patterns(
            ".venv", ".git", "__pycache__", "*.egg-info", ".pytest_cache", ".hypothesis"))
        return
    for f in files:
        target = dest / f
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, target)


def run_file(path: Path, *, scratch: Path, long: bool = False) -> Outcome:
    """Run every block of ``path`` in scratch directories below ``scratch``.

    Blocks marked ``long`` run only with ``long=True``."""
    outcome = Outcome(path=path)
    env = _environment()
    dirs: dict[str, Path] = {}

    def workdir(name: str) -> Path:
        if name not in dirs:
            d = scratch / name
            d.mkdir(parents=True, exist_ok=True)
            if name == "repo":
                _copy_repository(d)
            dirs[name] = d
        return dirs[name]

    current = "repo"
    for block in parse_blocks(path):
        name = block.directive("workdir")
        if name:
            current = name
        reason = block.directive("skip")
        target = block.directive("file")
        is_console = block.info == "console"
        is_doctest = block.info in ("python", "pycon") and bool(block.body) \
            and block.body[0].startswith(">>>")
        if reason is not None and (is_console or is_doctest):
            outcome.skipped.append(f"{block.label}: {reason}")
            continue
        slow = block.directive("long")
        if slow is not None and not long and (is_console or is_doctest):
            outcome.skipped.append(f"{block.label}: long, run by --long: {slow}")
            continue
        cwd = workdir(current)
        if target:
            (cwd / target).parent.mkdir(parents=True, exist_ok=True)
            (cwd / target).write_text("\n".join(block.body) + "\n", encoding="utf-8")
            continue
        t0 = time.perf_counter()
        if is_console:
            _run_console(block, cwd, env, outcome)
        elif is_doctest:
            _run_doctest(block, cwd, outcome)
        else:
            continue
        outcome.seconds[block.label] = time.perf_counter() - t0
        outcome.ran += 1
    return outcome


def _run_console(block: Block, cwd: Path, env: dict[str, str], outcome: Outcome) -> None:
    status = 0
    for cmd in parse_commands(block):
        script = f"(exit {status})\n{cmd.text}"
        proc = subprocess.Popen(["bash", "-c", script], cwd=cwd, env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)
        try:
            out, _ = proc.communicate(timeout=COMMAND_TIMEOUT)
            raw, status = out.decode("utf-8", "replace"), proc.returncode
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)  # the command's children too, not only bash
            proc.communicate()
            raw, status = f"<timed out after {COMMAND_TIMEOUT:.0f} s>", 124
            outcome.timed_out = True
        actual = normalise(raw, cwd)
        expected = normalise("\n".join(cmd.expected))
        if matches(expected, actual):
            continue
        first = cmd.text.splitlines()[0]
        outcome.mismatches.append(
            f"{block.label}: $ {first}\n--- expected\n" + "\n".join(expected)
            + "\n--- actual\n" + "\n".join(actual))
        if any(ELLIPSIS in ln for ln in expected):
            outcome.lost_ellipses.append(f"{block.label}: $ {first}")
        # keep one blank line before the next command, as the README does
        trailing_blank = bool(cmd.expected) and not cmd.expected[-1].strip()
        new = [(block.indent + ln) if ln else "" for ln in actual]
        if trailing_blank:
            new.append("")
        outcome.replacements.append((cmd.out_start, cmd.out_end, new))


class _TolerantChecker(doctest.OutputChecker):
    """doctest's comparison, then the documented numeric tolerance line by line."""

    def check_output(self, want: str, got: str, optionflags: int) -> bool:
        if super().check_output(want, got, optionflags):
            return True
        return matches([" ".join(ln.split()) for ln in normalise(want)],
                       [" ".join(ln.split()) for ln in normalise(got)])


def _run_doctest(block: Block, cwd: Path, outcome: Outcome) -> None:
    parser = doctest.DocTestParser()
    test = parser.get_doctest("\n".join(block.body) + "\n", {}, block.label, str(block.path),
                              block.line)
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    runner = doctest.DocTestRunner(checker=_TolerantChecker(), optionflags=flags)
    report: list[str] = []
    old = Path.cwd()
    sys.path.insert(0, str(ROOT))
    try:
        os.chdir(cwd)
        runner.run(test, out=report.append)
    finally:
        os.chdir(old)
        sys.path.remove(str(ROOT))
    if runner.failures:
        outcome.mismatches.append(f"{block.label}: doctest\n" + "".join(report))


def update_file(outcome: Outcome) -> None:
    """Write the actual outputs of the mismatching commands into the file."""
    if not outcome.replacements:
        return
    text = outcome.path.read_text(encoding="utf-8")
    lines = text.splitlines()
    for start, end, new in sorted(outcome.replacements, reverse=True):
        lines[start:end] = new
    outcome.path.write_text("\n".join(lines) + ("\n" if text.endswith("\n") else ""),
                            encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.readme_blocks",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="+", type=Path, help="Markdown files")
    ap.add_argument("--update", action="store_true",
                    help="rewrite the expected output of mismatching commands (default: compare)")
    ap.add_argument("--long", action="store_true",
                    help="also run the blocks marked long")
    ap.add_argument("--times", action="store_true", help="print the seconds of each block")
    args = ap.parse_args(argv)
    failed = False
    with tempfile.TemporaryDirectory(prefix="readme-blocks-") as tmp:
        for k, path in enumerate(args.files):
            outcome = run_file(path.resolve(), scratch=Path(tmp) / str(k),
                               long=args.long)
            for s in outcome.skipped:
                print(f"skipped {s}")
            if args.times:
                for label, sec in outcome.seconds.items():
                    print(f"{sec:7.1f} s  {label}")
            print(f"{path}: {outcome.ran} blocks run, {len(outcome.mismatches)} mismatches, "
                  f"{sum(outcome.seconds.values()):.1f} s")
            if args.update and outcome.timed_out:
                print(f"{path}: a command timed out: not updated")
                failed = True
            elif args.update:
                doctests = [m for m in outcome.mismatches if ": doctest\n" in m]
                update_file(outcome)
                for s in outcome.lost_ellipses:
                    print(f"updated in full ('...' elision dropped): {s}")
                for m in doctests:
                    print(m)
                    failed = True
            else:
                for m in outcome.mismatches:
                    print(m, end="\n\n")
                failed = failed or bool(outcome.mismatches)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
