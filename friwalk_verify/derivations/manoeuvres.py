r"""Obligation ``c-manoeuvres``: the three manoeuvres in the (l̃, θ̃) plane on a straight path.

On a straight path (:math:`\kappa = 0`) the normalised model is
:math:`\tilde l' = \sin\tilde\theta`, :math:`\tilde\theta' = u` with
:math:`u \in \{-1, 0, +1\}` (Turn Right, Go Straight, Turn Left; paper, Sec. "Hybrid
Solution").  The phase curves are level sets of first integrals (paper,
figure ``PhasePortTurning``).
"""

from __future__ import annotations

import sympy

from friwalk_verify.conventions import TURN_DEMAND, Action
from friwalk_verify.derivations.obligation import Obligation
from friwalk_verify.derivations.prose import prose
from friwalk_verify.derivations.symbols import normalised_rhs
from friwalk_verify.derivations.tools import eq_tex, is_identity, tex
from friwalk_verify.model.symbols import kappa_symbol, l_symbol, theta_symbol

__all__ = ["derive", "first_integral", "lie_derivative", "MOVING_ACTIONS"]

#: The three moving actions, in the paper's order.
MOVING_ACTIONS: tuple[Action, ...] = (Action.TURN_RIGHT, Action.TURN_LEFT, Action.GO_STRAIGHT)


def lie_derivative(h: sympy.Expr, u: int | sympy.Expr, kappa: sympy.Expr | int = 0) -> sympy.Expr:
    r"""Rate of ``h`` along the model: :math:`\nabla h \cdot (\tilde l', \tilde\theta')`."""
    l, th = l_symbol(), theta_symbol()
    dl, dth = normalised_rhs(l, th, u, kappa)
    return sympy.diff(h, l) * dl + sympy.diff(h, th) * dth


def first_integral(action: Action) -> sympy.Expr:
    r"""A first integral of ``action`` on a straight path, *derived* from its phase curves.

    For :math:`u \neq 0` the phase curve solves :math:`d\tilde l/d\tilde\theta = \sin\tilde\theta/u`
    (``sympy.dsolve``), i.e. :math:`\tilde l + \cos\tilde\theta/u = C`; for ``u = 0`` the heading
    is constant.

    Examples
    --------
    >>> first_integral(Action.TURN_RIGHT)
    l - cos(theta)
    """
    l, th = l_symbol(), theta_symbol()
    u = TURN_DEMAND[action]
    if u == 0:
        return th
    f = sympy.Function("f")
    sol = sympy.dsolve(sympy.Eq(f(th).diff(th), sympy.sin(th) / u), f(th))
    const = sympy.Symbol("C1")
    # l(theta) = C1 + g(theta)  =>  l - g(theta) = C1 is the first integral
    g = sol.rhs - const
    if g.has(const):  # pragma: no cover - dsolve's form for this linear ODE
        raise AssertionError(f"unexpected dsolve form {sol}")
    return sympy.expand(l - g)


def derive() -> Obligation:
    """Derive and decide the obligation ``c-manoeuvres``."""
    text = prose("c-manoeuvres")
    l, th = l_symbol(), theta_symbol()
    expected = {
        Action.TURN_RIGHT: l - sympy.cos(th),
        Action.TURN_LEFT: l + sympy.cos(th),
        Action.GO_STRAIGHT: th,
    }
    steps = []
    ok = True
    for action in MOVING_ACTIONS:
        h = first_integral(action)
        dh = sympy.simplify(lie_derivative(h, TURN_DEMAND[action]))
        ok = ok and dh == 0 and is_identity(h, expected[action])
        steps.append(
            rf"{action.name} ($u = {_signed(TURN_DEMAND[action])}$): $H = {tex(h)}$, "
            rf"$\dot H = {tex(dh)}$."
        )
    c1 = text.identity("c.1", holds=ok, steps=tuple(steps))
    # closed-form flow (kinematics.arc_flow)
    tau, l0, th0 = sympy.symbols("tau l_0 theta_0", real=True)
    ok_flow = True
    flow_steps = []
    for u in (-1, 1, 0):
        th_t = th0 + u * tau
        l_t = l0 - (sympy.cos(th_t) - sympy.cos(th0)) / u if u else l0 + tau * sympy.sin(th0)
        dl, dth = normalised_rhs(l_t, th_t, u)
        good = (
            is_identity(sympy.diff(l_t, tau), dl)
            and is_identity(sympy.diff(th_t, tau), dth)
            and is_identity(l_t.subs(tau, 0), l0)
            and is_identity(th_t.subs(tau, 0), th0)
        )
        ok_flow = ok_flow and good
        flow_steps.append(rf"$u = {_signed(u)}$: $\tilde l(\tau) = {tex(l_t)}$, "
                          rf"$\tilde\theta(\tau) = {tex(th_t)}$.")
    c2 = text.identity("c.2", holds=ok_flow, steps=tuple(flow_steps))
    kappa = kappa_symbol()
    drift = sympy.simplify(lie_derivative(l - sympy.cos(th), -1, kappa))
    c3 = text.identity(
        "c.3",
        holds=is_identity(drift, -kappa * sympy.sin(th) * sympy.cos(th) / (1 - kappa * l)),
        steps=("$$" + eq_tex(r"\frac{d}{d\tau}(\tilde l - \cos\tilde\theta)", drift) + "$$",),
    )
    return text.obligation(results=(c1, c2, c3))


def _signed(u: int) -> str:
    """``+1``, ``-1`` or ``0``."""
    return f"{u:+d}" if u else "0"
