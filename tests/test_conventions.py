"""The conventions module: wrapping, the delta sign, brakes, parameter validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from friwalk_verify.conventions import (
    TURN_DEMAND,
    Action,
    WalkerParameters,
    approach_heading,
    brake_command,
    wrap_angle,
)
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.kinematics import arc_flow, frenet_rhs


@given(st.floats(-1e4, 1e4))
def test_wrap_angle_lands_in_half_open_interval_and_preserves_angle(a: float) -> None:
    w = float(wrap_angle(a))
    assert -math.pi <= w < math.pi
    assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-9)
    assert math.isclose(math.cos(w), math.cos(a), abs_tol=1e-9)


def test_paper_example_delta_points_towards_the_path() -> None:
    # l > 0 is left of the path; steering to -delta must make l decrease (l' = sin theta).
    for l in (0.3, 1.0, 5.0, -0.3, -1.0, -5.0):
        theta = approach_heading(math.pi / 2 * math.tanh(l))
        dl, _, _ = frenet_rhs(l, theta, 0.0)
        assert np.sign(dl) == -np.sign(l)


def test_brake_command_matches_eq_bangbangbrake() -> None:
    p = WalkerParameters()
    right = brake_command(Action.TURN_RIGHT, p)
    assert (right.b_right, right.c_right, right.b_left, right.c_left) == (5.0, 1.0, 0.0, 0.0)
    stop = brake_command(Action.STOP, p)
    assert (stop.b_right, stop.c_right, stop.b_left, stop.c_left) == (5.0, 1.0, 5.0, 1.0)
    free = brake_command(Action.GO_STRAIGHT, p)
    assert (free.b_right, free.c_right, free.b_left, free.c_left) == (0.0, 0.0, 0.0, 0.0)
    assert TURN_DEMAND[Action.TURN_RIGHT] == -1 and TURN_DEMAND[Action.TURN_LEFT] == 1


@pytest.mark.parametrize(
    ("field", "value"),
    [("speed", 0.0), ("axle_length", -1.0), ("mass", float("nan")), ("wheel_radius", "1")],
)
def test_parameters_reject_bad_values_naming_the_field(field: str, value: object) -> None:
    with pytest.raises(InvalidArgument, match=field):
        WalkerParameters(**{field: value})  # type: ignore[arg-type]


def test_turning_radius_is_half_the_axle() -> None:
    assert WalkerParameters(axle_length=0.7).turning_radius == pytest.approx(0.35)


@given(
    st.floats(-5, 5), st.floats(-math.pi, math.pi), st.sampled_from([-1, 0, 1]), st.floats(0, 3)
)
def test_arc_flow_matches_numerical_integration(l0: float, th0: float, u: int, tau: float) -> None:
    from scipy.integrate import solve_ivp

    sol = solve_ivp(
        lambda t, y: [math.sin(y[1]), u], (0.0, tau), [l0, th0], rtol=1e-11, atol=1e-12
    )
    l, th = arc_flow(l0, th0, u, tau)
    assert float(l) == pytest.approx(sol.y[0, -1], abs=1e-8)
    assert float(th) == pytest.approx(sol.y[1, -1], abs=1e-8)
