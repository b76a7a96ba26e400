"""Obligation b-wheels-brakes, second route: numeric rigid-body kinematics and statics."""

from __future__ import annotations

import math

import numpy as np
import sympy
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from friwalk_verify.conventions import TURN_DEMAND, Action, WalkerParameters, brake_command
from friwalk_verify.derivations import wheels
from friwalk_verify.outcomes import Status

finite = st.floats(-3.0, 3.0)
positive = st.floats(0.05, 1.0)


def _subs(expr: sympy.Expr, **values: float) -> float:
    sym = {s.name: s for s in expr.free_symbols}
    return float(expr.subs({sym[k]: v for k, v in values.items() if k in sym}))


@given(v=finite, omega=finite, r=positive, d=positive)
def test_wheel_rates_from_numeric_rigid_body(v: float, omega: float, r: float, d: float) -> None:
    """Contact point velocity by numpy cross product -> wheel rates -> derived (v, omega)."""
    ez = np.array([0.0, 0.0, omega])
    rates = {}
    for name, y in (("alpha_r_dot", -d / 2), ("alpha_l_dot", d / 2)):
        vel = np.array([v, 0.0, 0.0]) + np.cross(ez, np.array([0.0, y, 0.0]))
        assert abs(vel[1]) < 1e-12  # no side slip at a wheel on the axle
        rates[name] = vel[0] / r
    v_expr, w_expr = wheels.wheel_kinematics()
    assert math.isclose(_subs(v_expr, r=r, d=d, **rates), v, abs_tol=1e-12)
    assert math.isclose(_subs(w_expr, r=r, d=d, **rates), omega, abs_tol=1e-9)


@given(st.sampled_from([Action.TURN_RIGHT, Action.TURN_LEFT]), st.floats(0.2, 1.5))
def test_locked_wheel_stays_put_and_walker_circles_it(action: Action, v: float) -> None:
    p = WalkerParameters(speed=v)
    omega = TURN_DEMAND[action] * v / p.turning_radius
    sol = solve_ivp(lambda t, q: [v * math.cos(q[2]), v * math.sin(q[2]), omega],
                    (0.0, 3.0), [0.0, 0.0, 0.3], t_eval=np.linspace(0, 3, 31),
                    rtol=1e-11, atol=1e-12)
    x, y, th = sol.y
    cmd = brake_command(action, p)
    side = -1.0 if cmd.c_right == 1.0 else 1.0  # the locked wheel: right at y = -d/2
    wx = x - side * p.axle_length / 2 * np.sin(th)
    wy = y + side * p.axle_length / 2 * np.cos(th)
    assert np.ptp(wx) < 1e-8 and np.ptp(wy) < 1e-8  # the locked wheel does not move
    assert np.allclose(np.hypot(x - wx, y - wy), p.turning_radius)


@given(tr=finite, tl=finite, r=positive, d=positive, ar=finite, al=finite)
def test_force_and_torque_from_numeric_statics(tr: float, tl: float, r: float, d: float,
                                               ar: float, al: float) -> None:
    forces = [np.array([tr / r, 0.0, 0.0]), np.array([tl / r, 0.0, 0.0])]
    points = [np.array([0.0, -d / 2, 0.0]), np.array([0.0, d / 2, 0.0])]
    f_num = sum(forces)[0]
    n_num = sum(np.cross(p, f) for p, f in zip(points, forces, strict=True))[2]
    # the paper's eq. f2t, typed independently of the derivation
    assert math.isclose(f_num, (tr + tl) / r, rel_tol=1e-12, abs_tol=1e-12)
    assert math.isclose(n_num, (tr - tl) * d / (2 * r), rel_tol=1e-12, abs_tol=1e-12)
    f_expr, n_expr = wheels.wheel_torques_to_body()
    assert math.isclose(_subs(f_expr, r=r, tau_r=tr, tau_l=tl), f_num, abs_tol=1e-9)
    assert math.isclose(_subs(n_expr, r=r, d=d, tau_r=tr, tau_l=tl), n_num, abs_tol=1e-9)
    # power balance with the wheel kinematics
    v = r * (ar + al) / 2
    w = r * (ar - al) / d
    assert math.isclose(f_num * v + n_num * w, tr * ar + tl * al, rel_tol=1e-9, abs_tol=1e-9)


def test_obligation_statuses() -> None:
    ob = wheels.derive()
    assert ob.id == "b-wheels-brakes"
    assert [r.status for r in ob.results] == [Status.PROVED, Status.PROVED, Status.REFUTED,
                                              Status.PROVED]
    assert dict(ob.result("b.3").counterexample)["derived omega (rad/s)"].startswith("-")


def test_b3_refutation_rests_on_the_default_walker_not_on_a_failed_simplify(
    monkeypatch,
) -> None:
    """With simplify deciding nothing, b.3 is still refuted by the numbers of the default
    walker (omega = -v/R for the right brake, not +v/R)."""
    monkeypatch.setattr(wheels, "is_identity", lambda *a, **k: False)
    b3 = wheels.derive().result("b.3")
    assert b3.status is Status.REFUTED and b3.counterexample
