"""The brake dynamics: pure rolling, the exact integrator, rolling/held switching, closed forms."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from friwalk_verify.brakes import (
    BrakeModel,
    ConstantPush,
    DynamicState,
    NoisyPush,
    advance,
    required_friction_closed_form,
    steady_radius_ratio,
    turn_response,
    walking_force,
)
from friwalk_verify.brakes.rolling import (
    body_velocity,
    body_wrench,
    hub_torques,
    mass_matrix,
    rolling_map,
    wheel_speeds,
)
from friwalk_verify.conventions import Action, BrakeCommand, WalkerParameters, brake_command
from friwalk_verify.errors import InvalidArgument

P = WalkerParameters()


def test_mass_matrix_is_the_lagrangian_of_body_plus_wheels() -> None:
    # kinetic energy 1/2 m v^2 + 1/2 J w^2 + 1/2 J_w |z|^2 at random wheel speeds
    rng = np.random.default_rng(1)
    m = mass_matrix(P)
    for z in rng.normal(size=(20, 2)):
        v, w = body_velocity(z, P)
        energy = 0.5 * (P.mass * v**2 + P.yaw_inertia * w**2 + P.wheel_inertia * z @ z)
        assert math.isclose(0.5 * z @ m @ z, energy, rel_tol=1e-12)


def test_f2t_is_the_virtual_work_dual_of_pure_rolling() -> None:
    rng = np.random.default_rng(2)
    s = rolling_map(P)
    for tau in rng.normal(size=(10, 2)):
        f, n = body_wrench(tau, P)
        np.testing.assert_allclose(s.T @ np.array([f, n]), tau, atol=1e-12)  # tau = S^T (F, N)
        np.testing.assert_allclose(hub_torques(f, n, P), tau, atol=1e-12)
    # eq. f2t written out, and the right wheel at body y = -d/2: faster right wheel turns left
    f, n = body_wrench(np.array([3.0, 1.0]), P)
    assert math.isclose(f, 4.0 / P.wheel_radius)
    assert math.isclose(n, 2.0 * P.axle_length / (2.0 * P.wheel_radius))
    assert body_velocity(np.array([2.0, 1.0]), P)[1] > 0.0
    np.testing.assert_allclose(body_velocity(wheel_speeds(0.4, -0.7, P), P), (0.4, -0.7))


def test_massless_wheels_reduce_to_eq_kin() -> None:
    p = dataclasses.replace(P, wheel_inertia=1e-12)
    tau = np.array([0.3, -0.1])
    vdot, wdot = rolling_map(p) @ np.linalg.solve(mass_matrix(p), tau)
    f, n = body_wrench(tau, p)
    assert math.isclose(vdot, f / p.mass, rel_tol=1e-9)
    assert math.isclose(wdot, n / p.yaw_inertia, rel_tol=1e-9)


def _rhs(p: WalkerParameters, cmd: BrakeCommand, tau_h: np.ndarray):
    m = mass_matrix(p)
    damping = np.array([cmd.b_right, cmd.b_left]) + p.rolling_friction

    def f(_t: float, y: np.ndarray) -> np.ndarray:
        z = y[3:]
        v, w = body_velocity(z, p)
        return np.concatenate([[v * math.cos(y[2]), v * math.sin(y[2]), w],
                               np.linalg.solve(m, tau_h - damping * z)])

    return f


@pytest.mark.parametrize("action", [Action.TURN_RIGHT, Action.TURN_LEFT, Action.GO_STRAIGHT])
def test_exact_integrator_matches_radau(action: Action) -> None:
    model = BrakeModel(params=P)
    tau_h = hub_torques(1.3, 0.02, P)
    cmd = brake_command(action, P)
    s0 = DynamicState(t=0.0, x=0.1, y=-0.2, theta=0.3, wheel_speeds=(4.0, 6.0))
    end, rec = advance(model, s0, 0.4, cmd, tau_h)
    ref = solve_ivp(_rhs(P, cmd, tau_h), (0.0, 0.4), [0.1, -0.2, 0.3, 4.0, 6.0],
                    method="Radau", rtol=1e-11, atol=1e-12, dense_output=True)
    np.testing.assert_allclose([end.x, end.y, end.theta, *end.wheel_speeds], ref.y[:, -1],
                               atol=1e-7)
    np.testing.assert_allclose(rec.poses, ref.sol(rec.ts)[:3].T, atol=1e-7)


def test_straight_push_turns_at_the_closed_form_radius() -> None:
    # the slow mode (M_ll / b_w ~ 5 s) has decayed after 40 s
    r = turn_response(BrakeModel(params=P), ConstantPush(force=1.0), duration=40.0, step=0.5)
    assert r.steady_radius_ratio == pytest.approx(1.0 + 2.0 * P.rolling_friction / 5.0, abs=1e-12)
    assert r.final_radius_ratio == pytest.approx(r.steady_radius_ratio, abs=1e-5)
    assert not r.held  # a viscous brake never stops a wheel pushed forward


def test_required_friction_brackets_the_simulated_radius() -> None:
    push = ConstantPush(force=1.0, torque=0.05)
    b_req = required_friction_closed_form(P, force=1.0, torque=0.05, tolerance=0.02)
    for factor, inside in ((1.05, True), (0.95, False)):
        p = dataclasses.replace(P, max_brake_friction=b_req * factor)
        assert (abs(steady_radius_ratio(p, force=1.0, torque=0.05) - 1.0) <= 0.02) is inside
        r = turn_response(BrakeModel(params=p), push, duration=40.0, step=0.5, tolerance=0.02)
        assert (abs(r.final_radius_ratio - 1.0) <= 0.02) is inside


def test_stop_creeps_at_the_closed_form_speed() -> None:
    tau_h = hub_torques(1.0, 0.0, P)
    s0 = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0, wheel_speeds=(5.0, 5.0))
    end, _ = advance(BrakeModel(params=P), s0, 2.0, brake_command(Action.STOP, P), tau_h)
    creep = tau_h / (P.max_brake_friction + P.rolling_friction)
    np.testing.assert_allclose(end.wheel_speeds, creep, rtol=1e-9)
    assert end.held == (False, False)


def test_a_wheel_pushed_backwards_is_held_and_the_turn_is_exactly_R() -> None:
    tau_h = hub_torques(1.0, -0.5, P)  # user steers right: right hub torque negative
    assert tau_h[0] < 0.0 < tau_h[1]
    s0 = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0, wheel_speeds=(5.0, 5.0))
    end, rec = advance(BrakeModel(params=P), s0, 2.0, brake_command(Action.TURN_RIGHT, P), tau_h)
    assert end.held == (True, False)
    assert end.wheel_speeds[0] == 0.0
    first = int(np.argmax(rec.held[:, 0]))
    assert np.all(rec.held[first:, 0]) and np.all(rec.wheel_speeds[first:, 0] == 0.0)
    assert np.all(rec.wheel_speeds[:first, 0] > -1e-12)  # stopped at the crossing, no reversal
    v, w = rec.velocity(P)
    np.testing.assert_allclose(np.abs(v[first + 1:] / w[first + 1:]), P.turning_radius,
                               rtol=1e-12)


def test_held_wheel_slips_when_its_holding_torque_exceeds_capacity() -> None:
    # right wheel held, left rolling and decelerating: the holding torque is
    # lambda(t) = M_rl * zl_dot(t) - tau_r with zl_dot(t) = zl_dot(0) exp(-k t), k = D_l / M_ll
    m = mass_matrix(P)
    tau_h = np.array([0.2, 1.0])
    zl0 = 0.0
    k = P.rolling_friction / m[1, 1]
    zl_dot0 = (tau_h[1] - P.rolling_friction * zl0) / m[1, 1]
    lam = lambda t: m[0, 1] * zl_dot0 * math.exp(-k * t) - tau_h[0]  # noqa: E731
    cap_ratio = 0.5 * (abs(lam(0.0)) + abs(lam(50.0)))
    assert abs(lam(0.0)) < cap_ratio < abs(lam(50.0))
    t_slip = -math.log((tau_h[0] - cap_ratio) / (m[0, 1] * zl_dot0)) / k  # lam = -cap
    assert lam(t_slip) == pytest.approx(-cap_ratio)
    model = BrakeModel(params=P, holding_capacity=cap_ratio)
    cmd = BrakeCommand(b_right=P.max_brake_friction, c_right=1.0, b_left=0.0, c_left=0.0)
    s0 = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0, wheel_speeds=(0.0, zl0),
                      held=(True, False))
    _, rec = advance(model, s0, 2.0 * t_slip, cmd, tau_h)
    last_held = rec.ts[np.nonzero(rec.held[:, 0])[0][-1]]  # the piece ends at the event
    assert last_held == pytest.approx(t_slip, abs=1e-9)
    assert not rec.held[-1, 0] and rec.wheel_speeds[-1, 0] != 0.0


def test_releasing_the_brake_frees_a_held_wheel() -> None:
    s0 = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0, wheel_speeds=(0.0, 5.0),
                      held=(True, False))
    end, _ = advance(BrakeModel(params=P), s0, 0.5, brake_command(Action.GO_STRAIGHT, P),
                     hub_torques(1.0, 0.0, P))
    assert end.held == (False, False) and end.wheel_speeds[0] > 0.0


def test_noisy_push_is_seeded_and_query_independent() -> None:
    a = NoisyPush(force=1.0, force_std=0.3, torque_std=0.1, seed=7, horizon=20.0)
    b = NoisyPush(force=1.0, force_std=0.3, torque_std=0.1, seed=7, horizon=40.0)
    t = np.linspace(0.0, 20.0, 333)
    np.testing.assert_array_equal(a.wrench(t)[0], b.wrench(t)[0])
    np.testing.assert_array_equal(a.wrench(t[::-1])[1], a.wrench(t)[1][::-1])
    assert not np.array_equal(a.wrench(t)[0], NoisyPush(force=1.0, force_std=0.3, seed=8,
                                                        horizon=20.0).wrench(t)[0])
    long = NoisyPush(force=0.0, force_std=0.3, seed=3, horizon=5000.0, correlation_time=0.2)
    f, _ = long.wrench(np.arange(0.0, 5000.0, 0.05))
    assert np.std(f) == pytest.approx(0.3, rel=0.1)  # sampled: the stationary deviation


def test_walking_force_gives_the_walking_speed() -> None:
    z = hub_torques(walking_force(P), 0.0, P) / P.rolling_friction
    assert body_velocity(z, P)[0] == pytest.approx(P.speed)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: BrakeModel(holding_capacity=-1.0), "holding_capacity"),
        (lambda: BrakeModel(substeps=3), "substeps"),
        (lambda: NoisyPush(force=1.0, force_std=-1.0), "force_std"),
        (lambda: ConstantPush(force=math.nan), "force"),
        (lambda: turn_response(BrakeModel(), ConstantPush(force=-1.0)), "push"),
        (lambda: walking_force(dataclasses.replace(P, rolling_friction=0.0)),
         "params.rolling_friction"),
    ],
)
def test_bad_input_names_the_argument(call, name: str) -> None:
    with pytest.raises(InvalidArgument) as info:
        call()
    assert info.value.name == name


def test_rolling_agrees_with_the_symbolic_derivation() -> None:
    # second route: the sympy rigid-body derivation of obligation b-wheels-brakes
    wheels = pytest.importorskip("friwalk_verify.derivations.wheels")
    import sympy

    v_expr, w_expr = wheels.wheel_kinematics()
    f_expr, n_expr = wheels.wheel_torques_to_body()
    sym = {s.name: s for s in (v_expr.free_symbols | w_expr.free_symbols
                               | f_expr.free_symbols | n_expr.free_symbols)}
    subs = {sym["r"]: P.wheel_radius, sym["d"]: P.axle_length}
    z = np.array([3.7, -1.2])
    subs_z = {**subs, sym["alpha_r_dot"]: z[0], sym["alpha_l_dot"]: z[1]}
    v, w = body_velocity(z, P)
    assert float(v_expr.subs(subs_z)) == pytest.approx(v)
    assert float(w_expr.subs(subs_z)) == pytest.approx(w)
    tau = np.array([0.4, -0.9])
    subs_t = {**subs, sym["tau_r"]: tau[0], sym["tau_l"]: tau[1]}
    f, n = body_wrench(tau, P)
    assert float(sympy.N(f_expr.subs(subs_t))) == pytest.approx(f)
    assert float(sympy.N(n_expr.subs(subs_t))) == pytest.approx(n)


def test_walking_user_pushes_harder_when_slowed_and_saturates() -> None:
    from friwalk_verify.brakes.push import WalkingPush

    user = WalkingPush.for_walker(P, gain=20.0, max_force=5.0)
    assert user.wrench_at(0.0, P.speed) == (pytest.approx(walking_force(P)), 0.0)
    assert user.wrench_at(0.0, 0.3)[0] == pytest.approx(walking_force(P) + 20.0 * 0.2)
    assert user.wrench_at(0.0, 0.0)[0] == 5.0  # saturated
    assert user.wrench_at(0.0, 2.0)[0] == 0.0  # never pulls back
    noisy = WalkingPush.for_walker(P, noise=NoisyPush(force=0.0, force_std=0.3, seed=2))
    f = [noisy.wrench_at(t, P.speed)[0] for t in (0.5, 1.0, 1.5)]
    assert f == [noisy.wrench_at(t, P.speed)[0] for t in (0.5, 1.0, 1.5)]
    assert len(set(f)) == 3


@given(st.floats(-8.0, 8.0), st.floats(-8.0, 8.0), st.sampled_from(list(Action)))
def test_without_a_push_the_brakes_only_dissipate(zr: float, zl: float, action: Action) -> None:
    # kinetic energy 1/2 z^T M z never grows when tau^h = 0 (rolling friction and brakes only)
    s0 = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0, wheel_speeds=(zr, zl))
    _, rec = advance(BrakeModel(params=P), s0, 0.2, brake_command(action, P), np.zeros(2))
    m = mass_matrix(P)
    energy = 0.5 * np.einsum("ti,ij,tj->t", rec.wheel_speeds, m, rec.wheel_speeds)
    assert np.all(np.diff(energy) <= 1e-12 * (1.0 + energy[:-1]))


def test_turn_left_mirrors_turn_right() -> None:
    model = BrakeModel(params=P)
    tau_h = hub_torques(1.0, 0.0, P)
    s0 = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0, wheel_speeds=(5.0, 5.0))
    right, rr = advance(model, s0, 1.0, brake_command(Action.TURN_RIGHT, P), tau_h)
    left, rl = advance(model, s0, 1.0, brake_command(Action.TURN_LEFT, P), tau_h)
    np.testing.assert_allclose(rl.poses[:, 0], rr.poses[:, 0], atol=1e-12)
    np.testing.assert_allclose(rl.poses[:, 1:], -rr.poses[:, 1:], atol=1e-12)
    np.testing.assert_allclose(rl.wheel_speeds, rr.wheel_speeds[:, ::-1], atol=1e-12)


def test_turning_radius_from_the_trajectory_geometry() -> None:
    # second route for rho = |v/omega|: the circumradius of three late positions
    model = BrakeModel(params=P)
    tau_h = hub_torques(1.0, 0.0, P)
    s0 = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0, wheel_speeds=(5.0, 5.0))
    cmd = brake_command(Action.TURN_RIGHT, P)
    s1, _ = advance(model, s0, 30.0, cmd, tau_h)  # settle the slow mode
    _, rec = advance(model, s1, 1.0, cmd, tau_h)
    a, b, c = (rec.poses[k, :2] for k in (0, len(rec.ts) // 2, -1))
    la, lb, lc = np.linalg.norm(b - c), np.linalg.norm(a - c), np.linalg.norm(a - b)
    area = 0.5 * abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
    circumradius = la * lb * lc / (4.0 * area)
    v, w = rec.velocity(P)
    assert circumradius == pytest.approx(abs(v[-1] / w[-1]), rel=1e-6)
    assert circumradius / P.turning_radius == pytest.approx(
        steady_radius_ratio(P, force=1.0), rel=1e-5)
