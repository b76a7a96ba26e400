r"""Lyapunov certificates: :math:`\dot V < 0` away from the origin, proved by intervals.

With :math:`V = (\tilde l^2 + \tilde\theta^2)/2` (paper, ``eq: Lyapunov function``) the proof of
``th:StabProof`` needs :math:`\dot V < 0`

* on the approach manifold :math:`\tilde\theta = -\delta(\tilde l)`:
  :math:`\dot V = -\sin\delta\,(\tilde l + \delta\delta')` for every :math:`\tilde l \ne 0` in
  the domain (:func:`~friwalk_verify.derivations.lyapunov.manifold_lyapunov_derivative`);
* on the Controlled branches :math:`\sigma_R = 0`, :math:`\tilde\theta \in (0, \pi)`, and
  :math:`\sigma_L = 0`, :math:`\tilde\theta \in (-\pi, 0)`
  (:func:`~friwalk_verify.derivations.lyapunov.controlled_branch_lyapunov_derivatives`).

:func:`certify_negative` proves ``g < 0`` on an interval minus the origin: next to the origin by
the leading Taylor term with a certified Lagrange remainder (:mod:`.origin`), elsewhere by
branch and bound on interval enclosures (:mod:`.branch_and_bound`).
"""

from __future__ import annotations

import math
from typing import Any

from friwalk_verify.certify.branch_and_bound import certify_sign, signed
from friwalk_verify.certify.interval import RealFunction, Unsupported
from friwalk_verify.certify.origin import sign_near_origin
from friwalk_verify.outcomes import Outcome, Status

__all__ = ["certify_negative", "lyapunov_outcomes"]

METHOD = (
    "interval arithmetic (python-flint arb), branch and bound; Taylor expansion with "
    "certified Lagrange remainder at the origin"
)


def certify_negative(expr: Any, var: Any, lo: float, hi: float, *, what: str) -> Outcome:
    """Prove ``expr < 0`` for every ``var`` in ``[lo, hi]`` other than 0, or refute it."""
    try:
        fn = RealFunction.build(expr, var)
    except Unsupported as exc:
        return Outcome(status=Status.INCONCLUSIVE, method=METHOD, detail=f"{what}: {exc}")
    pieces: list[tuple[float, float]] = []
    notes: list[str] = []
    if lo < 0.0 < hi or lo == 0.0 or hi == 0.0:
        for side in (-1, 1):
            if (side < 0 and lo >= 0.0) or (side > 0 and hi <= 0.0):
                continue
            extent = -lo if side < 0 else hi
            near = sign_near_origin(expr, var, side=side, r_max=min(0.5, extent))
            if not near.decided:
                return Outcome(
                    status=Status.INCONCLUSIVE,
                    method=METHOD,
                    detail=f"{what}: near the origin ({'-' if side < 0 else '+'} side) "
                    f"{near.detail}",
                )
            if near.sign > 0:
                x = near.radius * side
                value = fn.point(x)
                return Outcome(
                    status=Status.REFUTED,
                    method=METHOD,
                    counterexample={"point": x, "value": float(value.mid())},
                    detail=f"{what}: positive next to the origin ({near.detail})",
                )
            notes.append(
                f"{'-' if side < 0 else '+'} side: radius {near.radius:g}, order {near.order}"
            )
            r = near.radius
            if side < 0 and lo < -r:
                pieces.append((lo, -r))
            if side > 0 and hi > r:
                pieces.append((r, hi))
    else:
        pieces.append((lo, hi))
    bound = -math.inf
    boxes = 0
    for a, b in pieces:
        cert = certify_sign(signed(fn), a, b, strict=True)
        boxes += cert.boxes
        if cert.status == "refuted":
            return Outcome(
                status=Status.REFUTED,
                method=METHOD,
                counterexample={"point": cert.counterexample, "value": cert.value[0]},  # type: ignore[index]
                detail=f"{what}: not negative at the counterexample",
            )
        if cert.status == "inconclusive":
            where = ", ".join(f"[{u:.6g}, {v:.6g}]" for u, v in cert.undecided[:3])
            return Outcome(
                status=Status.INCONCLUSIVE,
                method=METHOD,
                detail=f"{what}: undecided boxes {where}",
            )
        bound = max(bound, cert.bound)
    origin = ("; origin ball: " + "; ".join(notes)) if notes else ""
    return Outcome(
        status=Status.PROVED,
        method=METHOD,
        margin=-bound if math.isfinite(bound) else None,
        detail=f"{what}: certified on [{lo:g}, {hi:g}] minus the origin with {boxes} boxes"
        f"{origin}; margin is -(largest certified upper bound outside the origin ball)",
    )


def lyapunov_outcomes(delta_expr: Any, domain: tuple[float, float]) -> dict[str, Outcome]:
    """The three Lyapunov obligations: ``manifold``, ``sigma_R`` and ``sigma_L``."""
    from friwalk_verify.approach_function import l_symbol
    from friwalk_verify.derivations.lyapunov import (
        CONTROLLED_BRANCHES,
        controlled_branch_lyapunov_derivatives,
        manifold_lyapunov_derivative,
    )
    from friwalk_verify.derivations.symbols import theta_symbol
    from friwalk_verify.expression import parse_expression

    l = l_symbol()
    out = {
        "manifold": certify_negative(
            manifold_lyapunov_derivative(delta_expr),
            l,
            domain[0],
            domain[1],
            what="dV/dtau = -sin(delta)(l + delta delta') on theta = -delta(l)",
        )
    }
    theta = theta_symbol()
    branches = controlled_branch_lyapunov_derivatives()
    for name, (_, _, (a_text, b_text)) in CONTROLLED_BRANCHES.items():
        a = float(parse_expression(a_text))  # the allow-list parser: no eval, even here
        b = float(parse_expression(b_text))
        # Cover the closed interval, widened by one ulp so that it contains (a, b) exactly.
        a = math.nextafter(a, -math.inf) if a != 0.0 else 0.0
        b = math.nextafter(b, math.inf) if b != 0.0 else 0.0
        out[name] = certify_negative(
            branches[name], theta, a, b, what=f"dV/dtau on the Controlled branch {name}"
        )
    return out
