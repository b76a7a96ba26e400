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

from friwalk_verify.errors import InvalidArgument

if TYPE_CHECKING:
    import sympy

__all__ = ["ApproachFunction", "l_symbol"]


def l_symbol() -> sympy.Symbol:
    """The one symbol of approach-function expressions: ``l`` (meaning ``l_tilde``), real."""
    import sympy

    return sympy.Symbol("l", real=True)


@dataclass(frozen=True)
class ApproachFunction:
    """``delta(l_tilde)``: a sympy expression in :func:`l_symbol` and its compiled numerics.

    Attributes
    ----------
    expr : sympy.Expr
        The expression; its only free symbol is ``l``.
    text : str
        A canonical text form (``sympy.sstr``) that :meth:`parse` accepts again.
    """

    expr: Any
    text: str
    _value: Callable[[np.ndarray], np.ndarray] = field(repr=False, compare=False)
    _slope: Callable[[np.ndarray], np.ndarray] = field(repr=False, compare=False)

    @classmethod
    def from_sympy(cls, expr: Any) -> ApproachFunction:
        """Wrap a trusted sympy expression whose only free symbol is ``l``."""
        import sympy

        if not isinstance(expr, sympy.Expr):
            raise InvalidArgument("delta", expr, "a sympy expression in l")
        l = l_symbol()
        extra = expr.free_symbols - {l}
        if extra:
            names = ", ".join(sorted(str(s) for s in extra))
            raise InvalidArgument("delta", str(expr), f"an expression in l only (found {names})")
        # lambdify compiles a *trusted sympy tree* (never user text) to numpy code.
        value = sympy.lambdify(l, expr, modules="numpy")
        # The derivative of sign/Heaviside pieces holds DiracDelta terms, which numpy cannot
        # print; numerically the slope is the almost-everywhere derivative, where they vanish.
        derivative = sympy.diff(expr, l).replace(sympy.DiracDelta, lambda *args: sympy.S.Zero)
        slope = sympy.lambdify(l, derivative, modules="numpy")
        return cls(expr=expr, text=sympy.sstr(expr), _value=value, _slope=slope)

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


def as_approach_function(delta: ApproachFunction | str | Any) -> ApproachFunction:
    """Accept an :class:`ApproachFunction`, user text, or a trusted sympy expression."""
    if isinstance(delta, ApproachFunction):
        return delta
    if isinstance(delta, str):
        return ApproachFunction.parse(delta)
    return ApproachFunction.from_sympy(delta)
