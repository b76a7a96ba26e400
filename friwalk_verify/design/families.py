r"""Design families: an expression in ``l`` with one or two named parameters and their ranges.

A member's δ is the family's text with each parameter replaced by a number, parsed by the
allow-list parser (:func:`~friwalk_verify.model.expression.parse_expression`): user text is never
evaluated.  Built-in families (:data:`FAMILIES`):

* ``tanh``: :math:`a\tanh(b\tilde l)`, ``a`` in ``[1, pi/2]``, ``b`` in ``[0.5, 2]``;
* ``atan``: :math:`a\arctan(b\tilde l)`, ``a`` in ``[0.6, 1]`` (so that :math:`|\delta| <
  \pi/2`), ``b`` in ``[0.5, 2]``;
* ``saturation``: :math:`\max(-a, \min(a, b\tilde l))`, a slope ``b`` saturated at ``a``.

Each built-in family declares a **gain**: the parameter ``b`` with :math:`\delta_b(\tilde l) =
\delta_1(b\tilde l)` (an identity of the template, checked by sympy in the tests).  For a gain
the feasible values form an interval ``(0, k*]`` (proved in
:mod:`friwalk_verify.certify.theorem.gain`), so the search brackets ``k*`` by bisection on
certificates instead of sampling it.  A user's expression has no declared gain: its grid is
searched point by point and nothing is assumed monotone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import Serialised

__all__ = ["Parameter", "Family", "FAMILIES", "family", "value_text"]

_RESERVED = ("l", "pi", "E")


def _constant(name: str, text: str) -> float:
    """The value of a constant expression (``"pi/2"``, ``"1.2"``), through the parser."""
    from friwalk_verify.model.expression import parse_expression

    expr = parse_expression(text)
    if expr.free_symbols:
        raise InvalidArgument(name, text, "a constant (no l), e.g. 1.2 or pi/2")
    value = float(expr)
    if not math.isfinite(value) or value <= 0.0:
        raise InvalidArgument(name, text, "a positive finite constant")
    return value


def value_text(value: float) -> str:
    """A short decimal text of a grid value (4 significant digits, read exactly by the parser)."""
    return format(float(value), ".4g")


@dataclass(frozen=True, kw_only=True)
class Parameter(Serialised):
    """A named parameter and its range (texts, read by the parser; values are floats).

    Attributes
    ----------
    name : str
        An identifier of the template (not ``l``, ``pi``, ``E`` or a function name).
    lo, hi : str
        The range's ends as constant expressions, ``0 < lo <= hi``.
    """

    name: str
    lo: str
    hi: str

    def __post_init__(self) -> None:
        from friwalk_verify.model.expression import FUNCTIONS

        if not self.name.isidentifier() or not self.name.isascii() or \
                self.name in _RESERVED or self.name in FUNCTIONS:
            raise InvalidArgument("parameter", self.name, "an ASCII identifier other than l, pi, "
                                  "E and the function names")
        lo, hi = _constant(f"{self.name} range", self.lo), _constant(f"{self.name} range", self.hi)
        if not lo <= hi:
            raise InvalidArgument(f"{self.name} range", f"{self.lo}:{self.hi}",
                                  "a non-empty range lo <= hi")

    @property
    def bounds(self) -> tuple[float, float]:
        """``(lo, hi)`` as floats."""
        return _constant(self.name, self.lo), _constant(self.name, self.hi)

    def grid(self, n: int) -> tuple[str, ...]:
        """``n`` texts from ``lo`` to ``hi`` (the ends as written; one point if ``lo == hi``)."""
        lo, hi = self.bounds
        if n == 1 or lo == hi:
            return (self.hi,)
        inner = tuple(value_text(lo + (hi - lo) * i / (n - 1)) for i in range(1, n - 1))
        return (self.lo, *inner, self.hi)


@dataclass(frozen=True, kw_only=True)
class Family(Serialised):
    """A design family.

    Attributes
    ----------
    name : str
        ``tanh``, ``atan``, ``saturation`` or ``custom``.
    template : str
        The expression in ``l`` and the parameters.
    parameters : tuple of Parameter
        One or two.
    gain : str or None
        The parameter ``b`` with :math:`\\delta_b(l) = \\delta_1(b l)` (built-ins only).
    """

    name: str
    template: str
    parameters: tuple[Parameter, ...]
    gain: str | None = None

    def __post_init__(self) -> None:
        from friwalk_verify.model.tokens import tokenize

        if not 1 <= len(self.parameters) <= 2:
            raise InvalidArgument("parameters", [p.name for p in self.parameters],
                                  "one or two named parameters")
        names = [p.name for p in self.parameters]
        if len(set(names)) != len(names):
            raise InvalidArgument("parameters", names, "distinct names")
        if not isinstance(self.template, str):
            raise InvalidArgument("family", self.template, "an expression text")
        found = {t.text for t in tokenize(self.template) if t.kind == "name"}
        for name in names:
            if name not in found:
                raise InvalidArgument("family", self.template,
                                      f"an expression in l that uses the parameter {name!r}")
        if self.gain is not None and self.gain not in names:
            raise InvalidArgument("gain", self.gain, f"one of the parameters {names}")
        self.member_text({p.name: p.lo for p in self.parameters})  # parses, or one-line error

    def parameter(self, name: str) -> Parameter:
        """The parameter called ``name``."""
        return next(p for p in self.parameters if p.name == name)

    def member_text(self, values: dict[str, str]) -> str:
        """The template with each parameter replaced by its value (parenthesised unless a plain
        number), checked by the parser."""
        from friwalk_verify.model.expression import parse_expression
        from friwalk_verify.model.tokens import tokenize

        out, pos = [], 0
        for tok in tokenize(self.template):
            if tok.kind == "name" and tok.text in values:
                start = tok.column - 1
                value = values[tok.text]
                plain = all(t.kind == "number" for t in tokenize(value)[:-1])
                out.append(self.template[pos:start] + (value if plain else f"({value})"))
                pos = start + len(tok.text)
        text = "".join(out) + self.template[pos:]
        parse_expression(text)
        return text

    #: The JSON object: the parameters last.
    JSON_FIELDS = ("name", "template", "gain", "parameters")


#: The built-in families: name -> (template, ranges of a and b).
FAMILIES: dict[str, tuple[str, tuple[str, str], tuple[str, str]]] = {
    "tanh": ("a*tanh(b*l)", ("1", "pi/2"), ("0.5", "2")),
    "atan": ("a*atan(b*l)", ("0.6", "1"), ("0.5", "2")),
    "saturation": ("Max(-a, Min(a, b*l))", ("1", "pi/2"), ("0.5", "2")),
}


def family(name: str, *, ranges: dict[str, tuple[str, str]] | None = None) -> Family:
    """A built-in family (``ranges`` overrides the default range of ``a`` and/or ``b``)."""
    if name not in FAMILIES:
        raise InvalidArgument("family", name, f"one of {sorted(FAMILIES)} or an expression "
                              "with named parameters")
    template, a, b = FAMILIES[name]
    given = dict(ranges or {})
    for key in given:
        if key not in ("a", "b"):
            raise InvalidArgument("parameter", key, f"a or b (the parameters of {template})")
    a = tuple(given.get("a", a))  # type: ignore[assignment]
    b = tuple(given.get("b", b))  # type: ignore[assignment]
    return Family(name=name, template=template, gain="b",
                  parameters=(Parameter(name="a", lo=a[0], hi=a[1]),
                              Parameter(name="b", lo=b[0], hi=b[1])))
