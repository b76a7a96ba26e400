r"""The first guard crossing on an arc of the path-following law (exact semantics).

On an arc with turn demand ``u = +-1`` from ``(l0, theta0)`` the state is
``theta = theta0 + u tau``, ``l = l0 - u (cos theta - cos theta0)`` and the guard value
(:func:`~friwalk_verify.hybrid.law.arc_guard_value`)

.. math:: a(\tau) = a_0 + \tau + u\,(\delta(l(\tau)) - \delta(l_0)),\qquad
          a'(\tau) = 1 + u\,\delta'(l)\sin\theta

must stay in ``[-pi, 0)``; the arc ends at the first ``tau`` in ``(0, 2 pi]`` where it leaves
(``a >= 0``: the manifold ``M``; ``a < -pi``: the anti-manifold ``A``).  Since
``a(2 pi) = a0 + 2 pi >= pi`` one exists.  :func:`first_exit` finds it in two stages:

1. **Bracket**: the first of the ``ARC_GRID`` points ``tau_j = 2 pi (j + 1) / ARC_GRID`` where
   ``a`` is outside.  Two scans return the *same* index:

   * :func:`scan_blocks` evaluates the grid ``_BLOCK`` columns at a time on rows not yet
     bracketed (used for small batches: no set-up cost);
   * :func:`scan_lipschitz` skips points that provably cannot fire.  With a certified bound
     ``|delta'| <= D`` on the arc's range of ``l`` (``l`` lies in ``[c - 1, c + 1]``,
     ``c = l0 + u cos theta0``), ``1 - D <= a' <= 1 + D``, so from a point with guard value
     ``a`` no point closer than ``-a / (1 + D)`` reaches ``M`` and none closer than
     ``(a + pi) / (D - 1)`` reaches ``A`` (never, if ``D <= 1``); a margin of ``1e-9`` in
     ``a`` covers rounding.  ``D`` is an interval (python-flint ``arb``)
     enclosure of ``|delta'|`` on boxes of width ``1/4``
     (:func:`~friwalk_verify.certify.interval.branch_and_bound.abs_max`), cached per ``delta``
     and 16 boxes;
     where there is none (an unbounded or unsupported slope) the scan visits every point.

   A grid cell can hide a pair of crossings closer than ``2 pi / ARC_GRID`` (a graze); both
   scans miss it alike (the independent ``solve_ivp`` cross-check in the tests guards it).
2. **Root**: safeguarded Newton inside the bracket (bisection where a step leaves it), from the
   secant point of the bracket, per row until the step or the bracket is below rounding.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["ARC_GRID", "LIPSCHITZ_ROWS", "first_exit", "scan_blocks", "scan_lipschitz",
           "slope_bounds"]

#: Bracketing grid points per revolution for the guard crossing on an arc.
ARC_GRID = 128
#: Batches of at least this many arcs use :func:`scan_lipschitz` (its bound costs ~10-50 ms
#: once per ``delta``; smaller batches scan blocks).  Both scans return the same bracket.
LIPSCHITZ_ROWS = 1 << 13
#: Grid columns evaluated per pass by :func:`scan_blocks`.
_BLOCK = 16
_CHUNK = 4096
#: Iteration cap of the safeguarded Newton polish (it stops earlier at rounding).
_NEWTON = 40
_TWO_PI = 2.0 * math.pi
#: Width of the boxes of the slope bound, and the margin of a skip (absolute, in ``a``).
_BOX = 0.25
_MARGIN = 1e-9


@lru_cache(maxsize=4)
def _grid(points: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bracketing grid ``tau_j`` (``j = 0 .. points - 1``) and its cosines and sines."""
    grid = np.linspace(0.0, _TWO_PI, points + 1)[1:]
    return grid, np.cos(grid), np.sin(grid)


def _guard(value, l0, c0, us0, base, u, j) -> np.ndarray:
    """``a`` at grid index ``j`` (one index per row, or columns), in one fixed operation order."""
    grid, cg, sg = _grid(ARC_GRID)
    cos_th = c0 * cg[j] - us0 * sg[j]
    return (base + grid[j]) + u * value(l0 - u * (cos_th - c0))


def scan_blocks(delta: ApproachFunction, l0: np.ndarray, c0: np.ndarray, s0: np.ndarray,
                u: np.ndarray, base: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The first grid index ``k`` where ``a`` is outside ``[-pi, 0)``, whether it is ``A``, and
    ``a`` there.

    Every grid point up to the first crossing is evaluated, ``_BLOCK`` at a time, in row
    chunks of ``_CHUNK`` (the arrays stay in cache).  ``base = a0 - u delta(l0)``.
    """
    value = compiled(delta).value
    n = len(l0)
    k = np.full(n, ARC_GRID - 1)
    anti = np.zeros(n, dtype=bool)
    a_k = np.full(n, np.nan)
    us0 = u * s0
    for r0 in range(0, n, _CHUNK):
        rows = np.arange(r0, min(r0 + _CHUNK, n))
        for j in range(0, ARC_GRID, _BLOCK):
            if rows.size == 0:
                break
            cols = np.arange(j, min(j + _BLOCK, ARC_GRID))
            a = _guard(value, l0[rows, None], c0[rows, None], us0[rows, None],
                       base[rows, None], u[rows, None], cols)
            out = (a >= 0.0) | (a < -math.pi)
            fired = out.any(axis=1)
            first = np.argmax(out, axis=1)[fired]
            hit = rows[fired]
            k[hit] = j + first
            a_k[hit] = a[fired, first]
            anti[hit] = a_k[hit] < -math.pi
            rows = rows[~fired]
    return k, anti, a_k


@lru_cache(maxsize=64)
def _slope_objective(expr: Any) -> Any:
    """The certified ``(low, high)`` of ``|delta'|`` on a box (``None``: no enclosure)."""
    import sympy

    from friwalk_verify.certify.interval.branch_and_bound import abs_max
    from friwalk_verify.certify.interval.enclosure import RealFunction, Unsupported
    from friwalk_verify.model.symbols import l_symbol

    var = l_symbol()
    try:
        return abs_max([RealFunction.build(sympy.diff(expr, var), var, mean_value=False)])
    except (Unsupported, TypeError, ValueError):
        return None


@lru_cache(maxsize=4096)
def _chunk_bounds(expr: Any, chunk: int) -> np.ndarray:
    """Certified upper bounds of ``|delta'|`` on the 16 boxes ``[k BOX, (k + 1) BOX]``,
    ``16 chunk <= k < 16 (chunk + 1)`` (``inf`` where there is no finite enclosure)."""
    from friwalk_verify.certify.interval.enclosure import Unsupported

    objective = _slope_objective(expr)
    out = np.full(16, np.inf)
    if objective is None:
        return out
    for i, k in enumerate(range(16 * chunk, 16 * chunk + 16)):
        try:
            out[i] = objective(k * _BOX, (k + 1) * _BOX, 53)[1]
        except (Unsupported, ArithmeticError, TypeError, ValueError):
            out[i] = np.inf
    return np.where(np.isnan(out), np.inf, out)


def _box_bounds(expr: Any, k_lo: int, k_hi: int) -> np.ndarray:
    """Certified upper bounds of ``|delta'|`` on ``[k BOX, (k + 1) BOX]``, ``k_lo <= k < k_hi``
    (multiples of 16), cached per 16 boxes: the blocks of a batch share them."""
    return np.concatenate([_chunk_bounds(expr, c) for c in range(k_lo // 16, k_hi // 16)])


def slope_bounds(delta: ApproachFunction, centre: np.ndarray) -> np.ndarray:
    """A certified bound of ``|delta'|`` on ``[c - 1, c + 1]`` for each ``c`` of ``centre``.

    The union of the width-``1/4`` boxes that cover the interval (padded by ``1e-6``) is
    bounded by the largest box bound (``inf`` where no finite enclosure exists).  Box bounds
    are computed on a range rounded out to multiples of 16 boxes and cached per ``delta``.
    """
    c = np.where(np.isfinite(centre), centre, 0.0)
    first = np.floor((c - 1.0 - 1e-6) / _BOX).astype(np.int64)
    last = np.floor((c + 1.0 + 1e-6) / _BOX).astype(np.int64)
    k_lo = int(first.min(initial=0)) // 16 * 16
    k_hi = -(-(int(last.max(initial=0)) + 1) // 16) * 16
    bounds = _box_bounds(delta.expr, k_lo, k_hi)
    span = int((last - first).max(initial=0))
    window = bounds.copy()
    for s in range(1, span + 1):  # window[i] = max(bounds[i .. i + span])
        window[:-s] = np.maximum(window[:-s], bounds[s:])
    out = window[first - k_lo]
    return np.where(np.isfinite(centre), out, np.inf)


def scan_lipschitz(delta: ApproachFunction, l0: np.ndarray, c0: np.ndarray, s0: np.ndarray,
                   u: np.ndarray, base: np.ndarray,
                   a0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bracket of :func:`scan_blocks`, visiting only points that may fire (module doc)."""
    k, anti, a_k, _ = _lipschitz_scan(delta, l0, c0, s0, u, base, a0)
    return k, anti, a_k


def _lipschitz_scan(delta: ApproachFunction, l0: np.ndarray, c0: np.ndarray, s0: np.ndarray,
                    u: np.ndarray, base: np.ndarray, a0: np.ndarray) -> tuple[np.ndarray, ...]:
    """:func:`scan_lipschitz`, and ``a`` at ``k - 1`` where the scan visited it (``a0`` where
    ``k = 0``; NaN where it was skipped)."""
    value = compiled(delta).value
    n = len(l0)
    k = np.full(n, ARC_GRID - 1)
    anti = np.zeros(n, dtype=bool)
    a_k = np.full(n, np.nan)
    a_before = np.full(n, np.nan)
    bound = slope_bounds(delta, l0 + u * c0)
    # a' lies in [1 - D, 1 + D]: grid steps per unit of distance to M (a rises at most at
    # 1 + D) and to A (a falls at most at D - 1; never if D < 1); 0 (visit all) if unbounded
    cell = (1.0 + 1e-12) * float(np.max(np.diff(_grid(ARC_GRID)[0], prepend=0.0)))
    finite = np.isfinite(bound)
    reach_m = np.where(finite, 1.0 / (cell * (1.0 + bound)), 0.0)
    reach_a = np.where(finite, 1.0 / (cell * np.maximum(bound - 1.0, 1e-12)), 0.0)
    # the rows' data stacked, compacted to the rows not yet bracketed after each pass
    work = np.stack([l0, c0, u * s0, base, u, reach_m, reach_a])
    act = np.arange(n)
    j = np.full(n, -1)
    a = a0
    while act.size:
        w_l0, w_c0, w_us0, w_base, w_u, w_rm, w_ra = work
        # the nearest point that may be outside: ceil of the smaller distance in grid steps
        to_m = np.maximum(-a - _MARGIN, 0.0) * w_rm
        to_a = np.maximum(a + (math.pi - _MARGIN), 0.0) * w_ra
        skip = np.ceil(np.minimum(to_m, to_a))
        j_old, a_old = j, a
        j = np.minimum(j + np.maximum(skip, 1.0).astype(np.int64), ARC_GRID - 1)
        a = _guard(value, w_l0, w_c0, w_us0, w_base, w_u, j)
        last = (a >= 0.0) | (a < -math.pi) | (j == ARC_GRID - 1)
        if last.any():
            # integer indices, not the mask: numpy's boolean indexing is several times slower
            fired = np.flatnonzero(last)
            hit, a_hit = act[fired], a[fired]
            k[hit] = j[fired]
            a_k[hit] = a_hit
            anti[hit] = a_hit < -math.pi
            a_before[hit] = np.where(j_old[fired] == j[fired] - 1, a_old[fired], np.nan)
            keep = np.flatnonzero(~last)
            act, j, a, work = act[keep], j[keep], a[keep], work.take(keep, axis=1)
    return k, anti, a_k, a_before


def first_exit(delta: ApproachFunction, l0: np.ndarray, th0: np.ndarray, u: np.ndarray,
               a0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """First ``tau`` in ``(0, 2 pi]`` where ``a`` leaves ``[-pi, 0)`` (see the module docstring).

    The start counts as inside (``a0 = 0`` leaves ``M``, ``a0 = -pi`` leaves ``A``).  Newton
    starts from the secant (regula falsi) point of the bracket where the guard is strictly
    negative at its left end, else from the midpoint.

    Returns
    -------
    (tau, hits_anti, cos_theta0) : ndarrays (N,)
        The crossing time, whether the guard that fired is ``A`` (else ``M``), and
        ``cos theta0`` (reused by the caller).
    """
    value = compiled(delta).value
    c0, s0 = np.cos(th0), np.sin(th0)
    base = a0 - u * value(l0)
    if len(l0) >= LIPSCHITZ_ROWS:
        k, anti, a_hi, a_lo = _lipschitz_scan(delta, l0, c0, s0, u, base, a0)
    else:
        k, anti, a_hi = scan_blocks(delta, l0, c0, s0, u, base)
        a_lo = np.where(k > 0, np.nan, a0)
    grid = _grid(ARC_GRID)[0]
    hi = grid[k]
    prev = np.maximum(k - 1, 0)
    lo = np.where(k > 0, grid[prev], 0.0)
    # a at the bracket's left end, where the scan did not already evaluate it (the same value)
    r = np.flatnonzero(np.isnan(a_lo) & (k > 0))
    a_lo[r] = _guard(value, l0[r], c0[r], u[r] * s0[r], base[r], u[r], prev[r])
    # g = s (a - c) goes from < 0 to >= 0: s = +1, c = 0 for M; s = -1, c = -pi for A
    sgn = np.where(anti, -1.0, 1.0)
    target = np.where(anti, -math.pi, 0.0)
    base_g = base - target  # a - c = base_g + tau + u delta(l(tau))
    g_lo, g_hi = sgn * (a_lo - target), sgn * (a_hi - target)
    with np.errstate(invalid="ignore", divide="ignore"):
        secant = lo + (hi - lo) * (g_lo / (g_lo - g_hi))
    start = np.where((g_lo < 0) & (secant > lo) & (secant < hi), secant, 0.5 * (lo + hi))
    tau = _newton(compiled(delta).value_and_slope, th0, l0, c0, u, base_g, sgn, lo, hi, start)
    return tau, anti, c0


def _newton(value_and_slope, th0, l0, c0, u, base_g, sgn, lo, hi, tau) -> np.ndarray:
    """Safeguarded Newton on ``g = sgn (base_g + tau + u delta(l(tau)))`` in ``[lo, hi]``.

    ``g(lo) < 0 <= g(hi)``; a step that leaves the bracket is replaced by bisection.  A row
    stops when its step or its bracket is below rounding; stopped rows are dropped from the
    working arrays once a quarter of them has stopped (until then they are carried, frozen).
    """
    out = np.empty(len(tau))
    rows = np.arange(len(tau))
    work = [th0, l0, c0, u, base_g, sgn, lo, hi, tau]
    live = np.ones(len(tau), dtype=bool)
    for _ in range(_NEWTON):
        w_th0, w_l0, w_c0, w_u, w_b, w_s, w_lo, w_hi, w_t = work
        th = w_th0 + w_u * w_t
        value, slope = value_and_slope(w_l0 - w_u * (np.cos(th) - w_c0))
        val = w_s * ((w_b + w_t) + w_u * value)
        der = w_s * (1.0 + w_u * slope * np.sin(th))
        lo_n = np.where(val < 0, w_t, w_lo)
        hi_n = np.where(val >= 0, w_t, w_hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = w_t - val / der
        ok = (der > 0) & (step >= lo_n) & (step <= hi_n)
        new = np.where(ok, step, 0.5 * (lo_n + hi_n))
        zero = np.flatnonzero(val == 0)  # on the root: stay (few rows; no full np.where)
        new[zero] = w_t[zero]
        scale = np.maximum(w_t, 1.0)
        going = ((np.abs(new - w_t) > 4e-16 * scale) & (hi_n - lo_n > 4e-15 * scale)
                 & (val != 0) & live)
        frozen = np.flatnonzero(~live)
        new[frozen] = w_t[frozen]
        work[6:] = [lo_n, hi_n, new]
        live = going
        count = int(np.count_nonzero(going))
        if count == 0:
            break
        if count < 0.75 * len(going):
            stopped, keep = np.flatnonzero(~going), np.flatnonzero(going)
            out[rows[stopped]] = new[stopped]
            rows = rows[keep]
            work = [w[keep] for w in work]
            live = np.ones(count, dtype=bool)
    out[rows] = work[8]
    return out
