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
from typing import Any

import sympy
from flint import arb

from friwalk_verify.certify.branch_and_bound import (
    abs_max,
    certify_sign,
    maximise,
    signed,
)
from friwalk_verify.certify.interval import (
    Interval,
    RealFunction,
    Unsupported,
    box,
    compile_enclosure,
)
from friwalk_verify.certify.origin import sign_near_origin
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
    x = 0.5 * (a + b)
    return {
        "l": x,
        "left_limit": float(left.mid()),
        "right_limit": float(right.mid()),
        "jump_within": [a, b],
    }


def check_continuous(
    expr: Any, l: Any, lo: float, hi: float, *, max_boxes: int = 20_000
) -> Outcome:
    """Continuity on ``[lo, hi]``: every subexpression defined, every jump node switched off."""
    try:
        whole = compile_enclosure(expr, l)
        jumps = [n for n in sympy.preorder_traversal(expr) if isinstance(n, _JUMPS)]
        jump_args = [compile_enclosure(n.args[0], l) for n in jumps]
    except Unsupported as exc:
        return _inconclusive(str(exc))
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
        if value.is_finite() and not switching:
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
                return Outcome(
                    status=Status.REFUTED,
                    method=METHOD + " (disjoint one-sided branches)",
                    counterexample=jump,
                    detail=f"delta jumps where {sympy.sstr(node)} switches, near l = {mid:.9g}",
                )
        exact = sympy.Rational(*mid.as_integer_ratio())
        at = expr.subs(l, exact)
        if at.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo) or at.is_real is False:
            return Outcome(
                status=Status.REFUTED,
                method="symbolic (sympy) evaluation",
                counterexample={"l": mid, "value": sympy.sstr(at)},
                detail=f"delta is not defined (as a real number) at l = {mid:.17g}",
            )
        what = (
            f"{sympy.sstr(switching[0])} switches" if switching else "the enclosure is not finite"
        )
        return _inconclusive(f"near l = {mid:.9g} {what}; continuity there is not decided")
    return Outcome(
        status=Status.PROVED,
        method=METHOD,
        detail=f"every subexpression is defined with a finite enclosure on a cover of "
        f"[{lo:g}, {hi:g}] by {boxes} boxes, no sign/Heaviside switches on it, and every admitted "
        "function is continuous on its domain",
    )


def check_bounded(fn: RealFunction, lo: float, hi: float) -> Outcome:
    """``|delta| < pi`` on ``[lo, hi]``."""
    best = maximise(abs_max([fn]), lo, hi, tol=1e-9)
    if best.upper < math.pi:  # math.pi < pi, so this is a strict certificate
        return Outcome(
            status=Status.PROVED,
            method=METHOD,
            margin=math.pi - best.upper,
            detail=f"max |delta| <= {best.upper:.9g} < pi",
        )
    if best.lower >= math.nextafter(math.pi, math.inf):
        return Outcome(
            status=Status.REFUTED,
            method=METHOD,
            margin=math.pi - best.lower,
            counterexample={"l": best.argmax, "abs_delta": best.lower},
            detail=f"|delta({best.argmax:.9g})| >= {best.lower:.9g} >= pi",
        )
    return _inconclusive(f"max |delta| is within the tolerance of pi ({best.upper:.12g})")


def _sign_claim(
    fn: RealFunction, lo: float, hi: float, scale: int, strict: bool, name: str, label: str
) -> Outcome:
    """Prove ``scale * f <= 0`` (or ``< 0``) on ``[lo, hi]``."""
    cert = certify_sign(signed(fn, scale), lo, hi, strict=strict)
    if cert.status == "proved":
        return Outcome(
            status=Status.PROVED,
            method=METHOD,
            margin=-cert.bound,
            detail=f"{label} certified on [{lo:g}, {hi:g}] with {cert.boxes} boxes",
        )
    if cert.status == "refuted":
        x = cert.counterexample
        value = fn.point(x)  # type: ignore[arg-type]
        return Outcome(
            status=Status.REFUTED,
            method=METHOD,
            counterexample={"l": x, name: float(value.mid())},
            detail=f"{label} fails at l = {x:.9g} ({name} = {float(value.mid()):.9g})",
        )
    where = ", ".join(f"[{a:.6g}, {b:.6g}]" for a, b in cert.undecided[:3])
    return _inconclusive(f"{label}: undecided near {where}")


def check_monotone(slope: RealFunction | None, lo: float, hi: float, printed: bool) -> Outcome:
    """``delta' >= 0`` (corrected) or ``-sign(l) delta' >= 0`` (printed), on ``[lo, hi]``."""
    if slope is None:
        return _inconclusive("the derivative of delta could not be enclosed")
    if not printed:
        return _sign_claim(slope, lo, hi, -1, False, "slope", "delta' >= 0")
    parts = []
    if hi > 0:
        parts.append(
            _sign_claim(slope, max(lo, 0.0), hi, +1, False, "slope", "delta' <= 0 (l > 0)")
        )
    if lo < 0:
        parts.append(
            _sign_claim(slope, lo, min(hi, 0.0), -1, False, "slope", "delta' >= 0 (l < 0)")
        )
    for outcome in parts:
        if outcome.status is Status.REFUTED:
            assert outcome.counterexample is not None
            if outcome.counterexample["l"] == 0.0:  # the claim says nothing at l = 0
                return _inconclusive("the only violation found is at l = 0")
            return outcome
    for outcome in parts:
        if outcome.status is not Status.PROVED:
            return outcome
    return Outcome(
        status=Status.PROVED,
        method=METHOD,
        detail="; ".join(p.detail for p in parts),
        margin=min((p.margin for p in parts if p.margin is not None), default=None),
    )


def check_sign(expr: Any, fn: RealFunction, l: Any, lo: float, hi: float) -> Outcome:
    """``l delta(l) > 0`` for ``l != 0`` in ``[lo, hi]``; at the origin by Taylor's theorem."""
    parts: list[Outcome] = []
    for side in (-1, 1):
        a, b = (lo, min(hi, 0.0)) if side < 0 else (max(lo, 0.0), hi)
        if a >= b:
            continue
        touches_origin = (side < 0 and b == 0.0) or (side > 0 and a == 0.0)
        if touches_origin:
            near = sign_near_origin(expr, l, side=side, r_max=min(0.5, b - a))
            if near.decided and near.sign != side:
                x = side * near.radius
                return Outcome(
                    status=Status.REFUTED,
                    method=METHOD + "; Taylor expansion at the origin",
                    counterexample={"l": x, "delta": float(fn.point(x).mid())},
                    detail=f"l*delta(l) <= 0 next to the origin ({near.detail})",
                )
            if not near.decided:
                for eps in (1e-3, 1e-6, 1e-9):  # look for a plain counterexample first
                    value = fn.point(side * eps)
                    if value.is_finite() and (value * side <= 0):
                        return Outcome(
                            status=Status.REFUTED,
                            method=METHOD,
                            counterexample={"l": side * eps, "delta": float(value.mid())},
                            detail=f"l*delta(l) <= 0 at l = {side * eps:g}",
                        )
                return _inconclusive(f"near the origin: {near.detail}")
            a, b = (a, -near.radius) if side < 0 else (near.radius, b)
            if a >= b:
                parts.append(Outcome(status=Status.PROVED, method=METHOD, detail=near.detail))
                continue
        label = "delta < 0 (l < 0)" if side < 0 else "delta > 0 (l > 0)"
        part = _sign_claim(fn, a, b, -side, True, "delta", label)
        if part.status is Status.REFUTED:
            return part
        parts.append(part)
    for part in parts:
        if part.status is not Status.PROVED:
            return part
    return Outcome(
        status=Status.PROVED,
        method=METHOD + "; Taylor expansion at the origin",
        detail="; ".join(p.detail for p in parts),
    )


def check_hypotheses(expr: Any, domain: tuple[float, float]) -> dict[str, Outcome]:
    """All hypotheses of both readings: ``continuous``, ``bounded``, ``monotone``,
    ``printed_monotone`` and ``sign``."""
    from friwalk_verify.approach_function import l_symbol

    l = l_symbol()
    lo, hi = domain
    out: dict[str, Outcome] = {"continuous": check_continuous(expr, l, lo, hi)}
    try:
        fn = RealFunction.build(expr, l)
    except Unsupported as exc:
        none = _inconclusive(str(exc))
        return {name: out.get(name, none) for name in HYPOTHESES + ("printed_monotone",)}
    try:
        slope: RealFunction | None = RealFunction.build(sympy.diff(expr, l), l)
    except Unsupported:
        slope = None
    out["bounded"] = check_bounded(fn, lo, hi)
    out["monotone"] = check_monotone(slope, lo, hi, printed=False)
    out["printed_monotone"] = check_monotone(slope, lo, hi, printed=True)
    out["sign"] = check_sign(expr, fn, l, lo, hi)
    return out
