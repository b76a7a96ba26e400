"""The CasADi/IPOPT OCP against the closed-form Dubins-to-line optimum; failures stay failures."""

from __future__ import annotations

import math

import numpy as np
import pytest

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.optimal.dubins_line import candidate_paths, dubins_to_line
from friwalk_verify.optimal.ocp import OcpSettings, exact_rollout, solve_approach_ocp
from friwalk_verify.optimal.ocp_check import OCP_TOLERANCE, ocp_cross_check


def _states(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-4.0, 4.0, n), rng.uniform(-math.pi, math.pi, n)])


def test_ocp_matches_closed_form_on_200_seeded_states():
    check = ocp_cross_check(_states(200, 20261213))
    bad = [
        (tuple(s), st, e)
        for s, st, e in zip(check.states, check.statuses, check.relative_error, strict=False)
        if st != "optimal" or not e < OCP_TOLERANCE
    ]
    assert not bad, f"OCP failed or disagreed with the closed form on {len(bad)} states: {bad[:5]}"
    assert check.outcome.status.value == "sampled evidence"
    assert not check.below_closed_form


def test_multistart_detects_local_optima_and_never_beats_the_closed_form():
    check = ocp_cross_check(_states(25, 7), multistart=True)
    # starting from the second-shortest extremal word, IPOPT stays in that (worse) extremal:
    # such solves must be reported as local optima, not silently accepted
    assert any(e["start"] == "second-word" for e in check.local_optima)
    for e in check.local_optima:
        assert e["ocp_length"] > e["closed_form"] * (1 + OCP_TOLERANCE)
    assert check.below_closed_form == ()
    # every start is accounted for: converged (at or above the optimum) or a reported failure
    assert all(f["status"] != "optimal" for f in check.failures)


def test_every_ocp_local_optimum_is_a_closed_form_extremal():
    # second route for the non-optimal extremals too: wherever multi-start IPOPT stops, its
    # length is that of one of the Pontryagin candidate words (C, CC, CCC, CSC)
    check = ocp_cross_check(_states(25, 11), multistart=True)
    assert check.local_optima
    for e in check.local_optima:
        lengths = np.array([p.length for p in candidate_paths(e["l"], e["theta"])])
        assert np.min(np.abs(lengths - e["ocp_length"]) / lengths) < 1e-4, e


def test_escapes_a_non_minimal_extremal():
    # from (3, 0.5) the CC word (length 4.833) is an extremal but not a local minimum; started
    # there, IPOPT reaches the optimum RSL (4.764)
    second = candidate_paths(3.0, 0.5)[1]
    assert second.word == "RL"
    res = solve_approach_ocp(3.0, 0.5, warm_start=second)
    assert res.success
    assert res.length == pytest.approx(dubins_to_line(3.0, 0.5).length, rel=1e-5)


def test_non_converged_solve_is_a_failure_with_ipopt_status():
    res = solve_approach_ocp(2.0, 1.0, warm_start="cold", settings=OcpSettings(max_iter=2))
    assert not res.success
    assert res.status == "Maximum_Iterations_Exceeded" == res.return_status
    assert res.length is None
    d = res.to_dict()
    assert d["length"] is None and d["status"] == "Maximum_Iterations_Exceeded"
    assert d["solver"]["return_status"] == "Maximum_Iterations_Exceeded"
    assert d["solver"]["iterations"] == 2


def test_result_trajectory_is_consistent_with_exact_flow():
    res = solve_approach_ocp(-2.5, 2.0)
    assert res.success and res.status == "optimal"
    assert res.ts[-1] == pytest.approx(res.length)
    assert np.all(np.abs(res.controls) <= 1.0 + 1e-7)  # IPOPT relaxes bounds by 1e-8
    roll = exact_rollout(res.l, res.theta, res.controls, res.durations)
    assert np.max(np.abs(roll - res.ys)) < 1e-5
    assert res.defect < 1e-5


def test_hybrid_trajectory_warm_start_pieces():
    # a duck-typed hybrid Trajectory (issue #4 contract: segments, switch_times, ts)
    from friwalk_verify.conventions import Action

    class FakeTrajectory:
        segments = (Action.TURN_RIGHT, Action.GO_STRAIGHT, Action.TURN_LEFT)
        switch_times = np.array([math.pi / 2, math.pi / 2 + 2.0])
        ts = np.array([0.0, math.pi + 2.0])

    res = solve_approach_ocp(4.0, 0.0, warm_start=FakeTrajectory())
    assert res.warm_start == "hybrid" and res.success
    assert res.length == pytest.approx(2.0 + math.pi, rel=1e-6)


def test_bad_settings_and_warm_start_are_input_errors():
    with pytest.raises(InvalidArgument, match="per_phase"):
        OcpSettings(per_phase=0)
    with pytest.raises(InvalidArgument, match="warm_start"):
        solve_approach_ocp(1.0, 0.0, warm_start="nonsense")


@pytest.mark.skipif(
    __import__("importlib").util.find_spec("friwalk_verify.hybrid.simulation") is None,
    reason="friwalk_verify.hybrid.simulation (issue #4) is not importable",
)
@pytest.mark.parametrize("delta", [math.pi / 2, math.pi / 3])
def test_warm_start_from_a_simulated_hybrid_trajectory(delta):
    from friwalk_verify.hybrid.simulation import simulate

    traj = simulate(approach_angle=delta, l=4.0, theta=0.3)
    res = solve_approach_ocp(4.0, 0.3, warm_start=traj)
    assert res.success and res.warm_start == "hybrid"
    # from the hybrid manoeuvre (longer for delta = pi/3) IPOPT reaches the optimum
    assert traj.length >= res.length * (1 - 1e-9)
    assert res.length == pytest.approx(dubins_to_line(4.0, 0.3).length, rel=1e-6)
