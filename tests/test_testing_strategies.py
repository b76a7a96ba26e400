"""The Hypothesis strategies shipped for users: ranges, hypotheses of th:StabProof, feasibility."""

from __future__ import annotations

import importlib.util
import math

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import turn_demand_on_manifold
from friwalk_verify.testing import strategies as fst

GRID = np.linspace(-20.0, 20.0, 8001)


@given(fst.initial_states(l_range=(-2.0, 3.0), theta_range=(-1.0, 1.0)))
def test_initial_states_lie_in_their_box(state: tuple[float, float]) -> None:
    l, theta = state
    assert -2.0 <= l <= 3.0 and -1.0 <= theta < 1.0


@given(fst.initial_state_arrays(min_size=2, max_size=5))
def test_initial_state_arrays_have_the_batch_layout(states: np.ndarray) -> None:
    assert states.dtype == float and states.ndim == 2 and states.shape[1] == 2
    assert 2 <= len(states) <= 5
    assert np.all(np.abs(states[:, 0]) <= 5.0) and np.all(states[:, 1] < math.pi)


@given(fst.poses(x_range=(0.0, 1.0)))
def test_poses_are_in_range(pose: tuple[float, float, float]) -> None:
    x, y, theta = pose
    assert 0.0 <= x <= 1.0 and -10.0 <= y <= 10.0 and -math.pi <= theta < math.pi


@given(fst.approach_angles())
def test_approach_angles_are_inside_zero_pi(delta: float) -> None:
    assert 0.0 < delta < math.pi


@settings(max_examples=30)
@given(fst.approach_functions())
def test_every_family_member_meets_the_hypotheses_of_the_stability_theorem(
    delta: ApproachFunction,
) -> None:
    v, s = delta.value(GRID), delta.slope(GRID)
    assert np.all(np.isfinite(v)) and np.all(np.abs(v) < math.pi)
    assert np.allclose(delta.value(-GRID), -v, atol=1e-12)  # odd
    nonzero = GRID != 0.0
    assert np.all(GRID[nonzero] * v[nonzero] > 0.0)  # l delta(l) > 0
    assert np.all(s >= 0.0)  # non-decreasing
    # the slope is the derivative: central differences, a second route
    h = 1e-6
    fd = (delta.value(GRID + h) - delta.value(GRID - h)) / (2 * h)
    assert np.allclose(fd, s, rtol=1e-5, atol=1e-7)


@settings(max_examples=30)
@given(fst.approach_functions(feasible=True))
def test_feasible_members_have_turn_demand_at_most_one(delta: ApproachFunction) -> None:
    u = turn_demand_on_manifold(delta.value(GRID), delta.slope(GRID))
    assert np.max(np.abs(u)) <= 1.0 + 1e-12
    # the sufficient condition itself: max |delta'| <= 1
    assert np.max(np.abs(delta.slope(GRID))) <= 1.0 + 1e-12


def test_unrestricted_families_do_reach_infeasible_members() -> None:
    """Without ``feasible=True`` the strategy is not secretly restricted (it finds k a > 1)."""
    from hypothesis import find

    steep = find(fst.approach_functions(families=("tanh",)),
                 lambda d: np.max(np.abs(turn_demand_on_manifold(d.value(GRID),
                                                                 d.slope(GRID)))) > 1.0,
                 settings=settings(derandomize=True, database=None, max_examples=200,
                                   phases=[Phase.generate]))
    assert np.max(np.abs(steep.slope(GRID))) > 1.0


@pytest.mark.parametrize(
    "call",
    [
        lambda: fst.initial_states(l_range=(1.0, 0.0)),
        lambda: fst.initial_states(theta_range=(0.0, math.inf)),
        lambda: fst.poses(x_range="ab"),
        lambda: fst.approach_angles(low=0.0),
        lambda: fst.approach_functions(families=("cubic",)),
        lambda: fst.approach_functions(families=()),
    ],
)
def test_bad_strategy_arguments_raise_invalid_argument(call: object) -> None:
    with pytest.raises(InvalidArgument):
        call()  # type: ignore[operator]


@given(st.data())
def test_family_parameters_are_exact_and_reparse(data: st.DataObject) -> None:
    delta = data.draw(fst.approach_functions())
    again = ApproachFunction.parse(delta.text)  # the canonical text goes through the parser
    assert np.allclose(again.value(GRID[::100]), delta.value(GRID[::100]), atol=1e-12)


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("friwalk_verify.check.verify") is None,
                    reason="not available: friwalk_verify.check.verify missing")
@settings(max_examples=5)
@given(fst.approach_functions(feasible=True))
def test_feasible_family_members_are_verified_and_feasible_by_the_certifier(
    delta: ApproachFunction,
) -> None:
    """Second route: the interval certifier agrees with the strategy's guarantees."""
    from friwalk_verify.testing import assert_delta_verified, assert_feasible

    assert_delta_verified(delta, domain=(-5.0, 5.0))
    assert_feasible(delta, domain=(-5.0, 5.0))
