r"""Evaluate the properties a project file requires of each δ candidate.

Each requirement of :mod:`friwalk_verify.ci.config` becomes one frozen
:class:`PropertyResult`: the measured value, the bound, pass / fail, and how the value was
obtained (:class:`~friwalk_verify.outcomes.Status`: proved, refuted, inconclusive or sampled
evidence).  Nothing here verifies or simulates by itself; it calls

* :func:`friwalk_verify.check.verify.verify` for ``verified``, ``feasible`` and
  ``turn_demand_margin`` (the turn demand on the approach manifold, eq. ``kin`` with
  ``theta_tilde = -delta``: ``u_eq = delta' sin delta + kappa cos delta / (1 - kappa l)``,
  feasible where ``|u_eq| <= 1``; paper: ``|delta_dot| <= v/R`` in the proof of
  ``th:StabProof``);
* :func:`friwalk_verify.hybrid.simulation.simulate_batch` for ``converged_fraction`` (exact
  semantics) and ``switching_rate`` (sampled-data semantics);
* :func:`friwalk_verify.optimal.dubins_line.dubins_to_line` (closed form) for ``length_ratio``.

The simulator runs on a straight path, so a candidate's ``curvature`` bound enters only the
three ``verify`` properties; the sampled ones say "straight path" in their method.

A property whose evaluation raised is an **error**: never a pass,
and never the "expected failure" of a candidate marked ``expect = "fail"``.  Sampled
properties draw their initial states with :meth:`Requirement.initial_states
<friwalk_verify.ci.config.Requirement.initial_states>` (uniform, ``default_rng(seed)``), so a run
is deterministic for fixed seeds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from friwalk_verify.budget import Budget, BudgetExhausted, backstop, check_timeout
from friwalk_verify.ci.config import Candidate, ProjectConfig, Requirement
from friwalk_verify.ci.evaluators import (
    EVALUATORS,
    PropertyContext,
)
from friwalk_verify.ci.results import CandidateResult, ProjectResult, PropertyResult
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.outcomes import PropertyOutcome, Status

__all__ = [
    "PropertyResult",
    "CandidateResult",
    "ProjectResult",
    "evaluate_candidate",
    "evaluate_project",
]


def _evaluate(ctx: PropertyContext, req: Requirement, budget: Budget) -> PropertyResult:
    status = Status.NOT_RUN
    own = budget if req.timeout is None else Budget.start(min(req.timeout, budget.remaining()))
    try:
        own.check(f"{ctx.candidate.name}.{req.name}")
        with backstop(own, grace=0.0):
            return EVALUATORS[req.name](ctx, req)
    except BudgetExhausted as exc:  # inconclusive, never a pass and never a failure
        seconds = exc.seconds
        detail, method = (f"not decided: the time budget of {seconds:g} s ran out "
                          f"({exc.stage})", "n/a")
        status = Status.INCONCLUSIVE
    except Exception as exc:  # a dependency's failure is this property's error, never a pass
        detail, method = f"evaluation failed: {type(exc).__name__}: {exc}", "n/a"
    return PropertyResult(candidate=ctx.candidate.name, name=req.name, bound=req.bound_text(),
                          line=req.line, measured=None, measured_text="error", passed=False,
                          error=True, status=status, method=method, detail=detail)


def _with_outcome(p: PropertyResult, expect: str, any_failed: bool) -> PropertyResult:
    if p.error:
        outcome = PropertyOutcome.ERROR
    elif expect == "pass":
        outcome = PropertyOutcome.PASSED if p.passed else PropertyOutcome.FAILED
    elif not p.passed:
        outcome = PropertyOutcome.XFAILED
    else:
        outcome = PropertyOutcome.PASSED if any_failed else PropertyOutcome.XPASSED
    return replace(p, outcome=outcome)


def evaluate_candidate(
    candidate: Candidate,
    *,
    params: WalkerParameters,
    seed: int = 0,
    progress: Callable[[str], None] | None = None,
    budget: Budget | None = None,
) -> CandidateResult:
    """Evaluate every requirement of one candidate (in the order of the project file).

    Parameters
    ----------
    candidate : Candidate
    params : WalkerParameters
    seed : int
        Seed handed to ``verify`` (sampled properties carry their own).
    progress : callable, optional
        Called with ``"<candidate>.<property>"`` after each property.
    budget : Budget, optional
        Time budget of the whole run; a property's own ``timeout`` narrows it.  A property not
        decided in time is an ``error`` with status *inconclusive*.
    """
    budget = budget or Budget.unlimited()
    ctx = PropertyContext(candidate=candidate, params=params, seed=seed)
    raw = []
    for req in candidate.requirements:
        raw.append(_evaluate(ctx, req, budget))
        if progress is not None:
            progress(f"{candidate.name}.{req.name}")
    any_failed = any(not p.passed and not p.error for p in raw)
    props = tuple(_with_outcome(p, candidate.expect, any_failed) for p in raw)
    return CandidateResult(name=candidate.name, expect=candidate.expect,
                           delta=candidate.delta.text, properties=props)


def evaluate_project(
    config: ProjectConfig, *, progress: Callable[[str], None] | None = None,
    timeout: float | None = None,
) -> ProjectResult:
    """Evaluate every candidate of a project file; deterministic for the file's seeds.

    ``timeout`` (s) bounds the whole run; properties not decided by then are inconclusive.
    """
    budget = Budget.start(check_timeout("timeout", timeout))
    results = tuple(
        evaluate_candidate(c, params=config.params, seed=config.seed, progress=progress,
                           budget=budget)
        for c in config.candidates
    )
    return ProjectResult(source=config.source, candidates=results)
