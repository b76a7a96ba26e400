r"""The path-following law with a state-dependent approach angle (paper, "Following the Path").

The walker is steered to the approach manifold ``M = {theta = -delta(l)}``
(:func:`~friwalk_verify.conventions.approach_heading`).  With the signed heading error

.. math:: e(\tilde l, \tilde\theta) = \operatorname{wrap}(\tilde\theta + \delta(\tilde l))
          \in [-\pi, \pi)

the law is: **Turn Right** (``u = -1``) where ``e > 0``, **Turn Left** (``u = +1``) where
``e < 0`` (so ``e = -pi`` turns left), and on ``M`` the Filippov sliding motion with the
equivalent control (theorem ``th:StabProof``, paper: "switching continuously between the
Turning State and the Go Straight")

.. math:: u_{eq} = \delta'(\tilde l)\sin\delta(\tilde l)
          + \frac{\kappa\cos\delta}{1-\kappa\tilde l}, \qquad
          \tilde l' = -\sin\delta(\tilde l)\ \text{on}\ M,

which is a convex combination of the available actions exactly where ``|u_eq| <= 1``.  On ``M``
``e' = u - u_eq``, so ``M`` is attractive from both sides iff ``|u_eq| < 1``.  Where
``|u_eq| > 1`` the walker turns at the limit ``u = sign(u_eq)`` and leaves ``M`` (the paper's
"unfeasible" stretch); it re-enters ``M`` where the arc meets it at a feasible point.

Sliding time is computed by quadrature of ``d tau = -d l / sin(delta(l))``
(:class:`ManifoldTable`), accurately and vectorised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.conventions import wrap_angle
from friwalk_verify.model.kinematics import turn_demand_on_manifold

__all__ = ["heading_error", "equivalent_control", "switching_demand", "ManifoldTable"]

# 12-point Gauss-Legendre rule on [0, 1].
_GL_X, _GL_W = np.polynomial.legendre.leggauss(12)
_GL_X = 0.5 * (_GL_X + 1.0)
_GL_W = 0.5 * _GL_W


def heading_error(delta: ApproachFunction, l: npt.ArrayLike, theta: npt.ArrayLike) -> np.ndarray:
    """``e = wrap(theta + delta(l))``: positive where the walker heads left of the manifold."""
    l = np.asarray(l, dtype=float)
    return wrap_angle(np.asarray(theta, dtype=float) + delta.value(l))


def equivalent_control(delta: ApproachFunction, l: npt.ArrayLike) -> np.ndarray:
    """``u_eq(l) = delta'(l) sin(delta(l))`` on a straight path (``kinematics``)."""
    l = np.asarray(l, dtype=float)
    return turn_demand_on_manifold(delta.value(l), delta.slope(l))


def switching_demand(error: npt.ArrayLike) -> np.ndarray:
    """The off-manifold turn demand: ``-1`` where ``e > 0``, ``+1`` where ``e <= 0``."""
    return np.where(np.asarray(error) > 0.0, -1, 1)


@dataclass(frozen=True, kw_only=True)
class ManifoldTable:
    """Precomputed sliding data of one ``delta`` on ``[-extent, extent]`` (straight path).

    Grid nodes are dense near ``l = 0`` (geometric) and uniform away from it.  For each cell the
    integral of ``1/|sin delta|`` is exact to rounding by a 12-point Gauss-Legendre rule; a
    sliding time is a prefix-sum difference plus two partial cells.

    Attributes
    ----------
    nodes : ndarray (M,)
        Increasing grid of ``l``.
    stop : ndarray (M-1,) of bool
        Cells where sliding cannot continue: ``|u_eq| >= 1`` somewhere at the cell's nodes,
        or ``sin delta`` changes sign (an equilibrium) in the cell.
    """

    delta: ApproachFunction
    ball: float
    extent: float
    nodes: np.ndarray = field(repr=False)
    cumulative: np.ndarray = field(repr=False)
    stop: np.ndarray = field(repr=False)
    ball_low: float = 0.0
    ball_high: float = 0.0

    @classmethod
    def build(cls, delta: ApproachFunction, *, ball: float, extent: float) -> ManifoldTable:
        """Tabulate ``delta`` for sliding on ``[-extent, extent]``; ``ball`` is epsilon."""
        pos = np.concatenate([np.geomspace(1e-9, 1.0, 1200), np.linspace(1.0, extent, 40 * int(
            math.ceil(extent)) + 1)[1:]])
        nodes = np.unique(np.concatenate([-pos[::-1], [0.0], pos]))
        a, b = nodes[:-1], nodes[1:]
        x = a[:, None] + (b - a)[:, None] * _GL_X[None, :]
        s = np.sin(delta.value(x))
        with np.errstate(divide="ignore"):
            cell = ((b - a)[:, None] * _GL_W[None, :] / np.abs(s)).sum(axis=1)
        sa, sb = np.sin(delta.value(a)), np.sin(delta.value(b))
        ua, ub = np.abs(equivalent_control(delta, a)), np.abs(equivalent_control(delta, b))
        stop = (np.sign(sa) != np.sign(sb)) | (sa == 0) | (sb == 0) | (ua >= 1) | (ub >= 1)
        stop |= ~np.isfinite(cell)
        cumulative = np.concatenate([[0.0], np.cumsum(np.where(stop, 0.0, cell))])
        table = cls(delta=delta, ball=ball, extent=extent, nodes=nodes, cumulative=cumulative,
                    stop=stop)
        low = table._ball_edge(-1.0)
        high = table._ball_edge(+1.0)
        object.__setattr__(table, "ball_low", low)
        object.__setattr__(table, "ball_high", high)
        return table

    def _ball_edge(self, side: float) -> float:
        """The ``l`` on the side ``sign(l) = side`` where ``max(|l|, |delta(l)|) = ball``."""
        g = lambda v: max(abs(v), abs(float(self.delta.value(v)))) - self.ball  # noqa: E731
        lo, hi = 0.0, side * self.ball  # g(0) < 0 (delta(0) = 0 is assumed), g(hi) >= 0
        if g(hi) < 0:  # delta(0) != 0: no ball edge on this side
            return hi
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if g(mid) < 0 else (lo, mid)
        return 0.5 * (lo + hi)

    def _partial(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``int_a^b dl / |sin delta(l)|`` by Gauss-Legendre (a, b in one cell)."""
        x = a[:, None] + (b - a)[:, None] * _GL_X[None, :]
        s = np.abs(np.sin(self.delta.value(x)))
        return np.abs(((b - a)[:, None] * _GL_W[None, :] / s).sum(axis=1))

    def slide(self, l0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Slide from each ``l0`` (on ``M``, feasible) until the ball or a stop.

        Returns
        -------
        (l_end, duration, reason) : ndarrays (N,)
            ``reason`` is ``0`` = reached the ball (converged), ``1`` = left ``M`` where
            ``|u_eq| = 1``, ``2`` = an equilibrium of the sliding motion or the table's edge
            (never converges).
        """
        l0 = np.asarray(l0, dtype=float)
        nodes = self.nodes
        direction = -np.sign(np.sin(self.delta.value(l0)))
        i0 = np.clip(np.searchsorted(nodes, l0, side="right") - 1, 0, len(nodes) - 2)
        # first stop cell at or beyond i0 in the sliding direction
        stop_idx = np.flatnonzero(self.stop)
        k = np.searchsorted(stop_idx, i0)
        nxt = np.where(k < len(stop_idx), stop_idx[np.minimum(k, len(stop_idx) - 1)], len(nodes))
        k2 = np.searchsorted(stop_idx, i0, side="right") - 1
        prv = np.where(k2 >= 0, stop_idx[np.maximum(k2, 0)], -1)
        ball_target = np.where(direction < 0, self.ball_high, self.ball_low)
        # the ball edge is reached first if it lies before the first stop cell
        up = direction > 0
        stop_cell = np.where(up, nxt, prv)
        ball_cell = np.searchsorted(nodes, ball_target, side="right") - 1
        ball_first = np.where(up, ball_cell <= stop_cell, ball_cell >= stop_cell) & (
            np.where(up, ball_target >= l0, ball_target <= l0))
        # end point when a stop cell is hit: refine |u_eq| = 1 (or the equilibrium) in the cell
        in_table = (stop_cell >= 0) & (stop_cell < len(nodes) - 1)
        sc = np.clip(stop_cell, 0, len(nodes) - 2)
        a = np.where(up, nodes[sc], nodes[sc + 1])
        b = np.where(up, nodes[sc + 1], nodes[sc])
        a = np.where(up, np.maximum(a, l0), np.minimum(a, l0))
        leave, reason_stop = self._refine_stop(a, b)
        reason = np.where(ball_first, 0, np.where(in_table, reason_stop, 2))
        l_end = np.where(ball_first, ball_target, np.where(in_table, leave, l0))
        duration = np.where(reason == 2, np.inf, self.duration(l0, l_end))
        inside = (l0 >= self.ball_low) & (l0 <= self.ball_high)
        l_end = np.where(inside, l0, l_end)
        duration = np.where(inside, 0.0, duration)
        reason = np.where(inside, 0, reason)
        return l_end, duration, reason.astype(int)

    def _refine_stop(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """First point from ``a`` towards ``b`` with ``|u_eq| >= 1`` (reason 1), else the
        equilibrium ``sin delta = 0`` in the cell (reason 2); bisection to rounding."""
        ua = np.abs(equivalent_control(self.delta, a)) >= 1
        ub = np.abs(equivalent_control(self.delta, b)) >= 1
        feas_hit = ~ua & ub
        lo, hi = a.copy(), b.copy()
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            bad = np.abs(equivalent_control(self.delta, mid)) >= 1
            hi = np.where(bad, mid, hi)
            lo = np.where(bad, lo, mid)
        leave = np.where(ua, a, np.where(feas_hit, hi, b))
        return leave, np.where(ua | feas_hit, 1, 2)

    def duration(self, l0: np.ndarray, l1: np.ndarray) -> np.ndarray:
        """Sliding time ``|int_{l0}^{l1} dl / sin delta(l)|`` (no stop cell in between)."""
        lo, hi = np.minimum(l0, l1), np.maximum(l0, l1)
        nodes = self.nodes
        i = np.clip(np.searchsorted(nodes, lo, side="right") - 1, 0, len(nodes) - 2)
        j = np.clip(np.searchsorted(nodes, hi, side="right") - 1, 0, len(nodes) - 2)
        same = i == j
        inner = self.cumulative[j] - self.cumulative[i + 1]
        head = self._partial(lo, np.where(same, hi, nodes[i + 1]))
        tail = self._partial(nodes[j], hi)
        return np.where(same, head, head + np.maximum(inner, 0.0) + tail)

    def times_along(self, l0: float, l1: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        """``count`` points ``l`` from ``l0`` to ``l1`` on ``M`` and their sliding times."""
        # concentrate points near the end (exponential approach to the origin)
        ls = l1 + (l0 - l1) * np.linspace(1.0, 0.0, count) ** 3
        ts = self.duration(np.full(count, l0), ls)
        return ts, ls
