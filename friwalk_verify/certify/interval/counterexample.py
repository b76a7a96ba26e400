r"""Independent confirmation of counterexamples: a refutation must be a true one.

Interval arithmetic (:mod:`.interval`) proposes a point where a claim fails.  Before any
check reports *refuted*, the value there is recomputed by a second, independent route: the
sympy tree is evaluated at the *exact* binary number (a ``Rational``, so no decimal rounding)
by ``sympy.evalf`` (mpmath with sympy's own precision tracking, ``strict=True``), at
:data:`DIGITS` significant digits.  The counterexample stands only if that value is a finite
real number satisfying the violated inequality with a margin far above the evaluation's
accuracy; a point where the expression is undefined (``0/0``, a pole, a non-real value) is
reported as *undefined*, never as a bound.

:func:`evaluate_at` returns a :class:`PointValue`; :func:`undefined_at` says whether an
expression is certainly undefined at a point (exact substitution gives ``nan``/``zoo``/``oo``
or a non-real number).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

__all__ = [
    "PointValue",
    "evaluate_at",
    "undefined_at",
    "exact_number",
    "DIGITS",
    "CONFIRMATION",
]

#: Significant digits of the confirming evaluation.
DIGITS = 40
#: How a counterexample is confirmed (for reports).
CONFIRMATION = f"sympy evalf (mpmath, strict) to {DIGITS} digits at the exact point"
_MAXN = 1200  # sympy's working-precision cap (digits) for cancellations like 1 - tanh(1000)**2
_NOT_FINITE = ("zoo", "nan", "oo", "-oo")


def exact_number(x: float) -> Any:
    """The float ``x`` as an exact sympy ``Rational`` (its binary value, no decimal rounding)."""
    import sympy

    return sympy.Rational(*float(x).as_integer_ratio())


@dataclass(frozen=True, kw_only=True)
class PointValue:
    """The value of an expression at one exact point, by ``sympy.evalf``.

    Attributes
    ----------
    x : float
        The point (an exact binary number).
    value : float or None
        The value rounded to a float, when it is a finite real number.
    text : str
        The value to :data:`DIGITS` digits, or why there is none (``"undefined (nan)"``, ...).
    defined : bool or None
        ``True``: a finite real value was computed; ``False``: the expression is certainly
        undefined (or not real) at ``x``; ``None``: the evaluation could not decide.
    sign : int or None
        The certain sign of the value (``-1``, ``0``, ``+1``): ``evalf(strict=True)`` returns
        a non-zero number only with every digit correct, so its sign is the true one; ``0``
        only for an exact zero (sympy decides ``is_zero``).  ``None`` when undecided.
    """

    x: float
    value: float | None
    text: str
    defined: bool | None
    sign: int | None = None


def _undefined_text(value: Any) -> str | None:
    import sympy

    if value.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
        return f"undefined ({sympy.sstr(value)[:60]})"
    if value.is_real is False:
        return f"not real ({sympy.sstr(value)[:60]})"
    return None


def undefined_at(expr: Any, var: Any, x: float) -> bool:
    """``expr`` is certainly undefined (or not real) at ``var = x``, by exact substitution."""
    return evaluate_at(expr, var, x).defined is False


def evaluate_at(expr: Any, var: Any, x: float) -> PointValue:
    """Evaluate the trusted sympy tree ``expr`` at ``var = x`` (exactly), to :data:`DIGITS`
    digits.

    Examples
    --------
    >>> import sympy
    >>> t = sympy.Symbol("t", real=True)
    >>> evaluate_at(t / sympy.sqrt(t**2 + t**4), t, 0.0).defined
    False
    >>> value = evaluate_at(sympy.tanh(t) - sympy.Rational(1, 2), t, 0.5)
    >>> value.sign, round(value.value, 12)
    (-1, -0.03788284274)
    """
    import sympy
    from sympy.core.evalf import PrecisionExhausted

    if not math.isfinite(x):
        return PointValue(x=x, value=None, text=f"no point ({x})", defined=None)
    try:
        at = expr.subs(var, exact_number(x))
    except (ValueError, TypeError) as exc:  # e.g. Min(2, zoo): "zoo is not comparable"
        pole = any(word in str(exc) for word in ("zoo", "nan", "oo"))
        text = f"undefined ({exc})" if pole else f"not evaluated ({exc})"
        return PointValue(x=x, value=None, text=text, defined=False if pole else None)
    why = _undefined_text(at)
    if why is not None:
        return PointValue(x=x, value=None, text=why, defined=False)
    if at.is_zero:
        return PointValue(x=x, value=0.0, text="0", defined=True, sign=0)
    try:
        value = at.evalf(DIGITS, strict=True, maxn=_MAXN)
    except PrecisionExhausted:
        return PointValue(x=x, value=None, text=f"not decided at {DIGITS} digits", defined=None)
    except (ValueError, TypeError, ZeroDivisionError) as exc:  # pragma: no cover - defensive
        return PointValue(x=x, value=None, text=f"not evaluated ({exc})", defined=None)
    why = _undefined_text(value)
    if why is not None:
        return PointValue(x=x, value=None, text=why, defined=False)
    re, im = value.as_real_imag()
    if im != 0:
        return PointValue(x=x, value=None, text=f"not real ({sympy.sstr(value)})", defined=False)
    if not re.is_Number:
        return PointValue(
            x=x, value=None, text=f"not a number ({sympy.sstr(re)[:60]})", defined=None
        )
    sign = 0 if re == 0 else (1 if re > 0 else -1)
    if sign == 0 and not at.is_zero:
        return PointValue(x=x, value=0.0, text="0 (not proved exact)", defined=True)
    text = sympy.sstr(re.evalf(20))
    return PointValue(x=x, value=float(re), text=text, defined=True, sign=sign)
