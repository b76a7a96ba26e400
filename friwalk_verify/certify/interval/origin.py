r"""Sign of a function next to the origin, from the leading term of its Taylor expansion.

Interval enclosures cannot prove ``g(x) < 0`` on a box that touches a zero of ``g``.  Near the
origin we use Taylor's theorem with the Lagrange remainder instead: if
:math:`g(0) = g'(0) = \dots = g^{(n-1)}(0) = 0` (each certified exactly), then for ``x`` in
``[0, r]`` (or ``[-r, 0]``)

.. math:: g(x) = \frac{g^{(n)}(\xi)}{n!}\,x^n \quad\text{for some } \xi \text{ between } 0, x,

so a certified enclosure of :math:`g^{(n)}` on the side box with a definite sign fixes the sign
of :math:`g` on the whole box except at 0.  This is how "``dV/dtau < 0`` for every
``l_tilde != 0``" and the sign hypothesis ``l_tilde delta(l_tilde) > 0`` are closed at the origin.
The theorem needs ``g`` to be ``n`` times differentiable on the box, so expressions with
piecewise nodes (``Abs``, ``sign``, ``Min``, ``Max``) are left undecided here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import sympy
from flint import arb

from friwalk_verify.certify.interval.enclosure import (
    Interval,
    Unsupported,
    box,
    compile_enclosure,
    working_precision,
)

__all__ = ["OriginSign", "sign_near_origin", "PIECEWISE"]

#: Nodes whose derivatives are not classical everywhere.
PIECEWISE = (sympy.Abs, sympy.sign, sympy.Min, sympy.Max, sympy.Heaviside, sympy.DiracDelta)

MAX_ORDER = 4


@dataclass(frozen=True, kw_only=True)
class OriginSign:
    """Result of :func:`sign_near_origin`.

    Attributes
    ----------
    decided : bool
        The sign of ``g`` is certified on the side box (except at 0).
    radius : float
        The side box is ``[0, radius]`` (``side = +1``) or ``[-radius, 0]``.
    order : int
        The order ``n`` of the leading non-zero derivative at 0 (0 if ``g(0) != 0``).
    leading : float
        A certified value of :math:`g^{(n)}(0)` (midpoint of its ball).
    sign : int
        The certified sign of ``g`` on the side box (``0`` when undecided).
    detail : str
        How it was decided, or why not.
    """

    decided: bool
    radius: float
    order: int
    leading: float
    sign: int
    detail: str


def _is_exact_zero(expr: Any, var: Any) -> bool | None:
    """``True``/``False`` when ``expr(0) == 0`` is decided, ``None`` when not."""
    try:
        value = compile_enclosure(expr, var)(arb(0))
    except Unsupported:
        value = Interval(arb.nan(), arb.nan(), defined=False)
    if value.is_finite():
        if value.is_zero():
            return True
        if not value.contains(0):
            return False
    exact = sympy.simplify(expr.subs(var, 0))
    if exact == 0:
        return True
    if exact.is_zero is False and exact.is_finite:
        return False
    return None


def _switching(expr: Any, var: Any, X: Interval) -> Any:
    """The first piecewise node of ``expr`` that may switch on the ball ``X`` (or ``None``)."""
    for node in sympy.preorder_traversal(expr):
        if not isinstance(node, PIECEWISE):
            continue
        if isinstance(node, sympy.Min | sympy.Max):
            args = node.args
            gaps = [a - b for i, a in enumerate(args) for b in args[i + 1 :]]
        else:
            gaps = [node.args[0]]
        for gap in gaps:
            try:
                value = compile_enclosure(gap, var)(X)
            except Unsupported:
                return node
            if not (value.is_finite() and (value > 0 or value < 0)):
                return node
    return None


def _undecided(detail: str, *, order: int = 0, leading: float = 0.0) -> OriginSign:
    """No certified sign next to the origin (``radius = 0``, ``sign = 0``), and why."""
    return OriginSign(
        decided=False, radius=0.0, order=order, leading=leading, sign=0, detail=detail
    )


def sign_near_origin(
    expr: Any, var: Any, *, side: int, r_max: float = 0.5, r_min: float = 1e-6
) -> OriginSign:
    """Certify the sign of ``expr`` on ``(0, r]`` (``side=+1``) or ``[-r, 0)`` (``side=-1``)."""
    if expr.has(*PIECEWISE):
        node = _switching(expr, var, box(-r_min, r_min))
        if node is not None:
            return _undecided(
                f"{sympy.sstr(node)} switches at the origin, so Taylor's theorem "
                "does not apply there"
            )
    derivative, previous = expr, None
    for order in range(MAX_ORDER + 1):  # noqa: B007 - the order is read after the loop
        zero = _is_exact_zero(derivative, var)
        # Not zero, or not decided (g may be undefined at 0 itself, a 0/0 form): order 0, i.e.
        # the sign is read off the enclosure of g on the box, which never uses g(0).
        if not zero:
            break
        derivative, previous = sympy.diff(derivative, var), derivative
    else:
        return _undecided(f"the first {MAX_ORDER + 1} derivatives vanish at 0", order=MAX_ORDER)
    try:
        fn = compile_enclosure(derivative, var)
        before = compile_enclosure(previous, var) if previous is not None else None
    except Unsupported as exc:
        return _undecided(str(exc), order=order)
    leading = float(fn(arb(0)).mid())  # NaN where g^(n) is unbounded at 0
    parity = 1 if side > 0 or order % 2 == 0 else -1
    r = r_max
    while r >= r_min:
        lo, hi = (0.0, r) if side > 0 else (-r, 0.0)
        X = box(lo, hi)
        with working_precision(53):
            ball = fn(X)
            previous_finite = before is None or before(X).is_finite()
        switching = expr.has(*PIECEWISE) and _switching(expr, var, X) is not None
        # Taylor's theorem needs g^(n-1) continuous on the closed box (a finite enclosure) and
        # g^(n) only inside it: a half-infinite enclosure [c, +inf] of g^(n), unbounded at the
        # origin itself (sqrt-like growth), still fixes the sign.
        usable = ball.defined and previous_finite
        if usable and not switching and (ball > 0 or ball < 0):
            sign = (1 if ball > 0 else -1) * parity
            how = (
                "g is certified of one sign on the box"
                if order == 0
                else f"g = g^({order})(xi) x^{order}/{order}! with g^({order}) enclosed in "
                f"[{float(ball.lower()):.6g}, {float(ball.upper()):.6g}] on the box"
            )
            return OriginSign(
                decided=True, radius=r, order=order, leading=leading, sign=sign, detail=how
            )
        r /= 2
    return _undecided(
        f"the derivative of order {order} has no certified sign on any box down to "
        f"radius {r_min:g}",
        order=order,
        leading=leading,
    )
