r"""The straight-path OCP's settings and result, and the exact rollout of a bang-bang solution.

:class:`OcpSettings` (discretisation and IPOPT options) goes into
:func:`~friwalk_verify.optimal.ocp.solve_approach_ocp`, which returns an
:class:`OptimalApproach`; :func:`exact_rollout` replays its piecewise-constant controls by the
exact arc flow (eq. ``kin``, normalised), the second route that checks every solution.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import ArrayFields, Serialised, SolverStatus

__all__ = ["OcpSettings", "IpoptSolution", "OptimalApproach", "ipopt_fields", "exact_rollout"]


@dataclass(frozen=True, kw_only=True)
class OcpSettings:
    """Discretisation and solver options of the straight-path OCP.

    Attributes
    ----------
    phases : int
        Number of control phases, each of free duration (one per piece of the warm start).
    per_phase : int
        Shooting intervals per phase (uniform within a phase); ``N = phases * per_phase``.
    substeps : int
        RK4 steps ``M`` per interval.
    max_length : float
        Upper bound on each phase's normalised duration (raised to twice the warm start's
        length when that is larger).
    max_iter : int
        IPOPT iteration limit.
    tol : float
        IPOPT convergence tolerance.
    defect_tolerance : float
        Largest accepted terminal error of the exact re-integration (normalised units).
    """

    phases: int = 4
    per_phase: int = 12
    substeps: int = 2
    max_length: float = 20.0
    max_iter: int = 300
    tol: float = 1e-10
    defect_tolerance: float = 1e-5

    def __post_init__(self) -> None:
        for name in ("phases", "per_phase", "substeps", "max_iter"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise InvalidArgument(name, value, "a positive integer")
        for name in ("max_length", "tol", "defect_tolerance"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
                raise InvalidArgument(name, value, "a positive finite number")


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)  # holds arrays: no elementwise ==
class IpoptSolution(Serialised, ArrayFields):
    """What IPOPT returned for one OCP, and whether the solution passed its checks (the part
    shared by :class:`OptimalApproach` and
    :class:`~friwalk_verify.optimal.ocp_curved.CurvedOptimalApproach`).

    Attributes
    ----------
    success : bool
        ``True`` iff IPOPT returned ``Solve_Succeeded`` and every check of the solution passed.
    status : SolverStatus
        ``OPTIMAL`` on success, else IPOPT's return status, or the first check that failed.
    return_status : str
        IPOPT's return status, verbatim (``solver.stats()["return_status"]``).
    iterations : int
        IPOPT iterations (``solver.stats()["iter_count"]``).
    length : float or None
        Optimal normalised length; ``None`` unless ``success``.
    ts : ndarray, shape (N + 1,)
        Normalised times of the shooting nodes.
    ys : ndarray, shape (N + 1, dim)
        Node states.
    controls : ndarray, shape (N,)
        Turn demand of each interval.
    solve_seconds : float
        Wall time of the IPOPT call (not part of ``to_dict``, which is deterministic).
    """

    success: bool
    status: SolverStatus
    return_status: str
    iterations: int
    length: float | None
    ts: np.ndarray
    ys: np.ndarray
    controls: np.ndarray
    solve_seconds: float = field(default=0.0, compare=False)

    @property
    def solver(self) -> dict[str, Any]:
        """The ``solver`` object of the JSON: name, return status, iterations, success."""
        return {"name": "ipopt", "return_status": self.return_status,
                "iterations": self.iterations, "success": self.success}


def ipopt_fields(stats: Mapping[str, Any], phase_t: np.ndarray, per_phase: int,
                 checks: Sequence[tuple[bool, SolverStatus]]) -> dict[str, Any]:
    """The :class:`IpoptSolution` fields of a solve (all but the node arrays): IPOPT's
    ``stats``, the phase durations ``phase_t`` (``per_phase`` intervals each) and the checks
    of the solution, ``(passed, status if not)`` in order."""
    return_status = str(stats.get("return_status", "unknown"))
    solved = return_status == "Solve_Succeeded"
    failed = next((status for passed, status in checks if not passed), None)
    success = solved and failed is None
    status = (SolverStatus.OPTIMAL if success else
              SolverStatus(return_status) if not solved else failed)
    return {"success": success, "status": status, "return_status": return_status,
            "iterations": int(stats.get("iter_count", -1)),
            "length": float(phase_t.sum()) if success else None,
            "ts": np.concatenate([[0.0], np.cumsum(np.repeat(phase_t / per_phase, per_phase))])}


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)  # holds arrays: no elementwise ==
class OptimalApproach(IpoptSolution, ArrayFields):
    """Result of one OCP solve on the straight path (:class:`IpoptSolution`, and:).

    The check of the solution: the exact re-integration of the controls ends on the path
    within ``defect_tolerance`` (else ``status`` is ``DEFECT_CHECK_FAILED``).

    Attributes
    ----------
    l, theta : float
        Initial state (``theta`` wrapped to ``[-pi, pi)``).
    ys : ndarray, shape (N + 1, 2)
        Node states ``(l_tilde, theta_tilde)`` (heading not wrapped).
    durations : ndarray, shape (N,)
        Duration of each interval.
    defect : float
        Terminal error of the exact re-integration of ``controls`` over ``durations``.
    warm_start : str
        Where the initial guess came from (``"dubins"``, ``"hybrid"``, ``"pieces"``, ``"cold"``).
    """

    l: float
    theta: float
    durations: np.ndarray
    defect: float
    warm_start: str

    #: The JSON object; ``to_dict(trajectory=True)`` adds the node arrays.
    JSON_FIELDS = ("l", "theta", "status", "length", "solver", "defect", "warm_start")
    JSON_OPTIONS = {"trajectory": ("ts", "ys", "controls")}


def exact_rollout(
    l: float, theta: float, controls: np.ndarray, durations: np.ndarray
) -> np.ndarray:
    """States at the interval ends under piecewise-constant ``u``, by the exact flow.

    For ``u != 0`` the motion is an arc of radius ``1/|u|``:
    ``l(h) = l_0 - (cos(theta_0 + u h) - cos(theta_0))/u``; for ``u = 0`` a straight line.
    Returns shape ``(N + 1, 2)``.
    """
    out = np.empty((len(controls) + 1, 2))
    out[0] = l, theta
    for k, (u, h) in enumerate(zip(controls, durations, strict=False)):
        th1 = theta + u * h
        if abs(u * h) > 1e-9:
            l = l - (math.cos(th1) - math.cos(theta)) / u
        else:  # second-order expansion of the arc, exact as u h -> 0
            l = l + h * math.sin(theta + u * h / 2.0)
        theta = th1
        out[k + 1] = l, theta
    return out
