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

from friwalk_verify.certify.interval.branch_and_bound import certify_sign, signed
from friwalk_verify.certify.interval.counterexample import CONFIRMATION, evaluate_at, exact_number
from friwalk_verify.certify.interval.enclosure import RealFunction, Unsupported, working_precision
from friwalk_verify.certify.interval.origin import OriginSign, sign_near_origin
from friwalk_verify.certify.interval.sides import Side, sides_of
from friwalk_verify.outcomes import Outcome, Status

__all__ = ["strict_sign_claim", "weak_sign_claim", "scope_text", "METHOD", "ORIGIN_METHOD"]

METHOD = "interval arithmetic (python-flint arb), branch and bound"
ORIGIN_METHOD = METHOD + "; Taylor expansion with certified Lagrange remainder at the origin"
MAX_EXACT = 4  # undecided boxes tried by exact (sympy) evaluation
TAYLOR = "next to 0 by the Taylor argument of certify/interval/origin.py"
PRESCREEN_PRECISION = 2048  # bits of the arb pre-screen before sympy is called at a point


def scope_text(var: Any, lo: float, hi: float, *, origin: str = "") -> str:
    """The set a claim is proved on: ``"l in [lo, hi]"``, minus ``{0}`` when 0 is in it.

    ``origin`` says how the neighbourhood of 0 was handled (appended in parentheses).
    """
    text = f"{var} in [{lo:g}, {hi:g}]"
    if lo <= 0.0 <= hi:
        text += " \\ {0}" + (f" ({origin})" if origin else "")
    return text


def _side_name(side: Side) -> str:
    return "l > 0" if side.sign > 0 else "l < 0"


def _refuted_at(
    expr: Any,
    var: Any,
    x: float,
    want: int,
    value_name: str,
    detail: str,
    *,
    strict: bool,
    method: str = METHOD,
) -> Outcome:
    """The claim ``want * expr > 0`` (``>= 0`` if not ``strict``) refuted at ``var = x``, once
    the value there is confirmed independently (:mod:`.counterexample`); otherwise
    *inconclusive*, saying that intervals and the second route disagree."""
    value = evaluate_at(expr, var, x)
    wrong = value.sign is not None and (value.sign == -want or (strict and value.sign == 0))
    if wrong:
        return Outcome(
            status=Status.REFUTED,
            method=f"{method}; counterexample confirmed by {CONFIRMATION}",
            counterexample={"l": x, value_name: value.value, "confirmed": value.text},
            detail=f"{detail}; value {value.value:.12g} confirmed by sympy evalf",
        )
    return Outcome(
        status=Status.INCONCLUSIVE,
        method=method,
        detail=f"{detail} by intervals, but the independent evaluation at l = {x:.17g} gives "
        f"{value.text}, which does not confirm it; please report this",
    )


def _undecided_boxes(side: Side, boxes: tuple[tuple[float, float], ...]) -> str:
    """The first three boxes branch and bound left undecided, as intervals in ``l``."""
    return ", ".join(
        "[{:.6g}, {:.6g}]".format(*sorted(side.l_interval(u, v))) for u, v in boxes[:3]
    )


def _point_sign(fn: RealFunction, t: float) -> int | None:
    """The sign of ``fn(t)`` from its enclosure at rising precision (``None``: contains 0)."""
    prec = 53
    while prec <= PRESCREEN_PRECISION:
        with working_precision(prec):
            value = fn.point(t)
        if not value.defined:
            return None
        if value > 0 or value < 0:
            return 1 if value > 0 else -1
        if value.is_zero():
            return 0
        prec *= 2
    return None


def _exact_refutation(
    g: Any, fn: RealFunction, side: Side, boxes: tuple[tuple[float, float], ...], want: int
) -> tuple[float, str] | None:
    """Where intervals cannot decide (a value exactly 0, such as ``sin(pi)``), look at the
    undecided boxes' ends and middles; a value of the wrong sign or 0 refutes the strict claim.

    Each point is screened first by ``arb`` at rising precision (cheap; a certified sign there
    decides it), then by ``sympy.evalf`` (strict), and only then by ``sympy.simplify``, which
    is slow but can prove an exact zero.
    """
    for u, v in boxes[:MAX_EXACT]:
        for x in (u, v, 0.5 * (u + v)):
            if x == 0.0:
                continue  # the claim says nothing at the origin
            screened = _point_sign(fn, x)
            if screened == want:
                continue
            value = evaluate_at(g, side.t, x)
            if value.sign == want:
                continue
            if value.sign is not None:  # a certified wrong sign, or an exact zero
                return x, value.text
            if value.defined is False:
                continue
            exact = sympy.simplify(g.subs(side.t, exact_number(x)))
            if exact.is_number and exact.is_real and (exact == 0 or (want * exact).is_negative):
                return x, sympy.sstr(exact)
    return None


def _origin_ball(expr: Any, var: Any, side: Side, g: Any, fn: RealFunction, want: int, what: str,
                 value_name: str) -> OriginSign | Outcome:
    """The sign of a strict claim next to the origin on a side that touches it: the ball where
    the leading Taylor term has the wanted sign, or the claim refuted (a wrong sign next to the
    origin, or a plain counterexample), or *inconclusive*."""
    near = sign_near_origin(g, side.t, side=+1, r_max=min(0.5, side.t_hi))
    if near.decided and near.sign == want:
        return near
    if near.decided:
        x, method = near.radius, ORIGIN_METHOD
        detail = f"{what}: wrong sign next to the origin ({_side_name(side)}: {near.detail})"
    else:  # a plain counterexample, if there is one
        x = next((eps for eps in (1e-3, 1e-6, 1e-9)
                  if eps <= side.t_hi and fn.point(eps) * want <= 0), 0.0)
        if not x:
            return Outcome(
                status=Status.INCONCLUSIVE,
                method=ORIGIN_METHOD,
                detail=f"{what}: next to the origin ({_side_name(side)}) {near.detail}",
            )
        method, detail = METHOD, f"{what}: wrong sign at l = {side.to_l(x):g}"
    return _refuted_at(expr, var, side.to_l(x), want, value_name, detail, strict=True,
                       method=method)


def _sign_claim(expr: Any, var: Any, lo: float, hi: float, *, target: Callable[[int], int],
                what: str, value_name: str, strict: bool) -> Outcome:
    """:func:`strict_sign_claim` (``strict``) and :func:`weak_sign_claim`, side by side: one
    branch and bound per side (the strict claim first cuts off a ball at the origin)."""
    notes: list[str] = []
    margin = float("inf")
    used_origin = False
    for side in sides_of(lo, hi):
        want = target(side.sign)
        g = side.regular_expression(expr, var)
        try:
            fn = RealFunction.build(g, side.t)
        except Unsupported as exc:
            return Outcome(status=Status.INCONCLUSIVE, method=METHOD, detail=f"{what}: {exc}")
        a = side.t_lo
        if strict and side.touches_origin:
            used_origin = True
            near = _origin_ball(expr, var, side, g, fn, want, what, value_name)
            if isinstance(near, Outcome):
                return near
            notes.append(
                f"{_side_name(side)}: origin ball radius {near.radius:g}, order {near.order}"
            )
            a = near.radius
        if a >= side.t_hi:
            continue
        cert = certify_sign(signed(fn, -want), a, side.t_hi, strict=strict)
        if cert.status is Status.REFUTED:
            t = cert.counterexample
            assert t is not None
            if t == 0.0:  # a weak claim's side starts at 0; a strict one's at the ball's edge
                return Outcome(
                    status=Status.INCONCLUSIVE,
                    method=METHOD,
                    detail=f"{what}: the only violation found is the limit at l = 0",
                )
            wrong = "wrong sign at" if strict else "fails at"
            return _refuted_at(expr, var, side.to_l(t), want, value_name,
                               f"{what}: {wrong} l = {side.to_l(t):.9g}", strict=strict)
        if cert.status is Status.INCONCLUSIVE:
            exact = _exact_refutation(g, fn, side, cert.undecided, want) if strict else None
            if exact is not None:
                t, value = exact
                return Outcome(
                    status=Status.REFUTED,
                    method="symbolic (sympy) evaluation at an exact point",
                    counterexample={"l": side.to_l(t), value_name: value},
                    detail=f"{what}: fails at l = {side.to_l(t):.17g} (exact value {value})",
                )
            where = _undecided_boxes(side, cert.undecided)
            return Outcome(
                status=Status.INCONCLUSIVE,
                method=METHOD,
                detail=f"{what}: undecided {'boxes' if strict else 'near'} {where}",
            )
        margin = min(margin, -cert.bound)
        notes.append(f"{_side_name(side)}: {cert.boxes} boxes")
    scope = scope_text(var, lo, hi, origin=TAYLOR if used_origin else "")
    outside = "; margin = smallest certified |value| outside the origin ball" if strict else ""
    return Outcome(
        status=Status.PROVED,
        method=ORIGIN_METHOD if used_origin else METHOD,
        margin=margin + 0.0 if margin != float("inf") else None,
        detail=f"{what}: certified on {scope} ({'; '.join(notes)}){outside}",
        scope=scope,
    )


def strict_sign_claim(expr: Any, var: Any, lo: float, hi: float, *,
                      target: Callable[[int], int], what: str,
                      value_name: str = "value") -> Outcome:
    """Prove ``target(side) * expr > 0`` on ``[lo, hi]`` minus the origin, or refute it."""
    return _sign_claim(expr, var, lo, hi, target=target, what=what, value_name=value_name,
                       strict=True)


def weak_sign_claim(expr: Any, var: Any, lo: float, hi: float, *,
                    target: Callable[[int], int], what: str,
                    value_name: str = "value") -> Outcome:
    """Prove ``target(side) * expr >= 0`` on each closed side of ``[lo, hi]``, or refute it
    at a point ``!= 0``."""
    return _sign_claim(expr, var, lo, hi, target=target, what=what, value_name=value_name,
                       strict=False)
