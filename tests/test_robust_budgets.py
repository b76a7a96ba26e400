"""Issue 12, section 1: every run ends within a stated budget; sizes are bounded with the limit
in the message; an exhausted budget is *inconclusive* (exit 3) with what was decided.

The bounds on how long a run takes are on this process's CPU time (``time.process_time``),
not the wall clock: a busy CI machine stretches the wall clock, not the work done before a
(wall-clock) budget ends a run, so they hold however loaded the machine is."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from friwalk_verify import cli
from friwalk_verify.budget import Budget, BudgetExhausted, backstop, check_timeout
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import json_schema

NESTED_SINH = "sinh(" * 63 + "l" + ")" * 63
MIN16 = "Min(" + ", ".join(["atan(l)"] + [f"atan({k}*l)" for k in range(2, 17)]) + ")"


def test_budget_expires_and_backstop_interrupts_a_loop_that_never_checks() -> None:
    budget = Budget.start(0.2)
    t0 = time.process_time()
    with pytest.raises(BudgetExhausted), backstop(budget, grace=0.0):
        while True:
            pass
    assert time.process_time() - t0 < 2.0
    assert budget.expired()
    with pytest.raises(BudgetExhausted, match="time budget of 0.2 s exhausted during x"):
        budget.check("x")


def test_nested_backstops_never_extend_the_outer_deadline() -> None:
    outer = Budget.start(0.3)
    t0 = time.process_time()
    with pytest.raises(BudgetExhausted), backstop(outer, grace=0.0):
        with backstop(Budget.start(50.0), grace=0.0):
            pass
        while True:
            pass
    assert time.process_time() - t0 < 2.0


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf"), 1e9, True, "5"])
def test_timeout_is_validated(bad: object) -> None:
    with pytest.raises(InvalidArgument, match="seconds"):
        check_timeout("--timeout", bad)


#: (argv, fragment of the one-line error): the structural limits refuse at once.
STRUCTURAL = [
    (["check", NESTED_SINH], "derivative of at most"),
    (["check", MIN16], "derivative of at most"),
    (["check", "atan(sinh(sinh(sinh(l))))"], "working precision"),
    (["check", "pi/2*tanh(sin(1e300*l))"], "working precision"),
    (["simulate", "--approach-angle", "1", "--l", "1e6", "--theta", "0"], "|l| <= 1000"),
    (["simulate", "--approach-angle", "1", "--l", "1e300", "--theta", "0"], "|l| <= 1000"),
    (["simulate", "--approach-angle", "1", "--l", "1", "--theta", "1e300"], "|theta| <= 1000"),
    (["simulate", "--approach-angle", "1", "--l", "1", "--theta", "0", "--mode", "sampled",
      "--rate", "1e5"], "at most 1000"),
    (["simulate", "--approach-angle", "1", "--sample", "1000000000"], "at most 1000000"),
    (["simulate", "--approach-angle", "1", "--l", "1", "--theta", "0", "--max-time", "1e300",
      "--mode", "sampled"], "controller steps"),
    (["check", "l", "--sample", "10000000"], "sample"),
    (["check", "l", "--timeout", "0"], "--timeout"),
    (["optimal", "--l", "1e300", "--theta", "0"], "|l|, |theta| <= 1000"),
    (["compare", "--l-range", "1e300", "1e301"], "|l|, |theta| <= 1000"),
    (["brakes", "--b-max", "1e300"], "1e4"),
    (["brakes", "--bisection-steps", "100000"], "[1, 60]"),
    (["synthesize", "--knots", "100000000", "--out", "/tmp"], "[2, 2000]"),
]


@pytest.mark.parametrize(("argv", "fragment"), STRUCTURAL, ids=lambda v: " ".join(v)[:50]
                         if isinstance(v, list) else v)
def test_sizes_beyond_the_limits_are_one_line_errors_in_seconds(
    argv: list[str], fragment: str, capsys: pytest.CaptureFixture[str]
) -> None:
    t0 = time.process_time()
    assert cli.main(argv) == 2
    assert time.process_time() - t0 < 20.0
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1, err


def test_check_timeout_is_inconclusive_with_what_was_decided(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The review's >60 s input ends at the budget: exit 3, the stage named."""
    t0 = time.process_time()
    status = cli.main(["check", "sin(l+log(8)+Max(Min(pi,tanh(l)),l,l,l)/l)", "--timeout", "3",
                       "--no-simulation"])
    elapsed = time.process_time() - t0
    out = capsys.readouterr().out
    assert status == cli.EXIT_INCONCLUSIVE
    assert elapsed < 3 + 10  # the budget, the grace period and the start-up
    assert "time budget of 3 s ran out during" in out
    assert "verdict: inconclusive" in out


def test_api_verify_keeps_a_refutation_found_before_the_deadline() -> None:
    from friwalk_verify.check.verify import verify

    report = verify("-pi/2*tanh(l)", simulation=True, sample=50000, timeout=8.0)
    # whatever stage the budget cut, the decided stages are kept; the refutation stands
    if report.budget is not None:
        assert report.budget["exhausted_during"] in ("gain", "simulation")
        assert "hypotheses" in report.budget["decided"]
    assert report.verdict == "refuted"


def test_ci_property_timeout_is_inconclusive_exit_3(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tmp_path / "friwalk.toml"
    cfg.write_text(
        '[[candidate]]\nname = "slow"\n'
        'delta = "sin(l+log(8)+Max(Min(pi,tanh(l)),l,l,l)/l)"\n'
        "timeout = 2\nrequire.verified = true\n"
    )
    junit = tmp_path / "junit.xml"
    t0 = time.process_time()
    status = cli.main(["ci", "--config", str(cfg), "--junit", str(junit), "--no-progress"])
    assert time.process_time() - t0 < 15
    out = capsys.readouterr().out
    assert status == cli.EXIT_INCONCLUSIVE, out
    assert "not decided: the time budget of 2 s ran out" in out
    assert "<error" in junit.read_text()


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ('tool = 5\n', "tool.friwalk-verify"),
        ('[tool.friwalk-verify]\n[[tool.friwalk-verify.candidate]]\nname = "a"\n'
         'delta = "l"\ndomain = [-1e7, 1]\nrequire.verified = true\n', "pyproject.toml:5"),
    ],
)
def test_pyproject_problems_are_one_line_errors(
    text: str, fragment: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    (tmp_path / "pyproject.toml").write_text(text)
    monkeypatch.chdir(tmp_path)
    status = cli.main(["ci", "--config", "pyproject.toml"])
    err = capsys.readouterr().err
    assert status == 2 and fragment in err and len(err.strip().splitlines()) == 1, err


def test_find_project_file_with_a_non_table_tool(tmp_path: Path) -> None:
    from friwalk_verify.ci.config import find_project_file

    (tmp_path / "pyproject.toml").write_text("tool = 5\n")
    with pytest.raises(InvalidArgument, match="friwalk.toml or a pyproject.toml"):
        find_project_file(tmp_path)


@pytest.mark.parametrize(
    ("body", "line", "fragment"),
    [
        (b'[[candidate]]\nname = "a\xff"\n', 2, "UTF-8"),
        (b'[[candidate]]\nname = "a"\ndelta = "l"\ndomain = [-1e7, 1]\n'
         b'require.verified = true\n', 4, "<= 1000"),
        (b'[[candidate]]\nname = "a"\ndelta = "l"\ncurvature = 2.0\n'
         b'require.verified = true\n', 4, "curvature*R*max|l| < 1"),
        (b'[[candidate]]\nname = "a"\ndelta = "l"\n'
         b'require.switching_rate = { max = 40.0, sample_rate = 1e5 }\n', 4, "<= 1000"),
        (b'[[candidate]]\nname = "a"\ndelta = "l"\ndomain = [-5000, 5000]\n'
         b'require.converged_fraction = 0.9\n', 4, "<= 1000 (normalised l)"),
        (b'[[candidate]]\nname = "a"\ndelta = "l"\n'
         b'require.converged_fraction = { min = 0.9, l_range = [-5000, 5000] }\n', 4,
         "initial |l| <= 1000"),
        (b'[[candidate]]\nname = "a"\ndelta = "l"\ntimeout = -1\nrequire.verified = true\n',
         4, "timeout"),
        (b'[[candidate]]\nname = "a"\ndelta = "Min(l, 0**-1)"\nrequire.verified = true\n',
         3, "finite real"),
    ],
)
def test_config_values_are_checked_at_load_with_file_and_line(
    body: bytes, line: int, fragment: str, tmp_path: Path
) -> None:
    from friwalk_verify.ci.config import load_project

    cfg = tmp_path / "friwalk.toml"
    cfg.write_bytes(body)
    with pytest.raises(InvalidArgument) as info:
        load_project(cfg)
    assert f"friwalk.toml:{line}:" in str(info.value) and fragment in str(info.value)


def test_config_from_dev_zero_is_bounded() -> None:
    from friwalk_verify.ci.config import load_project

    t0 = time.process_time()
    with pytest.raises(InvalidArgument, match="at most 1048576 bytes"):
        load_project("/dev/zero")
    assert time.process_time() - t0 < 2.0


def test_the_budget_caps_the_closed_loop_certificate_and_the_report_stays_valid() -> None:
    """A saturation needs the box cover and is never decided by it (its exit sets have no
    certified turn), so with a work budget of 200000 arc enclosures (minutes of work on any
    machine) the time budget ends it: the verdict that rests on it is inconclusive (never
    verified), the report says the budget ran out during the closed loop, and it still
    validates against the published schema.  (π/2·tanh(1.25 l̃), used here before, is proved in
    782 enclosures, about 3 s: a faster machine would have proved it within the budget.)"""
    import json

    import jsonschema

    from friwalk_verify.check.verify import verify

    t0 = time.process_time()
    report = verify("Max(Min(3*l, 1.4), -1.4)", simulation=False, gain=False, timeout=4.0,
                    effort=200000)
    assert time.process_time() - t0 < 4.0 + 10.0
    data = report.to_dict()
    assert data["closed_loop"]["status"] == "inconclusive"
    assert data["budget"]["exhausted_during"] == "closed_loop"
    assert report.verdict == "inconclusive"
    schema = json.loads(json_schema("check"))
    jsonschema.validate(report.to_dict(), schema)


def test_a_budget_spent_before_the_closed_loop_leaves_it_undecided() -> None:
    from friwalk_verify.certify.closed_loop.certificate import not_decided
    from friwalk_verify.check.stages import undecided

    cert = not_decided((-3.0, 2.0), detail=undecided(BudgetExhausted("lyapunov", 1.0)).detail)
    assert cert.status.value == "inconclusive"
    assert cert.region == (-5.0, 4.0)  # [min(lo, 0) - 2, max(hi, 0) + 2]
    assert "ran out during lyapunov" in cert.detail


def test_the_longest_delta_synthesize_can_export_passes_the_derivative_limit() -> None:
    """synthesize's output (2 atan of a hinge sum, at most 2000 characters, the parser's limit)
    must stay checkable: the structural limit is for nesting and many-argument Min/Max, which
    the refusals above exercise, not for a long sum of two-argument hinges."""
    from friwalk_verify.model.expression import MAX_LENGTH, parse_expression
    from friwalk_verify.model.expression_tree import MAX_DERIVATIVE_COST, derivative_cost

    terms, k = [], 0
    head = "2*atan(10.3993388483764*l"
    while True:
        knot = f"{0.002 * (k + 1) ** 2:.15g}"
        term = (f" + (-0.{k + 1:014d})*(Max(0,l-{knot})-Max(0,-l-{knot}))")
        if len(head) + sum(map(len, terms)) + len(term) + 1 > MAX_LENGTH:
            break
        terms.append(term)
        k += 1
    text = head + "".join(terms) + ")"
    assert len(text) <= MAX_LENGTH and k > 20
    assert derivative_cost(parse_expression(text)) <= MAX_DERIVATIVE_COST
    assert derivative_cost(parse_expression(MIN16)) > MAX_DERIVATIVE_COST
    assert derivative_cost(parse_expression(NESTED_SINH)) > MAX_DERIVATIVE_COST


def test_a_lost_backstop_signal_fires_again() -> None:
    """A BudgetExhausted raised where it cannot propagate (here: swallowed by a handler, as in a
    gc callback) is followed by another one; a broad ``except Exception`` cannot swallow it."""
    swallowed = 0
    t0 = time.process_time()
    with pytest.raises(BudgetExhausted), backstop(Budget.start(0.2), grace=0.0):
        while True:
            try:
                while True:
                    pass
            except Exception:  # noqa: BLE001 - what a careless library does
                pytest.fail("BudgetExhausted must not be an Exception")
            except BudgetExhausted:
                swallowed += 1
                if swallowed == 1:
                    continue  # lost once; the next signal must come
                raise
    assert swallowed == 2
    assert time.process_time() - t0 < 3.0


def test_the_backstop_does_not_raise_inside_a_finaliser_a_gc_callback_or_an_import(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Where an exception would be reported as unraisable (and lost) or would leave a module half
    imported, the backstop's signal handler waits for the next signal (budget._safe_point)."""
    import gc
    import sys

    from friwalk_verify.budget import _safe_point

    seen: dict[str, bool] = {}

    class Finalised:
        def __del__(self) -> None:
            seen["__del__"] = _safe_point(sys._getframe())

    def on_gc(phase: str, info: dict[str, int]) -> None:
        if phase == "start" and "gc" not in seen:
            seen["gc"] = _safe_point(sys._getframe())

    Finalised()  # collected at once (no reference kept)
    gc.callbacks.append(on_gc)
    try:
        gc.collect()
    finally:
        gc.callbacks.remove(on_gc)
    seen["plain"] = _safe_point(sys._getframe())
    (tmp_path / "half_imported.py").write_text(
        "import sys\nfrom friwalk_verify.budget import _safe_point\n"
        "SAFE = _safe_point(sys._getframe())\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import half_imported  # type: ignore[import-not-found]

    seen["import"] = half_imported.SAFE
    assert seen == {"__del__": False, "gc": False, "plain": True, "import": False}


def test_a_backstop_entered_during_an_import_still_fires(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Only the frames entered since the block began count (budget._safe_point stops at the
    ``with`` statement): a module whose top-level code runs a backstopped loop is interrupted."""
    (tmp_path / "loops_at_import.py").write_text(
        "from friwalk_verify.budget import Budget, BudgetExhausted, backstop\n"
        "FIRED = False\n"
        "try:\n"
        "    with backstop(Budget.start(0.2), grace=0.0):\n"
        "        while True:\n"
        "            pass\n"
        "except BudgetExhausted:\n"
        "    FIRED = True\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    t0 = time.process_time()
    import loops_at_import  # type: ignore[import-not-found]

    assert loops_at_import.FIRED
    assert time.process_time() - t0 < 30.0  # generous: it ends 0.2 s after the start
