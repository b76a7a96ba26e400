r"""A state-dependent approach angle ``delta(l_tilde)`` as a value: a sympy tree plus numerics.

The walker is steered to ``theta_tilde = -delta(l_tilde)`` (:func:`conventions.approach_heading`).
Build one from a trusted sympy expression with :meth:`ApproachFunction.from_sympy`, or from user
text with :meth:`ApproachFunction.parse` (which goes through the allow-list parser of
:mod:`friwalk_verify.model.expression`, never through ``sympify``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from friwalk_verify.model.symbols import l_symbol

if TYPE_CHECKING:
    pass

__all__ = ["ApproachFunction", "check_approach_function", "as_approach_function"]


@dataclass(frozen=True)
class ApproachFunction:
    """``delta(l_tilde)``: a sympy expression in ``l`` (:mod:`~friwalk_verify.model.symbols`)
    and its compiled numerics.

    Attributes
    ----------
    expr : sympy.Expr
        The expression; its only free symbol is ``l``.
    text : str
        A canonical text form that :meth:`parse` accepts again
        (:func:`~friwalk_verify.model.expression_text.expression_text`: ``sympy.sstr`` with long
        exact numbers as ``{m}e{k}``).
    """

    expr: Any
    text: str
    _value: Callable[[np.ndarray], np.ndarray] = field(repr=False, compare=False)
    _slope: Callable[[np.ndarray], np.ndarray] = field(repr=False, compare=False)

    @classmethod
    def from_sympy(cls, expr: Any, *, name: str = "delta") -> ApproachFunction:
        """Wrap a sympy expression in ``l`` after checking it against the allow-list of trees
        (:func:`~friwalk_verify.model.expression_tree.check_expression_tree`): only admitted
        functions, real, finite.  Nothing is compiled: numerics walk the tree
        (:func:`~friwalk_verify.model.numeric.value_and_slope`)."""
        import sympy

        from friwalk_verify.model.expression_text import expression_text
        from friwalk_verify.model.expression_tree import check_expression_tree
        from friwalk_verify.model.numeric import value_and_slope

        if isinstance(expr, sympy.Expr):
            # a user's Symbol("l") without assumptions means the real l of this package
            plain = sympy.Symbol("l")
            if plain in expr.free_symbols:
                expr = expr.xreplace({plain: l_symbol()})
        check_expression_tree(expr, name=name)

        def value(l: np.ndarray) -> np.ndarray:
            return value_and_slope(expr, l)[0]

        def slope(l: np.ndarray) -> np.ndarray:
            return value_and_slope(expr, l)[1]

        return cls(expr=expr, text=expression_text(expr), _value=value, _slope=slope)

    @classmethod
    def parse(cls, text: str) -> ApproachFunction:
        """Parse user text with the allow-list parser (no ``eval``); see :mod:`expression`."""
        from friwalk_verify.model.expression import parse_expression

        return cls.from_sympy(parse_expression(text))

    def value(self, l: npt.ArrayLike) -> np.ndarray:
        """``delta(l_tilde)`` (rad), vectorised."""
        l = np.asarray(l, dtype=float)
        return np.broadcast_to(np.asarray(self._value(l), dtype=float), l.shape).copy()

    def slope(self, l: npt.ArrayLike) -> np.ndarray:
        """``d delta / d l_tilde`` (rad), vectorised."""
        l = np.asarray(l, dtype=float)
        return np.broadcast_to(np.asarray(self._slope(l), dtype=float), l.shape).copy()


def check_approach_function(delta: ApproachFunction | str | Any, *,
                            name: str = "delta") -> ApproachFunction:
    """The approach function of user input, checked once at the boundary.

    Accepts an :class:`ApproachFunction` (returned as is), expression text (the allow-list
    parser: no eval, no sympify) or a trusted sympy expression (checked against the allow-list
    of trees); anything else raises :class:`~friwalk_verify.errors.InvalidArgument` naming
    ``name``.

    Examples
    --------
    >>> check_approach_function("pi/2*tanh(l)").text
    'pi*tanh(l)/2'
    """
    if isinstance(delta, ApproachFunction):
        return delta
    if isinstance(delta, str):
        return ApproachFunction.parse(delta)
    return ApproachFunction.from_sympy(delta, name=name)


#: The former name of :func:`check_approach_function` (kept while other branches still use it).
as_approach_function = check_approach_function
