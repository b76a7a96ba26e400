r"""The canonical text of an approach function: ``sympy.sstr`` with compact exact numbers.

The parser of :mod:`friwalk_verify.model.expression` turns a decimal literal into an exact
rational (``1e300`` is the integer :math:`10^{300}`, ``3e-300`` the rational
:math:`3/10^{300}`).  ``sympy.sstr`` prints such a number with all its digits: a user who typed
``3e-300*l`` would find a 301-digit literal in the report, one that is longer than anything they
typed and close to the parser's limits.  :func:`expression_text` prints an integer
:math:`m \cdot 10^k` with more than :data:`COMPACT_DIGITS` digits (and a mantissa :math:`m` of
at most that many) as ``{m}e{k}``, which the parser reads back as the same exact integer, so
that ``parse_expression(expression_text(e)) == e``.

Examples
--------
>>> import sympy
>>> from friwalk_verify.model.symbols import l_symbol
>>> expression_text(3 * l_symbol() / sympy.Integer(10) ** 300)
'3*l/1e300'
>>> expression_text(sympy.pi * sympy.tanh(l_symbol()) / 2)
'pi*tanh(l)/2'
"""

from __future__ import annotations

from typing import Any, Final

__all__ = ["expression_text", "COMPACT_DIGITS"]

#: Integers with more digits than this are printed as ``{m}e{k}`` when exact.
COMPACT_DIGITS: Final[int] = 15


def _integer_text(n: int) -> str:
    """``n`` in decimal, or ``{m}e{k}`` when ``n = m * 10**k`` is long and ``m`` short."""
    digits = str(abs(n))
    if len(digits) <= COMPACT_DIGITS:
        return str(n)
    mantissa = digits.rstrip("0")
    if len(mantissa) > COMPACT_DIGITS:
        return str(n)
    sign = "-" if n < 0 else ""
    return f"{sign}{mantissa}e{len(digits) - len(mantissa)}"


def expression_text(expr: Any) -> str:
    """The canonical text of a sympy tree that the allow-list parser accepts again.

    Parameters
    ----------
    expr : sympy.Expr
        A trusted tree (see :func:`~friwalk_verify.model.expression_tree.check_expression_tree`).

    Returns
    -------
    str
        ``sympy.sstr(expr)`` except that long exact integers (also as numerator or denominator
        of a rational) are printed as ``{m}e{k}``.
    """
    from sympy.printing.str import StrPrinter

    class _Printer(StrPrinter):
        def _print_Integer(self, expr: Any) -> str:
            return _integer_text(int(expr.p))

        def _print_Rational(self, expr: Any) -> str:
            if expr.q == 1:
                return _integer_text(int(expr.p))
            return f"{_integer_text(int(expr.p))}/{_integer_text(int(expr.q))}"

    return str(_Printer().doprint(expr))
