r"""The sympy symbols and the normalised model shared by every derivation.

The symbols ``l`` (:math:`\tilde l`), ``theta`` (:math:`\tilde\theta`) and ``delta`` are
:mod:`friwalk_verify.model.symbols`.  :func:`normalised_rhs` is the
normalised Frenet model of :mod:`friwalk_verify.conventions`; the obligation ``a-frenet-model``
(:mod:`friwalk_verify.derivations.frenet`) derives it from the Cartesian unicycle.
"""

from __future__ import annotations

from typing import Any

import sympy

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.symbols import l_symbol

__all__ = [
    "delta_function",
    "normalised_rhs",
    "check_delta_expr",
    "check_kappa",
]


def delta_function() -> sympy.Expr:
    r"""A generic approach function :math:`\delta(\tilde l)` (an undefined sympy function)."""
    return sympy.Function("delta", real=True)(l_symbol())


def normalised_rhs(l: Any, theta: Any, u: Any, kappa: Any = 0) -> tuple[sympy.Expr, sympy.Expr]:
    r"""Symbolic normalised Frenet model (paper, eq. ``kin``, in units of ``R`` and ``v/R``).

    .. math::

        \tilde l' = \sin\tilde\theta,\qquad
        \tilde\theta' = u - \frac{\kappa\cos\tilde\theta}{1-\kappa\tilde l}
    """
    return sympy.sin(theta), u - kappa * sympy.cos(theta) / (1 - kappa * l)


def check_delta_expr(delta_expr: Any, name: str = "delta_expr") -> sympy.Expr:
    """Return ``delta_expr`` if it is a sympy expression, else raise ``InvalidArgument``.

    The expression is read as a function of ``l``; any other free symbol is a parameter.
    """
    if not isinstance(delta_expr, sympy.Expr):
        raise InvalidArgument(name, delta_expr, "a sympy expression in l")
    return delta_expr


def check_kappa(kappa: Any) -> sympy.Expr:
    """Return the curvature ``kappa`` as a sympy expression; a real number or a sympy
    expression is accepted (never text: user text goes through ``expression.parse_expression``).
    """
    if isinstance(kappa, bool) or not isinstance(kappa, int | float | sympy.Expr):
        raise InvalidArgument("kappa", kappa, "a real number or a sympy expression")
    return sympy.sympify(kappa)
