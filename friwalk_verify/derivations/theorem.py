r"""Obligation ``g-theorem-1``: Theorem 1 (``th:StabProof``) as printed, and as corrected.

Printed hypotheses on :math:`\delta(\tilde l)`, for all :math:`\tilde l \neq 0`:

* P1: :math:`\delta` continuous;
* P2: :math:`\delta(\tilde l) \in (-\pi, \pi)`;
* P3: :math:`-\operatorname{sign}(\tilde l)\,\partial\delta/\partial\tilde l \ge 0`;
* P4: :math:`\tilde l\,\delta(\tilde l) > 0`.

P1 and P4 force :math:`\delta(0) = 0`; P3 makes :math:`\delta` non-increasing on
:math:`(0, \infty)`, so :math:`\delta(\tilde l) \le 0` there, against P4: no :math:`\delta`
satisfies them, and the paper's own example violates P3.  The toolkit verifies the corrected
hypotheses :data:`CORRECTED_HYPOTHESES` (names used by the ``check`` command), with the walker
steered to :math:`\tilde\theta = -\delta(\tilde l)`.
"""

from __future__ import annotations

import sympy

from friwalk_verify.derivations.lyapunov import manifold_lyapunov_derivative
from friwalk_verify.derivations.obligation import Obligation
from friwalk_verify.derivations.prose import prose
from friwalk_verify.derivations.signs import manifold_vdot_negative_under_h2_h4, sin_sign_on
from friwalk_verify.derivations.symbols import delta_function, normalised_rhs
from friwalk_verify.derivations.tools import num, tex
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.symbols import l_symbol
from friwalk_verify.outcomes import Status

__all__ = ["derive", "CORRECTED_HYPOTHESES", "PRINTED_HYPOTHESES", "example_hypotheses"]

#: The hypotheses as printed in ``th:StabProof``.
PRINTED_HYPOTHESES: dict[str, str] = {
    "P1": r"$\delta$ continuous",
    "P2": r"$\delta(\tilde l) \in (-\pi, \pi)$",
    "P3": r"$-\operatorname{sign}(\tilde l)\,\partial\delta/\partial\tilde l \ge 0$",
    "P4": r"$\tilde l\,\delta(\tilde l) > 0$ for $\tilde l \neq 0$",
}

#: The corrected hypotheses the toolkit verifies (the ``check`` command uses these names).
CORRECTED_HYPOTHESES: dict[str, str] = {
    "continuous": r"H1: $\delta$ continuous, and $C^1$ where the manifold is used",
    "bounded": r"H2: $|\delta(\tilde l)| < \pi$",
    "monotone": r"H3: $\delta'(\tilde l) \ge 0$ ($|\delta|$ non-decreasing in $|\tilde l|$)",
    "sign": r"H4: $\tilde l\,\delta(\tilde l) > 0$ for $\tilde l \neq 0$",
}


def example_hypotheses(delta_expr: sympy.Expr) -> dict[str, bool | None]:
    r"""Decide H1-H4 symbolically for ``pi/2 tanh``-like expressions (``None``: undecided).

    H1 by ``continuous_domain``; H3 by the sign of :math:`\delta'` rewritten with ``cosh``;
    H4 by the sign of :math:`\delta` at a positive and at a negative symbol; H2 from H3 and the
    limits at :math:`\pm\infty` (a monotone function lies between its limits).
    """
    from sympy.calculus.util import continuous_domain

    l = l_symbol()
    p = sympy.Symbol("p", positive=True)
    n = sympy.Symbol("n", negative=True)
    cont = continuous_domain(delta_expr, l, sympy.S.Reals) == sympy.S.Reals
    slope = sympy.simplify(sympy.diff(delta_expr, l).rewrite(sympy.cosh))
    mono = slope.is_nonnegative
    sign = (delta_expr.subs(l, p).is_positive and delta_expr.subs(l, n).is_negative) or (
        False if (delta_expr.subs(l, p).is_negative or delta_expr.subs(l, n).is_positive) else None
    )
    lim_hi = sympy.limit(delta_expr, l, sympy.oo)
    lim_lo = sympy.limit(delta_expr, l, -sympy.oo)
    bounded = None
    if mono:
        bounded = bool(abs(lim_hi) <= sympy.pi and abs(lim_lo) <= sympy.pi and
                       slope.is_positive)  # strictly monotone: the limits are not attained
    return {"continuous": cont, "bounded": bounded, "monotone": mono, "sign": sign}


def derive() -> Obligation:
    """Derive and decide the obligation ``g-theorem-1``."""
    text = prose("g-theorem-1")
    l = l_symbol()
    paper = paper_delta().expr
    slope = sympy.diff(paper, l)
    # g.1: the printed hypotheses are inconsistent
    g1 = text.result("g.1", status=Status.ARGUED)
    # g.2: the paper's example against the printed hypotheses
    p3_at_1 = (-slope).subs(l, 1)
    g2 = text.witness(
        "g.2",
        # one exact point can refute P3, never prove P1-P4: no witness leaves it undecided
        refuted=bool(p3_at_1 < 0),
        steps=(rf"$-\operatorname{{sign}}(\tilde l)\,\delta'(\tilde l) = {tex(-slope)}$ for "
               r"$\tilde l > 0$: negative everywhere on $(0, \infty)$.",),
        counterexample=(
            ("l_tilde", "1"),
            ("-sign(l) d delta / d l",
             f"{sympy.sstr(p3_at_1)} = {num(p3_at_1)} < 0 (P3 fails)"),
        ),
    )
    # g.3: corrected hypotheses hold for the example, and fail for its negation
    verdict = example_hypotheses(paper)
    neg = example_hypotheses(-paper)
    ok_g3 = all(verdict.values()) and neg["sign"] is False
    g3 = text.identity(
        "g.3",
        holds=ok_g3,
        steps=(
            rf"$\delta' = {tex(sympy.simplify(slope.rewrite(sympy.cosh)))} > 0$; "
            r"$\lim_{\tilde l\to\pm\infty}\delta = \pm\pi/2$, so $|\delta| < \pi/2 < \pi$.",
            "decided: " + ", ".join(f"{k} = {v}" for k, v in verdict.items())
            + "; negation: " + ", ".join(f"{k} = {v}" for k, v in neg.items()) + ".",
        ),
    )
    # g.4: H2-H4 imply V' < 0 on the manifold
    d = delta_function()
    vdot = manifold_lyapunov_derivative(d)
    ok_g4, sides = manifold_vdot_negative_under_h2_h4(vdot)
    v_ex = manifold_lyapunov_derivative(paper).subs(l, 1)
    ok_g4 = ok_g4 and sin_sign_on(0, sympy.pi) == 1 and bool(v_ex < 0)
    g4 = text.identity(
        "g.4",
        holds=ok_g4,
        steps=(
            r"$\tilde l > 0$: $\delta \in (0, \pi)$, $\sin\delta > 0$, $\delta\delta' \ge 0$: "
            rf"${tex(sides[1])} < 0$.",
            r"$\tilde l < 0$: $\delta \in (-\pi, 0)$, $\sin\delta < 0$, $\delta\delta' \le 0$: "
            rf"${tex(sides[-1])} < 0$.",
            rf"Example at $\tilde l = 1$: $\dot V \approx {num(v_ex)} < 0$.",
        ),
    )
    # g.5: the negated example is destabilising on its manifold
    v_neg = manifold_lyapunov_derivative(-d)
    ok_g5, _ = manifold_vdot_negative_under_h2_h4(-v_neg)
    g5 = text.identity("g.5", holds=ok_g5, steps=(rf"$$\dot V = {tex(v_neg)}$$",))
    # g.6: on the manifold, convergence needs only H1, H2, H4.  The sign step is decided by
    # sympy from the model (l' = sin(theta) at theta = -delta); the convergence step is a
    # human argument, so the result is ARGUED, never PROVED.
    theta = sympy.Symbol("theta", real=True)
    l_rate = normalised_rhs(l, theta, 0)[0].subs(theta, -d)  # l' on the manifold
    half_sq_rate = sympy.simplify(l * l_rate)  # d/dtau (l^2/2)
    ok_g6 = sympy.simplify(half_sq_rate + l * sympy.sin(d)) == 0
    for kw, lo, hi in (({"positive": True}, 0, sympy.pi), ({"negative": True}, -sympy.pi, 0)):
        l_side = sympy.Symbol("l_s", **kw)
        s_kw = {"positive": True} if sin_sign_on(lo, hi) > 0 else {"negative": True}
        s_side = sympy.Symbol("s_s", **s_kw)
        rate_side = half_sq_rate.subs(sympy.sin(d), s_side).subs(l, l_side)
        ok_g6 = ok_g6 and bool(rate_side.is_negative) and sin_sign_on(lo, hi) != 0
    g6 = text.result(
        "g.6",
        status=Status.ARGUED if ok_g6 else Status.INCONCLUSIVE,
        steps=(
            rf"Decided by sympy: $\tfrac{{d}}{{d\tau}}\tfrac{{\tilde l^2}}{{2}} = "
            rf"{tex(half_sq_rate)}$, negative for $\tilde l \neq 0$ since $\sin\delta$ has the "
            r"sign of $\tilde l$ (H2, H4).",
            r"Argued: $|\tilde l|$ is then monotone and bounded, so it converges to some "
            r"$\tilde l^*$, an equilibrium: $\sin\delta(\tilde l^*) = 0$, which H2 and H4 "
            r"allow only at $\tilde l^* = 0$; continuity (H1) gives "
            r"$\tilde\theta = -\delta(\tilde l) \to 0$.",
        ),
        why="the convergence step (a monotone bounded solution tends to an equilibrium) is a "
        "human argument, not machine-checked; only the sign step is decided by sympy"
        if ok_g6
        else "a sign could not be decided",
    )
    g7 = text.result("g.7", status=Status.INCONCLUSIVE)
    return text.obligation(
        steps=tuple(f"{k}: {v}." for k, v in PRINTED_HYPOTHESES.items())
        + tuple(f"`{k}` {v}." for k, v in CORRECTED_HYPOTHESES.items())
        + (r"The walker is steered to $\tilde\theta = -\delta(\tilde l)$ "
           r"(`conventions.approach_heading`).",),
        results=(g1, g2, g3, g4, g5, g6, g7),
    )
