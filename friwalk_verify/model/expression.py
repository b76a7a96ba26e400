r"""The allow-list parser for approach functions: user text in, trusted sympy tree out.

User text never reaches ``eval``, ``sympify`` or ``parse_expr``.  A small tokenizer and a
recursive-descent grammar with an explicit depth limit build the sympy tree from sympy
constructors, node by node:

.. code-block:: text

    expr    := term (('+' | '-') term)*
    term    := unary (('*' | '/') unary)*
    unary   := ('+' | '-') unary | power
    power   := atom ('**' unary)?            (right-associative, as in Python)
    atom    := NUMBER | 'l' | 'pi' | 'E' | FUNCTION '(' expr (',' expr)* ')' | '(' expr ')'

Admitted: decimal numbers (``2``, ``0.9``, ``1e-3``; decimals become exact rationals), the
variable ``l`` (meaning ``l_tilde``), the constants ``pi`` and ``E``, the operators
``+ - * / **`` and the functions of :data:`FUNCTIONS`.  Anything else is an
:class:`~friwalk_verify.errors.InvalidArgument` whose one-line message names the offending
token and its column (1-based).

Limits, so that no input can hang, exhaust memory or crash the process:

* at most :data:`MAX_LENGTH` characters (checked before anything else);
* at most :data:`MAX_DEPTH` nested parentheses, calls, unary signs or powers;
* exponents must be constant with ``|exponent| <= MAX_EXPONENT``, and a power of a constant
  must have a magnitude within ``10**±MAX_CONSTANT_DIGITS``; numeric literals must have a
  decimal exponent within ``±MAX_CONSTANT_DIGITS``;
* only ASCII characters (look-alike digits such as ``３`` or ``٣`` are refused, saying so);
* the finished tree passes :func:`~friwalk_verify.model.expression_tree.check_expression_tree`
  (the same check the Python API applies to sympy input): every *value* within
  ``10**±MAX_CONSTANT_DIGITS`` (``1e300*1e300`` is refused, not only each literal), every
  constant finite and real.

Examples
--------
>>> parse_expression("pi/2*tanh(l)")
pi*tanh(l)/2
>>> parse_expression("sign(l)*acos(Max(1 - 0.9*Abs(l), 0.2))")
acos(Max(1/5, 1 - 9*Abs(l)/10))*sign(l)
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Final

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.expression_tree import (
    MAX_CONSTANT_DIGITS,
    MAX_EXPONENT,
    MAX_PERIODIC_COEFFICIENT,
    check_expression_tree,
    constant_value,
)
from friwalk_verify.model.symbols import l_symbol
from friwalk_verify.model.tokens import Token, refuse_bad, token_error, tokenize

if TYPE_CHECKING:
    import sympy

#: ``MAX_EXPONENT`` and ``MAX_CONSTANT_DIGITS`` are :mod:`.expression_tree`'s, exported there.
__all__ = ["parse_expression", "FUNCTIONS", "MAX_LENGTH", "MAX_DEPTH"]

MAX_LENGTH: Final[int] = 2000
MAX_DEPTH: Final[int] = 64

#: Admitted function name -> (sympy attribute, minimum arity, maximum arity).
FUNCTIONS: Final[dict[str, tuple[str, int, int]]] = {
    "tanh": ("tanh", 1, 1),
    "atan": ("atan", 1, 1),
    "sin": ("sin", 1, 1),
    "cos": ("cos", 1, 1),
    "tan": ("tan", 1, 1),
    "asin": ("asin", 1, 1),
    "acos": ("acos", 1, 1),
    "sinh": ("sinh", 1, 1),
    "cosh": ("cosh", 1, 1),
    "atanh": ("atanh", 1, 1),
    "erf": ("erf", 1, 1),
    "exp": ("exp", 1, 1),
    "log": ("log", 1, 1),
    "sqrt": ("sqrt", 1, 1),
    "Abs": ("Abs", 1, 1),
    "sign": ("sign", 1, 1),
    "Min": ("Min", 2, 16),
    "Max": ("Max", 2, 16),
}

_CONSTANTS: Final[tuple[str, ...]] = ("l", "pi", "E")


class _Parser:
    """Recursive descent over the token list; ``depth`` bounds the recursion explicitly."""

    def __init__(self, tokens: list[Token]) -> None:
        import sympy

        self.sp = sympy
        self.l = l_symbol()
        self.tokens = tokens
        self.i = 0
        self.depth = 0

    # -- helpers ---------------------------------------------------------------------------
    def peek(self) -> Token:
        tok = self.tokens[self.i]
        refuse_bad(tok)
        return tok

    def take(self) -> Token:
        tok = self.tokens[self.i]
        refuse_bad(tok)
        self.i += 1
        return tok

    def expect(self, text: str) -> Token:
        tok = self.peek()
        if tok.text != text or tok.kind != "op":
            shown = tok.text or "end of input"
            raise token_error(shown, tok.column, f"{text!r}" + self.product_hint())
        return self.take()

    def product_hint(self) -> str:
        """``"; did you mean 2*l? ..."`` when the unexpected token follows an operand directly
        (``2l``, ``2 pi``, ``l(1 + l)``, ``(l)(l)``): a product needs an explicit ``*``."""
        if self.i == 0:
            return ""
        before, tok = self.tokens[self.i - 1], self.tokens[self.i]
        ends = before.kind in ("number", "name") or before.text == ")"
        starts = tok.kind in ("number", "name") or tok.text == "("
        if not (ends and starts) or before.text in FUNCTIONS:
            return ""
        return (f"; did you mean {before.text}*{tok.text}? a product needs an explicit * "
                "(no implicit multiplication)")

    def enter(self, tok: Token) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise token_error(tok.text, tok.column, f"at most {MAX_DEPTH} levels of nesting")

    # -- grammar ---------------------------------------------------------------------------
    def expr(self) -> Any:
        terms = [self.term()]
        while self.peek().kind == "op" and self.peek().text in "+-":
            op = self.take()
            rhs = self.term()
            terms.append(rhs if op.text == "+" else self.sp.Mul(-1, rhs))
        return terms[0] if len(terms) == 1 else self.sp.Add(*terms)

    def term(self) -> Any:
        value = self.unary()
        while self.peek().kind == "op" and self.peek().text in ("*", "/"):
            op = self.take()
            rhs = self.unary()
            if op.text == "*":
                value = self.sp.Mul(value, rhs)
            else:
                if rhs == 0:
                    raise token_error("/", op.column, "a divisor that is not identically zero")
                value = self.sp.Mul(value, self.sp.Pow(rhs, -1))
        return value

    def unary(self) -> Any:
        tok = self.peek()
        if tok.kind == "op" and tok.text in "+-":
            self.take()
            self.enter(tok)
            operand = self.unary()
            self.depth -= 1
            return operand if tok.text == "+" else self.sp.Mul(-1, operand)
        return self.power()

    def power(self) -> Any:
        base = self.atom()
        tok = self.peek()
        if tok.kind == "op" and tok.text == "**":
            self.take()
            self.enter(tok)
            exponent = self.unary()
            self.depth -= 1
            return self.make_power(base, exponent, tok)
        return base

    def make_power(self, base: Any, exponent: Any, tok: Token) -> Any:
        sp = self.sp
        if exponent.free_symbols:
            raise token_error("**", tok.column,
                              "a constant exponent (use exp(...) for powers in l)")
        value = _magnitude(exponent)
        if value is None or value > MAX_EXPONENT:
            raise token_error("**", tok.column, f"an exponent of magnitude at most {MAX_EXPONENT}")
        if not base.free_symbols:
            log_base = _log10_magnitude(base)
            exp_value = _real_value(exponent)
            if log_base is None or exp_value is None:
                raise token_error("**", tok.column, "a power of a finite real constant")
            if abs(log_base * exp_value) > MAX_CONSTANT_DIGITS:
                raise token_error(
                    "**", tok.column, f"a constant power within 10**±{MAX_CONSTANT_DIGITS}"
                )
            value = sp.Pow(base, exponent)
            if _real_value(value) is None:
                raise token_error(
                    "**", tok.column, f"a real power (δ must be a finite real expression; {value} "
                    "is not finite and real)"
                )
            return value
        return sp.Pow(base, exponent)

    def atom(self) -> Any:
        sp = self.sp
        tok = self.take()
        if tok.kind == "number":
            return _number(tok)
        if tok.kind == "name":
            if tok.text in FUNCTIONS:
                return self.call(tok)
            if tok.text == "l":
                return self.l
            if tok.text == "pi":
                return sp.pi
            if tok.text == "E":
                return sp.E
            allowed = ", ".join(_CONSTANTS + tuple(FUNCTIONS))
            raise token_error(tok.text, tok.column, f"one of the names {allowed}")
        if tok.kind == "op" and tok.text == "(":
            self.enter(tok)
            inner = self.expr()
            self.expect(")")
            self.depth -= 1
            return inner
        shown = tok.text or "end of input"
        raise token_error(shown, tok.column, "a number, l, pi, E, a function call or '('")

    def call(self, name: Token) -> Any:
        attr, low, high = FUNCTIONS[name.text]
        self.enter(name)
        self.expect("(")
        args = [self.expr()]
        while self.peek().kind == "op" and self.peek().text == ",":
            self.take()
            args.append(self.expr())
        close = self.peek()
        self.expect(")")
        self.depth -= 1
        if not low <= len(args) <= high:
            arity = f"{low}" if low == high else f"{low} to {high}"
            raise token_error(name.text, name.column, f"{arity} argument(s) to {name.text}")
        del close
        if attr in ("sin", "cos", "tan"):
            limit = MAX_PERIODIC_COEFFICIENT
            big = [a for a in args[0].atoms(self.sp.Number) if a != 0 and abs(a) > limit]
            if big:
                raise token_error(
                    name.text, name.column, f"coefficients of magnitude at most {limit:g} inside "
                    f"{name.text}(...) (its enclosure cannot be computed at working precision)"
                )
        try:
            value = getattr(self.sp, attr)(*args)
        except Exception as exc:  # noqa: BLE001 - sympy's own failures on extreme constants
            raise token_error(
                name.text, name.column, f"arguments sympy can evaluate ({type(exc).__name__}: "
                f"{_first_line(exc)})"
            ) from None
        if not value.free_symbols:
            magnitude = _log10_magnitude(value)
            if magnitude is None or abs(magnitude) > MAX_CONSTANT_DIGITS:
                raise token_error(
                    name.text,
                    name.column,
                    f"a finite real constant within 10**±{MAX_CONSTANT_DIGITS}",
                )
        return value


def _number(tok: Token) -> Any:
    import sympy

    text = tok.text
    mantissa, _, exp_text = text.lower().partition("e")
    exp10 = int(exp_text) if exp_text else 0
    whole_digits = len(mantissa.partition(".")[0].lstrip("0"))
    if abs(exp10) > MAX_CONSTANT_DIGITS + len(mantissa) or whole_digits + exp10 > (
        MAX_CONSTANT_DIGITS + 1
    ):
        raise token_error(text, tok.column, f"a number within 10**±{MAX_CONSTANT_DIGITS}")
    if "." not in mantissa and not exp_text:
        return sympy.Integer(int(mantissa))
    # Decimals are taken exactly: "0.9" is 9/10 (no binary rounding before certification).
    whole, _, frac = mantissa.partition(".")
    numerator = int((whole or "0") + frac)
    shift = exp10 - len(frac)
    if shift >= 0:
        return sympy.Integer(numerator * 10**shift)
    return sympy.Rational(numerator, 10**-shift)


_real_value = constant_value


def _magnitude(expr: Any) -> float | None:
    value = _real_value(expr)
    return None if value is None else abs(value)


def _log10_magnitude(expr: Any) -> float | None:
    """``log10 |expr|`` of a constant (``0.0`` for zero), ``None`` if not finite real."""
    value = _magnitude(expr)
    if value is None:
        return None
    return 0.0 if value == 0.0 else math.log10(value)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return (text[0] if text else type(exc).__name__)[:120]


def parse_expression(text: str) -> sympy.Expr:
    """Parse an approach function ``delta(l_tilde)`` written in ``l`` into a sympy tree.

    Parameters
    ----------
    text : str
        The expression, e.g. ``"pi/2*tanh(l)"``.  See the module docstring for the grammar.

    Returns
    -------
    sympy.Expr
        A real expression whose only free symbol is ``l`` (real).

    Raises
    ------
    InvalidArgument
        On any input outside the grammar, with the offending token and its column.
    """
    if not isinstance(text, str):
        raise InvalidArgument("expression", text, "a string")
    if len(text) > MAX_LENGTH:
        raise token_error(
            text[:12] + "...", MAX_LENGTH + 1, f"at most {MAX_LENGTH} characters (got {len(text)})"
        )
    tokens = tokenize(text)
    if len(tokens) == 1:
        raise token_error("", 1, "a non-empty expression")
    parser = _Parser(tokens)
    try:
        expr = parser.expr()
    except RecursionError:  # pragma: no cover - MAX_DEPTH keeps us far from the limit
        raise token_error(text[:12], 1, f"at most {MAX_DEPTH} levels of nesting") from None
    except (TypeError, ValueError, ArithmeticError) as exc:
        if isinstance(exc, InvalidArgument):
            raise
        # sympy refuses a node (e.g. Min(l, zoo): "not comparable"): never a traceback
        raise InvalidArgument(
            "expression", text, f"a finite real expression (δ must be a finite real expression; "
            f"{_first_line(exc)})"
        ) from None
    end = parser.peek()
    if end.kind != "end":
        raise token_error(end.text, end.column, "an operator or the end of the expression"
                          + parser.product_hint())
    return check_expression_tree(expr, name="expression", text=text)
