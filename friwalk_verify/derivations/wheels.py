r"""Obligation ``b-wheels-brakes``: wheel kinematics, locked wheels and wheel torques.

Body frame: ``x`` forward, ``y`` to the left, the rear axle's mid-point at the origin, the right
wheel at :math:`(0, -d/2)` and the left wheel at :math:`(0, +d/2)`, both of radius ``r``.  Pure
rolling: a wheel's contact point moves forward at :math:`r\dot\alpha` and not sideways.
(Paper, Secs. "Vehicle Dynamic Model" and "Braking System", eqs. ``f2t``, ``BangBangBrake``.)
"""

from __future__ import annotations

import sympy

from friwalk_verify.conventions import TURN_DEMAND, Action, WalkerParameters, brake_command
from friwalk_verify.derivations.obligation import Obligation
from friwalk_verify.derivations.prose import prose
from friwalk_verify.derivations.tools import eq_tex, is_identity, num

__all__ = ["derive", "wheel_kinematics", "wheel_torques_to_body"]


def _symbols() -> dict[str, sympy.Symbol]:
    r, d = sympy.symbols("r d", positive=True)
    v, omega = sympy.symbols("v omega", real=True)
    ar, al = sympy.symbols("alpha_r_dot alpha_l_dot", real=True)
    tr, tl = sympy.symbols("tau_r tau_l", real=True)
    return {"r": r, "d": d, "v": v, "omega": omega, "ar": ar, "al": al, "tr": tr, "tl": tl}


def _point_velocity(v: sympy.Expr, omega: sympy.Expr, y: sympy.Expr) -> sympy.Matrix:
    """Velocity of the body point ``(0, y, 0)``: ``v e_x + omega e_z x (0, y, 0)``."""
    return sympy.Matrix([v, 0, 0]) + sympy.Matrix([0, 0, omega]).cross(sympy.Matrix([0, y, 0]))


def wheel_kinematics() -> tuple[sympy.Expr, sympy.Expr]:
    r"""``(v, omega)`` in terms of the wheel speeds, solved from pure rolling.

    .. math:: v = r\frac{\dot\alpha_r + \dot\alpha_l}{2},\qquad
              \omega = r\frac{\dot\alpha_r - \dot\alpha_l}{d}
    """
    s = _symbols()
    right = _point_velocity(s["v"], s["omega"], -s["d"] / 2)
    left = _point_velocity(s["v"], s["omega"], s["d"] / 2)
    eqs = [right[0] - s["r"] * s["ar"], left[0] - s["r"] * s["al"]]
    (sol,) = sympy.solve(eqs, [s["v"], s["omega"]], dict=True)
    return sol[s["v"]], sol[s["omega"]]


def wheel_torques_to_body() -> tuple[sympy.Expr, sympy.Expr]:
    r"""``(F, N)`` from the wheel torques: the longitudinal ground force :math:`\tau/r` of each
    wheel, summed, and its moment about :math:`Z_w` at the axle's mid-point."""
    s = _symbols()
    f_r = sympy.Matrix([s["tr"] / s["r"], 0, 0])
    f_l = sympy.Matrix([s["tl"] / s["r"], 0, 0])
    p_r = sympy.Matrix([0, -s["d"] / 2, 0])
    p_l = sympy.Matrix([0, s["d"] / 2, 0])
    force = (f_r + f_l)[0]
    moment = (p_r.cross(f_r) + p_l.cross(f_l))[2]
    return sympy.simplify(force), sympy.simplify(moment)


def derive() -> Obligation:
    """Derive and decide the obligation ``b-wheels-brakes``."""
    text = prose("b-wheels-brakes")
    s = _symbols()
    r, d, v = s["r"], s["d"], s["v"]
    v_expr, w_expr = wheel_kinematics()
    ok_kin = is_identity(v_expr, r * (s["ar"] + s["al"]) / 2) and is_identity(
        w_expr, r * (s["ar"] - s["al"]) / d
    )
    b1 = text.identity(
        "b.1",
        holds=ok_kin,
        steps=(
            r"Contact point velocities $v \pm \omega d/2$ (right $+$, left $-$) equal "
            r"$r\dot\alpha_{r,l}$:",
            "$$" + eq_tex("v", v_expr) + r",\qquad " + eq_tex(r"\omega", w_expr) + "$$",
        ),
    )
    # locked wheels
    rows = []
    ok_lock = True
    omega_of: dict[str, sympy.Expr] = {}
    for name, locked, action in (
        ("right", s["ar"], Action.TURN_RIGHT),
        ("left", s["al"], Action.TURN_LEFT),
    ):
        free = s["al"] if locked is s["ar"] else s["ar"]
        free_rate = sympy.solve(sympy.Eq(v_expr.subs(locked, 0), v), free)[0]
        omega_locked = sympy.simplify(w_expr.subs(locked, 0).subs(free, free_rate))
        omega_of[name] = omega_locked
        y_icr = sympy.simplify(v / omega_locked)  # zero-velocity point (0, y): v - omega y = 0
        radius = sympy.Abs(y_icr)
        wheel_y = -d / 2 if name == "right" else d / 2
        sign = -1 if name == "right" else 1
        ok = (
            is_identity(omega_locked, sign * v / (d / 2))
            and is_identity(y_icr, wheel_y)
            and is_identity(radius, d / 2)
            and TURN_DEMAND[action] == sign
        )
        cmd = brake_command(action, WalkerParameters())
        ok = ok and ((cmd.c_right == 1.0) == (name == "right")) and (
            (cmd.c_left == 1.0) == (name == "left")
        )
        ok_lock = ok_lock and ok
        rows.append(
            rf"{name} wheel locked: $\omega = {sympy.latex(omega_locked)}$, centre of rotation "
            rf"at body $y = {sympy.latex(y_icr)}$ (the {name} wheel), radius $d/2 = R$; "
            rf"`{action.name}` has turn demand {TURN_DEMAND[action]:+d} and locks the {name} "
            "wheel in `conventions.brake_command`."
        )
    both_v = v_expr.subs({s["ar"]: 0, s["al"]: 0})
    both_w = w_expr.subs({s["ar"]: 0, s["al"]: 0})
    b2 = text.identity(
        "b.2",
        holds=ok_lock and both_v == 0 and both_w == 0,
        steps=tuple(rows)
        + (rf"both locked: $v = {sympy.latex(both_v)}$, $\omega = {sympy.latex(both_w)}$.",),
    )
    p = WalkerParameters()
    printed = v / (d / 2)
    printed_holds = all(is_identity(w, printed) for w in omega_of.values())
    omega_right = float(omega_of["right"].subs({v: p.speed, d: p.axle_length}))
    # a failed simplify is not a refutation: the default walker must separate the values
    separated = abs(omega_right - p.speed / p.turning_radius) > 1e-9
    b3 = text.witness(
        "b.3",
        holds=printed_holds,
        refuted=separated,
        counterexample=(
            ("brake", "right wheel locked (Turn Right)"),
            ("v (m/s), R (m)", f"{num(p.speed)}, {num(p.turning_radius)}"),
            ("derived omega (rad/s)", num(omega_right)),
            ("printed v/R (rad/s)", num(p.speed / p.turning_radius)),
        ),
    )
    force, moment = wheel_torques_to_body()
    ok_f2t = is_identity(force, (s["tr"] + s["tl"]) / r) and is_identity(
        moment, (s["tr"] - s["tl"]) * d / (2 * r)
    )
    power = force * v_expr + moment * w_expr - (s["tr"] * s["ar"] + s["tl"] * s["al"])
    ok_power = is_identity(power, 0)
    jac = sympy.Matrix([[force.diff(s["tr"]), force.diff(s["tl"])],
                        [moment.diff(s["tr"]), moment.diff(s["tl"])]])
    det = sympy.simplify(jac.det())
    b4 = text.identity(
        "b.4",
        holds=ok_f2t and ok_power and det != 0,
        steps=(
            "$$" + eq_tex("F", force) + r",\qquad " + eq_tex("N", moment) + "$$",
            r"Power balance with b.1: $Fv + N\omega - (\tau_r\dot\alpha_r + "
            r"\tau_l\dot\alpha_l)$ simplifies to $0$.",
            rf"$\det\partial(F, N)/\partial(\tau_r, \tau_l) = {sympy.latex(det)} \neq 0$.",
            r"Model: each wheel transmits the longitudinal ground force $\tau/r$ at its "
            r"contact point (the wheel's own inertia $J_w$ enters the wheel equation "
            r"$J_w\ddot\alpha = \tau$ separately).",
        ),
    )
    return text.obligation(results=(b1, b2, b3, b4))
