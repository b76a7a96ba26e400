r"""Float evaluation of an admitted δ tree and its slope, by forward-mode differentiation.

:func:`value_and_slope` walks the sympy tree once and carries, for every node, the pair
``(f(l), f'(l))`` as numpy arrays (dual numbers).  No code is generated (no ``lambdify``, so no
name in the tree is ever printed as Python code) and the work is linear in the size of the tree:

* ``Min``/``Max`` take the slope of the argument that attains the extremum (the first one at a
  tie), instead of the sum over ``Heaviside`` products that ``sympy.diff`` produces and whose
  compiled size grows steeply with the number of arguments;
* ``sign`` has slope 0 and ``Abs(u)`` slope ``sign(u) u'``: the almost-everywhere derivative,
  as the sampled routes need (the certified routes enclose the jumps themselves);
* values outside a function's real domain are NaN, never complex.

Examples
--------
>>> import sympy, numpy as np
>>> l = sympy.Symbol("l", real=True)
>>> v, s = value_and_slope(sympy.pi / 2 * sympy.tanh(l), np.array([0.0, 1.0]))
>>> np.round(v, 6).tolist(), np.round(s, 6).tolist()
([0.0, 1.196309], [1.570796, 0.659694])
>>> value_and_slope(sympy.Min(l, 2 * l), np.array([-1.0, 1.0]))[1].tolist()
[2.0, 1.0]
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = ["value_and_slope", "check_working_precision", "MAX_INTERMEDIATE"]

Pair = tuple[np.ndarray, np.ndarray]


def _erf(u: np.ndarray) -> Pair:
    """``(erf(u), 2/sqrt(pi) exp(-u^2))`` (scipy's erf, imported here: scipy is heavy)."""
    from scipy.special import erf

    return erf(u), 2.0 / np.sqrt(np.pi) * np.exp(-u * u)


def _unary(name: str) -> Callable[[np.ndarray], Pair] | None:
    """``u -> (f(u), f'(u))`` of an admitted one-argument function."""
    table: dict[str, Callable[[np.ndarray], Pair]] = {
        "tanh": lambda u: (np.tanh(u), 1.0 - np.tanh(u) ** 2),
        "atan": lambda u: (np.arctan(u), 1.0 / (1.0 + u * u)),
        "sin": lambda u: (np.sin(u), np.cos(u)),
        "cos": lambda u: (np.cos(u), -np.sin(u)),
        "tan": lambda u: (np.tan(u), 1.0 + np.tan(u) ** 2),
        "asin": lambda u: (np.arcsin(u), 1.0 / np.sqrt(1.0 - u * u)),
        "acos": lambda u: (np.arccos(u), -1.0 / np.sqrt(1.0 - u * u)),
        "sinh": lambda u: (np.sinh(u), np.cosh(u)),
        "cosh": lambda u: (np.cosh(u), np.sinh(u)),
        "atanh": lambda u: (np.arctanh(u), 1.0 / (1.0 - u * u)),
        "erf": _erf,
        "exp": lambda u: (np.exp(u), np.exp(u)),
        "log": lambda u: (np.log(u), 1.0 / u),
        "Abs": lambda u: (np.abs(u), np.sign(u)),
        "sign": lambda u: (np.sign(u), np.zeros_like(u)),
    }
    return table.get(name)


def _power(base: Pair, exponent: float) -> Pair:
    u, du = base
    value = np.power(u, exponent)  # NaN for a negative base and a fractional exponent
    slope = exponent * np.power(u, exponent - 1.0) * du
    return value, np.where(du == 0, 0.0, slope)


def value_and_slope(expr: Any, l: np.ndarray) -> Pair:
    """``(δ(l), δ'(l))`` of an admitted tree (see :mod:`friwalk_verify.model.expression_tree`)
    on the float array ``l``; NaN where δ is undefined.  Floating-point warnings are silenced:
    non-finite values are the data the callers check."""
    value, slope = _evaluate(expr, l)[expr]
    return np.asarray(value, dtype=float), np.asarray(slope, dtype=float)


@functools.lru_cache(maxsize=4096)
def _constant(node: Any) -> float | None:
    """The float of a node without ``l`` (``evalf`` to 17 digits), ``None`` for one with ``l``.

    Memoised on the (immutable, hashable) sympy node: a simulation evaluates the same tree at
    every step, and ``free_symbols``/``evalf`` cost more than the arithmetic on one sample."""
    if node.free_symbols:
        return None
    return float(node.evalf(17))


def _evaluate(expr: Any, l: np.ndarray) -> dict[Any, Pair]:
    """The pair ``(value, slope)`` of every node of ``expr`` on ``l`` (node -> pair)."""
    import sympy

    l = np.asarray(l, dtype=float)
    cache: dict[Any, Pair] = {}

    def ev(node: Any) -> Pair:
        hit = cache.get(node)
        if hit is not None:
            return hit
        constant = _constant(node)
        if constant is not None:
            out: Pair = (np.full(l.shape, constant), np.zeros(l.shape))
        elif isinstance(node, sympy.Symbol):
            out = (l, np.ones(l.shape))
        elif isinstance(node, sympy.Add):
            parts = [ev(a) for a in node.args]
            out = (sum(p[0] for p in parts), sum(p[1] for p in parts))  # type: ignore[assignment]
        elif isinstance(node, sympy.Mul):
            value, slope = ev(node.args[0])
            for arg in node.args[1:]:
                v, s = ev(arg)
                value, slope = value * v, slope * v + value * s
            out = (value, slope)
        elif isinstance(node, sympy.Pow):
            out = _power(ev(node.base), float(node.exp))
        elif isinstance(node, sympy.Min | sympy.Max):
            parts = [ev(a) for a in node.args]
            values = np.stack([p[0] for p in parts])
            slopes = np.stack([p[1] for p in parts])
            pick = np.argmin if isinstance(node, sympy.Min) else np.argmax
            index = pick(values, axis=0)[None, ...]  # NaN propagates, as in numpy's amin
            out = (
                np.take_along_axis(values, index, 0)[0],
                np.take_along_axis(slopes, index, 0)[0],
            )
        else:
            fn = _unary(type(node).__name__)
            if fn is None or len(node.args) != 1:
                raise TypeError(f"not an admitted node: {type(node).__name__}")
            u, du = ev(node.args[0])
            f, df = fn(u)
            out = (f, np.where(du == 0, 0.0, df * du))
        cache[node] = out
        return out

    with np.errstate(all="ignore"):
        ev(expr)
    return cache


#: Largest magnitude of any intermediate value of δ on its domain accepted for certification.
MAX_INTERMEDIATE = 1e150


def check_working_precision(
    expr: Any, domain: tuple[float, float], *, text: str | None = None, n: int = 4097
) -> None:
    """Refuse a δ whose sub-expressions leave the double range on ``domain``.

    Every node of the tree is evaluated on ``n`` points of the domain (a grid offset by the
    golden ratio, so that isolated poles such as ``l = 0`` are not hit exactly).  A node whose
    magnitude exceeds :data:`MAX_INTERMEDIATE` where its arguments are finite (e.g.
    ``sinh(sinh(sinh(l)))`` for ``|l| > 2.7``) cannot be enclosed at working precision: the
    interval bounds would be infinite and branch and bound would never end.

    Raises
    ------
    InvalidArgument
        Naming the sub-expression, where it overflows, and the limit.
    """
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.model.expression_text import expression_text

    lo, hi = domain
    l = lo + (hi - lo) * (np.arange(n) + 0.6180339887498949) / n
    pairs = _evaluate(expr, l)
    with np.errstate(all="ignore"):
        for node, (value, _) in pairs.items():
            if not node.free_symbols or not node.args:
                continue
            args_finite = np.ones(n, dtype=bool)
            for arg in node.args:
                if arg in pairs:  # (an exponent is a constant, not evaluated)
                    args_finite &= np.isfinite(pairs[arg][0])
            bad = args_finite & (np.abs(value) > MAX_INTERMEDIATE)  # inf included, NaN not
            if np.any(bad):
                where = float(l[np.argmax(bad)])
                raise InvalidArgument(
                    "delta", text if text is not None else expression_text(expr)[:60],
                    f"sub-expressions within 1e150 on the domain [{lo:g}, {hi:g}] "
                    f"({expression_text(node)[:40]} exceeds it at l = {where:.6g}: its enclosures "
                    "cannot be computed at working precision; shrink the domain)",
                )
