r"""The hypotheses of Theorem ``th:StabProof``, each proved, refuted or left inconclusive.

Corrected reading (the derivations' obligation; walker steered to :math:`\tilde\theta=-\delta`):

* ``continuous``: :math:`\delta` is continuous on the domain;
* ``bounded``: :math:`|\delta(\tilde l)| < \pi`;
* ``monotone``: :math:`\delta'(\tilde l) \ge 0`;
* ``sign``: :math:`\tilde l\,\delta(\tilde l) > 0` for :math:`\tilde l \ne 0`.

The printed reading replaces ``monotone`` by ``printed_monotone``:
:math:`-\mathrm{sign}(\tilde l)\,\delta'(\tilde l) \ge 0`.  Together with ``sign`` and
``continuous`` it cannot hold on any domain containing a neighbourhood of 0 (``delta(0) = 0`` and
``delta`` non-increasing on ``l > 0`` force ``delta <= 0`` there), and it is refuted for the
paper's own example ``pi/2 tanh(l)`` at every ``l != 0``.

Derivatives of piecewise expressions are enclosed by the sets of their one-sided values
(:mod:`.interval`), so ``delta' >= 0`` certified on a cover of the domain, with continuity,
proves that ``delta`` is non-decreasing.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import sympy
from flint import arb

from friwalk_verify.certify.interval.branch_and_bound import (
    abs_max,
    maximise,
)
from friwalk_verify.certify.interval.counterexample import CONFIRMATION, evaluate_at, undefined_at
from friwalk_verify.certify.interval.enclosure import (
    Interval,
    RealFunction,
    Unsupported,
    box,
    compile_enclosure,
)
from friwalk_verify.certify.interval.sides import Side, sides_of
from friwalk_verify.certify.theorem.claims import strict_sign_claim, weak_sign_claim
from friwalk_verify.outcomes import Outcome, Status

__all__ = ["HYPOTHESES", "PRINTED_HYPOTHESES", "check_hypotheses"]

HYPOTHESES = ("continuous", "bounded", "monotone", "sign")
PRINTED_HYPOTHESES = ("continuous", "bounded", "printed_monotone", "sign")

METHOD = "interval arithmetic (python-flint arb), branch and bound"
_JUMPS = (sympy.sign, sympy.Heaviside, sympy.DiracDelta)


def _inconclusive(detail: str, method: str = METHOD) -> Outcome:
    return Outcome(status=Status.INCONCLUSIVE, method=method, detail=detail)


def _jump_values(node: Any) -> tuple[Any, ...]:
    if isinstance(node, sympy.sign):
        return (-1, 0, 1)
    at_zero = node.args[1] if len(node.args) > 1 else sympy.Rational(1, 2)
    return (0, at_zero, 1)


def _jump_refutation(expr: Any, l: Any, node: Any, a: float, b: float) -> dict | None:
    """A certified jump of ``expr`` in ``[a, b]`` where the argument of ``node`` changes sign.

    With the argument ``g`` of one jump node of definite, opposite signs at ``a`` and ``b``,
    ``delta`` takes on ``[a, b]`` only values of the three branches ``F_s`` (``node = s``).  A
    continuous ``delta`` would map ``[a, b]`` onto an interval from ``F_{s(a)}`` to
    ``F_{s(b)}``; if the gap between them is not covered by the middle branch, it jumps.
    """
    g = compile_enclosure(node.args[0], l)
    ga, gb = g(arb(a)), g(arb(b))
    if not (ga.is_finite() and gb.is_finite()) or not ((ga < 0 and gb > 0) or (ga > 0 and gb < 0)):
        return None
    low, mid, high = _jump_values(node)
    X = box(a, b)
    branches = []
    for s in (low, mid, high):
        value = compile_enclosure(expr.subs(node, s), l)(X)
        if not value.is_finite():
            return None
        branches.append(value)
    left, middle, right = branches if ga < 0 else branches[::-1]
    if left.overlaps(right):
        return None
    low_side, high_side = (left, right) if left.hi < right.lo else (right, left)
    if middle.contains(Interval(low_side.hi, high_side.lo)):
        return None
    # Second route: delta at both ends, evaluated independently, lies on either side of the gap.
    at_a, at_b = evaluate_at(expr, l, a), evaluate_at(expr, l, b)
    gap = float(high_side.lo - low_side.hi)
    if at_a.value is None or at_b.value is None or abs(at_b.value - at_a.value) < 0.5 * gap:
        return None
    x = 0.5 * (a + b)
    return {
        "l": x,
        "left_limit": float(left.mid()),
        "right_limit": float(right.mid()),
        "jump_within": [a, b],
        "confirmed": f"delta = {at_a.text} and {at_b.text} at the ends ({CONFIRMATION})",
    }


def _continuous_on(
    expr: Any,
    l: Any,
    lo: float,
    hi: float,
    *,
    to_l: Callable[[float], float] = float,
    max_boxes: int = 20_000,
) -> Outcome:
    """Continuity on ``[lo, hi]``: every subexpression defined, every jump node switched off.

    "Defined" is read off a finite enclosure of *every* subexpression, not of the whole: an
    enclosure holds where the function is defined, and a pole can vanish from the whole one
    (``Min(2, 1/(l - 1))`` on ``[1, 3]`` encloses to ``[0.5, 2]``, yet ``1/(l - 1)`` encloses
    to ``[0.5, +inf]`` and is undefined at 1).

    ``to_l`` maps the variable of ``expr`` to ``l`` in the reported counterexamples.
    """
    try:
        parts = {n for n in sympy.preorder_traversal(expr) if not n.is_Atom and n.has(l)}
        enclosures = [compile_enclosure(n, l) for n in sorted(parts, key=sympy.default_sort_key)]
        whole = compile_enclosure(expr, l)
        jumps = [n for n in sympy.preorder_traversal(expr) if isinstance(n, _JUMPS)]
        jump_args = [compile_enclosure(n.args[0], l) for n in jumps]
    except Unsupported as exc:
        return _inconclusive(str(exc))

    def every_part_finite(X: Interval) -> bool:
        return all(f(X).is_finite() for f in enclosures)

    stack = [(lo, hi)]
    boxes = 0
    while stack:
        a, b = stack.pop()
        boxes += 1
        if boxes > max_boxes:
            return _inconclusive(f"box budget of {max_boxes} exhausted")
        X = box(a, b)
        value = whole(X)
        switching = [
            n
            for n, g in zip(jumps, jump_args, strict=True)
            if not (g(X).is_finite() and (g(X) > 0 or g(X) < 0))
        ]
        if value.is_finite() and not switching and every_part_finite(X):
            continue
        mid = 0.5 * (a + b)
        if b - a > 1e-9 and a < mid < b:
            stack.extend([(mid, b), (a, mid)])
            continue
        for node in switching:
            w = b - a
            jump = _jump_refutation(expr, l, node, a, b) or _jump_refutation(
                expr, l, node, a - w, b + w
            )
            if jump is not None:
                jump = {
                    **jump,
                    "l": to_l(jump["l"]),
                    "jump_within": sorted(to_l(v) for v in jump["jump_within"]),
                }
                if to_l(1.0) < 0:  # on the side l < 0 the limits swap
                    jump["left_limit"], jump["right_limit"] = (
                        jump["right_limit"],
                        jump["left_limit"],
                    )
                return Outcome(
                    status=Status.REFUTED,
                    method=METHOD + " (disjoint one-sided branches)",
                    counterexample=jump,
                    detail=f"delta jumps where {sympy.sstr(node)} switches, near l = "
                    f"{to_l(mid):.9g}",
                )
        for x in (mid, a, b):  # a point where delta is undefined refutes continuity
            if x == 0.0:
                continue  # on a side, t = 0 is the one-sided limit; l = 0 is checked apart
            at = evaluate_at(expr, l, x)
            if at.defined is False:
                return Outcome(
                    status=Status.REFUTED,
                    method="symbolic (sympy) evaluation",
                    counterexample={"l": to_l(x), "value": at.text},
                    detail=f"delta is not defined (as a real number) at l = {to_l(x):.17g}",
                )
        what = (
            f"{sympy.sstr(switching[0])} switches" if switching else "the enclosure is not finite"
        )
        return _inconclusive(f"near l = {to_l(mid):.9g} {what}; continuity there is not decided")
    return Outcome(
        status=Status.PROVED,
        method=METHOD,
        detail=f"every subexpression is defined with a finite enclosure on a cover of "
        f"[{lo:g}, {hi:g}] by {boxes} boxes, no sign/Heaviside switches on it, and every admitted "
        "function is continuous on its domain",
    )


def _limit_differs(expr: Any, l: Any, sign: int, at_zero: Any) -> bool:
    """Second route for a jump at 0: the exact one-sided limit (``sympy.limit``) differs from
    ``delta(0)``."""
    try:
        limit = sympy.limit(expr, l, 0, "+" if sign > 0 else "-")
        gap = evaluate_at(limit - at_zero, l, 0.0)
    except (NotImplementedError, ValueError, TypeError):  # pragma: no cover - sympy gave up
        return False
    return gap.sign in (-1, 1)


def _origin_junction(expr: Any, l: Any, sides: list[Side]) -> Outcome | None:
    """``delta(0)`` equals both one-sided limits (``None``), or a refutation / why not."""
    at_zero = expr.subs(l, 0)
    if at_zero.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo) or at_zero.is_real is False:
        return Outcome(
            status=Status.REFUTED,
            method="symbolic (sympy) evaluation",
            counterexample={"l": 0.0, "value": sympy.sstr(at_zero)},
            detail="delta is not defined (as a real number) at l = 0",
        )
    value = compile_enclosure(expr, l)(0.0)
    limits = {
        side.sign: compile_enclosure(side.expression(expr, l), side.t)(0.0)
        for side in sides
        if side.touches_origin
    }
    for sign, limit in limits.items():
        if value.is_finite() and limit.is_finite() and not value.overlaps(limit):
            if not _limit_differs(expr, l, sign, at_zero):
                return _inconclusive(
                    "intervals give a jump at l = 0 that the exact one-sided limit (sympy) does "
                    "not confirm; please report this"
                )
            left, right = limits.get(-1, value), limits.get(1, value)
            return Outcome(
                status=Status.REFUTED,
                method=METHOD + " (one-sided limits at the origin)",
                counterexample={
                    "l": 0.0,
                    "left_limit": float(left.mid()),
                    "right_limit": float(right.mid()),
                    "value": float(value.mid()),
                },
                detail="delta jumps at l = 0: a one-sided limit differs from delta(0)",
            )
    for sign, limit in limits.items():
        exact = value.is_finite() and value.lo == value.hi
        same = exact and limit.is_finite() and limit.lo == limit.hi and limit.lo == value.lo
        if not same:
            side = next(s for s in sides if s.sign == sign)
            gap = sympy.simplify(at_zero - side.expression(expr, l).subs(side.t, 0))
            if gap != 0:
                return _inconclusive(
                    "could not show that delta(0) equals its one-sided limit "
                    f"({'right' if sign > 0 else 'left'})"
                )
    return None


def check_continuous(expr: Any, l: Any, lo: float, hi: float) -> Outcome:
    """Continuity on ``[lo, hi]``: each side of the origin, and the junction at ``l = 0``.

    On each side the side expression (:mod:`.sides`) has a finite enclosure on a cover and no
    jump node switches; at the origin ``delta(0)`` equals both one-sided limits.
    """
    sides = sides_of(lo, hi)
    if lo <= 0.0 <= hi and undefined_at(expr, l, 0.0):  # first: it settles the question
        return Outcome(
            status=Status.REFUTED,
            method="symbolic (sympy) evaluation",
            counterexample={"l": 0.0, "value": evaluate_at(expr, l, 0.0).text},
            detail="delta is not defined (as a real number) at l = 0",
        )
    boxes = []
    for side in sides:
        g = side.regular_expression(expr, l)
        part = _continuous_on(g, side.t, side.t_lo, side.t_hi, to_l=side.to_l)
        if part.status is not Status.PROVED:
            return part
        boxes.append(part.detail.split(" by ")[1].split(" boxes")[0])
    if lo <= 0.0 <= hi:
        junction = _origin_junction(expr, l, sides)
        if junction is not None:
            return junction
    return Outcome(
        status=Status.PROVED,
        method=METHOD,
        scope=f"{l} in [{lo:g}, {hi:g}]",
        detail=f"on each side of the origin every subexpression has a finite enclosure on a "
        f"cover of the side ({' + '.join(boxes)} boxes) with no sign/Heaviside switch, every "
        "admitted function is continuous on its domain"
        + (", and delta(0) equals both one-sided limits" if lo <= 0.0 <= hi else ""),
    )


def _reaches_pi(expr: Any, l: Any, x: float) -> bool:
    """Second route: ``|delta(x)| >= pi``, evaluated independently."""
    return any(evaluate_at(s * expr - sympy.pi, l, x).sign in (0, 1) for s in (1, -1))


def check_bounded(expr: Any, l: Any, lo: float, hi: float) -> Outcome:
    """``|delta| < pi`` on ``[lo, hi]`` (side by side, and at ``l = 0``)."""
    upper, lower, arg = -math.inf, -math.inf, 0.0
    for side in sides_of(lo, hi):
        fn = RealFunction.build(side.regular_expression(expr, l), side.t)
        best = maximise(abs_max([fn]), side.t_lo, side.t_hi, tol=1e-9, open_lo=side.touches_origin)
        upper = max(upper, best.upper)
        if best.lower > lower:
            lower, arg = best.lower, side.to_l(best.argmax)
    if lo <= 0.0 <= hi:
        at_zero = abs_max([RealFunction.build(expr, l, mean_value=False)])(0.0, 0.0, 53)
        upper = max(upper, at_zero[1])
    if upper < math.pi:  # math.pi < pi, so this is a strict certificate
        return Outcome(
            status=Status.PROVED,
            method=METHOD,
            margin=math.pi - upper,
            detail=f"max |delta| <= {upper:.9g} < pi on {l} in [{lo:g}, {hi:g}]",
            scope=f"{l} in [{lo:g}, {hi:g}]",
        )
    if lower >= math.nextafter(math.pi, math.inf) and _reaches_pi(expr, l, arg):
        return Outcome(
            status=Status.REFUTED,
            method=METHOD,
            margin=math.pi - lower,
            counterexample={"l": arg, "abs_delta": lower},
            detail=f"|delta({arg:.9g})| >= {lower:.9g} >= pi",
        )
    # The maximum is within the tolerance of pi: prove delta - pi < 0 and -delta - pi < 0
    # directly, where sign certificates raise the precision as needed.
    parts = [
        strict_sign_claim(sgn * expr - sympy.pi, l, lo, hi, target=lambda s: -1, what=what)
        for sgn, what in ((1, "delta < pi"), (-1, "delta > -pi"))
    ]
    for part in parts:
        if part.status is Status.REFUTED:
            assert part.counterexample is not None
            return Outcome(
                status=Status.REFUTED,
                method=part.method,
                counterexample=part.counterexample,
                detail=f"|delta| >= pi: {part.detail}",
            )
    if all(p.status is Status.PROVED for p in parts):
        return Outcome(
            status=Status.PROVED,
            method=parts[0].method,
            detail=f"max |delta| is within 1e-9 of pi (bound {upper:.12g}); "
            + "; ".join(p.detail for p in parts),
            scope=parts[0].scope,
        )
    return _inconclusive(f"max |delta| is within the tolerance of pi (bound {upper:.12g})")


def check_hypotheses(expr: Any, domain: tuple[float, float]) -> dict[str, Outcome]:
    """All hypotheses of both readings: ``continuous``, ``bounded``, ``monotone``,
    ``printed_monotone`` and ``sign``."""
    from friwalk_verify.model.symbols import l_symbol

    l = l_symbol()
    lo, hi = domain
    out: dict[str, Outcome] = {"continuous": check_continuous(expr, l, lo, hi)}
    try:
        out["bounded"] = check_bounded(expr, l, lo, hi)
    except Unsupported as exc:
        out["bounded"] = _inconclusive(str(exc))
    slope = sympy.diff(expr, l)
    out["monotone"] = weak_sign_claim(
        slope, l, lo, hi, target=lambda s: 1, what="delta' >= 0", value_name="slope"
    )
    out["printed_monotone"] = weak_sign_claim(
        slope, l, lo, hi, target=lambda s: -s, what="-sign(l) delta' >= 0", value_name="slope"
    )
    out["sign"] = strict_sign_claim(
        expr, l, lo, hi, target=lambda s: s, what="l delta(l) > 0", value_name="delta"
    )
    return out
