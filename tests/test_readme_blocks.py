"""Every console block of README.md and docs/ is executed and must match (issue 13, section 1).

The runner and its normalisation are documented in ``tests/readme_blocks.py``; refresh the
expected outputs with ``make readme`` (this test only compares, it never rewrites).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from readme_blocks import (
    ABS_TOL,
    REL_TOL,
    ROOT,
    matches,
    normalise,
    numbers_match,
    parse_blocks,
    parse_commands,
    run_file,
)

DOCUMENTS = sorted([ROOT / "README.md", *(ROOT / "docs").rglob("*.md")])


def _status() -> str:
    try:
        return subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"],
                              cwd=ROOT, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return ""


@pytest.mark.slow
@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_console_blocks_match(path: Path, tmp_path: Path) -> None:
    before = _status()
    outcome = run_file(path, scratch=tmp_path)
    assert outcome.mismatches == [], "\n\n".join(
        [*outcome.mismatches, "refresh with: make readme (after checking the new output)"])
    assert _status() == before  # following the document leaves nothing in the checkout


def test_every_skipped_block_says_why() -> None:
    for path in DOCUMENTS:
        for block in parse_blocks(path):
            for verb in ("skip", "long"):
                reason = block.directive(verb)
                assert reason is None or len(reason) > 10, f"{block.label}: {verb} without reason"


def test_long_blocks_are_few() -> None:
    long = [b.label for p in DOCUMENTS for b in parse_blocks(p) if b.directive("long") is not None]
    assert len(long) <= 7, long


def test_every_console_block_parses_into_commands() -> None:
    n = 0
    for path in DOCUMENTS:
        for block in parse_blocks(path):
            if block.info == "console":
                assert parse_commands(block), block.label
                n += 1
    assert n >= 25


def test_ellipsis_and_normalisation(tmp_path: Path) -> None:
    assert matches(["a", "...", "d"], ["a", "b", "c", "d"])
    assert matches(["a", "...", "b"], ["a", "b"])
    assert not matches(["a", "...", "d"], ["a", "b", "c"])
    assert matches(["x = ... + 1"], ["x = 2*y + 1"]) and not matches(["x = ... + 1"], ["x = 2"])
    assert normalise("3 passed in 17.74s  \n\n") == ["3 passed in <T>s"]
    assert normalise("3 passed in 286.10s (0:04:46)") == ["3 passed in <T>s"]
    assert normalise("28 certificates in 54.7 s.") == ["28 certificates in <T>s."]
    assert normalise(f"wrote {tmp_path}/a.png", tmp_path) == ["wrote ./a.png"]
    assert not matches(normalise("1.0703"), normalise("1.0772"))  # not within the tolerance


def test_numbers_compare_within_the_documented_tolerance() -> None:
    assert (REL_TOL, ABS_TOL) == (1e-9, 1e-12)  # the values the docstring and README state
    # off in the 15th/16th significant digit (two CPUs' last digits): the same number
    assert matches(["time = length = 4.909237235811231"], ["time = length = 4.90923723581123"])
    assert matches(['{"max": 16.931981784743176, "mean": 1}'],
                   ['{"max": 16.931981784743172, "mean": 1}'])
    # off in the 5th: a different number
    assert not matches(["time = length = 4.9092"], ["time = length = 4.9093"])
    assert not matches(["x = 1.234567"], ["x = 1.234667"])
    # below the absolute floor both are zero
    assert matches(["final: l = -2.22e-16, theta = 0"], ["final: l = 4.44e-16, theta = 0"])
    assert not matches(["final: l = -2.22e-6"], ["final: l = 4.44e-6"])
    # counts are exact; words are compared exactly, numbers in words are words
    assert not matches(["switches: 95"], ["switches: 96"])
    assert not matches(["converged: True"], ["converged: False"])
    assert not matches(["segments: TURN_LEFT 1"], ["segments: TURN_RIGHT 1"])
    assert not matches(["commit 0d297ba"], ["commit 0d297bb"])
    assert not matches(["1 passed"], ["1 failed"])
    # the tolerance and the ellipsis together, and the number's position is kept
    assert matches(["l = 1.0000000000001 ... t = 2"], ["l = 1 and then t = 2.0000000000001"])
    assert not matches(["a 1 b 2"], ["a 2 b 1"])
    assert numbers_match(1e12, 1e12 + 1) and not numbers_match(1e12, 1e12 + 1e4)


def test_a_doctest_block_uses_the_same_tolerance(tmp_path: Path) -> None:
    doc = tmp_path / "x.md"
    doc.write_text("```python\n>>> 0.1 + 0.2\n0.3\n>>> 2 / 3\n0.6666666666666667\n```\n"
                   "```python\n>>> 2 / 3\n0.6667\n```\n")
    outcome = run_file(doc, scratch=tmp_path / "s")
    assert outcome.ran == 2 and len(outcome.mismatches) == 1, outcome.mismatches
    assert "x.md:7" in outcome.mismatches[0]  # the second block (its fence on line 7)


def test_a_multiline_command_and_its_output_are_split(tmp_path: Path) -> None:
    doc = tmp_path / "x.md"
    doc.write_text('```console\n$ python -c "\nprint(1)"\n1\n$ echo $?\n0\n```\n')
    (block,) = parse_blocks(doc)
    first, second = parse_commands(block)
    assert first.text == 'python -c "\nprint(1)"' and first.expected == ("1",)
    assert second.text == "echo $?" and second.expected == ("0",)


def test_a_wrong_expected_output_is_reported(tmp_path: Path) -> None:
    doc = tmp_path / "x.md"
    doc.write_text("```console\n$ echo hello\nhello\n$ false\n$ echo $?\n0\n```\n")
    outcome = run_file(doc, scratch=tmp_path / "s")
    assert len(outcome.mismatches) == 1 and "echo $?" in outcome.mismatches[0]
