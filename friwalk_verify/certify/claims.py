r"""Sign claims on a domain, side by side of the origin, returned as ``Outcome`` objects.

* :func:`strict_sign_claim` proves ``s(side) * g > 0`` for every ``x != 0`` in ``[lo, hi]``:
  next to the origin by the leading Taylor term (:mod:`.origin`), elsewhere by branch and bound
  (:mod:`.branch_and_bound`).  It serves ``dV/dtau < 0`` (``s = -1`` on both sides) and the sign
  hypothesis ``l delta(l) > 0`` (``s = side``).
* :func:`weak_sign_claim` proves ``s(side) * g >= 0`` on ``[lo, hi]`` minus the origin (closed
  sides; it serves the monotonicity hypotheses).

Each side is the expression with ``x = side * t``, ``t > 0`` (:mod:`.sides`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import sympy

from friwalk_verify.certify.branch_and_bound import certify_sign, signed
from friwalk_verify.certify.interval import RealFunction, Unsupported
from friwalk_verify.certify.origin import sign_near_origin
from friwalk_verify.certify.sides import Side, sides_of
from friwalk_verify.outcomes import Outcome, Status

__all__ = ["strict_sign_claim", "weak_sign_claim", "METHOD", "ORIGIN_METHOD"]

METHOD = "interval arithmetic (python-flint arb), branch and bound"
ORIGIN_METHOD = METHOD + "; Taylor expansion with certified Lagrange remainder at the origin"
MAX_EXACT = 4  # undecided boxes tried by exact (sympy) evaluation


def _side_name(side: Side) -> str:
    return "l > 0" if side.sign > 0 else "l < 0"


def _value(fn: RealFunction, t: float) -> float:
    return float(fn.point(t).mid())


def _refuted_at(fn: RealFunction, side: Side, t: float, value_name: str, detail: str) -> Outcome:
    """The claim refuted by interval arithmetic at ``l = side * t`` (a float counterexample)."""
    return Outcome(
        status=Status.REFUTED,
        method=METHOD,
        counterexample={"l": side.to_l(t), value_name: _value(fn, t)},
        detail=detail,
    )


def _undecided_boxes(side: Side, boxes: tuple[tuple[float, float], ...]) -> str:
    """The first three boxes branch and bound left undecided, as intervals in ``l``."""
    return ", ".join(
        "[{:.6g}, {:.6g}]".format(*sorted(side.l_interval(u, v))) for u, v in boxes[:3]
    )


def _exact_refutation(
    g: Any, side: Side, boxes: tuple[tuple[float, float], ...], want: int
) -> tuple[float, str] | None:
    """Where intervals cannot decide (a value exactly 0, such as ``sin(pi)``), evaluate ``g``
    exactly at the undecided boxes' ends and middles; a value of the wrong sign or 0 refutes
    the strict claim."""
    for u, v in boxes[:MAX_EXACT]:
        for x in (u, v, 0.5 * (u + v)):
            if x == 0.0:
                continue  # the claim says nothing at the origin
            value = sympy.simplify(g.subs(side.t, sympy.Rational(*x.as_integer_ratio())))
            if value.is_number and value.is_real and (value == 0 or (want * value).is_negative):
                return x, sympy.sstr(value)
    return None


def strict_sign_claim(
    expr: Any,
    var: Any,
    lo: float,
    hi: float,
    *,
    target: Callable[[int], int],
    what: str,
    value_name: str = "value",
) -> Outcome:
    """Prove ``target(side) * expr > 0`` on ``[lo, hi]`` minus the origin, or refute it."""
    notes: list[str] = []
    margin = float("inf")
    used_origin = False
    for side in sides_of(lo, hi):
        want = target(side.sign)
        g = side.expression(expr, var)
        try:
            fn = RealFunction.build(g, side.t)
        except Unsupported as exc:
            return Outcome(status=Status.INCONCLUSIVE, method=METHOD, detail=f"{what}: {exc}")
        a, b = side.t_lo, side.t_hi
        if side.touches_origin:
            used_origin = True
            near = sign_near_origin(g, side.t, side=+1, r_max=min(0.5, b))
            if near.decided and near.sign != want:
                return Outcome(
                    status=Status.REFUTED,
                    method=ORIGIN_METHOD,
                    counterexample={
                        "l": side.to_l(near.radius),
                        value_name: _value(fn, near.radius),
                    },
                    detail=f"{what}: wrong sign next to the origin ({_side_name(side)}: "
                    f"{near.detail})",
                )
            if not near.decided:
                for eps in (1e-3, 1e-6, 1e-9):  # a plain counterexample, if there is one
                    if eps <= b and fn.point(eps) * want <= 0:
                        return _refuted_at(
                            fn,
                            side,
                            eps,
                            value_name,
                            f"{what}: wrong sign at l = {side.to_l(eps):g}",
                        )
                return Outcome(
                    status=Status.INCONCLUSIVE,
                    method=ORIGIN_METHOD,
                    detail=f"{what}: next to the origin ({_side_name(side)}) {near.detail}",
                )
            notes.append(
                f"{_side_name(side)}: origin ball radius {near.radius:g}, order {near.order}"
            )
            a = near.radius
        if a >= b:
            continue
        cert = certify_sign(signed(fn, -want), a, b, strict=True)
        if cert.status == "refuted":
            t = cert.counterexample
            assert t is not None
            return _refuted_at(
                fn, side, t, value_name, f"{what}: wrong sign at l = {side.to_l(t):.9g}"
            )
        if cert.status == "inconclusive":
            exact = _exact_refutation(g, side, cert.undecided, want)
            if exact is not None:
                t, value = exact
                return Outcome(
                    status=Status.REFUTED,
                    method="symbolic (sympy) evaluation at an exact point",
                    counterexample={"l": side.to_l(t), value_name: value},
                    detail=f"{what}: fails at l = {side.to_l(t):.17g} (exact value {value})",
                )
            return Outcome(
                status=Status.INCONCLUSIVE,
                method=METHOD,
                detail=f"{what}: undecided boxes {_undecided_boxes(side, cert.undecided)}",
            )
        margin = min(margin, -cert.bound)
        notes.append(f"{_side_name(side)}: {cert.boxes} boxes")
    return Outcome(
        status=Status.PROVED,
        method=ORIGIN_METHOD if used_origin else METHOD,
        margin=margin if margin != float("inf") else None,
        detail=f"{what}: certified on [{lo:g}, {hi:g}] minus the origin ({'; '.join(notes)}); "
        "margin = smallest certified |value| outside the origin ball",
    )


def weak_sign_claim(
    expr: Any,
    var: Any,
    lo: float,
    hi: float,
    *,
    target: Callable[[int], int],
    what: str,
    value_name: str = "value",
) -> Outcome:
    """Prove ``target(side) * expr >= 0`` on each closed side of ``[lo, hi]``, or refute it
    at a point ``!= 0``."""
    margin = float("inf")
    notes = []
    for side in sides_of(lo, hi):
        want = target(side.sign)
        g = side.expression(expr, var)
        try:
            fn = RealFunction.build(g, side.t)
        except Unsupported as exc:
            return Outcome(status=Status.INCONCLUSIVE, method=METHOD, detail=f"{what}: {exc}")
        cert = certify_sign(signed(fn, -want), side.t_lo, side.t_hi, strict=False)
        if cert.status == "refuted":
            t = cert.counterexample
            assert t is not None
            if t == 0.0:
                return Outcome(
                    status=Status.INCONCLUSIVE,
                    method=METHOD,
                    detail=f"{what}: the only violation found is the limit at l = 0",
                )
            return _refuted_at(fn, side, t, value_name, f"{what}: fails at l = {side.to_l(t):.9g}")
        if cert.status == "inconclusive":
            where = _undecided_boxes(side, cert.undecided)
            return Outcome(
                status=Status.INCONCLUSIVE, method=METHOD, detail=f"{what}: undecided near {where}"
            )
        margin = min(margin, -cert.bound)
        notes.append(f"{_side_name(side)}: {cert.boxes} boxes")
    return Outcome(
        status=Status.PROVED,
        method=METHOD,
        margin=margin if margin != float("inf") else None,
        detail=f"{what}: certified on [{lo:g}, {hi:g}] ({'; '.join(notes)})",
    )
