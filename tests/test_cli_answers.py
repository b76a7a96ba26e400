"""Answers that do not mislead (issue 23, item 4): what the help promises, what the text says."""

from __future__ import annotations

import ast
import inspect
import math
import re

import pytest

from friwalk_verify import cli, outcomes

_EXIT_NAMES = {name: getattr(outcomes, name) for name in dir(outcomes) if name.startswith("EXIT_")}


def _help(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    with pytest.raises(SystemExit) as exc:
        cli.main([*argv, "--help"])
    assert exc.value.code == 0
    return " ".join(capsys.readouterr().out.split())


def _listed(text: str) -> set[int]:
    """The codes named after 'exit status:' (and after 'any command:')."""
    tail = text.split("exit status:", 1)[1]
    return {int(n) for n in re.findall(r"(?:^|[:,;]|\band)\s*(\d+) (?=[a-z(-])", tail)}


def _returned(module: object) -> set[int]:
    """Every exit status the command module can return, read from its source: the ``EXIT_*``
    names it uses and the integer literals of its ``run``'s return statements."""
    source = inspect.getsource(module)  # type: ignore[arg-type]
    codes = {code for name, code in _EXIT_NAMES.items() if re.search(rf"\b{name}\b", source)}
    run = next(n for n in ast.walk(ast.parse(source))
               if isinstance(n, ast.FunctionDef) and n.name == "run")
    for node in ast.walk(run):
        if isinstance(node, ast.Return) and node.value is not None:
            codes |= {c.value for c in ast.walk(node.value)
                      if isinstance(c, ast.Constant) and type(c.value) is int}
    return codes


@pytest.mark.parametrize("name", sorted(cli.COMMANDS))
def test_every_help_lists_every_exit_status_it_can_return(
    name: str, capsys: pytest.CaptureFixture[str],
) -> None:
    text = _help(capsys, name)
    assert "exit status:" in text, f"{name} --help names no exit status"
    can = _returned(cli.COMMANDS[name]) | {outcomes.EXIT_INPUT_ERROR,  # argparse, InvalidArgument
                                           outcomes.EXIT_INTERNAL_ERROR, outcomes.EXIT_INTERRUPTED}
    if "--timeout" in text:  # the backstop of cli.main: an exhausted budget is inconclusive
        can.add(outcomes.EXIT_INCONCLUSIVE)
    assert can <= _listed(text), f"{name} --help omits {sorted(can - _listed(text))}"


def test_the_exit_status_reader_sees_a_missing_code() -> None:
    # the test above must fail for simulate's old help (it listed 0, 1, 2 beside --timeout)
    old = "exit status: 0 every run converged, 1 some run did not, 2 input error."
    assert _listed(old) == {0, 1, 2}
    assert _listed("exit status: 0 ok, 2 input error, 3 inconclusive (x). any command: 70 internal"
                   " error, 130 interrupted (Ctrl-C).") == {0, 2, 3, 70, 130}


def test_ci_help_says_verified_rests_on_the_closed_loop_certificate(
    capsys: pytest.CaptureFixture[str],
) -> None:
    text = _help(capsys, "ci")
    assert "require.verified = true check's verdict is verified: the closed-loop certificate" \
        in text
    assert "every obligation of th:StabProof" not in text


def test_ci_detail_names_the_closed_loop_certificate_the_verdict_rests_on(
    tmp_path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
) -> None:
    # 2.5*tanh(5*l): every obligation of the theorem is proved, yet a certified periodic orbit
    # refutes convergence; the detail used to read "all 7 obligations proved" under FAIL
    (tmp_path / "friwalk.toml").write_text(
        '[[candidate]]\nname = "steep"\ndelta = "2.5*tanh(5*l)"\nrequire.verified = true\n')
    monkeypatch.chdir(tmp_path)
    assert cli.main(["ci", "--no-progress"]) == outcomes.EXIT_REFUTED
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("steep"))
    assert row.split()[2:] == ["refuted", "verified", "refuted", "FAIL"]
    detail = next(line for line in out.splitlines() if "steep.verified:" in line)
    assert "verdict refuted: closed-loop certificate refuted (a periodic orbit" in detail
    assert "theorem obligations, which do not decide it: all 7 proved" in detail


def test_check_reports_the_printed_hypothesis_as_a_finding_about_the_paper(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert cli.main(["check", "pi/2*tanh(l)", "--no-simulation"]) == outcomes.EXIT_OK
    out = capsys.readouterr().out
    table, _, rest = out.partition("\n\n")
    assert "printed" not in table  # not a row beside the design's obligations
    assert "\nabout the paper, not this design (th:StabProof as printed; the verdict does not " \
           "rest on it):\n  printed_monotone (-sign(l) delta' >= 0): refuted: fails at l = 5" \
           in "\n" + rest
    assert out.rstrip().splitlines()[-1].startswith("verdict: verified")


def test_the_markdown_report_gives_the_paper_its_own_section() -> None:
    from friwalk_verify.check.verify import verify

    md = verify("pi/2*tanh(l)", simulation=False, gain=False).to_markdown()
    section = md.split("## About the paper: its printed hypotheses\n\n", 1)[1].split("\n## ")[0]
    assert section.startswith("A finding about the paper, not about this design")
    assert "printed_monotone" in section and "refuted" in section
    assert "## Printed reading" not in md


@pytest.mark.parametrize(("text", "hint"), [
    ("atan(2l)", "did you mean 2*l?"),
    ("2l", "did you mean 2*l?"),
    ("2 pi*l", "did you mean 2*pi?"),
    ("l(1 + l)", "did you mean l*(?"),
    ("(l + 1)(l - 1)", "did you mean )*(?"),
])
def test_a_parse_error_hints_at_implicit_multiplication(
    text: str, hint: str, capsys: pytest.CaptureFixture[str],
) -> None:
    assert cli.main(["check", text]) == outcomes.EXIT_INPUT_ERROR
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and hint in err and "explicit *" in err


@pytest.mark.parametrize("text", ["tanh l", "pi/2*tanh(l", "l +", "2*l)"])
def test_no_product_hint_where_no_product_was_meant(
    text: str, capsys: pytest.CaptureFixture[str],
) -> None:
    assert cli.main(["check", text]) == outcomes.EXIT_INPUT_ERROR
    assert "did you mean" not in capsys.readouterr().err


def test_simulate_names_segments_and_modes_as_its_json_does(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["simulate", "--delta", "pi/2*tanh(l)", "--l", "4", "--theta", "2"]
    assert cli.main([*argv, "--json"]) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data["modes"] == ["TURNING", "SLIDING"]
    assert cli.main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1] == "segments: " + " -> ".join(data["segments"])
    assert lines[2] == "modes: TURNING -> SLIDING"
    assert lines[0].startswith("converged: yes  time = length = 10.22948768  switches: 1")


def test_a_run_that_does_not_converge_says_why_it_stopped(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["simulate", "--delta", "pi/2*tanh(l)", "--l", "4", "--theta", "2", "--max-time", "0.5"]
    assert cli.main(argv) == outcomes.EXIT_REFUTED
    head = capsys.readouterr().out.splitlines()[0]
    assert "None" not in head
    assert head.startswith("converged: no  stopped at the time limit tau = 0.5 before entering "
                           "the ball max(|l~|, |theta~|) <= 1e-3 (a longer --max-time")


def test_derive_check_outside_the_checkout_says_what_it_needs(
    tmp_path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)  # no proofs/ here
    assert cli.main(["derive", "--check"]) == outcomes.EXIT_INPUT_ERROR
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "compares with the committed proofs/ of the friwalk-verify checkout" in err
    assert "run it from the checkout, or give --out DIR" in err


def test_a_run_that_slides_away_says_it_stopped_before_the_time_limit(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # pi/2*tanh(l - 0.5) + 0.3 has an equilibrium of its sliding motion at
    # l* = 0.5 + atanh(-0.6/pi) (check refutes it): the run slides there and ends, long before
    # the default limit of 200
    argv = ["simulate", "--delta", "pi/2*tanh(l - 0.5) + 0.3", "--l", "2", "--theta", "0"]
    assert cli.main(argv) == outcomes.EXIT_REFUTED
    out = capsys.readouterr().out.splitlines()
    head = out[0]
    assert re.fullmatch(r"converged: no  stopped at tau = [0-9.]+, before the time limit 200: "
                        r"the sliding motion ends away from the path .*", head), head
    assert "time limit tau" not in head
    final = next(line for line in out if line.startswith("final: "))
    assert float(final.split("l = ")[1].split(",")[0]) == pytest.approx(
        0.5 + math.atanh(-0.6 / math.pi), abs=1e-3)
