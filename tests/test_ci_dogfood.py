"""The project's own CI runs ``friwalk-verify ci --config examples/friwalk.toml``.

The paper's ``pi/2 tanh(l)`` must pass every property; ``pi/2 tanh(2 l)`` is marked expected to
fail and must fail ``feasible`` (the largest feasible k in ``pi/2 tanh(k l)`` is ~1.1968;
closed-form second route below); the run exits 0 and the JUnit XML has one case per property.
"""

from __future__ import annotations

import importlib.util
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from friwalk_verify import cli
from friwalk_verify.ci.config import load_project

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "friwalk.toml"
NEEDED = ("friwalk_verify.check.verify", "friwalk_verify.hybrid.simulation")
MISSING = [m for m in NEEDED if importlib.util.find_spec(m) is None]
needs_modules = pytest.mark.skipif(bool(MISSING),
                                   reason=f"not available: {', '.join(MISSING)} missing")


def max_turn_demand_of_tanh(k: float) -> float:
    """max |u_eq| of pi/2 tanh(k l) on a straight path, by substituting x = k l:
    u_eq = k * g(x) with g(x) = pi/2 sech(x)^2 sin(pi/2 tanh x); g maximised on a fine grid."""
    x = np.linspace(0.0, 6.0, 600001)
    g = math.pi / 2 / np.cosh(x) ** 2 * np.sin(math.pi / 2 * np.tanh(x))
    return k * float(np.max(g))


def test_example_project_file_is_valid_and_says_what_the_test_expects() -> None:
    config = load_project(EXAMPLE)
    by = {c.name: c for c in config.candidates}
    assert by["paper"].expect == "pass" and by["steep"].expect == "fail"
    assert by["paper"].delta.text == "pi*tanh(l)/2"
    assert [r.name for r in by["steep"].requirements] == ["feasible"]
    # second route for the expectation itself: the closed-form turn demand of tanh(k l)
    assert max_turn_demand_of_tanh(1.0) < 1.0 - 0.15 < 1.0 < max_turn_demand_of_tanh(2.0)
    assert math.isclose(max_turn_demand_of_tanh(1.0), 0.8355, abs_tol=1e-4)


@pytest.mark.slow
@needs_modules
def test_ci_on_the_example_passes_the_paper_delta_and_fails_the_steep_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("CI", "true")
    junit = tmp_path / "junit.xml"
    status = cli.main(["ci", "--config", str(EXAMPLE), "--junit", str(junit)])
    out = capsys.readouterr().out
    assert status == 0, out
    root = ET.parse(junit).getroot()
    cases = {(c.get("classname"), c.get("name")): c for c in root.iter("testcase")}
    config = load_project(EXAMPLE)
    expected = {(f"friwalk.{c.name}", r.name) for c in config.candidates for r in c.requirements}
    assert set(cases) == expected and len(cases) == len(list(root.iter("testcase")))
    for (classname, _), case in cases.items():
        children = [child.tag for child in case]
        if classname == "friwalk.paper":
            assert children == ["system-out"], ET.tostring(case, encoding="unicode")
    steep = cases[("friwalk.steep", "feasible")]
    assert [child.tag for child in steep] == ["skipped"]
    assert steep.find("skipped").get("type") == "xfail"  # type: ignore[union-attr]
    rows = [line.split() for line in out.splitlines()]
    assert any(r[:2] == ["steep", "(expect"] and r[-1] == "XFAIL" for r in rows)
    paper_rows = [r for r in rows if r and r[0] == "paper"]
    assert len(paper_rows) == 6 and all(r[-1] == "PASS" for r in paper_rows)


@pytest.mark.slow
@needs_modules
def test_the_console_command_in_a_fresh_process_writes_the_same_junit(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    """Determinism across processes, through ``python -m friwalk_verify`` (what CI runs)."""
    here, there = tmp_path / "here.xml", tmp_path / "there.xml"
    assert cli.main(["ci", "--config", str(EXAMPLE), "--junit", str(here)]) == 0
    capsys.readouterr()
    env = {**os.environ, "CI": "true"}
    done = subprocess.run(
        [sys.executable, "-m", "friwalk_verify", "ci", "--config", str(EXAMPLE), "--junit",
         str(there)], capture_output=True, text=True, env=env, timeout=300, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stderr == ""  # no progress bar under CI=true
    assert "6 passed, 1 xfailed: OK" in done.stdout
    assert here.read_bytes() == there.read_bytes()
