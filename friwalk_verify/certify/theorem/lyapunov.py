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
from collections.abc import Mapping
from typing import Any

from friwalk_verify.certify.theorem.claims import scope_text, strict_sign_claim
from friwalk_verify.outcomes import Outcome, Status

__all__ = ["certify_negative", "implied_by_hypotheses", "lyapunov_outcomes"]

METHOD = (
    "interval arithmetic (python-flint arb), branch and bound; Taylor expansion with "
    "certified Lagrange remainder at the origin"
)


def certify_negative(expr: Any, var: Any, lo: float, hi: float, *, what: str) -> Outcome:
    """Prove ``expr < 0`` for every ``var`` in ``[lo, hi]`` other than 0, or refute it."""
    out = strict_sign_claim(expr, var, lo, hi, target=lambda s: -1, what=what, value_name="value")
    if out.counterexample is not None:  # report the variable's own name
        cx = dict(out.counterexample)
        cx["point"] = cx.pop("l")
        return Outcome(
            status=out.status,
            method=out.method,
            margin=out.margin,
            counterexample=cx,
            detail=out.detail,
            scope=out.scope,
        )
    return out


def implied_by_hypotheses(hypotheses: Mapping[str, Outcome]) -> Outcome | None:
    """``dV/dtau < 0`` on the manifold from the proved hypotheses, or ``None``.

    For ``l > 0``: ``sign`` and ``bounded`` give ``0 < delta < pi``, so ``sin(delta) > 0``;
    ``monotone`` gives ``delta delta' >= 0``, so ``l + delta delta' > 0``; hence
    ``-sin(delta)(l + delta delta') < 0``.  For ``l < 0`` every sign flips.  (Where ``delta'``
    is one-sided, the argument holds for each one-sided value.)
    """
    needed = ("sign", "bounded", "monotone")
    if not all(hypotheses[name].status is Status.PROVED for name in needed):
        return None
    return Outcome(
        status=Status.PROVED,
        method="implied by the proved hypotheses sign + bounded + monotone",
        detail="for l > 0: 0 < delta < pi gives sin(delta) > 0 and delta' >= 0 gives "
        "l + delta delta' > 0, so -sin(delta)(l + delta delta') < 0; for l < 0 all signs flip",
    )


def lyapunov_outcomes(
    delta_expr: Any,
    domain: tuple[float, float],
    hypotheses: Mapping[str, Outcome] | None = None,
) -> dict[str, Outcome]:
    """The three Lyapunov obligations: ``manifold``, ``sigma_R`` and ``sigma_L``.

    When the direct certificate on the manifold is inconclusive (an unbounded ``delta'`` at
    the origin, say) and ``hypotheses`` are given, :func:`implied_by_hypotheses` is tried.
    """
    from friwalk_verify.derivations.lyapunov import (
        CONTROLLED_BRANCHES,
        controlled_branch_lyapunov_derivatives,
        manifold_lyapunov_derivative,
    )
    from friwalk_verify.model.expression import parse_expression
    from friwalk_verify.model.symbols import l_symbol, theta_symbol

    l = l_symbol()
    direct = certify_negative(
        manifold_lyapunov_derivative(delta_expr),
        l,
        domain[0],
        domain[1],
        what="dV/dtau = -sin(delta)(l + delta delta') on theta = -delta(l)",
    )
    if direct.status is Status.INCONCLUSIVE and hypotheses is not None:
        implied = implied_by_hypotheses(hypotheses)
        if implied is not None:
            direct = Outcome(
                status=implied.status,
                method=implied.method,
                detail=f"{implied.detail} (the direct interval certificate was inconclusive: "
                f"{direct.detail})",
                scope=scope_text(l, domain[0], domain[1]),
            )
    if direct.status is Status.REFUTED and hypotheses is not None:
        if implied_by_hypotheses(hypotheses) is not None:  # two routes disagree: a bug somewhere
            direct = Outcome(
                status=Status.INCONCLUSIVE,
                method=direct.method,
                detail="internal disagreement: the hypotheses sign, bounded and monotone are "
                f"proved, which implies dV/dtau < 0, yet the interval route refutes it "
                f"({direct.detail}); please report this",
            )
    out = {"manifold": direct}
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
