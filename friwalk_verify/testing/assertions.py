"""``assert_*`` helpers for users' tests: raise :class:`AssertionError` with a readable message.

Each helper calls the library (``verification.verify``, the simulator's results) and turns a
negative outcome into one message that says what was required, what was found and how it was
obtained (proved / refuted / sampled evidence).  They return the underlying result so a test can
inspect it further.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from friwalk_verify.errors import InvalidArgument, check_real
from friwalk_verify.model.approach_function import check_approach_function

__all__ = [
    "assert_delta_verified",
    "assert_feasible",
    "assert_turn_demand_margin",
    "assert_trajectory_converges",
    "assert_batch_converges",
]


def _verify(delta: Any, domain: tuple[float, float], curvature: Any, params: Any,
            seed: int, *, closed_loop: bool = True) -> Any:
    from friwalk_verify.check.verify import verify

    return verify(check_approach_function(delta), domain=domain, curvature=curvature,
                  params=params, simulation=False, seed=seed, gain=False, closed_loop=closed_loop)


def _name(delta: Any) -> str:
    return getattr(delta, "text", None) or str(delta)


def assert_delta_verified(delta: Any, *, domain: tuple[float, float] = (-10.0, 10.0),
                          curvature: Any = None, params: Any = None, seed: int = 0) -> Any:
    """Assert ``verify(delta, ...)`` returns the verdict ``"verified"``; returns the report.

    Examples
    --------
    >>> str(assert_delta_verified("pi/2*tanh(l)").verdict)
    'verified'
    """
    report = _verify(delta, domain, curvature, params, seed)
    from friwalk_verify.outcomes import Status, Verdict

    if report.verdict != Verdict.VERIFIED:

        obligations = {**report.hypotheses, **report.lyapunov}
        why = "; ".join(f"{name} {o.status.value}: {o.detail}" for name, o in obligations.items()
                        if o.status is not Status.PROVED)
        raise AssertionError(
            f"delta(l) = {_name(delta)} is not verified on l in {list(domain)}: verdict "
            f"{str(report.verdict)!r}" + (f" ({why})" if why else ""))
    return report


def assert_feasible(delta: Any, *, domain: tuple[float, float] = (-10.0, 10.0),
                    curvature: Any = None, params: Any = None, seed: int = 0) -> Any:
    """Assert the approach manifold is feasible, ``|u_eq| <= 1`` on ``domain`` (proved).

    Only the feasibility certificate is run (``verify(..., closed_loop=False)``), not the
    closed-loop cover: the returned report's verdict is therefore *inconclusive*."""
    report = _verify(delta, domain, curvature, params, seed, closed_loop=False)
    if report.feasible is not True:
        intervals = [list(iv) for iv in report.infeasible_intervals]
        raise AssertionError(
            f"delta(l) = {_name(delta)} is not proved feasible on l in {list(domain)}: "
            f"{report.feasibility.status.value}: {report.feasibility.detail}"
            + (f"; infeasible on {intervals}" if intervals else ""))
    return report


def assert_turn_demand_margin(delta: Any, margin: float, *,
                              domain: tuple[float, float] = (-10.0, 10.0), curvature: Any = None,
                              params: Any = None, seed: int = 0) -> Any:
    """Assert ``1 - (certified max |u_eq|) >= margin``: the walker keeps ``margin`` of its
    turning authority on the manifold (eq. ``kin``); like :func:`assert_feasible` it runs the
    feasibility certificate only, not the closed-loop cover.  ``margin`` is a number in
    ``[0, 1]``."""
    margin = check_real("margin", margin, low=0.0, high=1.0, expected="a number in [0, 1]")
    report = _verify(delta, domain, curvature, params, seed, closed_loop=False)
    bound = float(report.turn_demand_bound)
    if not 1.0 - bound >= margin:
        raise AssertionError(
            f"delta(l) = {_name(delta)}: turn-demand margin 1 - max |u_eq| >= {1.0 - bound:.6g} "
            f"(certified max |u_eq| <= {bound:.6g}; {report.turn_demand_max:.6g} attained at "
            f"l = {report.turn_demand_argmax:.4g}) is below the required {margin:g}")
    return report


def assert_trajectory_converges(trajectory: Any) -> Any:
    """Assert a simulated trajectory (``simulation.Trajectory``) converged to the path.

    Simulation is sampled evidence for this one initial state, never a proof.
    """
    if not hasattr(trajectory, "converged"):
        raise InvalidArgument("trajectory", trajectory, "a Trajectory (friwalk_verify.simulate)")
    if not bool(trajectory.converged):
        ys = np.asarray(trajectory.ys)
        start = ys[0] if len(ys) else (float("nan"), float("nan"))
        final = tuple(float(v) for v in trajectory.final)
        raise AssertionError(
            f"trajectory from (l, theta) = ({start[0]:.6g}, {start[1]:.6g}) did not converge: "
            f"final (l, theta) = ({final[0]:.6g}, {final[1]:.6g}) at tau = "
            f"{float(np.asarray(trajectory.ts)[-1]):.6g} after {int(trajectory.switches)} switches")
    return trajectory


def assert_batch_converges(batch: Any, *, min_fraction: float = 1.0) -> Any:
    """Assert at least ``min_fraction`` (in ``[0, 1]``) of a ``simulation.BatchResult``
    converged."""
    if not all(hasattr(batch, key) for key in ("converged_fraction", "n", "counterexamples")):
        raise InvalidArgument("batch", batch, "a BatchResult (friwalk_verify.simulate_batch)")
    min_fraction = check_real("min_fraction", min_fraction, low=0.0, high=1.0,
                              expected="a fraction in [0, 1]")
    fraction = float(batch.converged_fraction)
    if not fraction >= min_fraction:
        bad = np.asarray(batch.counterexamples).reshape(-1, 2)
        shown = ", ".join(f"({l:.4g}, {th:.4g})" for l, th in bad[:3])
        raise AssertionError(
            f"{round(fraction * int(batch.n))} of {int(batch.n)} trajectories converged "
            f"(fraction {fraction:.4g}), required {min_fraction:g}"
            + (f"; not converged from (l, theta) = {shown}" if shown else ""))
    return batch
