r"""Sliding on the manifold of a state-dependent ``delta(l)`` (paper, "Following the Path").

The law itself (the turn demand as a function of the state, the rule at ``e = +-pi``, the
Filippov sliding motion on ``M = {theta = -delta(l)}`` with ``u_eq = delta' sin delta``) is
defined once in :mod:`friwalk_verify.hybrid.law`; :func:`heading_error` and
:func:`equivalent_control` are re-exported from there.  This module holds the sliding motion

.. math:: \tilde l' = -\sin\delta(\tilde l)\ \text{on}\ M,

feasible where ``|u_eq| < 1``.

Sliding time is computed by quadrature of ``d tau = -d l / sin(delta(l))``
(:class:`ManifoldTable`), accurately and vectorised.  The points where sliding stops are
located by root isolation (bisection on a sign change, to rounding), never at a grid cell's
end: the equilibria ``sin delta(l) = 0`` (an offset ``delta`` settles on a parallel line there)
and the feasibility boundaries ``|u_eq(l)| = 1``.  The time table is split at every
equilibrium and anchored, on each stretch between two of them, where ``|sin delta|`` is
largest, so that no prefix sum runs through the near-singular cells of another stretch (when
``delta'(0) = 0``, ``1/sin delta`` grows like ``1/l^3`` at the origin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.hybrid.law import equivalent_control, heading_error
from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["heading_error", "equivalent_control", "ManifoldTable"]

# 12-point Gauss-Legendre rule on [0, 1].
_GL_X, _GL_W = np.polynomial.legendre.leggauss(12)
_GL_X = 0.5 * (_GL_X + 1.0)
_GL_W = 0.5 * _GL_W


@dataclass(frozen=True, kw_only=True)
class ManifoldTable:
    """Precomputed sliding data of one ``delta`` on ``[-extent, extent]`` (straight path).

    Grid nodes are dense (geometric) near ``l = 0`` and near every equilibrium, uniform
    elsewhere, and include every located stop point.  For each cell the integral of
    ``1/|sin delta|`` is exact to rounding by a 12-point Gauss-Legendre rule.  On each stretch
    between equilibria, ``cumulative`` is the signed integral from the stretch's anchor node, so
    a sliding time is a difference of two values of one stretch plus partial cells.

    Attributes
    ----------
    nodes : ndarray (M,)
        Increasing grid of ``l``.
    cumulative : ndarray (M-1, 2)
        Per cell, the stretch's cumulative integral at the cell's left and right node.
    anchor_side : ndarray (M-1,) of bool
        Whether a cell lies left of its stretch's anchor (its right node is the reference).
    stops : ndarray (S,)
        Sorted stop points: ball edges (kind 0), ``|u_eq| = 1`` (kind 1), equilibria and the
        table's edges (kind 2); ``kinds`` holds the kinds.
    """

    delta: ApproachFunction
    ball: float
    extent: float
    nodes: np.ndarray = field(repr=False)
    cumulative: np.ndarray = field(repr=False)
    anchor_side: np.ndarray = field(repr=False)
    stops: np.ndarray = field(repr=False)
    kinds: np.ndarray = field(repr=False)
    equilibria: np.ndarray = field(repr=False)
    ball_low: float = math.inf
    ball_high: float = -math.inf

    @classmethod
    def build(cls, delta: ApproachFunction, *, ball: float, extent: float) -> ManifoldTable:
        """Tabulate ``delta`` for sliding on ``[-extent, extent]``; ``ball`` is epsilon."""
        pos = np.concatenate([np.geomspace(1e-9, 1.0, 1200), np.linspace(1.0, extent, 40 * int(
            math.ceil(extent)) + 1)[1:]])
        base = np.unique(np.concatenate([-pos[::-1], [0.0], pos]))
        value = compiled(delta).value
        sin_d = lambda x: np.sin(value(x))  # noqa: E731
        excess = lambda x: np.abs(equivalent_control(delta, x)) - 1.0  # noqa: E731
        equilibria = _roots(sin_d, base)
        leaves = _roots(excess, base)
        low, high = _ball_edges(delta, ball)
        near = np.geomspace(1e-13, 0.05, 240)
        extra = [equilibria, leaves] + [q + sgn * near for q in equilibria if q != 0.0
                                        for sgn in (-1.0, 1.0)]
        if math.isfinite(low):
            extra.append(np.array([low, high]))
        nodes = np.unique(np.concatenate([base] + extra))
        nodes = nodes[np.abs(nodes) <= extent]
        a, b = nodes[:-1], nodes[1:]
        with np.errstate(divide="ignore"):
            cell = _gl(sin_d, a, b)
        singular = np.isin(nodes, equilibria)
        cell[singular[:-1] | singular[1:]] = np.inf
        cumulative, anchor_side = _stretches(nodes, cell, singular, np.abs(sin_d(nodes)))
        eq_out = equilibria[(equilibria < low) | (equilibria > high)]
        stops = [(eq_out, 2), (leaves, 1), (np.array([-extent, extent]), 2)]
        if math.isfinite(low):
            stops.append((np.array([low, high]), 0))
        pts = np.concatenate([p for p, _ in stops])
        kinds = np.concatenate([np.full(len(p), k) for p, k in stops])
        order = np.argsort(pts, kind="stable")
        return cls(delta=delta, ball=ball, extent=extent, nodes=nodes, cumulative=cumulative,
                   anchor_side=anchor_side, stops=pts[order],
                   kinds=kinds[order], equilibria=equilibria, ball_low=low, ball_high=high)

    def _partial(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``int_a^b dl / |sin delta(l)|`` by Gauss-Legendre (a, b in one cell), signed."""
        value = compiled(self.delta).value
        return _gl(lambda x: np.sin(value(x)), a, b)

    def _cell(self, l: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self.nodes, l, side="right") - 1, 0, len(self.nodes) - 2)

    def _value(self, l: np.ndarray, cell: np.ndarray) -> np.ndarray:
        """The stretch's cumulative integral at ``l`` (in ``cell``), from its non-singular end."""
        left = self.anchor_side[cell]
        ref = np.where(left, self.nodes[cell + 1], self.nodes[cell])
        base = np.where(left, self.cumulative[cell, 1], self.cumulative[cell, 0])
        out = base.copy()
        part = l != ref  # a point on a node needs no quadrature
        if np.any(part):
            out[part] += self._partial(ref[part], l[part])
        return out

    def slide(self, l0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Slide from each ``l0`` (on ``M``, feasible) until the ball or a stop point.

        Returns
        -------
        (l_end, duration, reason) : ndarrays (N,)
            ``reason`` is ``0`` = reached the ball (converged), ``1`` = left ``M`` where
            ``|u_eq| = 1``, ``2`` = an equilibrium of the sliding motion (``duration = inf``,
            ``l_end`` the equilibrium) or the table's edge (never converges).
        """
        l0 = np.asarray(l0, dtype=float)
        s0 = np.sin(compiled(self.delta).value(l0))
        up = -s0 > 0
        still = s0 == 0
        j = np.searchsorted(self.stops, l0, side="right")
        i = np.searchsorted(self.stops, l0, side="left") - 1
        k = np.clip(np.where(up, j, i), 0, len(self.stops) - 1)
        l_end = self.stops[k]
        reason = self.kinds[k].copy()
        eq = np.isin(l_end, self.equilibria)
        duration = np.where(eq, np.inf, self.duration(l0, l_end))
        inside = (l0 >= self.ball_low) & (l0 <= self.ball_high)
        l_end = np.where(inside | still, l0, l_end)
        duration = np.where(inside, 0.0, np.where(still, np.inf, duration))
        reason = np.where(inside, 0, np.where(still, 2, reason))
        return l_end, duration, reason.astype(int)

    def duration(self, l0: np.ndarray, l1: np.ndarray) -> np.ndarray:
        """Sliding time ``|int_{l0}^{l1} dl / sin delta(l)|`` (no equilibrium in between)."""
        l0, l1 = np.asarray(l0, dtype=float), np.asarray(l1, dtype=float)
        c0, c1 = self._cell(l0), self._cell(l1)
        same = c0 == c1
        # the end at an equilibrium node belongs to the stretch of the start
        c1 = np.where((self.nodes[np.minimum(c1, len(self.nodes) - 1)] == l1) & (l1 > l0)
                      & (c1 > 0), c1 - 1, c1)
        with np.errstate(invalid="ignore"):
            out = np.abs(self._value(l1, c1) - self._value(l0, c0))
        if np.any(same):
            out[same] = np.abs(self._partial(l0[same], l1[same]))
        return out

    def position(self, l0: np.ndarray, l_end: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The point reached after sliding ``tau`` from ``l0`` towards ``l_end``.

        ``tau`` must not exceed the sliding time to ``l_end``.  Bisection to rounding on the
        sliding time, ``l`` between ``l0`` and ``l_end``.
        """
        lo, hi = np.asarray(l0, dtype=float).copy(), np.asarray(l_end, dtype=float).copy()
        for _ in range(1100):
            mid = 0.5 * (lo + hi)
            if np.all((mid == lo) | (mid == hi)):
                break
            before = self.duration(l0, mid) <= tau
            lo = np.where(before, mid, lo)
            hi = np.where(before, hi, mid)
        return lo

    def times_along(self, l0: float, l1: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        """``count`` points ``l`` from ``l0`` to ``l1`` on ``M`` and their sliding times."""
        # concentrate points near the end (exponential approach to the origin)
        ls = l1 + (l0 - l1) * np.linspace(1.0, 0.0, count) ** 3
        ts = self.duration(np.full(count, l0), ls)
        return ts, ls


def _gl(sin_d, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``int_a^b dl / |sin_d(l)|`` (12-point Gauss-Legendre, signed by ``b - a``)."""
    x = a[:, None] + (b - a)[:, None] * _GL_X[None, :]
    with np.errstate(divide="ignore"):
        return ((b - a)[:, None] * _GL_W[None, :] / np.abs(sin_d(x))).sum(axis=1)


def _roots(f, grid: np.ndarray) -> np.ndarray:
    """Every sign change of ``f`` between grid nodes, bisected to adjacent floats.

    A node where ``f`` is exactly 0 is a root.  Two roots inside one cell cancel and are not
    seen (the grid is the resolution of this isolation).
    """
    v = f(grid)
    zero = grid[v == 0.0]
    sv = np.sign(v)
    k = np.flatnonzero((sv[:-1] * sv[1:]) < 0)
    lo, hi = grid[k].copy(), grid[k + 1].copy()
    s_lo = sv[k]
    for _ in range(1100):
        mid = 0.5 * (lo + hi)
        done = (mid == lo) | (mid == hi)
        if np.all(done):
            break
        fm = np.sign(f(mid))
        same = fm == s_lo
        hit = fm == 0
        lo = np.where(same & ~done, mid, lo)
        hi = np.where(~same & ~done, mid, hi)
        lo = np.where(hit, mid, lo)
        hi = np.where(hit, mid, hi)
    flo, fhi = np.abs(f(lo)), np.abs(f(hi))
    return np.unique(np.concatenate([zero, np.where(flo <= fhi, lo, hi)]))


def _ball_edges(delta: ApproachFunction, ball: float) -> tuple[float, float]:
    """``[low, high]``: the part of ``M`` in ``max(|l|, |delta(l)|) <= ball`` around ``l = 0``.

    Empty (``(inf, -inf)``) when ``|delta(0)| > ball``: then ``M`` does not pass through the
    ball at the origin and no sliding motion converges.
    """
    value = compiled(delta).value
    g = lambda v: max(abs(v), abs(float(value(np.array([v]))[0]))) - ball  # noqa: E731
    if g(0.0) > 0:
        return math.inf, -math.inf
    edges = []
    for side in (-1.0, 1.0):
        lo, hi = 0.0, side * ball  # g(lo) <= 0 <= g(hi)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid in (lo, hi):
                break
            lo, hi = (mid, hi) if g(mid) <= 0 else (lo, mid)
        edges.append(lo)
    return edges[0], edges[1]


def _stretches(nodes: np.ndarray, cell: np.ndarray, singular: np.ndarray,
               weight: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-cell cumulative integrals on each stretch between equilibria (see the class)."""
    m = len(cell)
    cumulative = np.empty((m, 2))
    anchor_side = np.zeros(m, dtype=bool)
    cuts = [0] + [int(i) for i in np.flatnonzero(singular) if 0 < i < len(nodes) - 1] + [
        len(nodes) - 1]
    for p, q in zip(cuts[:-1], cuts[1:], strict=True):
        w = weight[p:q + 1].copy()
        w[[0, -1]] = np.where(singular[[p, q]], -1.0, w[[0, -1]])
        anchor = p + int(np.argmax(w))
        c = np.zeros(q - p + 1)
        with np.errstate(invalid="ignore"):
            c[anchor - p + 1:] = np.cumsum(cell[anchor:q])
            c[:anchor - p] = -np.cumsum(cell[p:anchor][::-1])[::-1]
        cumulative[p:q, 0] = c[:-1]
        cumulative[p:q, 1] = c[1:]
        anchor_side[p:q] = np.arange(p, q) < anchor
    return cumulative, anchor_side
