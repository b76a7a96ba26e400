r"""Obligation ``d-boundaries``: the boundary functions of eq. ``Boundary``, derived.

Each boundary function is the first integral of one manoeuvre (obligation ``c-manoeuvres``)
shifted so that its zero set passes through a chosen point: :math:`\sigma_R` (Turn Right) and
:math:`\sigma_L` (Turn Left) through the origin, :math:`\sigma_N` (Turn Left) and
:math:`\sigma_P` (Turn Right) through the corner points where the approach line meets
:math:`\sigma_R = 0` and :math:`\sigma_L = 0`.  The approach line for a constant approach angle
:math:`\delta \in (0, \pi)` is :math:`\tilde\theta = -\operatorname{sign}(\tilde l)\,\delta`
(:func:`friwalk_verify.conventions.approach_heading`).  The numeric functions of
:mod:`friwalk_verify.model.boundary_functions` are compared with the derived ones.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import sympy

from friwalk_verify.conventions import TURN_DEMAND, Action
from friwalk_verify.derivations.manoeuvres import first_integral, lie_derivative
from friwalk_verify.derivations.obligation import Obligation
from friwalk_verify.derivations.prose import prose
from friwalk_verify.derivations.symbols import normalised_rhs
from friwalk_verify.derivations.tools import is_identity, num, tex
from friwalk_verify.model import boundary_functions as numeric
from friwalk_verify.model.symbols import delta_symbol, l_symbol, theta_symbol
from friwalk_verify.outcomes import Status

__all__ = ["derive", "derived_boundaries", "paper_boundaries"]


def paper_boundaries() -> dict[str, sympy.Expr]:
    """eq. ``Boundary`` as printed."""
    l, th, d = l_symbol(), theta_symbol(), delta_symbol()
    cos = sympy.cos
    return {
        "sigma_R": l + 1 - cos(th),
        "sigma_L": l - 1 + cos(th),
        "sigma_N": l + 1 - 2 * cos(d) + cos(th),
        "sigma_P": l - 1 + 2 * cos(d) - cos(th),
    }


def corner_points() -> dict[str, tuple[sympy.Expr, sympy.Expr]]:
    r"""Where the approach line meets the Controlled branches, solved from
    :math:`\sigma_R = 0` at :math:`\tilde\theta = +\delta` (``l < 0``) and
    :math:`\sigma_L = 0` at :math:`\tilde\theta = -\delta` (``l > 0``)."""
    l, th, d = l_symbol(), theta_symbol(), delta_symbol()
    p = paper_boundaries()
    (l_r,) = sympy.solve(p["sigma_R"].subs(th, d), l)
    (l_l,) = sympy.solve(p["sigma_L"].subs(th, -d), l)
    return {"right": (l_r, d), "left": (l_l, -d)}


def derived_boundaries() -> dict[str, sympy.Expr]:
    """The boundary functions built from the first integrals and their anchor points."""
    l, th = l_symbol(), theta_symbol()
    h_r = first_integral(Action.TURN_RIGHT)
    h_l = first_integral(Action.TURN_LEFT)
    corners = corner_points()

    def at(h: sympy.Expr, point: tuple[sympy.Expr, sympy.Expr]) -> sympy.Expr:
        return h.subs({l: point[0], th: point[1]}, simultaneous=True)

    origin = (sympy.Integer(0), sympy.Integer(0))
    return {
        "sigma_R": h_r - at(h_r, origin),
        "sigma_L": h_l - at(h_l, origin),
        # sigma_N: the Turn Left curve through the right corner; sigma_P: the Turn Right curve
        # through the left corner, with the paper's orientation (sign) of each.
        "sigma_N": h_l - at(h_l, corners["right"]),
        "sigma_P": h_r - at(h_r, corners["left"]),
    }


#: Which manoeuvre keeps each boundary function constant.
CONSERVED_BY: dict[str, Action] = {
    "sigma_R": Action.TURN_RIGHT,
    "sigma_L": Action.TURN_LEFT,
    "sigma_N": Action.TURN_LEFT,
    "sigma_P": Action.TURN_RIGHT,
}

_NUMERIC = {
    "sigma_R": lambda l, t, d: numeric.sigma_right(l, t),
    "sigma_L": lambda l, t, d: numeric.sigma_left(l, t),
    "sigma_N": numeric.sigma_negative,
    "sigma_P": numeric.sigma_positive,
}


def derive() -> Obligation:
    """Derive and decide the obligation ``d-boundaries``."""
    text = prose("d-boundaries")
    l, th, d = l_symbol(), theta_symbol(), delta_symbol()
    printed = paper_boundaries()
    derived = derived_boundaries()
    ok_eq = all(is_identity(derived[k], printed[k]) for k in printed)
    ok_cons = all(
        sympy.simplify(lie_derivative(printed[k], TURN_DEMAND[a])) == 0
        for k, a in CONSERVED_BY.items()
    )
    d1 = text.identity(
        "d.1",
        holds=ok_eq and ok_cons,
        steps=tuple(
            rf"$\{k} = {tex(derived[k])}$, constant along {CONSERVED_BY[k].name}."
            for k in sorted(derived)
        ),
    )
    origin = {l: 0, th: 0}
    ok_origin = all(printed[k].subs(origin) == 0 for k in ("sigma_R", "sigma_L"))
    d2 = text.witness(
        "d.2",
        holds=ok_origin,
        refuted=not ok_origin,
        counterexample=(("point", "(0, 0)"),),
    )
    corners = corner_points()
    checks = []
    for name, (lc, _) in sorted(corners.items()):
        k = "sigma_N" if name == "right" else "sigma_P"
        for sign in (1, -1):
            checks.append(sympy.simplify(printed[k].subs({l: lc, th: sign * d})) == 0)
    ok_corner = all(checks) and is_identity(corners["right"][0], sympy.cos(d) - 1)
    d3 = text.identity(
        "d.3",
        holds=ok_corner,
        steps=(
            rf"right corner: $\tilde l = {tex(corners['right'][0])}$ at "
            rf"$\tilde\theta = \delta$; left corner: $\tilde l = {tex(corners['left'][0])}$ "
            r"at $\tilde\theta = -\delta$.",
        ),
    )
    # numeric implementation against the derived functions (deterministic grid)
    grid_l = np.linspace(-3.0, 3.0, 7)
    grid_t = np.linspace(-math.pi, math.pi, 9)
    grid_d = (math.pi / 6, math.pi / 3, math.pi / 2, 2.5)
    worst = 0.0
    for k, expr in derived.items():
        f = sympy.lambdify((l, th, d), expr, "math")
        for lv, tv, dv in itertools.product(grid_l, grid_t, grid_d):
            worst = max(worst, abs(float(_NUMERIC[k](lv, tv, dv)) - f(lv, tv, dv)))
    d4 = text.result(
        "d.4",
        status=Status.SAMPLED if worst < 1e-12 else Status.REFUTED,
        steps=("largest absolute difference "
               + ("below 1e-12." if worst < 1e-12 else f"{num(worst, 3)}."),),
        counterexample=() if worst < 1e-12 else (("largest difference", num(worst)),),
    )
    # trajectory E as printed: turn right until theta = +delta, go straight, turn left
    # Decided by sympy from the model (eq. kin, straight path): on Go Straight (u = 0) theta
    # is constant, so the segment at theta = +delta ends with theta = delta; the Turn Left
    # Controlled branch sigma_L = 0 has theta in (-pi, 0); and l' = sin(delta) there.
    delta_fig = sympy.pi / 3
    l_e = sympy.Integer(2)
    l_rate, theta_rate = normalised_rhs(l, th, 0)
    rate = l_rate.subs(th, delta_fig)
    theta_constant = sympy.simplify(theta_rate) == 0
    on_turn_left_branch = bool(sympy.Interval.open(-sympy.pi, 0).contains(delta_fig))
    printed_ok = not theta_constant or (bool(rate.is_negative) and on_turn_left_branch)
    d5 = text.witness(
        "d.5",
        # two necessary conditions: failing one refutes, passing both proves nothing
        refuted=not printed_ok,
        counterexample=(
            ("delta", "pi/3"),
            ("state on the straight segment", f"l_tilde = {num(l_e)}, theta_tilde = pi/3"),
            ("d l_tilde / d tau", f"{sympy.sstr(rate)} = {num(rate)} > 0 (moving away)"),
            ("theta_tilde at the end of the segment", "pi/3, outside (-pi, 0) of sigma_L = 0"),
        ),
    )
    return text.obligation(results=(d1, d2, d3, d4, d5))
