"""Figures built on the simulator: PhasePortBicchi, VarDelta, ExampleStab (data, not pixels)."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("friwalk_verify.hybrid.simulation",
                    reason="needs friwalk_verify.hybrid.simulation")

from friwalk_verify.figures.approach import EXPECTED_SEGMENTS, approach_portrait  # noqa: E402
from friwalk_verify.figures.following import example_stab, var_delta_portrait  # noqa: E402
from friwalk_verify.figures.partition import dark_region, light_region  # noqa: E402
from friwalk_verify.model.approach_function import ApproachFunction  # noqa: E402
from friwalk_verify.model.boundary_functions import (  # noqa: E402
    sigma_left,
    sigma_negative,
    sigma_positive,
    sigma_right,
)
from friwalk_verify.model.kinematics import turn_demand_on_manifold  # noqa: E402


@pytest.fixture(scope="module")
def bicchi():
    return approach_portrait()


def test_bicchi_trajectories_have_the_theorys_manoeuvres_and_reach_the_origin(bicchi) -> None:
    assert set(bicchi.trajectories) == set("ABCDEF")
    for label, tr in bicchi.trajectories.items():
        assert tuple(a.value for a in tr.segments) == EXPECTED_SEGMENTS[label], label
        assert tr.converged
        np.testing.assert_allclose(tr.final, (0.0, 0.0), atol=1e-9)


def test_bicchi_starts_lie_where_the_boundary_functions_say(bicchi) -> None:
    d = bicchi.delta
    start = {k: tuple(t.ys[0]) for k, t in bicchi.trajectories.items()}
    assert sigma_right(*start["A"]) == pytest.approx(0.0, abs=1e-12)
    assert sigma_left(*start["D"]) == pytest.approx(0.0, abs=1e-12)
    assert light_region(*start["B"], d) and dark_region(*start["C"], d)
    assert start["F"][1] == pytest.approx(-d) and sigma_positive(*start["F"], d) > 0


def test_bicchi_turns_keep_their_first_integral(bicchi) -> None:
    # along each Turn Right sigma_R (and sigma_P) is constant, along Turn Left sigma_L and sigma_N
    d = bicchi.delta
    for tr in bicchi.trajectories.values():
        bounds = np.concatenate([[0.0], tr.switch_times, [tr.ts[-1]]])
        for action, t0, t1 in zip(tr.segments, bounds[:-1], bounds[1:], strict=True):
            inside = (tr.ts > t0 + 1e-9) & (tr.ts < t1 - 1e-9)
            l, th = tr.ys[inside, 0], tr.ys[inside, 1]
            if action.value == "TURN_RIGHT":
                assert np.ptp(sigma_right(l, th)) < 1e-9
                assert np.ptp(sigma_positive(l, th, d)) < 1e-9
            elif action.value == "TURN_LEFT":
                assert np.ptp(sigma_left(l, th)) < 1e-9
                assert np.ptp(sigma_negative(l, th, d)) < 1e-9
            else:
                assert np.ptp(th) < 1e-12


def test_paper_partition_agrees_with_the_simulated_automaton() -> None:
    # second route for the Boundaries figure: inside the shaded regions (off their boundaries)
    # the automaton's plan is Turn Right -> Turn Left (light) / Turn Left -> Turn Right (dark)
    from friwalk_verify.hybrid.approach_automaton import plan_approach

    d = math.pi / 3
    l, th = np.meshgrid(np.linspace(-4, 4, 161), np.linspace(-math.pi, math.pi, 161))
    off = np.min(np.abs(np.stack([sigma_right(l, th), sigma_left(l, th),
                                  sigma_negative(l, th, d), sigma_positive(l, th, d)])), 0) > 1e-6
    off &= np.abs(th) < math.pi - 1e-9  # the seam theta = -pi = pi, where the masks are cut
    plan = plan_approach(l, th, d)
    rl = (plan.turn_demand == -1) & (plan.straight_length == 0) & (plan.control_demand == 1)
    lr = (plan.turn_demand == 1) & (plan.straight_length == 0) & (plan.control_demand == -1)
    light, dark = light_region(l, th, d) & off, dark_region(l, th, d) & off
    assert light.sum() > 100 and dark.sum() > 100
    assert np.all(rl[light]) and np.all(lr[dark])


def test_var_delta_converges_and_stays_on_the_manifold() -> None:
    p = var_delta_portrait()
    delta = ApproachFunction.parse("pi/2*tanh(l)")
    assert len(p.runs) == 12
    for run in p.runs:
        assert run.converged
        assert max(abs(run.final[0]), abs(run.final[1])) <= 1e-3 + 1e-12
        # once sliding, the heading error to -delta(l) stays ~0 (feasible: |u_eq| < 1)
        modes = [m.value for m in run.modes]
        if "SLIDING" in modes:
            k = modes.index("SLIDING")
            t_slide = 0.0 if k == 0 else run.switch_times[k - 1]
            after = run.ts >= t_slide
            e = run.ys[after, 1] + delta.value(run.ys[after, 0])
            assert np.max(np.abs(e)) < 1e-6
            assert "CONTROLLED" not in modes[k:] and "TURNING" not in modes[k:]


def test_example_stab_leaves_the_manifold_where_it_is_infeasible_and_still_converges() -> None:
    ex = example_stab()
    delta = ApproachFunction.parse("pi/2*tanh(2*l)")
    assert ex.max_turn_demand > 1.0  # infeasible somewhere
    run = ex.run
    assert run.converged
    l, th = run.ys[:, 0], run.ys[:, 1]
    e = np.abs(th + delta.value(l))
    u = np.abs(turn_demand_on_manifold(delta.value(l), delta.slope(l)))
    # it slides in the feasible part, and is off the manifold (by > 0.05 rad) only after
    # reaching the stretch where |u_eq| > 1
    modes = [m.value for m in run.modes]
    assert modes.count("SLIDING") >= 2
    first_infeasible = np.argmax(u > 1.0)
    slid = run.ts >= run.switch_times[0]
    off = slid & (e > 0.05)
    assert off.any() and np.all(np.nonzero(off)[0] >= first_infeasible)
    # re-entry closer to the path (proof of th:StabProof): |l| decreases across the departure
    k = modes.index("SLIDING", 2)
    assert abs(l[run.ts >= run.switch_times[k - 1]][0]) < abs(l[first_infeasible])
    # Cartesian: y = R l and the end is on the path
    np.testing.assert_allclose(ex.cartesian[:, 1], l * ex.radius)
    assert abs(ex.cartesian[-1, 1]) < 1e-3 * ex.radius + 1e-12


def test_from_the_dashed_approach_line_the_manoeuvre_is_straight_then_controlled() -> None:
    # paper (Fig. Boundaries): "From the dashed line ... Straight state - Controlled state"
    from friwalk_verify.hybrid.simulation import simulate

    d = math.pi / 3
    for l0 in (0.6, 1.0, 2.0, 3.0, 6.0):
        for sign in (1.0, -1.0):
            tr = simulate(approach_angle=d, l=sign * l0, theta=-sign * d)
            expected = ("GO_STRAIGHT", "TURN_LEFT" if sign > 0 else "TURN_RIGHT")
            assert tuple(a.value for a in tr.segments) == expected, (sign * l0, tr.segments)
            np.testing.assert_allclose(tr.final, (0.0, 0.0), atol=1e-9)
