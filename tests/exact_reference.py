"""The exact engine's arc event as it was before issue 14's second pass: the slow reference.

``reference_arc_event`` is the previous ``friwalk_verify.hybrid.exact._arc_event`` verbatim
(commit 7807af9: every grid point up to the first crossing, 16 columns at a time, then
safeguarded Newton from the bracket's midpoint until the step is below rounding).  Together
with 12-node Gauss-Legendre on every partial cell (``path_following._ORDERS = ()``) it
recomputes the previous engine's outputs in the tests (``tests/test_sim_speed.py``).
"""

from __future__ import annotations

import math

import numpy as np

from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.model.approach_function import ApproachFunction

ARC_GRID = 128
_BLOCK = 16
_CHUNK = 4096
_NEWTON = 40
_TWO_PI = 2.0 * math.pi


def _value(delta: ApproachFunction, x: np.ndarray) -> np.ndarray:
    return compiled(delta).value(x)


def reference_first_exit(delta: ApproachFunction, l0: np.ndarray, th0: np.ndarray,
                         u: np.ndarray, a0: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(tau, anti, cos theta0)`` as ``hybrid.arc_event.first_exit`` returns them."""
    tau, anti = reference_arc_event(delta, l0, th0, u, a0)
    return tau, anti, np.cos(th0)


def reference_arc_event(delta: ApproachFunction, l0: np.ndarray, th0: np.ndarray,
                        u: np.ndarray, a0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First ``tau`` in ``(0, 2 pi]`` where the guard value ``a`` leaves ``[-pi, 0)``.

    ``a(tau) = a0 + tau + u (delta(l(tau)) - delta(l0))`` on the arc ``l = l0 - u (cos theta -
    cos theta0)`` (:func:`~friwalk_verify.hybrid.law.arc_guard_value`; ``u = +-1``).  The start
    counts as inside (``a0 = 0`` leaves ``M``, ``a0 = -pi`` leaves ``A``).  The grid is
    evaluated lazily, ``_BLOCK`` columns at a time and only on rows not yet bracketed; the root
    is then bisected and polished by safeguarded Newton (``a' = 1 + u delta'(l) sin theta``).

    Returns
    -------
    (tau, hits_anti) : ndarrays (N,)
        The crossing time and whether the guard that fired is ``A`` (else ``M``).
    """
    n = len(l0)
    d0 = _value(delta, l0)
    c0, s0 = np.cos(th0), np.sin(th0)
    grid = np.linspace(0.0, _TWO_PI, ARC_GRID + 1)[1:]
    cg, sg = np.cos(grid), np.sin(grid)
    base = a0 - u * d0
    k = np.full(n, ARC_GRID - 1)
    anti = np.zeros(n, dtype=bool)
    for r0 in range(0, n, _CHUNK):  # row chunks keep the (rows, _BLOCK) arrays in cache
        rows = np.arange(r0, min(r0 + _CHUNK, n))
        for j in range(0, ARC_GRID, _BLOCK):
            if rows.size == 0:
                break
            cols = slice(j, min(j + _BLOCK, ARC_GRID))
            ur = u[rows, None]
            cos_th = c0[rows, None] * cg[cols] - (ur * s0[rows, None]) * sg[cols]
            lg = l0[rows, None] - ur * (cos_th - c0[rows, None])
            a = (base[rows, None] + grid[cols]) + ur * _value(delta, lg)
            out = (a >= 0.0) | (a < -math.pi)
            fired = out.any(axis=1)
            first = np.argmax(out, axis=1)[fired]
            hit = rows[fired]
            k[hit] = j + first
            anti[hit] = a[fired, first] < -math.pi
            rows = rows[~fired]
    hi = grid[k]
    lo = np.where(k > 0, grid[np.maximum(k - 1, 0)], 0.0)
    # g = s (a - c) goes from < 0 to >= 0: s = +1, c = 0 for M; s = -1, c = -pi for A
    sgn = np.where(anti, -1.0, 1.0)
    target = np.where(anti, -math.pi, 0.0)

    both = compiled(delta).value_and_slope
    # safeguarded Newton inside the bracket (bisection where a step leaves it), per row until
    # the step is below rounding; only unfinished rows are evaluated
    tau = 0.5 * (lo + hi)
    act = np.arange(n)
    for _ in range(_NEWTON):
        t_a, u_a, sg_a = tau[act], u[act], sgn[act]
        th = th0[act] + u_a * t_a
        value, slope = both(l0[act] - u_a * (np.cos(th) - c0[act]))
        val = sg_a * (base[act] + t_a + u_a * value - target[act])
        der = sg_a * (1.0 + u_a * slope * np.sin(th))
        lo_a = np.where(val < 0, t_a, lo[act])
        hi_a = np.where(val >= 0, t_a, hi[act])
        with np.errstate(divide="ignore", invalid="ignore"):
            step = t_a - val / der
        ok = (der > 0) & (step >= lo_a) & (step <= hi_a)
        new = np.where(val == 0, t_a, np.where(ok, step, 0.5 * (lo_a + hi_a)))
        lo[act], hi[act], tau[act] = lo_a, hi_a, new
        going = (np.abs(new - t_a) > 4e-16 * np.maximum(t_a, 1.0)) & (val != 0)
        act = act[going]
        if act.size == 0:
            break
    return tau, anti
