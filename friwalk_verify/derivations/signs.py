r"""Sign decisions used by the Lyapunov and theorem obligations.

A sign is decided symbolically in two moves: the sign of a trigonometric factor on an open
interval by ``sympy.solveset`` (the set where it is positive is the whole interval *and* the
set where it is not is empty), then the sign of a product/sum of factors of known sign by
sympy's assumption system.

``solveset`` is only asked about :math:`(0, \pi)`: sympy 1.14 answers ``EmptySet`` for every
inequality in ``sin(x)`` on :math:`(-\pi, 0)` (a sympy bug), so that interval is reduced to
:math:`(0, \pi)` by the exact identity :math:`\sin(-x) = -\sin x`.
"""

from __future__ import annotations

import sympy

from friwalk_verify.derivations.symbols import delta_function
from friwalk_verify.model.symbols import l_symbol

__all__ = ["sin_sign_on", "manifold_vdot_negative_under_h2_h4", "branch_vdot_negative"]


def sin_sign_on(lo: sympy.Expr, hi: sympy.Expr) -> int:
    """``+1`` if ``sin > 0`` on ``(lo, hi)``, ``-1`` if ``sin < 0`` there, ``0`` if undecided.

    Only ``(0, pi)`` and ``(-pi, 0)`` are decided (the latter by ``sin(-x) = -sin(x)``).
    """
    x = sympy.Symbol("x", real=True)
    lo, hi = sympy.sympify(lo), sympy.sympify(hi)
    if (lo, hi) == (-sympy.pi, sympy.Integer(0)):
        if sympy.sin(-x) + sympy.sin(x) != 0:  # pragma: no cover - sympy canonicalises sin(-x)
            return 0
        return -sin_sign_on(0, sympy.pi)
    if (lo, hi) != (sympy.Integer(0), sympy.pi):
        return 0
    interval = sympy.Interval.open(lo, hi)
    positive = sympy.solveset(sympy.sin(x) > 0, x, interval) == interval
    not_positive = sympy.solveset(sympy.sin(x) <= 0, x, interval) == sympy.EmptySet
    return 1 if positive and not_positive else 0


def _on_factors(vdot: sympy.Expr, side: int) -> sympy.Expr:
    """Replace l, delta(l), delta'(l), sin(delta(l)) by symbols carrying H2-H4's signs."""
    l, d = l_symbol(), delta_function()
    sign_kw = {"positive": True} if side > 0 else {"negative": True}
    l_s = sympy.Symbol("l_s", **sign_kw)
    d_s = sympy.Symbol("d_s", **sign_kw)  # H4: delta has the sign of l
    dp_s = sympy.Symbol("dp_s", nonnegative=True)  # H3: delta' >= 0
    s_sign = sin_sign_on(0, sympy.pi) if side > 0 else sin_sign_on(-sympy.pi, 0)  # H2 + H4
    s_kw = {"positive": True} if s_sign > 0 else {"negative": True} if s_sign < 0 else {}
    s_s = sympy.Symbol("s_s", real=True, **s_kw)
    expr = vdot.subs(sympy.Derivative(d, l), dp_s)
    expr = expr.subs(sympy.sin(d), s_s).subs(d, d_s).subs(l, l_s)
    return expr


def manifold_vdot_negative_under_h2_h4(vdot: sympy.Expr) -> tuple[bool, dict[int, sympy.Expr]]:
    r"""Decide :math:`\dot V < 0` for :math:`\tilde l \neq 0` from H2 (:math:`|\delta| < \pi`),
    H3 (:math:`\delta' \ge 0`) and H4 (:math:`\tilde l\,\delta > 0`), for an expression in the
    generic :func:`~friwalk_verify.derivations.symbols.delta_function`.

    Returns whether both sides (``l > 0`` and ``l < 0``) are decided negative, and the
    expression in sign-carrying symbols for each side.
    """
    out = {side: _on_factors(vdot, side) for side in (1, -1)}
    return all(bool(e.is_negative) for e in out.values()), out


def branch_vdot_negative(vdot: sympy.Expr, theta: sympy.Symbol, side: int) -> bool:
    r"""Decide :math:`\dot V < 0` on a Controlled branch for :math:`\tilde\theta` in
    :math:`(0, \pi)` (``side = +1``) or :math:`(-\pi, 0)` (``side = -1``).

    Uses :math:`\cos\tilde\theta - 1 \le 0` (``solveset(cos > 1)`` is empty) and the sign of
    :math:`\sin` on the interval.
    """
    x = sympy.Symbol("x", real=True)
    if sympy.solveset(sympy.cos(x) > 1, x, sympy.S.Reals) != sympy.EmptySet:  # pragma: no cover
        return False
    lo, hi = (0, sympy.pi) if side > 0 else (-sympy.pi, 0)
    s_sign = sin_sign_on(lo, hi)
    if s_sign == 0:  # pragma: no cover
        return False
    c = sympy.Symbol("c_s", nonpositive=True)  # cos(theta) - 1
    s = sympy.Symbol("s_s", positive=True) if s_sign > 0 else sympy.Symbol("s_s", negative=True)
    t = sympy.Symbol("t_s", positive=True) if side > 0 else sympy.Symbol("t_s", negative=True)
    expr = sympy.expand(vdot).subs(sympy.sin(theta) * sympy.cos(theta), s * (c + 1))
    expr = expr.subs({sympy.sin(theta): s, theta: t})
    return bool(sympy.factor(expr).is_negative)
