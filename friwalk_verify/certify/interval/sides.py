r"""The two sides of the origin, handled separately.

Approach functions are often piecewise at the origin (``sign(l)``, ``Abs(l)``), and the paper's
obligations are about :math:`\tilde l \ne 0`.  On each side we substitute
:math:`\tilde l = s\,t` with :math:`s = \pm 1` and a *positive* symbol :math:`t`: sympy then
resolves ``sign(l)``, ``Abs(l)``, ``DiracDelta(l)`` and the like, and simplifies
``sin(acos(x))`` against the ``1/sqrt(1 - x**2)`` of a derivative, so quantities such as
:math:`u_{eq} = \delta'\sin\delta` that are :math:`0\cdot\infty` forms at the origin become
finite expressions.  The side expression equals the original on :math:`t > 0`; at :math:`t = 0`
it is the one-sided limit, so the point :math:`\tilde l = 0` itself is treated apart.

Automatic simplification does not always remove a ``0/0`` form (``t/sqrt(t**2 + t**4)``), and
then no enclosure next to ``t = 0`` is finite.  :meth:`Side.regular_expression` then tries
``sympy.simplify`` (an identity on ``t > 0``, checked by a second route: both forms' enclosures
must overlap at a few points) and keeps the simplified form only if it encloses finitely there.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import sympy

__all__ = ["Side", "sides_of"]

_PROBE = 1e-6  # width of the box next to the origin whose enclosure must be finite
_CHECKS = (0.25, 0.5, 0.75)  # fractions of the side where the two forms are compared


@dataclass(frozen=True)
class Side:
    """One side of the origin within a domain.

    Attributes
    ----------
    sign : int
        ``+1`` for ``l >= 0``, ``-1`` for ``l <= 0``.
    t_lo, t_hi : float
        The side is ``l = sign * t`` for ``t`` in ``[t_lo, t_hi]`` (``t_lo >= 0``).
    t : sympy.Symbol
        The positive symbol substituted for ``sign * l``.
    """

    sign: int
    t_lo: float
    t_hi: float
    t: Any

    def expression(self, expr: Any, var: Any) -> Any:
        """``expr`` with ``var = sign * t`` (differentiate in ``var`` *before* calling this)."""
        return expr.subs(var, self.sign * self.t)

    def regular_expression(self, expr: Any, var: Any) -> Any:
        """:meth:`expression`, simplified when that makes it enclose finitely next to 0.

        Only for a side that touches the origin and whose plain form has no finite enclosure
        on ``[0, 1e-6]``; the simplified form replaces it only where it encloses finitely
        there and agrees with the plain form (overlapping enclosures) at three points.
        Memoised on the side, the trees and the precision in force (the probes are enclosed
        at it).
        """
        import flint

        return _regular(self, expr, var, flint.ctx.prec)

    def _regular_expression(self, expr: Any, var: Any) -> Any:
        from friwalk_verify.certify.interval.enclosure import Unsupported, box, compile_enclosure

        g = self.expression(expr, var)
        if not self.touches_origin or self.t_hi <= _PROBE:
            return g
        try:
            if compile_enclosure(g, self.t)(box(0.0, _PROBE)).is_finite():
                return g
            simple = sympy.simplify(g)
            plain, regular = compile_enclosure(g, self.t), compile_enclosure(simple, self.t)
        except Unsupported:
            return g
        if not regular(box(0.0, _PROBE)).is_finite():
            return g
        for fraction in _CHECKS:
            x = self.t_lo + fraction * (self.t_hi - self.t_lo)
            a, b = plain(x), regular(x)
            if not (a.is_finite() and b.is_finite() and a.overlaps(b)):
                return g
        return simple

    def to_l(self, t: float) -> float:
        """The ``l`` of a ``t`` on this side."""
        return self.sign * t

    def l_interval(self, a: float, b: float) -> tuple[float, float]:
        """The ``l`` interval of ``t`` in ``[a, b]``."""
        return (a, b) if self.sign > 0 else (-b, -a)

    @property
    def touches_origin(self) -> bool:
        """The side starts at ``l = 0``."""
        return self.t_lo == 0.0


@lru_cache(maxsize=512)
def _regular(side: Side, expr: Any, var: Any, prec: int) -> Any:
    """:meth:`Side.regular_expression` at ``prec`` bits, computed once."""
    return side._regular_expression(expr, var)


def sides_of(lo: float, hi: float) -> list[Side]:
    """The sides of the origin that meet ``[lo, hi]`` (``l <= 0`` first)."""
    t = sympy.Symbol("t", positive=True)
    out = []
    if lo < 0.0:
        out.append(Side(sign=-1, t_lo=max(-hi, 0.0), t_hi=-lo, t=t))
    if hi > 0.0:
        out.append(Side(sign=+1, t_lo=max(lo, 0.0), t_hi=hi, t=t))
    return out
