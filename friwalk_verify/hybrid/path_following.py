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
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.hybrid.law import equivalent_control, heading_error
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.outcomes import ArrayFields

__all__ = ["heading_error", "equivalent_control", "ManifoldTable", "sign_change_roots"]

#: Gauss-Legendre rules on [0, 1] by number of nodes: 12 everywhere, unless a lower order
#: of ``_ORDERS`` agrees with it to ``_AGREE`` (relative) on the cell and on both halves.
_RULES = {n: (0.5 * (x + 1.0), 0.5 * w) for n, (x, w) in
          ((n, np.polynomial.legendre.leggauss(n)) for n in (4, 6, 8, 12))}
_ORDERS = (8, 6, 4)
_AGREE = 4.5e-16


@dataclass(frozen=True, kw_only=True, repr=False)
class ManifoldTable(ArrayFields):
    """Precomputed sliding data of one ``delta`` on ``[-extent, extent]`` (straight path).

    Grid nodes are dense (geometric) near ``l = 0`` and near every equilibrium, uniform
    elsewhere, and include every located stop point.  For each cell the integral of
    ``1/|sin delta|`` is exact to rounding by a 12-point Gauss-Legendre rule; a partial cell
    uses the cell's ``orders`` (the fewest nodes of 4, 6, 8 whose rule agrees with the 12-point
    one to ``4.5e-16`` relative on the cell and on both its halves, else 12).  On each stretch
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
    orders : ndarray (M-1,)
        Gauss-Legendre nodes used on a part of each cell.
    stops : ndarray (S,)
        Sorted stop points: ball edges (kind 0), ``|u_eq| = 1`` (kind 1), equilibria (kind 2)
        and the table's edges ``+-extent`` (kind 3); ``kinds`` holds the kinds.
    stop_values : ndarray (S, 2)
        The stretch's cumulative integral at each stop, reached from below (column 0) and from
        above (column 1), as :meth:`duration` computes it; ``stop_cells`` their cells.
    ref_node, ref_value : ndarray (M-1,)
        Per cell, the node on its stretch's anchor side and the cumulative integral there.
    """

    delta: ApproachFunction
    ball: float
    extent: float
    nodes: np.ndarray
    cumulative: np.ndarray
    anchor_side: np.ndarray
    orders: np.ndarray
    stops: np.ndarray
    stop_values: np.ndarray
    stop_cells: np.ndarray
    ref_node: np.ndarray
    ref_value: np.ndarray
    kinds: np.ndarray
    equilibria: np.ndarray
    ball_low: float = math.inf
    ball_high: float = -math.inf

    @classmethod
    def cached(cls, delta: ApproachFunction, *, ball: float, extent: float) -> ManifoldTable:
        """:meth:`build`, memoised on ``(delta, ball, extent)`` (the table is immutable)."""
        return _cached_table(delta, float(ball), float(extent))

    @classmethod
    def build(cls, delta: ApproachFunction, *, ball: float, extent: float) -> ManifoldTable:
        """Tabulate ``delta`` for sliding on ``[-extent, extent]``; ``ball`` is epsilon."""
        pos = np.concatenate([np.geomspace(1e-9, 1.0, 1200), np.linspace(1.0, extent, 40 * int(
            math.ceil(extent)) + 1)[1:]])
        base = np.unique(np.concatenate([-pos[::-1], [0.0], pos]))
        value = compiled(delta).value
        def sin_d(x: np.ndarray) -> np.ndarray:
            with np.errstate(invalid="ignore"):  # NaN where delta is not finite: no sign change
                return np.sin(value(x))

        def excess(x: np.ndarray) -> np.ndarray:
            with np.errstate(invalid="ignore"):  # likewise
                return np.abs(equivalent_control(delta, x)) - 1.0

        equilibria = sign_change_roots(sin_d, base)
        leaves = sign_change_roots(excess, base)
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
        stops = [(eq_out, 2), (leaves, 1), (np.array([-extent, extent]), 3)]
        if math.isfinite(low):
            stops.append((np.array([low, high]), 0))
        pts = np.concatenate([p for p, _ in stops])
        kinds = np.concatenate([np.full(len(p), k) for p, k in stops])
        order = np.argsort(pts, kind="stable")
        ref_node = np.where(anchor_side, nodes[1:], nodes[:-1])
        ref_value = np.where(anchor_side, cumulative[:, 1], cumulative[:, 0])
        st = pts[order]
        cs = np.clip(np.searchsorted(nodes, st, side="right") - 1, 0, len(nodes) - 2)
        table = cls(delta=delta, ball=ball, extent=extent, nodes=nodes, cumulative=cumulative,
                    anchor_side=anchor_side, orders=_orders(sin_d, a, b, cell), stops=st,
                    stop_values=np.zeros((len(pts), 2)), stop_cells=cs, ref_node=ref_node,
                    ref_value=ref_value, kinds=kinds[order], equilibria=equilibria,
                    ball_low=low, ball_high=high)
        # the end values of duration(l0, stop) for l0 below (c1 shifted onto the stretch of
        # the start when the stop is a node) and above the stop
        below = np.where((table.nodes[np.minimum(cs, len(nodes) - 1)] == st) & (cs > 0), cs - 1,
                         cs)
        with np.errstate(invalid="ignore"):
            table.stop_values[:, 0] = table._value(st, below)
            table.stop_values[:, 1] = table._value(st, cs)
        return table

    def _partial(self, a: np.ndarray, b: np.ndarray, cell: np.ndarray) -> np.ndarray:
        """``int_a^b dl / |sin delta(l)|`` by Gauss-Legendre (a, b in ``cell``), signed."""
        value = compiled(self.delta).value
        sin_d = lambda x: np.sin(value(x))  # noqa: E731
        orders = self.orders[cell]
        first = orders[0] if orders.size else 12
        if np.all(orders == first):
            return _gl(sin_d, a, b, int(first))
        out = np.empty(a.shape)
        for n in np.unique(orders):
            sel = orders == n
            out[sel] = _gl(sin_d, a[sel], b[sel], int(n))
        return out

    def _cell(self, l: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self.nodes, l, side="right") - 1, 0, len(self.nodes) - 2)

    def _value(self, l: np.ndarray, cell: np.ndarray) -> np.ndarray:
        """The stretch's cumulative integral at ``l`` (in ``cell``), from its non-singular end."""
        ref, out = self.ref_node[cell], self.ref_value[cell]
        part = l != ref  # a point on a node needs no quadrature
        if np.all(part):
            out += self._partial(ref, l, cell)
        elif np.any(part):
            out[part] += self._partial(ref[part], l[part], cell[part])
        return out

    def slide(self, l0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Slide from each ``l0`` (on ``M``, feasible) until the ball or a stop point.

        Returns
        -------
        (l_end, duration, reason) : ndarrays (N,)
            ``reason`` is ``0`` = reached the ball (converged), ``1`` = left ``M`` where
            ``|u_eq| = 1``, ``2`` = an equilibrium of the sliding motion (``duration = inf``,
            ``l_end`` the equilibrium), ``3`` = the table's edge ``+-extent`` (the slide goes
            on beyond it: the caller continues on a larger table).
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
        duration = np.where(eq, np.inf, self._to_stop(l0, k))
        inside = (l0 >= self.ball_low) & (l0 <= self.ball_high)
        l_end = np.where(inside | still, l0, l_end)
        duration = np.where(inside, 0.0, np.where(still, np.inf, duration))
        reason = np.where(inside, 0, np.where(still, 2, reason))
        return l_end, duration, reason.astype(int)

    def _to_stop(self, l0: np.ndarray, k: np.ndarray) -> np.ndarray:
        """``duration(l0, stops[k])``, the stop's end value read from ``stop_values``."""
        l1 = self.stops[k]
        c0 = self._cell(l0)
        same = c0 == self.stop_cells[k]
        end = np.where(l1 > l0, self.stop_values[k, 0], self.stop_values[k, 1])
        with np.errstate(invalid="ignore"):
            out = np.abs(end - self._value(l0, c0))
        if np.any(same):
            out[same] = np.abs(self._partial(l0[same], l1[same], c0[same]))
        return out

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
            out[same] = np.abs(self._partial(l0[same], l1[same], c0[same]))
        return out

    def position(self, l0: np.ndarray, l_end: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The point reached after sliding ``tau`` from ``l0`` towards ``l_end``.

        ``tau`` must not exceed the sliding time to ``l_end``.  Bisection to rounding on the
        sliding time, ``l`` between ``l0`` and ``l_end``.
        """
        shape = np.broadcast_shapes(np.shape(l0), np.shape(l_end), np.shape(tau))
        lo, hi, l0, tau = (np.broadcast_to(np.asarray(v, dtype=float), shape).ravel().copy()
                           for v in (l0, l_end, l0, tau))
        rows = np.arange(lo.size)
        for _ in range(1100):
            mid = 0.5 * (lo[rows] + hi[rows])
            going = (mid != lo[rows]) & (mid != hi[rows])
            # a row stops when its own bracket is adjacent floats: its answer does not depend
            # on which other rows share the batch
            rows, mid = rows[going], mid[going]
            if rows.size == 0:
                break
            before = self.duration(l0[rows], mid) <= tau[rows]
            lo[rows[before]] = mid[before]
            hi[rows[~before]] = mid[~before]
        return lo.reshape(shape)

    def times_along(self, l0: float, l1: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        """``count`` points ``l`` from ``l0`` to ``l1`` on ``M`` and their sliding times."""
        # concentrate points near the end (exponential approach to the origin)
        ls = l1 + (l0 - l1) * np.linspace(1.0, 0.0, count) ** 3
        ts = self.duration(np.full(count, l0), ls)
        return ts, ls


@lru_cache(maxsize=16)
def _cached_table(delta: ApproachFunction, ball: float, extent: float) -> ManifoldTable:
    return ManifoldTable.build(delta, ball=ball, extent=extent)


def _gl(sin_d, a: np.ndarray, b: np.ndarray, n: int = 12) -> np.ndarray:
    """``int_a^b dl / |sin_d(l)|`` (``n``-point Gauss-Legendre, signed by ``b - a``)."""
    gx, gw = _RULES[n]
    width = b - a
    x = a[None, :] + gx[:, None] * width[None, :]  # (n, N): one long row per node
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # 1/sin(1e-300 l)
        return (gw @ (1.0 / np.abs(sin_d(x)))) * width


def _orders(sin_d, a: np.ndarray, b: np.ndarray, full: np.ndarray) -> np.ndarray:
    """Per cell ``[a, b]``: the fewest nodes of ``_ORDERS`` that reproduce the 12-point rule.

    ``full`` is the 12-point value on each cell.  A rule qualifies when it agrees with the
    12-point rule to ``_AGREE`` (relative) on the cell and on both halves; a cell with a
    non-finite value keeps 12 nodes.
    """
    orders = np.full(len(a), 12, dtype=np.int8)
    if not _ORDERS or len(a) == 0:
        return orders
    m = 0.5 * (a + b)
    with np.errstate(invalid="ignore", divide="ignore"):
        refs = [(a, b, full), (a, m, _gl(sin_d, a, m)), (m, b, _gl(sin_d, m, b))]
        for n in _ORDERS:  # from the most nodes to the fewest: the last rule that agrees wins
            ok = np.ones(len(a), dtype=bool)
            for lo, hi, ref in refs:
                ok &= np.abs(_gl(sin_d, lo, hi, n) - ref) <= _AGREE * np.abs(ref)
            orders[ok] = n
    return orders


def sign_change_roots(f, grid: np.ndarray) -> np.ndarray:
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
