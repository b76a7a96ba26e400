"""Issue 12, section 2: a property test drives the CLI and the API with generated inputs.

Two kinds of input: grammar-valid expression trees (every allowed function, literals from 0 to
``1e300``, negative numbers, powers) and junk (arbitrary Unicode, and token soup that mixes the
grammar's tokens with Python syntax an attacker would try).  The only admissible outcomes are an
answer (a report, exit 0/1/3) or one :class:`~friwalk_verify.errors.InvalidArgument` (exit 2,
one line on stderr, no traceback), within the stated budget.  Any other exception, an internal
error (exit 70) or a run past its budget fails the test.

The examples are bounded (``max_examples``) and derandomised, so the suite's run time and its
result do not depend on the Hypothesis database.  ``capsys`` is read (and so reset) in every
example, which is why the function-scoped-fixture health check is off.
"""

from __future__ import annotations

import time
import warnings

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from friwalk_verify import cli
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction, l_symbol
from friwalk_verify.model.expression_tree import ALLOWED_FUNCTIONS

#: Hypothesis installs a garbage-collector callback (it times gc); a backstop signal that lands
#: there raises nothing (budget._safe_point) and a later one ends the run.  One lost where the
#: handler cannot tell (a C-level callback) is reported as "unraisable"; the backstop re-fires
#: (budget.REFIRE) and ends the run, which is what these tests assert (within the budget).
pytestmark = pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")

_UNARY = [f for f in ALLOWED_FUNCTIONS if f not in ("Min", "Max")]
_NUMBERS = st.sampled_from(["0", "1", "2", "0.5", "3.14159", "1e-300", "1e300", "1e308",
                            "10", "-1", "-0.25", "pi", "E", "pi/2", "2**-1074"])


def _trees() -> st.SearchStrategy[str]:
    leaves = st.one_of(st.just("l"), _NUMBERS)

    def extend(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
        return st.one_of(
            st.builds(lambda f, a: f"{f}({a})", st.sampled_from(_UNARY), inner),
            st.builds(lambda f, args: f"{f}({', '.join(args)})", st.sampled_from(["Min", "Max"]),
                      st.lists(inner, min_size=2, max_size=3)),
            st.builds(lambda a, op, b: f"({a}){op}({b})", inner,
                      st.sampled_from(["+", "-", "*", "/", "**"]), inner),
            st.builds(lambda a: f"-{a}", inner),
        )

    return st.recursive(leaves, extend, max_leaves=8)


_TOKENS = st.sampled_from([
    "l", "(", ")", ",", "+", "-", "*", "/", "**", "^", "1", "1e400", "0x10", "1_0", "pi",
    "tanh", "Min", "sympify", "__import__('os')", "lambda", ":", "[", "]", ".", "__class__",
    "Symbol('x')", "exec", "\\", "'", '"', "#", ";", "\n", " ", "\x00", "３", "δ", "l̃",
])
JUNK = st.one_of(st.text(max_size=40), st.lists(_TOKENS, max_size=12).map("".join))
TEXT = st.one_of(_trees(), JUNK)
#: mostly trees, for the commands (junk is refused at the parser, which the first test covers)
TREES_MOSTLY = st.one_of(_trees(), _trees(), _trees(), JUNK)

#: seconds given to each ``check``; the budget's grace period and start-up are on top.  The
#: tests bound the CPU time of this process (``time.process_time``), not the wall clock: a busy
#: machine stretches the wall clock, never the work a run does before its budget ends it.
TIMEOUT = 2.0
SLACK = 12.0

def _run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """Run ``cli.main`` and assert the contract every command keeps; returns (status, stdout).

    The contract: exit 0/1/2/3 (argparse's own exits, e.g. a text that looks like an option,
    count as their status), no traceback, exit 2 is one line on stderr, and the run's work
    (this process's CPU time) stays within its budget and the slack.
    """
    t0 = time.process_time()
    try:
        status = cli.main(argv)
    except SystemExit as exc:
        status = int(exc.code or 0)
    elapsed = time.process_time() - t0
    out, err = capsys.readouterr()
    event(f"exit {status}")
    assert status in (0, 1, 2, 3), (status, err)
    assert "Traceback" not in err
    if status == 2:
        assert len(err.strip().splitlines()) == 1, err
    assert elapsed < TIMEOUT + SLACK
    return status, out


def _settings(max_examples: int) -> settings:
    return settings(max_examples=max_examples, derandomize=True, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])


@_settings(400)
@given(TEXT)
def test_parsing_any_text_is_an_approach_function_or_one_invalid_argument(text: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            fn = ApproachFunction.parse(text)
        except InvalidArgument as exc:
            event("refused")
            assert "\n" not in str(exc).strip(), str(exc)
            return
    event("parsed")
    assert fn.expr.free_symbols <= {l_symbol()}  # δ of l̃ alone: no other name got through


@_settings(300)
@given(_trees())
def test_the_canonical_text_parses_back_to_the_same_tree(text: str) -> None:
    """Issue 12 §3: re-serialising a δ round-trips (the text of reports and messages).

    The tree read back from the text has the same values; its text is a fixed point.  (It
    need not be the same tree: sympy may leave a constant node such as ``Max(0, 1)`` unevaluated
    inside ``Min`` when the tree is built, and evaluate it when the text is read back.)
    """
    import numpy as np

    try:
        fn = ApproachFunction.parse(text)
    except InvalidArgument:
        return
    again = ApproachFunction.parse(fn.text)
    assert ApproachFunction.parse(again.text).text == again.text
    x = np.linspace(-3.0, 3.0, 61) + 1e-3  # (off l = 0, where 1/l-like trees are undefined)
    with np.errstate(all="ignore"):
        a, b = fn.value(x), again.value(x)
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-300, equal_nan=True)


@pytest.mark.parametrize(("typed", "canonical"), [
    ("3e-300*l + pi/2*tanh(l)", "3*l/1e300 + pi*tanh(l)/2"),
    ("2.5e-300*atan(l)", "atan(l)/4e299"),
    ("Min(l, 1e299)", "Min(1e299, l)"),
])
def test_the_report_does_not_print_a_300_digit_literal_nobody_typed(
    typed: str, canonical: str
) -> None:
    assert ApproachFunction.parse(typed).text == canonical


@pytest.mark.slow
@_settings(40)
@given(TREES_MOSTLY)
def test_the_api_verify_answers_or_refuses_within_its_budget(text: str) -> None:
    from friwalk_verify.check.verify import verify

    t0 = time.process_time()
    try:
        report = verify(text, simulation=False, gain=False, timeout=TIMEOUT,
                        closed_loop_timeout=TIMEOUT)
    except InvalidArgument:
        event("refused")
    else:
        event(f"verdict {report.verdict}")
        assert report.verdict in ("verified", "refuted", "inconclusive")
        if report.verdict == "verified":  # verified rests on the closed-loop proof, nothing else
            assert report.to_dict()["closed_loop"]["status"] == "proved"
    assert time.process_time() - t0 < TIMEOUT + SLACK


@pytest.mark.slow
@_settings(40)
@given(text=TREES_MOSTLY, extra=st.sampled_from([["--no-simulation"], ["--sample", "20"]]))
def test_the_cli_check_exits_0_1_2_or_3_with_one_line_errors(
    text: str, extra: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    status, out = _run_cli(["check", text, "--timeout", str(TIMEOUT), *extra], capsys)
    if status != 2:
        assert "verdict:" in out


_MAGNITUDES = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                        st.sampled_from([0.0, 1.0, -3.0, 1e3, 1e6, 1e300]))


@pytest.mark.slow
@_settings(30)
@given(text=TREES_MOSTLY, l0=_MAGNITUDES, theta0=_MAGNITUDES,
       mode=st.sampled_from(["exact", "sampled"]))
def test_the_cli_simulate_answers_or_refuses_in_one_line(
    text: str, l0: float, theta0: float, mode: str, capsys: pytest.CaptureFixture[str]
) -> None:
    _run_cli(["simulate", "--delta", text, "--l", repr(l0), "--theta", repr(theta0),
              "--mode", mode, "--timeout", str(TIMEOUT)], capsys)
