"""The CI runner's logic (properties, expected failures, JUnit, the command) against test doubles.

The verifier and simulator are replaced here by small fakes (``sys.modules`` entries) so that
the bookkeeping -- pass / fail / xfail strict / error, exit status, JUnit counts, determinism --
is tested independently of their numerics; ``test_ci_dogfood.py`` runs the real ones.
"""

from __future__ import annotations

import math
import sys
import types
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from friwalk_verify import cli
from friwalk_verify import outcomes as exits
from friwalk_verify.ci.config import loads_project
from friwalk_verify.ci.junit import to_junit_xml
from friwalk_verify.ci.properties import evaluate_project
from friwalk_verify.commands import ci as ci_command
from friwalk_verify.outcomes import Outcome, Status

# Certified-looking bounds the fake verifier reports, per delta text.  For pi/2 tanh(k l) the
# true max |u_eq| is k * 0.83548... (substitute x = k l); 0.8356 and 1.672 are upper bounds.
FAKE = {
    "pi*tanh(l)/2": ("verified", True, 0.8356),
    "pi*tanh(2*l)/2": ("refuted", False, 1.672),
    "pi*tanh(l/2)/2": ("verified", True, 0.2),  # a wrong "bound": the true max is ~0.418
}


def fake_report(text: str) -> Any:
    verdict, feasible, bound = FAKE[text]
    proved = Outcome(status=Status.PROVED, method="fake", detail="fake proof")
    refuted = Outcome(status=Status.REFUTED, method="fake", counterexample={"l": 1.0},
                      detail="fake counterexample")
    return types.SimpleNamespace(
        verdict=verdict, feasible=feasible, feasibility=proved if feasible else refuted,
        turn_demand_bound=bound, turn_demand_max=bound - 1e-4, turn_demand_argmax=0.58,
        infeasible_intervals=() if feasible else ((0.1, 0.6),),
        hypotheses={"sign": proved}, lyapunov={"manifold": proved if feasible else refuted})


def fake_verify(delta: Any, *, domain: Any, curvature: Any, params: Any, simulation: bool,
                seed: int, gain: bool, closed_loop: bool = True) -> Any:
    assert simulation is False and gain is False and isinstance(closed_loop, bool)
    return fake_report(delta.text)


def fake_simulate_batch(*, delta: Any, initial_states: np.ndarray, mode: str, params: Any,
                        sample_rate: float = 50.0) -> Any:
    states = np.asarray(initial_states)
    converged = np.abs(states[:, 0]) < 4.0  # "diverges" from |l| >= 4
    return types.SimpleNamespace(
        n=len(states), initial_states=states, converged=converged,
        converged_fraction=float(np.mean(converged)),
        time=np.abs(states[:, 0]) + 1.0, length=2.0 * (np.abs(states[:, 0]) + 1.0),
        switches=np.full(len(states), 10 if mode == "sampled" else 2),
        switch_rate=np.abs(states[:, 0]) if mode == "sampled" else None,
        counterexamples=states[~converged])


@pytest.fixture
def fakes(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "friwalk_verify.check.verify",
                        types.SimpleNamespace(verify=fake_verify))
    monkeypatch.setitem(sys.modules, "friwalk_verify.hybrid.simulation",
                        types.SimpleNamespace(simulate_batch=fake_simulate_batch))


PROJECT = """\
[[candidate]]
name = "paper"
delta = "pi/2*tanh(l)"
require.verified = true
require.feasible = true
require.turn_demand_margin = 0.15
require.converged_fraction = { min = 1.0, samples = 20, seed = 4, l_range = [-3, 3] }
require.switching_rate = { max = 20, samples = 5, l_range = [1, 2] }

[[candidate]]
name = "steep"
delta = "pi/2*tanh(2*l)"
expect = "fail"
require.verified = true
require.feasible = true
"""


def run_text(text: str) -> Any:
    return evaluate_project(loads_project(text, source="friwalk.toml"))


def outcomes(result: Any) -> dict[str, str]:
    return {f"{p.candidate}.{p.name}": p.outcome for p in result.properties}


def test_passing_and_expected_failing_candidates(fakes: None) -> None:
    result = run_text(PROJECT)
    assert outcomes(result) == {
        "paper.verified": "passed", "paper.feasible": "passed",
        "paper.turn_demand_margin": "passed", "paper.converged_fraction": "passed",
        "paper.switching_rate": "passed", "steep.verified": "xfailed",
        "steep.feasible": "xfailed"}
    assert result.ok
    by = {f"{p.candidate}.{p.name}": p for p in result.properties}
    assert by["paper.verified"].status is Status.PROVED
    assert by["steep.feasible"].status is Status.REFUTED
    assert by["paper.converged_fraction"].status is Status.SAMPLED
    margin = by["paper.turn_demand_margin"]
    assert math.isclose(margin.measured, 1.0 - 0.8356) and margin.status is Status.PROVED
    # switches per second from the fake's |l| switches per unit tau, tau = |v| t / R
    # (R = 0.3 m, v = 0.5 m/s)
    states = loads_project(PROJECT).candidates[0].requirements[4].initial_states()
    expected = np.max(np.abs(states[:, 0])) * 0.5 / 0.3
    assert math.isclose(by["paper.switching_rate"].measured, expected)


def test_failures_and_strict_xpass(fakes: None) -> None:
    text = PROJECT.replace("min = 1.0", "min = 0.5").replace("l_range = [-3, 3]",
                                                             "l_range = [-8, 8]")
    result = run_text(text)
    assert result.ok  # 0.5 of states with |l| < 4 in [-8, 8]: fraction ~ 0.5
    frac = [p for p in result.properties if p.name == "converged_fraction"][0]
    assert frac.detail.count("did not") == 1 and frac.passed is (frac.measured >= 0.5)
    strict = run_text(PROJECT.replace("l_range = [-3, 3]", "l_range = [-8, 8]"))
    assert outcomes(strict)["paper.converged_fraction"] == "failed" and not strict.ok
    xpass = run_text(PROJECT.replace('delta = "pi/2*tanh(2*l)"', 'delta = "pi/2*tanh(l)"'))
    assert {v for k, v in outcomes(xpass).items() if k.startswith("steep")} == {"xpassed"}
    assert not xpass.ok and not xpass.candidates[1].ok and xpass.candidates[0].ok


def test_a_missing_module_is_an_error_never_a_pass_nor_an_expected_failure(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setitem(sys.modules, "friwalk_verify.check.verify", None)  # import fails
    monkeypatch.setitem(sys.modules, "friwalk_verify.hybrid.simulation", None)
    result = run_text(PROJECT)
    assert set(outcomes(result).values()) == {"error"}
    assert not result.ok and not result.candidates[1].ok  # the xfail candidate too
    details = {p.detail.split(" (")[0].split(";")[0] for p in result.properties}
    assert all(d.startswith("evaluation failed: ModuleNotFoundError") for d in details)
    assert {"friwalk_verify.check.verify" in d for d in details} == {True, False}


def test_a_certified_bound_below_the_sampled_turn_demand_is_reported_as_an_error(
    fakes: None,
) -> None:
    result = run_text('[[candidate]]\nname = "x"\ndelta = "pi/2*tanh(l/2)"\n'
                      "require.turn_demand_margin = 0.1\n")
    (p,) = result.properties
    assert p.outcome == "error" and "cross-check failed" in p.detail


def test_a_feasibility_cross_check_failure_in_verify_is_an_error_not_a_proved_margin(
    fakes: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    broken = fake_report("pi*tanh(l)/2")
    broken.feasibility = Outcome(status=Status.INCONCLUSIVE, method="fake",
                                 detail="internal disagreement: sampled |u_eq| exceeds the bound")
    monkeypatch.setitem(sys.modules, "friwalk_verify.check.verify",
                        types.SimpleNamespace(verify=lambda delta, **kw: broken))
    result = run_text('[[candidate]]\nname = "x"\ndelta = "pi/2*tanh(l)"\n'
                      "require.turn_demand_margin = 0.1\n")
    (p,) = result.properties
    assert p.outcome == "error" and "internal disagreement" in p.detail and not result.ok


def test_sampled_states_are_deterministic_for_a_seed_and_inside_the_box() -> None:
    req = loads_project(PROJECT).candidates[0].requirements[3]
    a, b = req.initial_states(), req.initial_states()
    assert a.shape == (20, 2) and np.array_equal(a, b)
    assert np.all((a[:, 0] >= -3) & (a[:, 0] <= 3) & (np.abs(a[:, 1]) <= math.pi))
    other = loads_project(PROJECT.replace("seed = 4", "seed = 5")).candidates[0].requirements[3]
    assert not np.array_equal(a, other.initial_states())


def test_junit_has_one_case_per_property_right_counts_and_is_deterministic(fakes: None) -> None:
    text = PROJECT.replace("min = 1.0", "min = 1.0").replace("l_range = [-3, 3]",
                                                             "l_range = [-8, 8]")
    first = to_junit_xml(run_text(text))
    assert first == to_junit_xml(run_text(text))
    root = ET.fromstring(first)
    suite = root.find("testsuite")
    assert suite is not None
    cases = suite.findall("testcase")
    assert [(c.get("classname"), c.get("name")) for c in cases] == [
        ("friwalk.paper", "verified"), ("friwalk.paper", "feasible"),
        ("friwalk.paper", "turn_demand_margin"), ("friwalk.paper", "converged_fraction"),
        ("friwalk.paper", "switching_rate"), ("friwalk.steep", "verified"),
        ("friwalk.steep", "feasible")]
    config = loads_project(text, source="friwalk.toml")
    lines = [str(r.line) for c in config.candidates for r in c.requirements]
    assert [c.get("line") for c in cases] == lines and {c.get("file") for c in cases} == {
        "friwalk.toml"}
    fraction_line = [i + 1 for i, row in enumerate(text.splitlines())
                     if row.startswith("require.converged_fraction")]
    assert lines[3] == str(fraction_line[0])
    kinds = [[child.tag for child in c] for c in cases]
    assert kinds[3] == ["failure"] and kinds[5] == kinds[6] == ["skipped"]
    assert kinds[0] == ["system-out"]
    for node in (root, suite):
        assert (node.get("tests"), node.get("failures"), node.get("errors"),
                node.get("skipped")) == ("7", "1", "0", "2")


def write(tmp_path: Path, text: str, name: str = "friwalk.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_command_exit_status_table_and_junit(fakes: None, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    config = write(tmp_path, PROJECT)
    junit = tmp_path / "out" / "junit.xml"
    junit.parent.mkdir()
    assert cli.main(["ci", "--config", str(config), "--junit", str(junit)]) == 0
    out = capsys.readouterr()
    assert out.err == ""  # no progress bar: stderr is not a terminal
    rows = [line.split() for line in out.out.splitlines()]
    assert ["paper", "turn_demand_margin", "0.1644", ">=", "0.15", "proved", "PASS"] in rows
    assert ["steep", "(expect", "fail)", "feasible", "infeasible", "feasible", "refuted",
            "XFAIL"] in rows
    assert ET.parse(junit).getroot().get("tests") == "7"
    bad = write(tmp_path, PROJECT.replace('expect = "fail"', ""))
    assert cli.main(["ci", "--config", str(bad)]) == exits.EXIT_REFUTED
    assert "FAILED (candidates: steep)" in capsys.readouterr().out


def test_command_input_errors_exit_2_with_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    config = write(tmp_path, PROJECT.replace("feasible = true", "feasible = 1", 1))
    assert cli.main(["ci", "--config", str(config)]) == exits.EXIT_INPUT_ERROR
    err = capsys.readouterr().err.strip()
    assert err == (f"friwalk-verify ci: error: {config}:5: candidate[0].require.feasible=1: "
                   "expected true or false")
    monkeypatch.chdir(tmp_path / "..")
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.chdir(empty)
    assert cli.main(["ci"]) == exits.EXIT_INPUT_ERROR
    assert "friwalk.toml or a pyproject.toml" in capsys.readouterr().err


def test_command_finds_the_config_in_the_working_directory(
    fakes: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    write(tmp_path, "[tool.friwalk-verify]\n" + PROJECT.replace(
        "[[candidate]]", "[[tool.friwalk-verify.candidate]]"), "pyproject.toml")
    monkeypatch.chdir(tmp_path)
    assert cli.main(["ci"]) == 0
    assert "pyproject.toml" in capsys.readouterr().out.splitlines()[0]
    write(tmp_path, PROJECT.replace('expect = "fail"', ""))  # friwalk.toml wins
    assert cli.main(["ci"]) == 1


class Tty:
    def __init__(self) -> None:
        self.text = ""

    def write(self, s: str) -> None:
        self.text += s

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize(("ci_env", "shown"), [(None, True), ("true", False), ("1", False),
                                               ("false", True)])
def test_progress_bar_only_on_a_terminal_outside_ci(
    fakes: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, ci_env: str | None,
    shown: bool,
) -> None:
    if ci_env is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci_env)
    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    monkeypatch.setattr(ci_command, "PROGRESS_DELAY", 0.0)  # the fakes make the run short
    assert cli.main(["ci", "--config", str(write(tmp_path, PROJECT))]) == 0
    assert ("7/7" in tty.text) is shown
    assert ("[" in tty.text) is shown


def test_short_runs_show_no_progress_bar_even_on_a_terminal(
    fakes: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("CI", raising=False)
    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    monkeypatch.setattr(ci_command, "PROGRESS_DELAY", 3600.0)
    assert cli.main(["ci", "--config", str(write(tmp_path, PROJECT))]) == 0
    assert tty.text == ""


def test_table_lists_every_property_with_measured_value_and_bound(fakes: None) -> None:
    table = ci_command.format_table(run_text(PROJECT))
    lines = table.splitlines()
    assert lines[0].split() == ["candidate", "property", "measured", "required", "obtained",
                                "result"]
    assert sum(1 for line in lines if line.startswith(("paper ", "steep "))) == 7


def test_length_ratio_is_the_worst_ratio_to_the_closed_form_optimum(fakes: None) -> None:
    from friwalk_verify.optimal.dubins_line import dubins_to_line

    text = ('[[candidate]]\nname = "x"\ndelta = "pi/2*tanh(l)"\n'
            "require.length_ratio = { max = 100, samples = 6, seed = 9, l_range = [1, 6] }\n")
    (p,) = run_text(text).properties
    states = loads_project(text).candidates[0].requirements[0].initial_states()
    # the fake counts |l| >= 4 as not converged: an infinite ratio, so the property fails
    ratios = [2.0 * (abs(l) + 1.0) / dubins_to_line(l, th).length if abs(l) < 4 else math.inf
              for l, th in states]
    assert p.measured == max(ratios) and p.status is Status.SAMPLED
    assert p.passed is (max(ratios) <= 100)
    assert any(math.isinf(r) for r in ratios) and p.outcome == "failed"


def test_json_output_is_strict_json_with_infinite_ratios_as_text(
    fakes: None, tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    import json

    text = ('[[candidate]]\nname = "x"\ndelta = "pi/2*tanh(l)"\n'
            "require.length_ratio = { max = 100, samples = 6, seed = 9, l_range = [1, 6] }\n")
    out = tmp_path / "r.json"
    assert cli.main(["ci", "--config", str(write(tmp_path, text)), "--json", str(out)]) == 1
    capsys.readouterr()
    data = json.loads(out.read_text(), parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))
    (prop,) = data["candidates"][0]["properties"]
    assert data["ok"] is False and prop["measured"] is None and prop["outcome"] == "failed"


def test_a_verifier_failure_is_an_error_of_each_verify_property_and_verify_runs_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls = []

    def broken(delta: Any, **kw: Any) -> Any:
        calls.append(delta.text)
        raise FloatingPointError("enclosure diverged")

    monkeypatch.setitem(sys.modules, "friwalk_verify.check.verify",
                        types.SimpleNamespace(verify=broken))
    result = run_text(PROJECT.replace('expect = "fail"\n', ""))
    verify_props = [p for p in result.properties if p.name in ("verified", "feasible",
                                                                 "turn_demand_margin")]
    assert {p.outcome for p in verify_props} == {"error"}
    assert all(p.detail == "evaluation failed: FloatingPointError: enclosure diverged"
               for p in verify_props)
    assert calls == ["pi*tanh(l)/2", "pi*tanh(2*l)/2"]


def test_output_files_in_missing_directories_are_input_errors_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    config = write(tmp_path, PROJECT)
    for flag in ("--junit", "--json"):
        target = str(tmp_path / "missing" / "out")
        assert cli.main(["ci", "--config", str(config), flag, target]) == exits.EXIT_INPUT_ERROR
        out = capsys.readouterr()
        assert out.out == "" and f"{flag}=" in out.err
