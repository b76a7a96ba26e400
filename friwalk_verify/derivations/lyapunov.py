r"""Obligation ``e-lyapunov``: :math:`V = (\tilde l^2 + \tilde\theta^2)/2` along the automaton.

Along the normalised model :math:`\dot V = \tilde l\sin\tilde\theta + \tilde\theta\,\tilde\theta'`.
On the approach manifold :math:`\tilde\theta = -\delta(\tilde l)` (the walker's equivalent
control keeps it there) this is

.. math::

    \dot V = -\sin\delta(\tilde l)\,\bigl(\tilde l + \delta(\tilde l)\,\delta'(\tilde l)\bigr),

and on the *Controlled* branches of ``eq:Boundary`` it is a function of :math:`\tilde\theta`
alone (paper, proof of ``th:StabProof``).
"""

from __future__ import annotations

import functools
from typing import Any

import sympy

from friwalk_verify.derivations.feasibility import generic_turn_demand
from friwalk_verify.derivations.symbols import (
    check_delta_expr,
    check_kappa,
    delta_function,
    normalised_rhs,
)
from friwalk_verify.model.canned import paper_delta
from friwalk_verify.model.symbols import delta_symbol, kappa_symbol, l_symbol, theta_symbol

__all__ = [
    "lyapunov_function",
    "lyapunov_derivative",
    "generic_manifold_lyapunov_derivative",
    "manifold_lyapunov_derivative",
    "controlled_branch_lyapunov_derivatives",
    "CONTROLLED_BRANCHES",
]

#: The Controlled branches: name -> (turn demand u, l on the branch as a function of theta,
#: open theta interval).  sigma_R = l + 1 - cos(theta) = 0 is ridden with Turn Right for
#: theta in (0, pi); sigma_L = l - 1 + cos(theta) = 0 with Turn Left for theta in (-pi, 0).
CONTROLLED_BRANCHES: dict[str, tuple[int, str, tuple[str, str]]] = {
    "sigma_R": (-1, "cos(theta) - 1", ("0", "pi")),
    "sigma_L": (+1, "1 - cos(theta)", ("-pi", "0")),
}


def _branch_l(name: str) -> sympy.Expr:
    r""":math:`\tilde l` on a Controlled branch, from :math:`\sigma = 0` (``eq:Boundary``)."""
    l, theta = l_symbol(), theta_symbol()
    sigma = {"sigma_R": l + 1 - sympy.cos(theta), "sigma_L": l - 1 + sympy.cos(theta)}[name]
    (solution,) = sympy.solve(sigma, l)
    return solution


def lyapunov_function() -> sympy.Expr:
    r""":math:`V = (\tilde l^2 + \tilde\theta^2)/2` (``eq: Lyapunov function``)."""
    l, theta = l_symbol(), theta_symbol()
    return (l**2 + theta**2) / 2


def lyapunov_derivative(u: Any, kappa: Any = 0) -> sympy.Expr:
    r""":math:`\dot V` along the normalised model for turn demand ``u`` and curvature ``kappa``."""
    l, theta = l_symbol(), theta_symbol()
    dl, dtheta = normalised_rhs(l, theta, u, kappa)
    v = lyapunov_function()
    return sympy.diff(v, l) * dl + sympy.diff(v, theta) * dtheta


@functools.lru_cache(maxsize=16)
def generic_manifold_lyapunov_derivative(kappa: Any = 0) -> sympy.Expr:
    r""":math:`\dot V` on :math:`\tilde\theta = -\delta(\tilde l)` for a generic :math:`\delta`.

    The equivalent control of :func:`~friwalk_verify.derivations.feasibility.generic_turn_demand`
    is substituted into :func:`lyapunov_derivative`, then :math:`\tilde\theta = -\delta`.
    It does not depend on :math:`\delta`, so it is simplified once per process and cached
    (sympy expressions are immutable; ``kappa`` is hashable).
    """
    theta = theta_symbol()
    u_eq = generic_turn_demand(kappa)
    vdot = lyapunov_derivative(u_eq, kappa).subs(theta, -delta_function())
    # Rational cancellation removes the curvature terms (an exact identity) in a few ms; the
    # general simplify (0.5 s) is the fallback when a denominator survives it.
    quick = sympy.factor(sympy.cancel(vdot))
    if sympy.fraction(quick)[1].is_number:
        return quick
    return sympy.factor(sympy.simplify(vdot))  # pragma: no cover - cancel suffices today


def manifold_lyapunov_derivative(delta_expr: Any, kappa: Any = 0) -> sympy.Expr:
    r""":math:`\dot V` on the approach manifold :math:`\tilde\theta = -\delta(\tilde l)`.

    .. math:: \dot V = -\sin\delta\,(\tilde l + \delta\,\delta')

    It does not depend on the curvature: the equivalent control cancels it.

    Parameters
    ----------
    delta_expr : sympy.Expr
        :math:`\delta` as an expression in :func:`~friwalk_verify.model.symbols.l_symbol`.
    kappa : number or sympy.Expr
        Normalised path curvature (default ``0``, a straight path).

    Returns
    -------
    sympy.Expr
        :math:`\dot V` as an expression in ``l``.

    Examples
    --------
    >>> import sympy
    >>> from friwalk_verify.model.symbols import l_symbol
    >>> l = l_symbol()
    >>> manifold_lyapunov_derivative(2 * l)
    -5*l*sin(2*l)
    """
    delta_expr = check_delta_expr(delta_expr)
    generic = generic_manifold_lyapunov_derivative(check_kappa(kappa))
    return generic.subs(delta_function(), delta_expr).doit()


def controlled_branch_lyapunov_derivatives() -> dict[str, sympy.Expr]:
    r""":math:`\dot V` as a function of :math:`\tilde\theta` on the two Controlled branches.

    * ``"sigma_R"``: :math:`\sigma_R = 0` ridden with Turn Right (``u = -1``),
      :math:`\tilde\theta \in (0, \pi)`:
      :math:`\dot V = (\cos\tilde\theta - 1)\sin\tilde\theta - \tilde\theta`;
    * ``"sigma_L"``: :math:`\sigma_L = 0` ridden with Turn Left (``u = +1``),
      :math:`\tilde\theta \in (-\pi, 0)`:
      :math:`\dot V = (1 - \cos\tilde\theta)\sin\tilde\theta + \tilde\theta`.

    Both are negative on their open intervals (obligation ``e-lyapunov``).  The expressions are
    in :func:`~friwalk_verify.model.symbols.theta_symbol` (straight path).

    Examples
    --------
    >>> sorted(controlled_branch_lyapunov_derivatives())
    ['sigma_L', 'sigma_R']
    """
    return dict(_controlled_branch_lyapunov_derivatives())


@functools.lru_cache(maxsize=1)
def _controlled_branch_lyapunov_derivatives() -> tuple[tuple[str, sympy.Expr], ...]:
    """The cached items of :func:`controlled_branch_lyapunov_derivatives` (independent of
    delta; a tuple, so the cache cannot be mutated by a caller)."""
    l = l_symbol()
    out: dict[str, sympy.Expr] = {}
    for name, (u, _, _) in CONTROLLED_BRANCHES.items():
        out[name] = lyapunov_derivative(u).subs(l, _branch_l(name))
    return tuple(out.items())


def _value(expr: sympy.Expr, point: dict[sympy.Symbol, Any]) -> sympy.Expr:
    return sympy.nsimplify(expr.subs(point, simultaneous=True))


def derive() -> Any:
    """Derive and decide the obligation ``e-lyapunov``."""
    from friwalk_verify.conventions import TURN_DEMAND, Action
    from friwalk_verify.derivations.prose import prose
    from friwalk_verify.derivations.signs import branch_vdot_negative
    from friwalk_verify.derivations.tools import is_identity, num, tex

    text = prose("e-lyapunov")

    l, th = l_symbol(), theta_symbol()
    half = sympy.Rational(1, 2)
    # e.1: each manoeuvre, with a point of each sign
    rows, ok_e1 = [], True
    witnesses = {
        Action.TURN_RIGHT: ((2, half), (-1, half)),
        Action.TURN_LEFT: ((-2, -half), (1, -half)),
        Action.GO_STRAIGHT: ((1, half), (1, -half)),
    }
    for action, (pos, neg) in witnesses.items():
        vd = lyapunov_derivative(TURN_DEMAND[action])
        vp = vd.subs({l: pos[0], th: pos[1]})
        vn = vd.subs({l: neg[0], th: neg[1]})
        ok_e1 = ok_e1 and bool(vp > 0) and bool(vn < 0)
        rows.append(
            rf"{action.name}: $\dot V = {tex(vd)}$; at $({tex(pos[0])}, {tex(pos[1])})$ "
            rf"$\dot V = {tex(vp)} \approx {num(vp)} > 0$, at $({tex(neg[0])}, {tex(neg[1])})$ "
            rf"$\dot V \approx {num(vn)} < 0$."
        )
    e1 = text.identity("e.1", holds=ok_e1, steps=tuple(rows))
    # e.2: Controlled branches
    branches = controlled_branch_lyapunov_derivatives()
    ok_e2 = branch_vdot_negative(branches["sigma_R"], th, +1) and branch_vdot_negative(
        branches["sigma_L"], th, -1
    )
    e2 = text.identity(
        "e.2",
        holds=ok_e2,
        steps=(
            rf"$\sigma_R$: $\dot V = {tex(branches['sigma_R'])}$.",
            rf"$\sigma_L$: $\dot V = {tex(branches['sigma_L'])}$.",
        ),
    )
    # e.3: Straight state on the approach line theta = -sign(l) delta
    d = delta_symbol()
    lp = sympy.Symbol("l_p", positive=True)
    vd_s = lyapunov_derivative(0)
    right = sympy.simplify(vd_s.subs({l: lp, th: -d}))
    left = sympy.simplify(vd_s.subs({l: -lp, th: d}))
    ok_e3 = is_identity(right, -lp * sympy.sin(d)) and is_identity(left, -lp * sympy.sin(d))
    e3 = text.identity(
        "e.3",
        holds=ok_e3,
        steps=(rf"$\tilde l > 0$: $\dot V = {tex(right)}$; $\tilde l < 0$: "
               rf"$\dot V = {tex(left)}$ with $|\tilde l| = l_p$.",),
    )
    # e.4: the Turning state: a point where V increases (paper's proof claims all cases)
    pt = {l: 2, th: half}
    vt = lyapunov_derivative(TURN_DEMAND[Action.TURN_RIGHT]).subs(pt)
    increases = bool(vt > 0)
    e4 = text.witness(
        "e.4",
        refuted=increases,
        steps=(
            r"At $(\tilde l, \tilde\theta) = (2, 1/2)$ the walker is left of the path heading "
            r"away from it ($\tilde\theta > -\delta$ for every $\delta \in (0, \pi)$, and for "
            r"$\delta(\tilde l) = \tfrac{\pi}{2}\tanh\tilde l$); the Turning state turns right "
            r"(trajectory E), and along Turn Right",
            rf"$$\dot V = {tex(vt)} \approx {num(vt)} > 0.$$",
            r"So $V$ is not a Lyapunov function of the closed loop: convergence from the "
            r"Turning state needs another argument (e.g. the finite duration of the turn), "
            r"which the paper does not give.",
        ),
        counterexample=(("state", "l_tilde = 2, theta_tilde = 1/2, action TURN_RIGHT"),
                        ("V_dot", f"2 sin(1/2) - 1/2 = {num(vt)}")),
    )
    # e.5: on the manifold theta = -delta(l), generic delta, any curvature
    dgen = delta_function()
    kappa = kappa_symbol()
    vm = manifold_lyapunov_derivative(dgen)
    target = -sympy.sin(dgen) * (l + dgen * sympy.diff(dgen, l))
    ok_e5 = is_identity(vm, target) and is_identity(
        manifold_lyapunov_derivative(dgen, kappa), target
    )
    e5 = text.identity("e.5", holds=ok_e5, steps=(rf"$$\dot V = {tex(vm)}$$",))
    # e.6: as printed, theta = +delta(l): V' for the paper's example
    l1 = sympy.Integer(1)
    paper = paper_delta().expr
    vplus = manifold_lyapunov_derivative(-dgen).subs(dgen, paper).doit()
    v_at = vplus.subs(l, l1)
    printed_ok = bool(v_at < 0)
    e6 = text.witness(
        "e.6",
        # V' < 0 at one point cannot prove negative definiteness: then it stays undecided
        refuted=not printed_ok,
        steps=(
            r"On $\tilde\theta = +\delta$: $\dot V = \sin\delta\,(\tilde l + \delta\delta')$;",
            rf"$$\dot V = {tex(vplus)}$$",
            r"With the conventions' reading $\tilde\theta = -\delta(\tilde l)$ the claim holds "
            r"(g.4).",
        ),
        counterexample=(
            ("state", "l_tilde = 1, theta_tilde = +pi/2 tanh(1)"),
            ("V_dot", num(v_at)),
        ),
    )
    return text.obligation(results=(e1, e2, e3, e4, e5, e6))
