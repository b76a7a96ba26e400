r"""The allow-list of approach-function *trees*: what a sympy δ may contain, from text or from code.

The parser (:mod:`friwalk_verify.model.expression`) builds trees only from allowed constructors,
and :func:`check_expression_tree` checks every tree once more, whatever its origin: the Python
API accepts sympy expressions too, and a crafted ``sympy.Function("__import__('os')...")`` must
never reach code generation.  A tree is admitted when

* it is a :class:`sympy.Expr` whose only free symbol is ``l`` (real);
* every node is ``l``, a number, ``pi``, ``E``, ``+``, ``*``, ``**`` with a constant exponent of
  magnitude at most :data:`MAX_EXPONENT`, or one of the functions of :data:`ALLOWED_FUNCTIONS`;
* it has at most :data:`MAX_NODES` nodes;
* every number lies within ``10**±MAX_CONSTANT_DIGITS`` (rationals: numerator and denominator),
  and every constant sub-expression evaluates to a finite *real* number: δ must be a finite real
  expression, so ``(-1)**(1/3)``, ``(-2)**pi`` or ``0**-1`` are refused, never truncated to their
  real part;
* the argument of a periodic function (``sin``, ``cos``, ``tan``) has coefficients of magnitude at
  most :data:`MAX_PERIODIC_COEFFICIENT`: beyond that an enclosure over any interval of ``l`` is the
  whole range and no certificate can be computed at working precision.

Examples
--------
>>> import sympy
>>> l = sympy.Symbol("l", real=True)
>>> check_expression_tree(sympy.pi / 2 * sympy.tanh(l))
pi*tanh(l)/2
>>> check_expression_tree(sympy.Function("evil")(l))
Traceback (most recent call last):
...
friwalk_verify.errors.InvalidArgument: delta='evil(l)': expected only the functions ...
"""

from __future__ import annotations

import math
from typing import Any, Final

from friwalk_verify.errors import InvalidArgument

__all__ = [
    "check_expression_tree",
    "constant_value",
    "ALLOWED_FUNCTIONS",
    "MAX_NODES",
    "MAX_EXPONENT",
    "MAX_CONSTANT_DIGITS",
    "MAX_PERIODIC_COEFFICIENT",
]

MAX_NODES: Final[int] = 2000
MAX_EXPONENT: Final[int] = 100
MAX_CONSTANT_DIGITS: Final[int] = 300
MAX_PERIODIC_COEFFICIENT: Final[float] = 1e6

#: Names of the sympy function classes a δ may contain (``sqrt`` is a ``Pow``).
ALLOWED_FUNCTIONS: Final[tuple[str, ...]] = (
    "tanh", "atan", "sin", "cos", "tan", "asin", "acos", "sinh", "cosh", "atanh", "erf", "exp",
    "log", "Abs", "sign", "Min", "Max",
)

_PERIODIC: Final[tuple[str, ...]] = ("sin", "cos", "tan")
_REAL: Final[str] = "δ must be a finite real expression"


def constant_value(expr: Any) -> float | None:
    """A float value of a constant sympy expression, or ``None`` if it is not finite and real.

    Evaluation failures of any kind (sympy raises a variety of exceptions, some of them its own
    bugs, on extreme constants) count as "not finite real": such a constant is refused.
    """
    try:
        value = complex(expr.evalf(20))
    except Exception:  # noqa: BLE001 - see the docstring: any failure means "refuse"
        return None
    if value.imag != 0.0 or not math.isfinite(value.real):
        return None
    return value.real


def _shown(expr: Any) -> str:
    text = str(expr)
    return text if len(text) <= 60 else text[:57] + "..."


def _digits_ok(n: int) -> bool:
    return n == 0 or len(str(abs(n))) <= MAX_CONSTANT_DIGITS + 1


def _coefficients(expr: Any) -> list[float]:
    import sympy

    return [abs(float(a)) for a in expr.atoms(sympy.Number) if a != 0]


def _check_number(node: Any, name: str, shown: str) -> None:
    import sympy

    if node.is_finite is not True or node is sympy.nan:
        raise InvalidArgument(name, shown, f"finite real constants ({_REAL}; found {node})")
    if isinstance(node, sympy.Rational):
        p, q = abs(int(node.p)), int(node.q)
        if not (_digits_ok(p) and _digits_ok(q)):
            digits = max(len(str(p)), len(str(q)))
            raise InvalidArgument(
                name, shown, f"numbers within 10**±{MAX_CONSTANT_DIGITS} (found one of {digits} "
                "digits)"
            )
    elif node != 0 and abs(math.log10(abs(float(node)))) > MAX_CONSTANT_DIGITS:
        raise InvalidArgument(name, shown, f"numbers within 10**±{MAX_CONSTANT_DIGITS}")


def check_expression_tree(expr: Any, *, name: str = "delta", text: str | None = None) -> Any:
    """Return ``expr`` if it is an admitted approach-function tree, else raise.

    Parameters
    ----------
    expr : sympy.Expr
        The tree.
    name : str
        The argument name used in the error message.
    text : str or None
        The user's text, shown in the error message instead of the tree when given.

    Raises
    ------
    InvalidArgument
        Naming the first node that is not admitted and why.
    """
    import sympy

    if not isinstance(expr, sympy.Expr):
        raise InvalidArgument(name, expr, "a sympy expression in l")
    shown = text if text is not None else _shown(expr)
    l = sympy.Symbol("l", real=True)
    extra = expr.free_symbols - {l}
    if extra:
        names = ", ".join(sorted(str(s) for s in extra))
        raise InvalidArgument(
            name, shown, f"an expression in the real symbol l only (found {names})"
        )
    allowed = tuple(getattr(sympy, f) for f in ALLOWED_FUNCTIONS)
    count = 0
    stack: list[tuple[Any, bool]] = [(expr, False)]
    while stack:
        node, inside_constant = stack.pop()
        count += 1
        if count > MAX_NODES:
            raise InvalidArgument(name, shown, f"an expression of at most {MAX_NODES} nodes")
        if node == l:
            continue
        if node.is_Atom and node.is_number and (node.is_finite is not True or node is sympy.I):
            raise InvalidArgument(name, shown, f"finite real constants ({_REAL}; found {node})")
        if isinstance(node, sympy.Number):
            _check_number(node, name, shown)
            continue
        if node is sympy.pi or node is sympy.E:
            continue
        if isinstance(node, sympy.Pow):
            _check_exponent(node, name, shown)
        elif isinstance(node, sympy.Add | sympy.Mul):
            pass
        elif isinstance(node, allowed):
            if type(node).__name__ in _PERIODIC:
                _check_periodic(node, name, shown)
        else:
            funcs = ", ".join(ALLOWED_FUNCTIONS)
            raise InvalidArgument(
                name, shown, f"only the functions {funcs}, + - * / ** and l, pi, E "
                f"(found {_shown(type(node).__name__)})"
            )
        constant = not node.free_symbols
        if constant and not inside_constant:
            _check_constant(node, name, shown)
        stack.extend((arg, inside_constant or constant) for arg in node.args)
    return expr


def _check_constant(node: Any, name: str, shown: str) -> None:
    value = constant_value(node)
    if value is None:
        raise InvalidArgument(
            name, shown, f"finite real constants ({_REAL}; {_shown(node)} is not)"
        )
    if value != 0 and abs(math.log10(abs(value))) > MAX_CONSTANT_DIGITS:
        raise InvalidArgument(
            name, shown, f"constants within 10**±{MAX_CONSTANT_DIGITS} (found {_shown(node)})"
        )


def _check_exponent(node: Any, name: str, shown: str) -> None:
    exponent = node.exp
    if exponent.free_symbols:
        raise InvalidArgument(name, shown, "a constant exponent (use exp(...) for powers in l)")
    value = constant_value(exponent)
    if value is None or abs(value) > MAX_EXPONENT:
        raise InvalidArgument(name, shown, f"an exponent of magnitude at most {MAX_EXPONENT}")


def _check_periodic(node: Any, name: str, shown: str) -> None:
    big = [c for c in _coefficients(node.args[0]) if c > MAX_PERIODIC_COEFFICIENT]
    if big:
        raise InvalidArgument(
            name, shown, f"coefficients of magnitude at most {MAX_PERIODIC_COEFFICIENT:g} inside "
            f"{type(node).__name__}(...) (an enclosure of {_shown(node)} cannot be computed at "
            "working precision)"
        )


#: Largest estimated size (nodes) of d delta / d l accepted for certification.
MAX_DERIVATIVE_COST: Final[int] = 3000


def derivative_cost(expr: Any) -> int:
    """An estimate of the number of nodes of ``d expr / d l`` as sympy writes it, computed in
    one pass without differentiating (``sympy.diff`` of a 16-argument ``Min`` alone takes
    seconds).  Sums get the sum of their terms' costs; products the product rule; a function of
    ``u`` copies ``u`` once more; ``Min``/``Max`` of ``n`` arguments weigh the ``n - 1``
    Heaviside factors of each non-constant argument's term by ``n - 1`` again (their pairwise
    rewriting is what grows; a constant argument has no term).  A work estimate in node units,
    not an exact count.

    Examples
    --------
    >>> import sympy
    >>> l = sympy.Symbol("l", real=True)
    >>> derivative_cost(sympy.pi / 2 * sympy.tanh(l)) < 20
    True
    """
    import sympy

    sizes: dict[Any, int] = {}

    def size(node: Any) -> int:
        if node not in sizes:
            sizes[node] = 1 + sum(size(a) for a in node.args)
        return sizes[node]

    costs: dict[Any, int] = {}

    def cost(node: Any) -> int:
        if node in costs:
            return costs[node]
        if not node.free_symbols:
            out = 0
        elif not node.args:
            out = 1
        elif isinstance(node, sympy.Add):
            out = 1 + sum(cost(a) for a in node.args)
        elif isinstance(node, sympy.Mul):
            total = sum(size(a) for a in node.args)
            out = 1 + sum(cost(a) + total - size(a) + 1 for a in node.args if a.free_symbols)
        elif isinstance(node, sympy.Min | sympy.Max):
            # d Max(a_1..a_n) = sum_i a_i' prod_{j != i} Heaviside(a_i - a_j): a constant a_i
            # has no term; each other one carries n - 1 Heaviside factors.  Their pairwise
            # rewriting (lambdify, interval enclosure) grows with (n - 1)**2, not n - 1: measured
            # check times 9.5 s for 6 arguments, 25 s for 8 and minutes for 16.
            total = sum(size(a) for a in node.args)
            n = len(node.args)
            out = 1 + sum(cost(a) + (n - 1) ** 2 * (size(a) + 2) + total - size(a)
                          for a in node.args if a.free_symbols)
        else:
            out = 2 + 2 * sum(size(a) for a in node.args) + sum(cost(a) for a in node.args)
        costs[node] = out
        return out

    return cost(expr)


def check_derivative_cost(expr: Any, *, name: str = "delta", text: str | None = None) -> None:
    """Refuse a δ whose derivative is too large to certify in reasonable time (see
    :func:`derivative_cost`, limit :data:`MAX_DERIVATIVE_COST`)."""
    estimate = derivative_cost(expr)
    if estimate > MAX_DERIVATIVE_COST:
        raise InvalidArgument(
            name, text if text is not None else _shown(expr),
            f"a derivative of at most about {MAX_DERIVATIVE_COST} nodes for certification "
            f"(estimated {estimate}: too many nested functions or Min/Max arguments)",
        )
