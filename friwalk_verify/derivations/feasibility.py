r"""Obligation ``f-feasibility``: the equivalent control on the approach manifold.

The walker is steered to the manifold :math:`\tilde\theta = -\delta(\tilde l)`
(:func:`friwalk_verify.conventions.approach_heading`).  Staying on it requires
:math:`\frac{d}{d\tau}\bigl(\tilde\theta + \delta(\tilde l)\bigr) = 0`; solving for the turn
demand gives the equivalent (sliding) control

.. math::

    u_{eq}(\tilde l) = \delta'(\tilde l)\sin\delta(\tilde l)
        + \frac{\kappa\cos\delta(\tilde l)}{1-\kappa\tilde l},

feasible where :math:`|u_{eq}| \le 1` (the paper's :math:`|\dot\delta| \le v/R`, proof of
``th:StabProof``).
"""

from __future__ import annotations

from typing import Any

import sympy

from friwalk_verify.derivations.symbols import (
    check_delta_expr,
    check_kappa,
    delta_function,
    normalised_rhs,
)
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.symbols import kappa_symbol, l_symbol, theta_symbol

__all__ = ["turn_demand_expression", "generic_turn_demand"]


def generic_turn_demand(kappa: Any = 0) -> sympy.Expr:
    r"""Derive :math:`u_{eq}` for a generic :math:`\delta(\tilde l)` and curvature ``kappa``.

    The invariance condition :math:`\dot{\tilde\theta} + \delta'(\tilde l)\,\dot{\tilde l} = 0`
    is imposed on the normalised model at :math:`\tilde\theta = -\delta(\tilde l)` and solved for
    ``u`` (it is linear in ``u``, so the solution is unique).
    """
    l, theta = l_symbol(), theta_symbol()
    u = sympy.Symbol("u", real=True)
    delta = delta_function()
    dl, dtheta = normalised_rhs(l, theta, u, kappa)
    invariance = (dtheta + sympy.diff(delta, l) * dl).subs(theta, -delta)
    # The condition is affine in u: invariance = a*u + b with a free of u and non-zero.
    a = sympy.diff(invariance, u)
    b = invariance.subs(u, 0)
    if a.has(u) or sympy.simplify(a) == 0:  # pragma: no cover - the model is affine in u
        raise AssertionError("the invariance condition is not affine in u")
    return -b / a


def turn_demand_expression(delta_expr: Any, kappa: Any = 0) -> sympy.Expr:
    r"""Equivalent turn demand :math:`u_{eq}(\tilde l)` on :math:`\tilde\theta = -\delta(\tilde l)`.

    .. math::

        u_{eq} = \delta'(\tilde l)\sin\delta(\tilde l)
            + \frac{\kappa\cos\delta(\tilde l)}{1-\kappa\tilde l}

    Derived (not typed): :func:`generic_turn_demand` solves the invariance condition of the
    manifold for ``u``, then ``delta_expr`` is substituted for the generic :math:`\delta`.

    Parameters
    ----------
    delta_expr : sympy.Expr
        :math:`\delta` as an expression in :func:`~friwalk_verify.model.approach_function.l_symbol`.
    kappa : number or sympy.Expr
        Normalised path curvature :math:`\kappa = c R` (``0``: straight path).

    Returns
    -------
    sympy.Expr
        :math:`u_{eq}` as an expression in ``l`` (and in ``kappa`` if it is symbolic).

    Raises
    ------
    InvalidArgument
        If ``delta_expr`` is not a sympy expression, or ``kappa`` is neither a real number nor
        a sympy expression.

    Examples
    --------
    >>> import sympy
    >>> from friwalk_verify.model.symbols import l_symbol
    >>> l = l_symbol()
    >>> turn_demand_expression(sympy.pi / 2 * sympy.tanh(l))
    pi*(1 - tanh(l)**2)*sin(pi*tanh(l)/2)/2
    """
    delta_expr = check_delta_expr(delta_expr)
    kappa = check_kappa(kappa)
    generic = generic_turn_demand(kappa)
    return generic.subs(delta_function(), delta_expr).doit()


#: A curved-path state where the paper's straight-path condition holds but the manifold is
#: infeasible: paper's delta, kappa = 9/10 (path radius R/0.9 > R), l_tilde = 3/10.
CURVED_COUNTEREXAMPLE: dict[str, sympy.Rational] = {
    "kappa": sympy.Rational(9, 10),
    "l": sympy.Rational(3, 10),
}


def paper_maximum() -> dict[str, float]:
    r"""Max of :math:`|u_{eq}|` for :math:`\delta = \tfrac{\pi}{2}\tanh\tilde l` by two routes.

    Route 1: the stationary point of :math:`u_{eq}` in :math:`t = \tanh\tilde l` by
    ``sympy.nsolve`` (30 digits).  Route 2: dense sampling of :math:`u_{eq}(\tilde l)` on
    :math:`[0, 6]` (odd function).  Returns both maximisers and maxima, and the largest
    feasible gain :math:`k` in :math:`\tfrac{\pi}{2}\tanh(k\tilde l)` (:math:`1/\max`, by the
    scaling :math:`u_k(\tilde l) = k\,u_1(k\tilde l)`).
    """
    import numpy as np

    l = l_symbol()
    t = sympy.Symbol("t", real=True)
    u = turn_demand_expression(paper_delta().expr)
    u_t = u.subs(sympy.tanh(l), t)
    t_star = sympy.nsolve(sympy.diff(u_t, t), t, 0.5, prec=30)
    l_star = sympy.atanh(t_star)
    u_star = u_t.subs(t, t_star)
    grid = np.linspace(0.0, 6.0, 600_001)
    values = sympy.lambdify(l, u, "numpy")(grid)
    i = int(np.argmax(values))
    return {
        "l_root": float(l_star),
        "u_root": float(u_star),
        "l_grid": float(grid[i]),
        "u_grid": float(values[i]),
        "k_max": float(1 / u_star),
    }


def derive() -> Any:
    """Derive and decide the obligation ``f-feasibility``."""
    from friwalk_verify.derivations.prose import prose
    from friwalk_verify.derivations.tools import is_identity, num, tex
    from friwalk_verify.outcomes import Status

    text = prose("f-feasibility")

    l = l_symbol()
    kappa = kappa_symbol()
    d = delta_function()
    dp = sympy.diff(d, l)
    u_eq = generic_turn_demand(kappa)
    ok_f1 = is_identity(u_eq, dp * sympy.sin(d) + kappa * sympy.cos(d) / (1 - kappa * l))
    f1 = text.identity(
        "f.1",
        holds=ok_f1,
        steps=(
            r"$\frac{d}{d\tau}(\tilde\theta + \delta) = u - "
            r"\frac{\kappa\cos\tilde\theta}{1 - \kappa\tilde l} + \delta'\sin\tilde\theta = 0$ "
            r"at $\tilde\theta = -\delta$:",
            rf"$$u_{{eq}} = {tex(u_eq)}$$",
        ),
    )
    # f.2: the paper's |delta_dot| <= v/R on a straight path
    t_, v, R = sympy.Symbol("t", real=True), sympy.Symbol("v", positive=True), sympy.Symbol(
        "R", positive=True
    )
    theta = theta_symbol()
    # delta_dot = delta'(l) * d l/dt = delta' * (v/R) sin(theta) (l = l_tilde = distance / R)
    delta_dot = dp * (v / R) * normalised_rhs(l, theta, 0)[0]
    on_manifold = delta_dot.subs(theta, -d)
    ratio = sympy.simplify(on_manifold * R / v)
    ok_f2 = is_identity(ratio, -generic_turn_demand(0))
    f2 = text.identity(
        "f.2",
        holds=ok_f2,
        steps=(
            rf"$$\tfrac{{R}}{{v}}\dot\delta = {tex(ratio)}$$",
            r"The paper's gloss “instantaneous curvatures that are less than $R$” should read "
            r"radii of curvature not less than $R$ (curvature at most $1/R$).",
        ),
    )
    del t_
    # f.3: curvature: the paper's condition is not sufficient
    paper = paper_delta().expr
    pt = CURVED_COUNTEREXAMPLE
    straight_part = (sympy.diff(paper, l) * sympy.sin(paper)).subs(l, pt["l"])
    u_curved = turn_demand_expression(paper, pt["kappa"]).subs(l, pt["l"])
    sufficient = not (bool(abs(straight_part) <= 1) and bool(abs(u_curved) > 1))
    f3 = text.witness(
        "f.3",
        # no counterexample at one state proves nothing: then the claim stays undecided
        refuted=not sufficient,
        counterexample=(
            ("delta", "pi/2 tanh(l_tilde)"),
            ("kappa, l_tilde", f"{pt['kappa']}, {pt['l']}"),
            ("|R delta_dot / v| = |delta' sin delta|", num(abs(straight_part))),
            ("u_eq (curved)", num(u_curved)),
        ),
    )
    # f.4: the paper's example is feasible on a straight path (symbolic bound)
    tt = sympy.Symbol("t", nonnegative=True)
    u_paper = turn_demand_expression(paper)
    u_t = sympy.simplify(u_paper.subs(sympy.tanh(l), tt))
    odd = is_identity(u_t.subs(tt, -tt), -u_t)
    bound = sympy.pi**2 / 4 * tt * (1 - tt**2)  # sin(x) <= x for x >= 0
    crit = sympy.solve(sympy.diff(bound, tt), tt)
    bmax = sympy.simplify(max((bound.subs(tt, c) for c in crit if c.is_nonnegative),
                              key=lambda e: float(e)))
    ok_f4 = (
        odd
        and is_identity(u_t, sympy.pi / 2 * (1 - tt**2) * sympy.sin(sympy.pi * tt / 2))
        and bool(bmax < 1)
    )
    f4 = text.identity(
        "f.4",
        holds=ok_f4,
        steps=(
            rf"With $t = \tanh\tilde l \in (-1, 1)$: $u_{{eq}} = {tex(u_t)}$, odd in $t$.",
            r"For $t \in [0, 1)$: $0 \le \sin(\pi t/2) \le \pi t/2$, so "
            rf"$0 \le u_{{eq}} \le {tex(bound)}$.",
            rf"Its maximum on $[0, 1]$ (stationary point $t = {tex(crit[-1])}$) is "
            rf"${tex(bmax)} \approx {num(bmax)} < 1$.",
        ),
    )
    m = paper_maximum()
    k = sympy.Symbol("k", positive=True)
    scaled = turn_demand_expression(sympy.pi / 2 * sympy.tanh(k * l))
    scaling = is_identity(scaled, k * u_paper.subs(l, k * l))
    agree = (
        scaling
        and abs(m["u_root"] - m["u_grid"]) < 1e-9
        and abs(m["l_root"] - m["l_grid"]) < 1e-4
    )
    f5 = text.result(
        "f.5",
        statement=r"$\max|u_{eq}| \approx "
        + num(m["u_root"], 4)
        + r"$ at $|\tilde l| \approx "
        + num(m["l_root"], 4)
        + r"$; the largest feasible $k$ in $\tfrac{\pi}{2}\tanh(k\tilde l)$ is $\approx "
        + num(m["k_max"], 5)
        + "$.",
        status=Status.SAMPLED if agree else Status.INCONCLUSIVE,
        steps=(
            f"root: l_tilde = {num(m['l_root'], 8)}, u = {num(m['u_root'], 8)}; "
            f"grid: l_tilde = {num(m['l_grid'], 5)}, u = {num(m['u_grid'], 8)}.",
            r"Scaling (sympy identity): $u_k(\tilde l) = k\,u_1(k\tilde l)$, so "
            r"$k_{\max} = 1/\max|u_1|$.",
        ),
        why="two numeric routes, not an interval certificate (the bound of f.4 is the proof "
        "of feasibility)" if agree else "the two numeric routes disagree",
    )
    return text.obligation(results=(f1, f2, f3, f4, f5))
