"""The allow-list parser: valid text builds the trusted tree; anything else is an input error."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest
import sympy
from hypothesis import assume, given
from hypothesis import strategies as st

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.expression import FUNCTIONS, MAX_LENGTH, parse_expression
from friwalk_verify.model.symbols import l_symbol

L = l_symbol()
PY = sys.executable

MALICIOUS = [
    "__import__('os').system('echo hacked')",
    "l.__class__",
    "(l).real",
    "lambda x: x",
    "l[0]",
    "[x for x in (1, 2)]",
    "{x for x in l}",
    "9**9**9",
    "x" * 100_000,
    "(" * 10_000 + "l" + ")" * 10_000,
    "(" * 900 + "l" + ")" * 900,
    "-" * 1999 + "l",
    "sin(" * 400 + "l" + ")" * 400,
    "eval('1')",
    "exec",
    "open('/etc/passwd')",
    "l if l else 1",
    "l; 1",
    "1 @ l",
    "(10**100)**100",
    "exp(exp(exp(100)))",
    "1e999",
    "l**l",
    "2**(10**3)",
    "",
    "   ",
    "tanh(l",
    "tanh l",
    "Min(l)",
    "sin(l, l)",
    "1/0",
    "log(0)",
    "sqrt(-1)",
    "l ^ 2",
    "\x00",
    "l\n+\n__import__",
]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("pi/2*tanh(l)", sympy.pi / 2 * sympy.tanh(L)),
        ("-l**2", -(L**2)),
        ("2**-1*l", L / 2),
        ("0.9*Abs(l)", sympy.Rational(9, 10) * sympy.Abs(L)),
        ("1e-3*l", L / 1000),
        ("atan(l) + E - E", sympy.atan(L)),
        (
            "sign(l)*acos(Max(1 - 0.9*Abs(l), 0.2))",
            sympy.sign(L)
            * sympy.acos(sympy.Max(1 - sympy.Rational(9, 10) * sympy.Abs(L), sympy.Rational(1, 5))),
        ),
        ("sqrt(Abs(l))", sympy.sqrt(sympy.Abs(L))),
        ("Min(l, 1, 2*l)", sympy.Min(L, 1, 2 * L)),
        ("l - -l", 2 * L),
        ("((l))", L),
    ],
)
def test_valid_text_builds_the_trusted_tree(text: str, expected: sympy.Expr) -> None:
    assert parse_expression(text) == expected


@pytest.mark.parametrize("text", MALICIOUS, ids=lambda t: repr(t[:30]))
def test_malicious_or_invalid_input_is_an_input_error_at_once(text: str) -> None:
    start = time.process_time()
    with pytest.raises(InvalidArgument) as info:
        parse_expression(text)
    assert time.process_time() - start < 2.0
    message = str(info.value)
    assert "\n" not in message and message.startswith("expression=")


def test_error_names_the_offending_token_and_its_column() -> None:
    with pytest.raises(InvalidArgument) as info:
        parse_expression("__import__('os').system('echo hacked')")
    assert "'__import__'" in str(info.value) and "column 1)" in str(info.value)
    with pytest.raises(InvalidArgument) as info:
        parse_expression("tanh(l).real")
    assert "'.'" in str(info.value) and "column 8" in str(info.value)
    with pytest.raises(InvalidArgument) as info:
        parse_expression("x" * (MAX_LENGTH + 1))
    assert "characters" in str(info.value)


def test_nothing_is_evaluated_and_sympify_is_never_called(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []

    def forbidden(*args: object, **kwargs: object) -> None:
        calls.append(repr(args)[:40])
        raise AssertionError("called")

    monkeypatch.setattr(os, "system", forbidden)
    monkeypatch.setattr(sympy, "sympify", forbidden)
    import sympy.parsing.sympy_parser as sp_parser

    monkeypatch.setattr(sp_parser, "parse_expr", forbidden)
    for text in MALICIOUS[:8]:
        with pytest.raises(InvalidArgument):
            parse_expression(text)
    assert parse_expression("pi/2*tanh(l) + Max(l, 0.5)").has(sympy.tanh)
    assert calls == []


@pytest.mark.parametrize(
    "text", ["__import__('os').system('echo hacked')", "9**9**9", "(" * 10_000 + "l" + ")" * 10_000]
)
def test_cli_input_error_exits_2_without_traceback(text: str) -> None:
    proc = subprocess.run(
        [PY, "-m", "friwalk_verify", "check", text, "--no-simulation"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "hacked" not in proc.stdout
    assert len(proc.stderr.strip().splitlines()) == 1


def test_approach_function_parse_uses_the_parser() -> None:
    af = ApproachFunction.parse("pi/2*tanh(l)")
    assert float(af.value(1.0)) == pytest.approx(sympy.N(sympy.pi / 2 * sympy.tanh(1)))


# -- property tests -------------------------------------------------------------------------

_UNARY = ["tanh", "atan", "sin", "cos", "exp", "Abs", "sinh", "cosh"]


def _leaves() -> st.SearchStrategy[tuple[str, sympy.Expr]]:
    ints = st.integers(0, 50).map(lambda n: (str(n), sympy.Integer(n)))
    decimals = st.tuples(st.integers(0, 99), st.integers(1, 99)).map(
        lambda p: (f"{p[0]}.{p[1]:02d}", sympy.Rational(100 * p[0] + p[1], 100))
    )
    names = st.sampled_from([("l", L), ("pi", sympy.pi), ("E", sympy.E)])
    return st.one_of(ints, decimals, names)


def _extend(children: st.SearchStrategy) -> st.SearchStrategy[tuple[str, sympy.Expr]]:
    unary = st.tuples(st.sampled_from(_UNARY), children).map(
        lambda t: (f"{t[0]}({t[1][0]})", getattr(sympy, t[0])(t[1][1]))
    )
    neg = children.map(lambda c: (f"-({c[0]})", -c[1]))
    ops = st.tuples(children, st.sampled_from(["+", "-", "*"]), children).map(
        lambda t: (
            f"({t[0][0]}) {t[1]} ({t[2][0]})",
            {"+": t[0][1] + t[2][1], "-": t[0][1] - t[2][1], "*": t[0][1] * t[2][1]}[t[1]],
        )
    )
    power = st.tuples(children, st.integers(1, 3)).map(
        lambda t: (f"({t[0][0]})**{t[1]}", t[0][1] ** t[1])
    )
    extremum = st.tuples(st.sampled_from(["Min", "Max"]), children, children).map(
        lambda t: (f"{t[0]}({t[1][0]}, {t[2][0]})", getattr(sympy, t[0])(t[1][1], t[2][1]))
    )
    return st.one_of(unary, neg, ops, power, extremum)


EXPRESSIONS = st.recursive(_leaves(), _extend, max_leaves=6)


def _same_value(a: sympy.Expr, b: sympy.Expr) -> bool:
    if a == b:
        return True
    for x in (sympy.Rational(-7, 3), sympy.Rational(1, 5), sympy.Rational(13, 7)):
        va, vb = complex(a.subs(L, x).evalf(30)), complex(b.subs(L, x).evalf(30))
        if abs(va - vb) > 1e-12 * (1 + abs(vb)):
            return False
    return True


@given(EXPRESSIONS)
def test_random_valid_expressions_parse_to_the_trusted_construction(pair: tuple) -> None:
    text, trusted = pair
    assume(not trusted.has(sympy.zoo, sympy.nan, sympy.oo))
    assume(abs(complex(trusted.subs(L, 1).evalf(20))) < 1e30)
    parsed = parse_expression(text)
    assert _same_value(parsed, trusted)


@given(st.text(max_size=120))
def test_random_text_is_parsed_or_an_input_error_never_another_exception(text: str) -> None:
    try:
        result = parse_expression(text)
    except InvalidArgument as exc:
        assert "\n" not in str(exc)
        return
    assert isinstance(result, sympy.Expr) and result.free_symbols <= {L}


_FORBIDDEN = list("'\"[]{}.:;@!$%&|<>=~`#?\\") + ["__", "lambda", "import", "x", "os"]


@given(EXPRESSIONS, st.sampled_from(_FORBIDDEN), st.integers(0, 1000))
def test_valid_text_with_a_forbidden_token_is_an_input_error(
    pair: tuple, bad: str, where: int
) -> None:
    text = pair[0]
    cut = where % (len(text) + 1)
    mutated = text[:cut] + " " + bad + " " + text[cut:]
    with pytest.raises(InvalidArgument) as info:
        parse_expression(mutated)
    assert "column" in str(info.value) or "finite real" in str(info.value)


def test_function_allow_list_is_documented() -> None:
    required = {"tanh", "atan", "sin", "cos", "exp", "log", "sqrt", "Abs", "sign", "Min", "Max"}
    assert required <= set(FUNCTIONS)
