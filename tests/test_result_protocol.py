"""One result protocol (issue 22): typed certificates in the report, one serialisation.

The second route for the JSON is the hand-written ``to_dict`` each result had before the
generic :class:`~friwalk_verify.outcomes.Serialised` replaced it, copied here as the reference:
``to_dict()`` must equal it key for key and in order, on a verified and on a refuted design.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import pytest

from friwalk_verify.certify.closed_loop.result import ClosedLoopCertificate
from friwalk_verify.check.evidence import SimulationEvidence
from friwalk_verify.check.gain import GainCertificate
from friwalk_verify.check.verify import verify
from friwalk_verify.optimal.ocp_result import ipopt_fields
from friwalk_verify.outcomes import Outcome, Serialised, SolverStatus, Status, json_ready


def _old_outcome(o: Outcome) -> dict[str, Any]:
    return {"status": o.status.value, "method": o.method, "margin": json_ready(o.margin),
            "counterexample": json_ready(o.counterexample), "detail": o.detail,
            **({"extra": json_ready(o.extra)} if o.extra else {}),
            **({"scope": o.scope} if o.scope else {})}


def _old_closed_loop(c: ClosedLoopCertificate) -> dict[str, Any]:
    return {
        "status": c.status.value, "method": c.method,
        "claim": "every start in domain x [-pi, pi) stays in region x [-pi, pi) and "
        "converges to the origin (exact semantics; paths: "
        + (f"every path with |kappa| <= {c.kappa_max:g}" if c.kappa_max else "straight") + ")",
        "kappa_max": c.kappa_max, "domain": list(c.domain), "region": list(c.region),
        "ball": c.ball, "boxes_decided": c.boxes_decided, "boxes_undecided": c.boxes_undecided,
        "manifold_cells": c.manifold_cells,
        "basin": None if c.basin is None else list(c.basin),
        "reaching_time_bound": json_ready(c.reaching_time_bound),
        "ball_time_bound": json_ready(c.ball_time_bound), "switch_bound": c.switch_bound,
        "counterexample": json_ready(c.counterexample),
        "undecided_boxes": [list(b) for b in c.undecided_boxes[:200]], "detail": c.detail,
        "elapsed": round(c.elapsed, 3), "effort": c.effort, "evaluations": c.evaluations,
        "backstop": c.backstop, "undecided_regions": [list(b) for b in c.undecided_regions],
        "reasons": dict(sorted(c.reasons.items())),
        "proved_subdomain": None if c.proved_subdomain is None else list(c.proved_subdomain),
        "suggestion": c.suggestion,
    }


def _old_gain(g: GainCertificate) -> dict[str, Any]:
    outcome = Outcome(status=g.status, method=g.method, margin=g.margin,
                      counterexample=g.counterexample, detail=g.detail, extra=g.extra,
                      scope=g.scope)
    return {**_old_outcome(outcome), "k_feasible": g.k_feasible, "k_infeasible": g.k_infeasible}


def _old_simulation(s: SimulationEvidence) -> dict[str, Any]:
    if s.status is not Status.SAMPLED:
        return {"status": s.status.value, "method": s.method, "detail": s.detail}
    assert s.counterexamples is not None
    return {"status": s.status.value, "method": s.method, "n": s.n, "seed": s.seed,
            "initial_l": list(s.initial_l or ()), "initial_theta": list(s.initial_theta or ()),
            "converged_fraction": s.converged_fraction, "not_converged": s.not_converged,
            "counterexamples": [list(c) for c in s.counterexamples], "detail": s.detail}


@pytest.fixture(scope="module", params=["pi/2*tanh(l)", "-pi/2*tanh(l)"])
def report(request: pytest.FixtureRequest) -> Any:
    return verify(request.param, sample=8, seed=1)


def test_the_report_holds_typed_certificates_and_their_json_is_unchanged(report: Any) -> None:
    assert isinstance(report.closed_loop, ClosedLoopCertificate)
    assert isinstance(report.largest_feasible_gain, GainCertificate)
    assert isinstance(report.simulation, SimulationEvidence)
    data = report.to_dict()
    for key, old in (("closed_loop", _old_closed_loop(report.closed_loop)),
                     ("largest_feasible_gain", _old_gain(report.largest_feasible_gain)),
                     ("simulation", _old_simulation(report.simulation)),
                     ("feasibility", _old_outcome(report.feasibility))):
        assert list(data[key].items()) == list(json_ready(old).items()), key
    for group in ("hypotheses", "printed_theorem", "lyapunov"):
        assert data[group] == {k: _old_outcome(v) for k, v in getattr(report, group).items()}
    json.dumps(data, allow_nan=False)  # strict JSON: no NaN or Infinity anywhere


def test_the_two_designs_have_the_verdicts_they_are_known_to_have(report: Any) -> None:
    # tanh is verified (one-revolution lemma), its negation turns away from the path
    closed = report.closed_loop
    if report.expression.startswith("-"):
        assert report.verdict == "refuted" and closed.status is Status.REFUTED
        assert closed.counterexample["kind"] == "leaves region"
    else:
        assert report.verdict == "verified" and closed.status is Status.PROVED
        assert report.simulation.converged_fraction == 1.0


@dataclass(frozen=True, kw_only=True)
class _Run(Serialised):
    n: int
    ts: tuple[float, ...] = ()
    note: str = ""

    @property
    def twice(self) -> int:
        return 2 * self.n

    JSON_FIELDS = ("n", "twice", "note")
    JSON_KEYS = {"n": "count"}
    JSON_OPTIONAL = frozenset({"note"})
    JSON_OPTIONS = {"samples": ("ts",)}


def test_serialised_renames_derives_omits_and_adds_on_request() -> None:
    assert _Run(n=2).to_dict() == {"count": 2, "twice": 4}  # the note at its default is left out
    assert _Run(n=2, note="x").to_dict() == {"count": 2, "twice": 4, "note": "x"}
    assert _Run(n=1, ts=(0.0, math.inf)).to_dict(samples=True) == {
        "count": 1, "twice": 2, "ts": [0.0, None]}
    assert _Run(n=1, ts=(0.5,)).to_dict(samples=False) == {"count": 1, "twice": 2}
    with pytest.raises(TypeError, match="trajectory"):
        _Run(n=1).to_dict(trajectory=True)


def test_solver_status_keeps_every_word_of_the_solver() -> None:
    assert SolverStatus("optimal") is SolverStatus.OPTIMAL
    odd = SolverStatus("solver_error: the LP solver crashed")  # not a listed member
    assert isinstance(odd, SolverStatus) and str(odd) == "solver_error: the LP solver crashed"
    assert json.dumps({"status": odd}) == '{"status": "solver_error: the LP solver crashed"}'
    assert f"{SolverStatus.DEFECT_CHECK_FAILED}" == "Defect_Check_Failed"


@pytest.mark.parametrize(("return_status", "checks", "status", "success"), [
    ("Solve_Succeeded", [(True, SolverStatus.DEFECT_CHECK_FAILED)], SolverStatus.OPTIMAL, True),
    ("Solve_Succeeded", [(False, SolverStatus.DEFECT_CHECK_FAILED)],
     SolverStatus.DEFECT_CHECK_FAILED, False),
    ("Solve_Succeeded", [(True, SolverStatus.TUBE_CONSTRAINT_ACTIVE),
                         (False, SolverStatus.TERMINAL_CHECK_FAILED)],
     SolverStatus.TERMINAL_CHECK_FAILED, False),
    ("Solve_Succeeded", [(False, SolverStatus.TUBE_CONSTRAINT_ACTIVE),
                         (False, SolverStatus.TERMINAL_CHECK_FAILED)],
     SolverStatus.TUBE_CONSTRAINT_ACTIVE, False),
    ("Maximum_Iterations_Exceeded", [(True, SolverStatus.DEFECT_CHECK_FAILED)],
     SolverStatus.MAXIMUM_ITERATIONS_EXCEEDED, False),
    ("Diverging_Iterates", [], "Diverging_Iterates", False),
])
def test_an_ocp_status_is_optimal_only_when_solved_and_checked(
        return_status: str, checks: list[tuple[bool, SolverStatus]], status: str,
        success: bool) -> None:
    import numpy as np

    phase_t = np.array([0.5, 1.5])
    out = ipopt_fields({"return_status": return_status, "iter_count": 7}, phase_t, 2, checks)
    assert out["status"] == status and isinstance(out["status"], SolverStatus)
    assert out["success"] is success and out["iterations"] == 7
    assert out["length"] == (2.0 if success else None)
    assert out["ts"].tolist() == [0.0, 0.25, 0.5, 1.25, 2.0]  # two intervals per phase


def test_a_failed_synthesis_writes_strict_json() -> None:
    # the knots of a synthesis that stops before its LP are NaN: null in the JSON (JSON has no
    # NaN), as every non-finite number of every output; the status keeps its word
    from friwalk_verify.optimal.synthesis import synthesize_delta

    result = synthesize_delta(domain=(-1.0, 1.0), margin=0.1, curvature=3.0, verify=False)
    data = result.to_dict()
    assert result.status is SolverStatus.INFEASIBLE_AT_ORIGIN and result.text is None
    assert data["status"] == "infeasible_at_origin" and data["delta"] is None
    assert data["cos_delta"] and all(v is None for v in data["cos_delta"])
    json.dumps(data, allow_nan=False)


def test_a_result_that_holds_arrays_shows_them_by_shape_not_values() -> None:
    """``outcomes.ArrayFields``: a batch of 5000 runs prints in one short line; a field declared
    ``repr=False`` stays hidden; the generated dataclass repr would print the values."""
    import numpy as np

    from friwalk_verify.hybrid.trajectory import BatchResult
    from friwalk_verify.outcomes import ArrayFields

    n = 5000
    batch = BatchResult(n=n, initial_states=np.zeros((n, 2)), converged=np.ones(n, bool),
                        converged_fraction=1.0, time=np.full(n, 0.123456789), length=np.zeros(n),
                        switches=np.zeros(n, np.int64), counterexamples=np.zeros((0, 2)),
                        final=np.zeros((n, 2)), semantics="exact", options={"secret": 1})
    text = repr(batch)
    assert type(batch).__repr__ is ArrayFields.__repr__
    assert "time=<ndarray float64 (5000,)>" in text and "converged=<ndarray bool (5000,)>" in text
    assert "0.123456789" not in text and "secret" not in text  # values; a repr=False field
    assert text.startswith("BatchResult(n=5000, ") and len(text) < 700
