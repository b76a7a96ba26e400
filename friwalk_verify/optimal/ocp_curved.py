r"""Minimum-length approach from a Cartesian pose to a curved path (CasADi + IPOPT).

The path (lines, arcs, clothoids: :class:`friwalk_verify.model.paths.Path`) enters only through its
curvature ``c(s)``, which is affine on each segment.  In normalised units (``kappa = c R``,
``s_tilde = s/R``; paper, eq. ``kin``):

.. math::

    \tilde l' = \sin\tilde\theta,\quad
    \tilde\theta' = u - \frac{\kappa(\tilde s)\cos\tilde\theta}{1-\kappa(\tilde s)\tilde l},\quad
    \tilde s' = \frac{\cos\tilde\theta}{1-\kappa(\tilde s)\tilde l},\qquad |u|\le 1,

from the projection of the start pose (:meth:`Path.project`) to ``l_tilde(T) = 0``,
``sin(theta_tilde(T)/2) = 0``, ``s(T)`` free in ``[0, length]``; minimise ``T``.  The model is
the Frenet one, valid while ``1 - kappa l_tilde > 0`` (the tube where the projection is unique);
the solve constrains ``1 - kappa l_tilde >= tube_margin`` and reports a failure if that is
active.  Discretisation and failure reporting are those of :mod:`~friwalk_verify.optimal.ocp`
(free phase durations, RK4, IPOPT status read from ``solver.stats()``).  The warm start is the
straight-path closed form from the projected state (:func:`~friwalk_verify.optimal.dubins_line.
dubins_to_line`), its ``s`` integrated along the path.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.conventions import WalkerParameters, wrap_angle
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.paths import check_pose
from friwalk_verify.optimal.dubins_line import dubins_to_line
from friwalk_verify.optimal.ocp import (
    OcpSettings,
    ipopt_options,
    rk4_flow,
    shooting_defects,
    unpack,
    variable_bounds,
)
from friwalk_verify.optimal.ocp_result import IpoptSolution, ipopt_fields
from friwalk_verify.outcomes import ArrayFields, SolverStatus

__all__ = ["CurvedOptimalApproach", "solve_curved_approach_ocp"]


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)  # holds arrays: no elementwise ==
class CurvedOptimalApproach(IpoptSolution, ArrayFields):
    """Result of one curved-path OCP solve
    (:class:`~friwalk_verify.optimal.ocp_result.IpoptSolution`, and:).

    The checks of the solution: the tube constraint is not active (else ``status`` is
    ``TUBE_CONSTRAINT_ACTIVE``) and the end is on the path, heading along it (else
    ``TERMINAL_CHECK_FAILED``).  ``length * R`` is metres.

    Attributes
    ----------
    pose : (float, float, float)
        Start pose ``(x, y, theta)`` (m, rad).
    start : (float, float, float)
        Its projection ``(s_tilde, l_tilde, theta_tilde)`` (normalised).
    ys : ndarray (N + 1, 3)
        Nodes ``(s_tilde, l_tilde, theta_tilde)``.
    xy : ndarray (N + 1, 2)
        Cartesian points of the nodes (m): the path pose at ``s`` offset by ``l`` along the
        normal.
    min_tube : float
        Smallest ``1 - kappa l_tilde`` along the solution.
    """

    pose: tuple[float, float, float]
    start: tuple[float, float, float]
    xy: np.ndarray
    min_tube: float

    #: The JSON object (no timings, no arrays).
    JSON_FIELDS = ("pose", "start", "status", "length", "solver", "min_tube")


def _kappa_expr(s: Any, path: Any, radius: float) -> Any:
    """Normalised ``kappa(s_tilde)`` as a CasADi expression (affine per segment, clamped)."""
    import casadi as ca

    starts = np.concatenate([[0.0], np.cumsum([seg.length for seg in path.segments])]) / radius
    out = 0
    last = len(path.segments) - 1
    for k, seg in enumerate(path.segments):
        a, length = starts[k], seg.length / radius
        k0, k1 = seg.c0 * radius, seg.c1 * radius
        piece = k0 + (k1 - k0) * (s - a) / length
        lo = s >= a if k > 0 else 1
        hi = s < a + length if k < last else 1
        out = out + ca.if_else(ca.logic_and(lo, hi), piece, 0)
    return out


def _build(path: Any, radius: float, settings: OcpSettings, tube_margin: float) -> Any:
    import casadi as ca

    phases, per_phase, m = settings.phases, settings.per_phase, settings.substeps
    x = ca.SX.sym("x", 3)  # s, l, theta
    u = ca.SX.sym("u")
    h = ca.SX.sym("h")

    def rhs(z: Any) -> Any:
        kap = _kappa_expr(z[0], path, radius)
        ds = ca.cos(z[2]) / (1 - kap * z[1])
        return ca.vertcat(ds, ca.sin(z[2]), u - kap * ds)

    flow = rk4_flow(rhs, x, u, h, m)
    tube = ca.Function("tube", [x], [1 - _kappa_expr(x[0], path, radius) * x[1]])

    n = phases * per_phase
    X = ca.SX.sym("X", 3, n + 1)
    U = ca.SX.sym("U", n)
    P = ca.SX.sym("P", phases)
    p = ca.SX.sym("p", 3)
    tubes = tube.map(n + 1)(X)
    g = ca.vertcat(X[:, 0] - p, shooting_defects(flow, X, U, P, per_phase), X[1, n],
                   ca.sin(X[2, n] / 2), tubes.T)
    w = ca.vertcat(ca.reshape(X, 3 * (n + 1), 1), U, P)
    opts = ipopt_options(settings.max_iter, settings.tol, warm=True)
    solver = ca.nlpsol("curved_ocp", "ipopt", {"x": w, "f": ca.sum1(P), "g": g, "p": p}, opts)
    n_eq = 3 + 3 * n + 2
    lbg = np.concatenate([np.zeros(n_eq), np.full(n + 1, tube_margin)])
    ubg = np.concatenate([np.zeros(n_eq), np.full(n + 1, np.inf)])
    return solver, lbg, ubg


def _guess(path: Any, radius: float, start: tuple[float, float, float], settings: OcpSettings
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    s0, l0, th0 = start
    ref = dubins_to_line(l0, th0)
    pieces = [(float(u), t) for u, t in zip(ref.controls, ref.durations, strict=False) if t > 1e-12]
    pieces = pieces or [(0.0, 1e-3)]
    phases, per_phase = settings.phases, settings.per_phase
    if len(pieces) > phases:  # pragma: no cover - closed-form words have at most 3 pieces
        raise InvalidArgument("settings.phases", phases, f">= {len(pieces)}")
    used = np.zeros(phases, dtype=bool)
    used[: len(pieces)] = True
    phase_t = np.array([t for _, t in pieces] + [0.0] * (phases - len(pieces)))
    controls = np.repeat([u for u, _ in pieces] + [0.0] * (phases - len(pieces)), per_phase)
    ts = np.concatenate([[0.0], np.cumsum(np.repeat(phase_t / per_phase, per_phase))])
    lt = ref.sample(ts)
    s = np.empty(ts.size)
    s[0] = s0
    for k in range(ts.size - 1):  # s along the guess, explicit midpoint
        kap = float(path.curvature(s[k] * radius)) * radius
        ds = math.cos(lt[k, 1]) / max(1 - kap * lt[k, 0], 1e-3)
        s[k + 1] = s[k] + (ts[k + 1] - ts[k]) * ds
    ys = np.column_stack([s, lt])
    # the path term changes theta too: the straight-path guess is only a guess
    return controls, phase_t, ys, used


def solve_curved_approach_ocp(
    path: Any,
    pose: tuple[float, float, float],
    *,
    params: WalkerParameters | None = None,
    settings: OcpSettings | None = None,
    tube_margin: float = 0.05,
) -> CurvedOptimalApproach:
    """Minimum-length approach from a Cartesian ``pose`` (m, rad) to ``path``.

    Parameters
    ----------
    path : friwalk_verify.model.paths.Path
    pose : (x, y, theta)
        Start pose in metres and radians.
    params : WalkerParameters, optional
        For the turning radius ``R`` (default: the documented rollator, ``R = 0.3`` m).
    settings : OcpSettings, optional
    tube_margin : float
        Lower bound on ``1 - kappa l_tilde`` along the solution.
    """
    params = params or WalkerParameters()
    settings = settings or OcpSettings(per_phase=16)
    radius = params.turning_radius
    x, y, th = check_pose(pose)
    s_m, l_m, th_t, _ = (float(np.ravel(v)[0]) for v in path.project(x, y, th))
    start = (s_m / radius, l_m / radius, float(th_t))
    solver, lbg, ubg = _build(path, radius, settings, tube_margin)
    controls0, phase_t0, ys0, used = _guess(path, radius, start, settings)
    per_phase = settings.per_phase
    n = settings.phases * per_phase
    lbw, ubw = variable_bounds(3, used, phase_t0, settings)
    lbw[3 * n], ubw[3 * n] = 0.0, path.length / radius  # final s on the path
    w0 = np.concatenate([ys0.reshape(-1), controls0, phase_t0])
    t0 = time.perf_counter()
    sol = solver(x0=w0, p=list(start), lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
    seconds = time.perf_counter() - t0
    ys, controls, phase_t = unpack(sol["x"], 3, n)
    g = np.asarray(sol["g"]).ravel()
    min_tube = float(np.min(g[-(n + 1):]))
    terminal_ok = abs(ys[-1, 1]) < 1e-6 and abs(float(wrap_angle(ys[-1, 2]))) < 1e-6
    checks = [(min_tube > tube_margin + 1e-6, SolverStatus.TUBE_CONSTRAINT_ACTIVE),
              (terminal_ok, SolverStatus.TERMINAL_CHECK_FAILED)]
    px, py, pth = path.pose(np.clip(ys[:, 0] * radius, 0.0, path.length))
    xy = np.column_stack([px - ys[:, 1] * radius * np.sin(pth),
                          py + ys[:, 1] * radius * np.cos(pth)])
    return CurvedOptimalApproach(pose=(x, y, th), start=start, ys=ys, controls=controls, xy=xy,
                                 min_tube=min_tube, solve_seconds=seconds,
                                 **ipopt_fields(solver.stats(), phase_t, per_phase, checks))
