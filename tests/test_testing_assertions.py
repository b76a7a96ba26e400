"""The ``assert_*`` helpers: pass silently on good results, readable AssertionError otherwise."""

from __future__ import annotations

import importlib.util
import sys
import types
from typing import Any

import numpy as np
import pytest

from friwalk_verify.outcomes import Outcome, Status
from friwalk_verify.testing import (
    assert_batch_converges,
    assert_delta_verified,
    assert_feasible,
    assert_trajectory_converges,
    assert_turn_demand_margin,
)


def report(verdict: str, feasible: bool, bound: float) -> Any:
    proved = Outcome(status=Status.PROVED, method="fake", detail="fake proof")
    refuted = Outcome(status=Status.REFUTED, method="fake", counterexample={"l": -1.0},
                      detail="l*delta(l) = -0.76 at l = -1")
    return types.SimpleNamespace(
        verdict=verdict, feasible=feasible,
        feasibility=proved if feasible else Outcome(status=Status.REFUTED, method="fake",
                                                   counterexample={"l": 0.3},
                                                   detail="|u_eq| = 1.67 > 1 at l = 0.3"),
        turn_demand_bound=bound, turn_demand_max=bound - 1e-4, turn_demand_argmax=0.58,
        infeasible_intervals=() if feasible else ((0.2, 0.5),),
        hypotheses={"sign": proved if verdict != "refuted" else refuted},
        lyapunov={"manifold": proved})


@pytest.fixture
def fake_verify(monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    reports = {"pi*tanh(l)/2": report("verified", True, 0.8356),
               "-pi*tanh(l)/2": report("refuted", True, 0.8356),
               "pi*tanh(2*l)/2": report("verified", False, 1.672)}

    def verify(delta: Any, **kw: Any) -> Any:
        return reports[delta.text]

    monkeypatch.setitem(sys.modules, "friwalk_verify.check.verify",
                        types.SimpleNamespace(verify=verify))
    return reports


def test_verified_delta_passes_and_returns_the_report(fake_verify: dict) -> None:
    assert assert_delta_verified("pi/2*tanh(l)") is fake_verify["pi*tanh(l)/2"]
    assert assert_feasible("pi/2*tanh(l)").feasible is True
    assert_turn_demand_margin("pi/2*tanh(l)", 0.16)


def test_failures_say_what_was_required_and_found(fake_verify: dict) -> None:
    with pytest.raises(AssertionError, match=r"delta\(l\) = -pi/2\*tanh\(l\) is not verified "
                       r".*'refuted' \(sign refuted: l\*delta\(l\) = -0.76 at l = -1\)"):
        assert_delta_verified("-pi/2*tanh(l)")
    with pytest.raises(AssertionError,
                       match=r"not proved feasible on l in \[-10.0, 10.0\]: refuted: "
                       r"\|u_eq\| = 1.67 > 1 at l = 0.3; infeasible on \[\[0.2, 0.5\]\]"):
        assert_feasible("pi/2*tanh(2*l)")
    with pytest.raises(AssertionError, match=r"margin 1 - max \|u_eq\| >= 0.1644 .* below the "
                       r"required 0.2"):
        assert_turn_demand_margin("pi/2*tanh(l)", 0.2)


def test_trajectory_and_batch_assertions() -> None:
    good = types.SimpleNamespace(converged=True)
    assert assert_trajectory_converges(good) is good
    bad = types.SimpleNamespace(converged=False, ys=np.array([[2.0, 0.5], [1.0, 0.1]]),
                                final=(1.0, 0.1), ts=np.array([0.0, 30.0]), switches=4)
    with pytest.raises(AssertionError, match=r"from \(l, theta\) = \(2, 0.5\) did not converge: "
                       r"final \(l, theta\) = \(1, 0.1\) at tau = 30 after 4 switches"):
        assert_trajectory_converges(bad)
    batch = types.SimpleNamespace(converged_fraction=0.5, n=4,
                                  counterexamples=np.array([[3.0, 1.0], [-3.0, 2.0]]))
    assert assert_batch_converges(batch, min_fraction=0.5) is batch
    with pytest.raises(AssertionError, match=r"2 of 4 trajectories converged \(fraction 0.5\), "
                       r"required 0.75; "
                       r"not converged from \(l, theta\) = \(3, 1\), \(-3, 2\)"):
        assert_batch_converges(batch, min_fraction=0.75)


@pytest.mark.skipif(importlib.util.find_spec("friwalk_verify.check.verify") is None,
                    reason="not available: friwalk_verify.check.verify missing")
def test_real_verifier_verifies_the_paper_delta_and_not_its_negation() -> None:
    report = assert_delta_verified("pi/2*tanh(l)")
    assert report.feasible is True
    with pytest.raises(AssertionError, match="is not verified"):
        assert_delta_verified("-pi/2*tanh(l)")
    with pytest.raises(AssertionError, match="not proved feasible"):
        assert_feasible("pi/2*tanh(2*l)")


@pytest.mark.skipif(importlib.util.find_spec("friwalk_verify.hybrid.simulation") is None,
                    reason="not available: friwalk_verify.hybrid.simulation missing")
def test_real_simulation_of_the_paper_delta_converges() -> None:
    from friwalk_verify.hybrid.simulation import simulate, simulate_batch

    assert_trajectory_converges(simulate(delta="pi/2*tanh(l)", l=2.0, theta=0.0))
    states = np.array([[1.0, 0.0], [-2.0, 1.0], [3.0, -2.0]])
    assert_batch_converges(simulate_batch(delta="pi/2*tanh(l)", initial_states=states))
