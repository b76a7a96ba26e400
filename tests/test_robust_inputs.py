"""Issue 12, section 2: every hostile input of the review is one line on stderr and exit 2.

Each row is an argv run in-process through :func:`friwalk_verify.cli.main` with the exit status
and a fragment of the one-line message it must print; a few run in a subprocess as well, to
prove that no traceback reaches the user.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings

import pytest
import sympy

from friwalk_verify import cli, outcomes
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction, l_symbol
from friwalk_verify.model.expression import parse_expression

FAST = ["--no-simulation"]

#: (argv, exit status, fragment of the stderr line)
INPUT_ERRORS = [
    (["check", "Min(l, 0**-1)", *FAST], 2, "δ must be a finite real expression"),
    (["check", "Max(l, (-1)**0.5)", *FAST], 2, "δ must be a finite real expression"),
    (["check", "1e300*1e300*l", *FAST], 2, "within 10**±300"),
    (["check", "acos(sin(1e180**1/3*E))", *FAST], 2, "working precision"),
    (["check", "pi/2*tanh(sin(1e300*l))", *FAST], 2, "working precision"),
    (["check", "atan(l)*(-1)**(1/3)", *FAST], 2, "δ must be a finite real expression"),
    (["check", "(-2)**pi*l", *FAST], 2, "δ must be a finite real expression"),
    (["check", "３*l", *FAST], 2, "ASCII characters only"),
    (["check", "٣*l", *FAST], 2, "ASCII characters only"),
    (["check", "𝟗*l", *FAST], 2, "ASCII characters only"),
    (["check", "pi/2*tanh(l)", "--seed", "-1"], 2, "seed=-1"),
    (["check", "pi/2*tanh(l)", "--domain", "-inf", "inf", *FAST], 2, "domain"),
    (["check", "pi/2*tanh(l)", "--report", "/dev/full", *FAST], 2, "--report"),
    (["check", "pi/2*tanh(l)", "--report", "/proc/no/such/dir", *FAST], 2, "--report"),
    (["check", "pi/2*tanh(l)", "--json", "--bogus"], 2, "unrecognized arguments"),
    (["ci", "--junit", "/dev/full", "--config", "/nonexistent.toml"], 2, "--junit"),
    (["ci", "--json", "/no/such/dir/x.json", "--config", "/nonexistent.toml"], 2, "--json"),
]


@pytest.mark.parametrize(("argv", "code", "fragment"), INPUT_ERRORS, ids=lambda v: str(v)[:40])
def test_hostile_argv_is_one_line_and_exit_2(
    argv: list[str], code: int, fragment: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning (or any other) would be a failure
        try:
            status = cli.main(argv)
        except SystemExit as exc:  # argparse's own errors
            status = int(exc.code or 0)
    err = capsys.readouterr().err
    assert status == code, err
    assert fragment in err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["check", "-pi/2*tanh(l)", *FAST], "verdict: refuted"),
        (["check", "pi/2*tanh(l)", "--domain", "-1e3", "1", *FAST], "domain l in [-1000, 1]"),
    ],
)
def test_leading_minus_values_need_no_double_dash(
    argv: list[str], fragment: str, capsys: pytest.CaptureFixture[str]
) -> None:
    status = cli.main(argv)
    out = capsys.readouterr().out
    assert fragment in out
    assert status in (outcomes.EXIT_OK, outcomes.EXIT_REFUTED, outcomes.EXIT_INCONCLUSIVE)


def test_the_paper_destabilising_example_is_refuted_from_the_command_line(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert cli.main(["check", "-pi/2*tanh(l)", *FAST]) == outcomes.EXIT_REFUTED
    assert "refuted" in capsys.readouterr().out


def test_unexpected_exception_is_internal_error_exit_70_never_1(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import friwalk_verify.check.verify as verify_module

    def boom(*args: object, **kwargs: object) -> None:
        raise ZeroDivisionError("simulated bug")

    monkeypatch.setattr(verify_module, "verify", boom)
    monkeypatch.delenv("FRIWALK_VERIFY_TRACEBACK", raising=False)
    assert cli.main(["check", "l"]) == outcomes.EXIT_INTERNAL_ERROR == 70
    err = capsys.readouterr().err
    assert err.startswith("friwalk-verify check: internal error: ZeroDivisionError: simulated bug")
    assert len(err.strip().splitlines()) == 1


def test_keyboard_interrupt_is_exit_130_and_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import friwalk_verify.check.verify as verify_module

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(verify_module, "verify", interrupted)
    assert cli.main(["check", "l"]) == outcomes.EXIT_INTERRUPTED == 130
    err = capsys.readouterr().err
    assert "interrupted" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "argv",
    [
        ["check", "Min(l, 0**-1)", *FAST],
        ["check", "３*l", *FAST],
        ["check", "pi/2*tanh(l)", "--seed", "-1"],
        ["check", "pi/2*tanh(l)", "--report", "/dev/full", *FAST],
    ],
)
def test_no_traceback_in_a_real_process(argv: list[str]) -> None:
    env = {**os.environ, "PYTHONWARNINGS": "error"}
    env.pop("FRIWALK_VERIFY_TRACEBACK", None)
    proc = subprocess.run(
        [sys.executable, "-m", "friwalk_verify", *argv],
        capture_output=True, text=True, timeout=120, env=env,
    )
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert proc.stderr.startswith("friwalk-verify check: error: ")


# -- the Python API validates sympy input the same way ---------------------------------------

L = l_symbol()


@pytest.mark.parametrize(
    ("expr", "fragment"),
    [
        (sympy.Function("__import__('os').system")(L), "only the functions"),
        (sympy.Function("tanh")(L), "only the functions"),  # a look-alike name, not sympy.tanh
        (sympy.Function("x")(1) + L, "only the functions"),
        (sympy.gamma(L), "only the functions"),
        (sympy.I * L, "δ must be a finite real expression"),
        (L * sympy.Integer(10) ** 400, "within 10**±300"),
        (L + sympy.oo, "finite real"),
        (sympy.Symbol("x") * L, "real symbol l only"),
        (L ** L, "constant exponent"),
        (sympy.sin(10**9 * L), "working precision"),
    ],
    ids=lambda v: str(v)[:30],
)
def test_api_refuses_sympy_trees_outside_the_allow_list(expr: object, fragment: str) -> None:
    with pytest.raises(InvalidArgument) as info:
        ApproachFunction.from_sympy(expr)
    assert fragment in str(info.value)


def test_api_verify_refuses_a_crafted_function_before_any_code_generation(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from friwalk_verify.check.verify import verify

    def no_lambdify(*args: object, **kwargs: object) -> None:
        raise AssertionError("lambdify must never see an unchecked tree")

    monkeypatch.setattr(sympy, "lambdify", no_lambdify)
    with pytest.raises(InvalidArgument, match="only the functions"):
        verify(sympy.Function("__import__('os').system('true')")(L), simulation=False)


def test_a_plain_symbol_l_is_the_real_l() -> None:
    af = ApproachFunction.from_sympy(sympy.pi / 2 * sympy.tanh(sympy.Symbol("l")))
    assert af.expr == sympy.pi / 2 * sympy.tanh(L)


@pytest.mark.parametrize(
    "text",
    ["1e300*l", "1e-300*l", "9.99e300*l", "pi/2*tanh(l)", "sign(l)*acos(Max(1 - 0.9*Abs(l), 0.2))",
     "0.123456789*atan(l)", "Min(l, 2*l, 1)", "sqrt(Abs(l))"],
)
def test_canonical_text_round_trips_through_the_parser(text: str) -> None:
    af = ApproachFunction.parse(text)
    assert parse_expression(af.text) == af.expr
    assert len(af.text) <= max(len(text), 40) + 320  # never longer than the numbers it holds


def test_numeric_slope_of_sign_of_a_function_is_zero_not_a_crash() -> None:
    import numpy as np

    af = ApproachFunction.parse("sign(atanh(30*l))")
    l = np.array([-0.02, 0.01])
    assert af.slope(l).tolist() == [0.0, 0.0]
    assert af.value(l).tolist() == [-1.0, 1.0]
