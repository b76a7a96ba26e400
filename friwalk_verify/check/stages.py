"""Stages of a verification under a time budget: what was decided, and what was not.

:func:`run_stages` runs named stages in order under one
:class:`~friwalk_verify.budget.Budget`.  When the budget runs out (checked between stages, and
by the :func:`~friwalk_verify.budget.backstop` timer inside a long stage), the stage in progress
and every later one are *not decided*: their results are absent and the caller reports them as
inconclusive outcomes built by :func:`undecided`.  Results of finished stages are kept: a
refutation found before the deadline is still a refutation.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

from friwalk_verify.budget import Budget, BudgetExhausted, backstop
from friwalk_verify.outcomes import Outcome, Status

__all__ = ["run_stages", "undecided", "METHOD"]

METHOD = "not decided (time budget)"


def undecided(exhausted: BudgetExhausted | None) -> Outcome:
    """The inconclusive outcome of an obligation the budget left undecided.

    ``exhausted`` is what :func:`run_stages` returned; a stage is missing only when the budget
    ran out, so ``None`` here is a bug and raises :class:`AssertionError`.
    """
    if exhausted is None:
        raise AssertionError("a stage has no result although the budget did not run out")
    return Outcome(
        status=Status.INCONCLUSIVE,
        method=METHOD,
        detail=f"not decided: the time budget of {exhausted.seconds:g} s ran out during "
        f"{exhausted.stage} (raise timeout= to decide it)",
    )


def run_stages(
    stages: Sequence[tuple[str, Callable[[], Any]]],
    budget: Budget,
    results: dict[str, Any] | None = None,
) -> tuple[dict[str, Any], dict[str, float], BudgetExhausted | None]:
    """Run ``stages`` in order until done or the budget is exhausted.

    ``results`` (filled in place, so that a stage can read the results of earlier ones) is a
    new dictionary when not given.

    Returns
    -------
    (results, elapsed, exhausted)
        Results and wall times (s) of the finished stages, and the exhaustion (naming the
        stage in progress) or ``None``.
    """
    import time

    results = {} if results is None else results
    elapsed: dict[str, float] = {}
    current = stages[0][0] if stages else ""
    try:
        with backstop(budget, grace=0.0):
            for name, run in stages:
                current = name
                budget.check(name)
                t0 = time.perf_counter()
                results[name] = run()
                elapsed[name] = time.perf_counter() - t0
    except BudgetExhausted as exc:  # ours, or an enclosing budget's backstop
        if len(results) < len(stages):  # (the timer may fire just after the last stage)
            seconds = budget.seconds if math.isfinite(budget.seconds) else exc.seconds
            return results, elapsed, BudgetExhausted(current, seconds)
    return results, elapsed, None
