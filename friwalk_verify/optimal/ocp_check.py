r"""The numerical OCP against the closed-form optimum, with multi-start local-optimum detection.

:func:`ocp_cross_check` solves :func:`~friwalk_verify.optimal.ocp.solve_approach_ocp` from each
sampled state (cold and warm starts) and compares its length with
:func:`~friwalk_verify.optimal.dubins_line.dubins_to_line`; a relative gap above
:data:`OCP_TOLERANCE` is a different (local) optimum of the OCP, reported, never hidden.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.optimal.approach_length import hybrid_approach_path
from friwalk_verify.optimal.dubins_line import candidate_paths, dubins_to_line
from friwalk_verify.outcomes import ArrayFields, Outcome, Serialised, SolverStatus, Status

__all__ = ["OCP_TOLERANCE", "OcpCrossCheck", "ocp_cross_check"]

#: OCP vs closed form: relative disagreement that counts as a different (local) optimum.
OCP_TOLERANCE = 1e-3


@dataclass(frozen=True, kw_only=True, repr=False, eq=False)  # holds arrays: no elementwise ==
class OcpCrossCheck(Serialised, ArrayFields):
    """The OCP against the closed form, with multi-start local-optimum detection.

    Attributes
    ----------
    states : ndarray, shape (N, 2)
    closed_form : ndarray, shape (N,)
        Closed-form optimum.
    ocp_length : ndarray, shape (N,)
        OCP length warm-started from the closed form (NaN on failure).
    statuses : tuple of SolverStatus
        Solver status of each warm-started solve (``OPTIMAL`` or IPOPT's status).
    relative_error : ndarray, shape (N,)
        ``|ocp - closed| / closed`` (NaN on failure).
    local_optima : tuple of dict
        Converged solves (any start) whose length exceeds the closed form by more than
        ``OCP_TOLERANCE`` relative: the OCP stopped in a worse local optimum.
    below_closed_form : tuple of dict
        Converged solves shorter than the closed form by more than ``OCP_TOLERANCE``: these
        would refute the closed form.
    failures : tuple of dict
        Solves that did not converge (state, start, IPOPT status).
    outcome : Outcome
    """

    states: np.ndarray
    closed_form: np.ndarray
    ocp_length: np.ndarray
    statuses: tuple[SolverStatus, ...]
    relative_error: np.ndarray
    local_optima: tuple[dict[str, Any], ...]
    below_closed_form: tuple[dict[str, Any], ...]
    failures: tuple[dict[str, Any], ...]
    starts: tuple[str, ...]
    outcome: Outcome
    iterations: np.ndarray

    @property
    def n_states(self) -> int:
        """Number of states solved."""
        return int(self.states.shape[0])

    @property
    def converged(self) -> int:
        """Warm-started solves that converged."""
        return int(np.isfinite(self.ocp_length).sum())

    @property
    def max_relative_error(self) -> float | None:
        """Largest relative error over the converged solves (``None`` if none converged)."""
        finite = self.relative_error[np.isfinite(self.relative_error)]
        return float(finite.max()) if finite.size else None

    @property
    def median_iterations(self) -> float:
        """Median IPOPT iterations of the warm-started solves."""
        return float(np.median(self.iterations))

    #: The JSON summary (no arrays).
    JSON_FIELDS = ("n_states", "starts", "converged", "max_relative_error", "median_iterations",
                   "local_optima", "below_closed_form", "failures", "outcome")


def _starts(l: float, th: float, multistart: bool) -> list[tuple[str, Any]]:
    starts: list[tuple[str, Any]] = [("closed-form", dubins_to_line(l, th))]
    if not multistart:
        return starts
    others = candidate_paths(l, th)
    if len(others) > 1:
        starts.append(("second-word", others[1]))
    hyb = hybrid_approach_path(l, th, math.pi / 3) if l != 0.0 else None
    if hyb is not None:
        starts.append(("hybrid-pi/3", list(zip(hyb.controls, hyb.durations, strict=False))))
    starts.append(("cold", "cold"))
    return starts


def ocp_cross_check(
    states: np.ndarray, *, multistart: bool = False, settings: Any = None
) -> OcpCrossCheck:
    """Solve the OCP from each state and compare with the closed form.

    With ``multistart`` every state is also solved from the second-shortest extremal word, the
    hybrid manoeuvre at ``delta = pi/3`` and a cold straight-line guess; every converged length
    that differs from the closed form by more than ``OCP_TOLERANCE`` is reported.
    """
    from friwalk_verify.optimal.ocp import solve_approach_ocp

    states = np.asarray(states, dtype=float)
    closed = np.array([dubins_to_line(l, th).length for l, th in states])
    ocp = np.full(states.shape[0], np.nan)
    iters = np.zeros(states.shape[0], dtype=int)
    statuses: list[SolverStatus] = []
    local, below, failures = [], [], []
    labels: list[str] = []
    for i, (l, th) in enumerate(states):
        for label, start in _starts(float(l), float(th), multistart):
            if label not in labels:
                labels.append(label)
            res = solve_approach_ocp(float(l), float(th), warm_start=start, settings=settings)
            if label == "closed-form":
                statuses.append(res.status)
                iters[i] = res.iterations
            if not res.success:
                failures.append({"l": float(l), "theta": float(th), "start": label,
                                 "status": res.status})
                continue
            assert res.length is not None
            if label == "closed-form":
                ocp[i] = res.length
            rel = (res.length - closed[i]) / max(closed[i], 1e-12)
            entry = {"l": float(l), "theta": float(th), "start": label,
                     "ocp_length": res.length, "closed_form": float(closed[i])}
            if rel > OCP_TOLERANCE:
                local.append(entry)
            elif rel < -OCP_TOLERANCE:
                below.append(entry)
    rel_err = np.abs(ocp - closed) / np.maximum(closed, 1e-12)
    warm_fail = [f for f in failures if f["start"] == "closed-form"]
    warm_local = [e for e in local if e["start"] == "closed-form"]
    method = "CasADi/IPOPT direct multiple shooting vs closed-form Dubins-to-line optimum"
    if below:
        outcome = Outcome(status=Status.REFUTED, method=method, counterexample=below[0],
                          detail="the OCP found a path shorter than the closed form")
    elif warm_fail or warm_local:
        outcome = Outcome(
            status=Status.INCONCLUSIVE,
            method=method,
            detail=f"{len(warm_fail)} warm-started solves failed and {len(warm_local)} ended in "
            "a worse local optimum",
        )
    else:
        outcome = Outcome(
            status=Status.SAMPLED,
            method=method,
            margin=float(OCP_TOLERANCE - np.nanmax(rel_err)),
            detail=f"{states.shape[0]} states: warm-started OCP within {OCP_TOLERANCE:g} relative "
            f"of the closed form; {len(local)} local optima from other starts, "
            f"{len(failures)} failed solves (reported, not used)",
        )
    return OcpCrossCheck(
        states=states,
        closed_form=closed,
        ocp_length=ocp,
        statuses=tuple(statuses),
        relative_error=rel_err,
        local_optima=tuple(local),
        below_closed_form=tuple(below),
        failures=tuple(failures),
        starts=tuple(labels),
        outcome=outcome,
        iterations=iters,
    )
