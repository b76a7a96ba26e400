r"""``delta(l)`` for the engines' hot loops: the admitted tree turned into numpy closures once.

:func:`friwalk_verify.model.numeric.value_and_slope` walks the sympy tree at every call and
always carries the slope.  The engines call ``delta`` thousands of times per batch, so
:func:`compiled` walks the tree **once** and returns two closures over numpy functions:
``value(x)`` (no slope work) and ``value_and_slope(x)`` (one pass, each transcendental called
once, e.g. ``tanh`` shared by the value and ``1 - tanh^2``).  Constants are evaluated once.  No
code is generated.  The results equal ``value_and_slope`` up to rounding (the test suite checks
them against each other); a node the closures do not know falls back to the tree walk.

Examples
--------
>>> from friwalk_verify.model.canned import paper_delta
>>> import numpy as np
>>> fast = compiled(paper_delta())
>>> np.round(fast.value(np.array([0.0, 1.0])), 6).tolist()
[0.0, 1.196309]
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["FastDelta", "compiled"]

Pair = tuple[np.ndarray, np.ndarray]
Value = Callable[[np.ndarray], np.ndarray]
Both = Callable[[np.ndarray], Pair]

_VALUE: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "tanh": np.tanh, "atan": np.arctan, "sin": np.sin, "cos": np.cos, "tan": np.tan,
    "asin": np.arcsin, "acos": np.arccos, "sinh": np.sinh, "cosh": np.cosh,
    "atanh": np.arctanh, "exp": np.exp, "log": np.log, "Abs": np.abs, "sign": np.sign,
}


def _derivative(name: str, u: np.ndarray, f: np.ndarray) -> np.ndarray:
    """``f'(u)`` given ``f = f(u)`` (reusing ``f`` where the derivative is a function of it)."""
    if name == "tanh":
        return 1.0 - f * f
    if name == "atan":
        return 1.0 / (1.0 + u * u)
    if name == "sin":
        return np.cos(u)
    if name == "cos":
        return -np.sin(u)
    if name == "tan":
        return 1.0 + f * f
    if name == "asin":
        return 1.0 / np.sqrt(1.0 - u * u)
    if name == "acos":
        return -1.0 / np.sqrt(1.0 - u * u)
    if name == "sinh":
        return np.cosh(u)
    if name == "cosh":
        return np.sinh(u)
    if name == "atanh":
        return 1.0 / (1.0 - u * u)
    if name == "exp":
        return f
    if name == "log":
        return 1.0 / u
    if name == "Abs":
        return np.sign(u)
    return np.zeros_like(u)  # sign


@dataclass(frozen=True)
class FastDelta:
    """``value(x)`` and ``value_and_slope(x)`` of one ``delta`` (float arrays, any shape)."""

    value: Value
    value_and_slope: Both


def _build(node: Any) -> tuple[Value, Both]:
    import sympy

    if not node.free_symbols:
        c = float(node.evalf(17))
        return (lambda x: np.full(x.shape, c),
                lambda x: (np.full(x.shape, c), np.zeros(x.shape)))
    if isinstance(node, sympy.Symbol):
        return (lambda x: x, lambda x: (x, np.ones(x.shape)))
    if isinstance(node, sympy.Add | sympy.Mul):
        const = [float(a.evalf(17)) for a in node.args if not a.free_symbols]
        parts = [_build(a) for a in node.args if a.free_symbols]
        add = isinstance(node, sympy.Add)
        k = (sum(const) if add else float(np.prod(const))) if const else (0.0 if add else 1.0)
        vals = [p[0] for p in parts]
        boths = [p[1] for p in parts]
        if add:
            def v_add(x):
                out = vals[0](x) + k
                for f in vals[1:]:
                    out = out + f(x)
                return out

            def b_add(x):
                v, s = boths[0](x)
                v = v + k
                for f in boths[1:]:
                    a, b = f(x)
                    v, s = v + a, s + b
                return v, s

            return v_add, b_add

        def v_mul(x):
            out = k * vals[0](x)
            for f in vals[1:]:
                out = out * f(x)
            return out

        def b_mul(x):
            v, s = boths[0](x)
            v, s = k * v, k * s
            for f in boths[1:]:
                a, b = f(x)
                v, s = v * a, s * a + v * b
            return v, s

        return v_mul, b_mul
    if isinstance(node, sympy.Pow) and not node.exp.free_symbols:
        p = float(node.exp)
        bv, bb = _build(node.base)
        integer = p.is_integer() and 1 <= p <= 4

        def v_pow(x):
            u = bv(x)
            if integer:
                out = u
                for _ in range(int(p) - 1):
                    out = out * u
                return out
            return np.power(u, p)

        def b_pow(x):
            u, du = bb(x)
            if integer:
                lower = np.ones_like(u) if p == 1 else u
                for _ in range(int(p) - 2):
                    lower = lower * u
                return lower * u, p * lower * du
            slope = p * np.power(u, p - 1.0) * du
            return np.power(u, p), np.where(du == 0, 0.0, slope)

        return v_pow, b_pow
    name = type(node).__name__
    if name in _VALUE and len(node.args) == 1:
        fv = _VALUE[name]
        if isinstance(node.args[0], sympy.Symbol):  # f(l): no inner closure, no factor 1
            return fv, lambda x: (f := fv(x), _derivative(name, x, f))
        av, ab = _build(node.args[0])

        def v_fn(x):
            return fv(av(x))

        def b_fn(x):
            u, du = ab(x)
            f = fv(u)
            return f, _derivative(name, u, f) * du

        return v_fn, b_fn
    raise TypeError(name)


@lru_cache(maxsize=64)
def _compiled(expr: Any) -> FastDelta | None:
    try:
        value, both = _build(expr)
    except (TypeError, ValueError):
        return None

    def safe_value(x: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"):
            return np.asarray(value(np.asarray(x, dtype=float)), dtype=float)

    def safe_both(x: np.ndarray) -> Pair:
        with np.errstate(all="ignore"):
            v, s = both(np.asarray(x, dtype=float))
        return np.asarray(v, dtype=float), np.asarray(s, dtype=float)

    return FastDelta(value=safe_value, value_and_slope=safe_both)


def compiled(delta: ApproachFunction) -> FastDelta:
    """The closures of ``delta`` (cached per expression); the tree walk if a node is unknown."""
    fast = _compiled(delta.expr)
    if fast is not None:
        return fast
    return FastDelta(value=delta.value,
                     value_and_slope=lambda x: (delta.value(x), delta.slope(x)))
