r"""The minimum-length approach to a straight path by direct multiple shooting (CasADi + IPOPT).

Normalised unicycle on a straight path (paper, eq. ``kin``; :mod:`friwalk_verify.conventions`):

.. math::

    \min_{u(\cdot),\,T} T \quad\text{s.t.}\quad
    \tilde l' = \sin\tilde\theta,\ \tilde\theta' = u,\ |u| \le 1,\
    (\tilde l, \tilde\theta)(0) = (\tilde l_0, \tilde\theta_0),\
    \tilde l(T) = 0,\ \sin(\tilde\theta(T)/2) = 0.

At unit speed length equals time.  The terminal heading condition ``sin(theta/2) = 0`` accepts
every ``theta = 2 pi k`` with a non-zero gradient.  The control is piecewise constant on ``N``
shooting intervals whose **durations are free** (``0 <= h_k <= h_max``, ``T = sum h_k``), so
the solver can put the bang-bang switches on interval boundaries; each interval is integrated by
``M`` RK4 steps.  After a solve, the controls are re-integrated by the exact arc flow and the
terminal defect is reported; a solve is an answer only if IPOPT returns ``Solve_Succeeded``
**and** that defect is below ``defect_tolerance``.  Anything else is a failure carrying IPOPT's
``return_status`` (never a length).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from friwalk_verify.conventions import TURN_DEMAND, wrap_angle
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.optimal.dubins_line import DubinsLinePath, check_state, dubins_to_line
from friwalk_verify.optimal.ocp_result import (
    OcpSettings,
    OptimalApproach,
    exact_rollout,
    ipopt_fields,
)
from friwalk_verify.outcomes import SolverStatus

__all__ = [
    "solve_approach_ocp",
    "warm_start_pieces",
    # the transcription pieces the curved-path OCP (ocp_curved.py) shares
    "rk4_flow",
    "shooting_defects",
    "variable_bounds",
    "unpack",
    "ipopt_options",
]


def rk4_flow(rhs: Callable[[Any], Any], x: Any, u: Any, h: Any, substeps: int) -> Any:
    """``flow(x, u, h)``: ``substeps`` classical RK4 steps of ``x' = rhs(x)`` over ``h``.

    ``u`` is held constant (a CasADi symbol inside ``rhs``); shared by the straight-path and
    the curved-path OCP (:mod:`~friwalk_verify.optimal.ocp_curved`).
    """
    import casadi as ca

    step = h / substeps
    xk = x
    for _ in range(substeps):
        k1 = rhs(xk)
        k2 = rhs(xk + step / 2 * k1)
        k3 = rhs(xk + step / 2 * k2)
        k4 = rhs(xk + step * k3)
        xk = xk + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("flow", [x, u, h], [xk])


def shooting_defects(flow: Any, X: Any, U: Any, P: Any, per_phase: int) -> Any:
    """Multiple-shooting continuity, ``flow`` over each interval minus the next node (a column).

    ``X`` holds the ``n + 1`` nodes as columns, ``U`` the ``n`` controls and ``P`` the phase
    durations, each split uniformly into ``per_phase`` intervals.
    """
    import casadi as ca

    dim, n = X.size1(), X.size2() - 1
    H = ca.repmat((P / per_phase).T, per_phase, 1)  # (per_phase, phases), column = phase
    H = ca.reshape(H, 1, n)
    ends = flow.map(n)(X[:, :n], U.T, H)
    return ca.reshape(ends - X[:, 1:], dim * n, 1)


def ipopt_options(max_iter: int, tol: float, *, warm: bool) -> dict[str, Any]:
    """Quiet IPOPT; a failure is returned (``error_on_fail`` off) and read from ``stats()``."""
    opts: dict[str, Any] = {
        "ipopt.print_level": 0,
        "print_time": False,
        "ipopt.sb": "yes",
        "ipopt.max_iter": max_iter,
        "ipopt.tol": tol,
        "error_on_fail": False,
    }
    if warm:  # a small initial barrier keeps IPOPT near a good primal guess
        opts["ipopt.mu_init"] = 1e-3
    return opts


def variable_bounds(
    dim: int, used: np.ndarray, phase_t0: np.ndarray, settings: OcpSettings
) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of ``w = (X, U, P)``: nodes free, ``|u| <= 1`` and ``0 <= P <= t_max`` on the
    used phases, ``u = P = 0`` on the unused ones."""
    phases, per_phase = settings.phases, settings.per_phase
    n = phases * per_phase
    t_max = max(settings.max_length, 2.0 * float(phase_t0.sum()))
    u_bound = np.repeat(np.where(used, 1.0, 0.0), per_phase)
    lbw = np.concatenate([np.full(dim * (n + 1), -np.inf), -u_bound, np.zeros(phases)])
    ubw = np.concatenate([np.full(dim * (n + 1), np.inf), u_bound, np.where(used, t_max, 0.0)])
    return lbw, ubw


def unpack(w: Any, dim: int, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nodes ``(n + 1, dim)``, controls ``(n,)`` and phase durations of a solution ``w``."""
    w = np.asarray(w).ravel()
    ys = w[: dim * (n + 1)].reshape(n + 1, dim)
    controls = w[dim * (n + 1) : dim * (n + 1) + n]
    phase_t = np.maximum(w[dim * (n + 1) + n :], 0.0)  # IPOPT relaxes the bound h >= 0 by ~1e-8
    return ys, controls, phase_t


@functools.lru_cache(maxsize=8)
def _solver(
    phases: int, per_phase: int, substeps: int, max_iter: int, tol: float, warm: bool
) -> Any:
    import casadi as ca

    x = ca.SX.sym("x", 2)
    u = ca.SX.sym("u")
    h = ca.SX.sym("h")

    def rhs(state: Any) -> Any:
        return ca.vertcat(ca.sin(state[1]), u)

    flow = rk4_flow(rhs, x, u, h, substeps)
    n = phases * per_phase
    X = ca.SX.sym("X", 2, n + 1)
    U = ca.SX.sym("U", n)
    P = ca.SX.sym("P", phases)  # phase durations
    p = ca.SX.sym("p", 2)  # initial state
    g = ca.vertcat(
        X[:, 0] - p,
        shooting_defects(flow, X, U, P, per_phase),
        X[0, n],
        ca.sin(X[1, n] / 2),
    )
    w = ca.vertcat(ca.reshape(X, 2 * (n + 1), 1), U, P)
    nlp = {"x": w, "f": ca.sum1(P), "g": g, "p": p}
    return ca.nlpsol("approach_ocp", "ipopt", nlp, ipopt_options(max_iter, tol, warm=warm))


Pieces = Sequence[tuple[float, float]]


def warm_start_pieces(source: Any) -> tuple[list[tuple[float, float]], str]:
    """``[(u, duration), ...]`` and a label from a warm-start source.

    ``source`` is a :class:`DubinsLinePath`, a hybrid ``Trajectory`` (its ``segments`` and
    ``switch_times``, issue #4), or a sequence of ``(u, duration)`` pieces.
    """
    if isinstance(source, DubinsLinePath):
        return list(zip(map(float, source.controls), source.durations, strict=False)), "dubins"
    if hasattr(source, "segments") and hasattr(source, "switch_times"):
        edges = [0.0, *map(float, source.switch_times), float(source.ts[-1])]
        pieces = [
            (float(TURN_DEMAND.get(action, 0)), max(edges[i + 1] - edges[i], 0.0))
            for i, action in enumerate(source.segments)
        ]
        return pieces, "hybrid"
    return [(float(u), float(t)) for u, t in source], "pieces"


def _merge(pieces: Pieces) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for u, t in pieces:
        if t <= 1e-12:
            continue
        if out and abs(out[-1][0] - u) < 1e-9:
            out[-1] = (u, out[-1][1] + t)
        else:
            out.append((u, t))
    return out


def _initial_guess(
    l: float, theta: float, pieces: Pieces, phases: int, per_phase: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One phase per piece; unused phases get zero duration (and are fixed there)."""
    merged = _merge(pieces) or [(0.0, 1e-3)]
    if len(merged) > phases:
        raise InvalidArgument("warm_start", len(merged), f"at most {phases} control pieces")
    used = np.zeros(phases, dtype=bool)
    used[: len(merged)] = True
    phase_u = np.array([u for u, _ in merged] + [0.0] * (phases - len(merged)))
    phase_t = np.array([t for _, t in merged] + [0.0] * (phases - len(merged)))
    controls = np.repeat(phase_u, per_phase)
    durations = np.repeat(phase_t / per_phase, per_phase)
    return controls, phase_t, exact_rollout(l, theta, controls, durations), used


def _cold_guess(
    l: float, theta: float, phases: int, per_phase: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Straight-line interpolation from the initial state to the origin, ``u = 0``."""
    n = phases * per_phase
    total = abs(l) + math.pi
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    ys = (1.0 - s) * np.array([[l, theta]])
    return np.zeros(n), np.full(phases, total / phases), ys, np.ones(phases, dtype=bool)


def solve_approach_ocp(
    l: float,
    theta: float,
    *,
    warm_start: Any = "dubins",
    settings: OcpSettings | None = None,
    refine: bool = True,
) -> OptimalApproach:
    """Solve the minimum-length approach to a straight path numerically.

    Parameters
    ----------
    l, theta : float
        Initial ``(l_tilde, theta_tilde)``.
    warm_start : {"dubins", "cold"}, DubinsLinePath, Trajectory or sequence of (u, duration)
        Initial guess: the closed-form optimum (default), a straight-line "cold" guess, a hybrid
        trajectory (issue #4's ``Trajectory``), or explicit control pieces.
    settings : OcpSettings, optional
        Discretisation and solver options.
    refine : bool
        If the converged controls are fractional somewhere (a switch inside an interval),
        re-solve once from their rounded bang/singular structure and keep the shorter result.

    Returns
    -------
    OptimalApproach
        ``length`` is set only on success; a failure carries IPOPT's ``return_status``.
    """
    l, theta = check_state(l, theta)
    settings = settings or OcpSettings()
    phases, per_phase = settings.phases, settings.per_phase
    if isinstance(warm_start, str):
        if warm_start == "dubins":
            pieces, label = warm_start_pieces(dubins_to_line(l, theta))
            guess = _initial_guess(l, theta, pieces, phases, per_phase)
        elif warm_start == "cold":
            label, guess = "cold", _cold_guess(l, theta, phases, per_phase)
        else:
            raise InvalidArgument("warm_start", warm_start, '"dubins", "cold" or a trajectory')
    else:
        pieces, label = warm_start_pieces(warm_start)
        guess = _initial_guess(l, theta, pieces, phases, per_phase)
    result = _solve(l, theta, guess, label, settings)
    if refine and result.success:
        bang = _bang_pieces(result.controls, result.durations)
        if bang is not None and len(bang) <= phases:
            again = _solve(l, theta, _initial_guess(l, theta, bang, phases, per_phase),
                           label, settings)
            if again.success and again.length is not None and result.length is not None \
                    and again.length < result.length:
                return replace(again, iterations=result.iterations + again.iterations,
                               solve_seconds=result.solve_seconds + again.solve_seconds)
    return result


def _bang_pieces(controls: np.ndarray, durations: np.ndarray) -> list[tuple[float, float]] | None:
    """Pieces of ``u`` rounded to ``{-1, 0, 1}`` if some interval has a fractional control.

    A bang-bang or singular switch that falls inside a shooting interval shows up as a
    fractional ``u`` there; re-solving with one phase per rounded piece puts the switch on a
    phase boundary.  ``None`` if all controls are already (numerically) in ``{-1, 0, 1}``.
    """
    rounded = np.rint(np.clip(controls, -1.0, 1.0))
    if np.max(np.abs(controls - rounded) * (durations > 1e-9)) < 1e-3:
        return None
    return _merge(list(zip(rounded.tolist(), durations.tolist(), strict=False)))


def _solve(
    l: float,
    theta: float,
    guess: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    label: str,
    settings: OcpSettings,
) -> OptimalApproach:
    phases, per_phase = settings.phases, settings.per_phase
    n = phases * per_phase
    controls0, phase_t0, ys0, used = guess
    warm = label != "cold"
    solver = _solver(phases, per_phase, settings.substeps, settings.max_iter, settings.tol, warm)
    w0 = np.concatenate([ys0.reshape(-1), controls0, phase_t0])
    lbw, ubw = variable_bounds(2, used, phase_t0, settings)
    started = time.perf_counter()
    sol = solver(x0=w0, p=[l, theta], lbx=lbw, ubx=ubw, lbg=0.0, ubg=0.0)
    seconds = time.perf_counter() - started
    ys, controls, phase_t = unpack(sol["x"], 2, n)
    durations = np.repeat(phase_t / per_phase, per_phase)
    rollout = exact_rollout(l, theta, controls, durations)
    if np.all(np.isfinite(rollout)):
        defect = float(max(abs(rollout[-1, 0]), abs(float(wrap_angle(rollout[-1, 1])))))
    else:
        defect = math.inf
    checks = [(defect <= settings.defect_tolerance, SolverStatus.DEFECT_CHECK_FAILED)]
    return OptimalApproach(l=l, theta=theta, ys=ys, controls=controls, durations=durations,
                           defect=defect, warm_start=label, solve_seconds=seconds,
                           **ipopt_fields(solver.stats(), phase_t, per_phase, checks))
