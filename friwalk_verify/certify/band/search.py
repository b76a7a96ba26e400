r"""One band certificate end to end: tables, seed, closure, attraction (the public entry point).

:func:`certify_band` builds the interval one-step map (:mod:`.band_map`), seeds the closure
with the cells visited by a few float iterations of the nominal sampled law (the seed only
speeds the search up: the closure is invariant whatever the seed), certifies invariance and
attraction (:mod:`.band`) and returns a :class:`~.band.BandCertificate`.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any, cast

import numpy as np

from friwalk_verify.certify.band.certificate import BandCertificate, attraction, closure
from friwalk_verify.certify.band.step_map import BandSettings, build_tables
from friwalk_verify.errors import InvalidArgument, check_finite
from friwalk_verify.outcomes import Status

__all__ = ["certify_band", "DEFAULT_DOMAIN", "DEFAULT_LIMIT"]

#: Default attraction domain ``(|l_tilde|, |theta_tilde|)`` (normalised, rad).
DEFAULT_DOMAIN = (0.25, 0.25)
#: Default band limit ``(|l_tilde|, |theta_tilde|)``: beyond it the band "fails" (2 cm at
#: ``R = 0.3 m``, 0.35 rad = 20 degrees).
DEFAULT_LIMIT = (0.02 / 0.3, 0.35)


@lru_cache(maxsize=8)
def _delta_function(expr: Any) -> Any:
    from friwalk_verify.certify.interval.enclosure import RealFunction
    from friwalk_verify.model.approach_function import l_symbol

    # natural extension only: over cells of width ~1e-4 it is tight, and three times cheaper
    return RealFunction.build(expr, l_symbol(), mean_value=False)


def _seed(delta: Any, settings: BandSettings) -> np.ndarray:
    """Tail states ``(l, theta, q)`` of the nominal sampled law from a few starts (floats).

    ``q`` is the queue code of the pending commands the run really has at that sample (digit
    ``t`` the command decided ``t + 1`` samples earlier, :data:`~.step_map.CODE`): seeding with
    the queues a trajectory produces, not every queue, keeps the closure near the true band.
    """
    h = settings.h[1]
    m, rho = settings.delay_split
    rho_f = float(rho)
    steps = int(math.ceil(30.0 / h))
    l0 = np.linspace(-0.3, 0.3, 17)
    th0 = np.linspace(-0.3, 0.3, 17)
    L, TH = (a.ravel().copy() for a in np.meshgrid(l0, th0))
    queue = np.ones((settings.queue_length + 1, L.size))
    # delta tabled once and interpolated: the seed is only a hint (B is invariant whatever it is)
    grid = np.linspace(-1.0, 1.0, 8193)
    table = delta.value(grid)
    tail = []
    for k in range(steps):
        e = TH + np.interp(L, grid, table)
        u = np.where(e > 0, -1.0, 1.0)
        queue = np.roll(queue, 1, axis=0)
        queue[0] = u
        a, b = queue[m + (1 if rho > 0 else 0)], queue[m]
        for uu, s in ((a, rho_f * h), (b, (1 - rho_f) * h)):
            L = L + 2 * np.sin(s / 2) * np.sin(TH + uu * s / 2)
            TH = TH + uu * s
        if k >= steps - 200:
            q = sum((queue[t] > 0).astype(np.int64) << (2 * t)
                    for t in range(settings.queue_length))
            tail.append(np.column_stack([L, TH, q + np.zeros_like(L)]))
    pts = np.concatenate(tail)
    return pts[np.all(np.isfinite(pts), axis=1) & (np.abs(pts[:, 0]) < 0.2)
               & (np.abs(pts[:, 1]) < 0.5)]


def _extent(tables: Any, band: np.ndarray) -> tuple[float, float]:
    """Bounding box ``(b_l, b_theta)`` of the cells ``band`` (rounded up)."""
    J, I = 2 * tables.n_theta, 2 * tables.n_l
    i = band % I - tables.n_l
    j = (band // I) % J - tables.n_theta
    b_l = float(max(np.max(i + 1), -np.min(i))) * tables.w_l
    b_th = float(max(np.max(j + 1), -np.min(j))) * tables.w_theta * (1 + 1e-9)
    return b_l, b_th


def certify_band(delta: Any, settings: BandSettings | None = None, *,
                 domain: tuple[float, float] = DEFAULT_DOMAIN,
                 limit: tuple[float, float] = DEFAULT_LIMIT,
                 max_time: float = 40.0, resolution: int = 1) -> BandCertificate:
    r"""Certify the ultimate band of the sampled law for ``delta`` under ``settings``.

    Parameters
    ----------
    delta : ApproachFunction
        The approach angle ``delta(l_tilde)``.
    settings : BandSettings
        Rate and disturbances (default: 50 Hz, 0.5 m/s, none).
    domain : (float, float)
        Attraction domain ``|l_tilde| <= domain[0]``, ``|theta_tilde| <= domain[1]``.
    limit : (float, float)
        Band limit: a closure leaving ``|l_tilde| <= limit[0]``, ``|theta| <= limit[1]`` fails.
    max_time : float
        Normalised time budget of the attraction phase (``max_time / h`` samples).
    resolution : int
        Grid refinement factor (cells per ``h``: ``128 r`` in ``l``, ``16 r`` in heading).
    """
    settings = settings or BandSettings()
    for name, pair, cap in (("domain", domain, (1.0, 1.0)), ("limit", limit, (0.5, 0.8))):
        vals = [check_finite(name, v) for v in pair]
        if len(vals) != 2 or not all(0 < v <= c for v, c in zip(vals, cap, strict=True)):
            raise InvalidArgument(name, pair, f"a pair of positive bounds at most {cap}")
    fn = _delta_function(delta.expr)
    l_ext = max(2 * domain[0], limit[0]) + 0.05
    h_hi = settings.h[1]
    th_ext = min(max(domain[1] + 0.5, limit[1]), math.pi / 2 - 2 * h_hi - 0.01)
    if th_ext < domain[1] + 0.1:
        return BandCertificate(status=Status.INCONCLUSIVE, settings=settings,
                               domain=(domain[0], domain[1]), grid={}, b_l=None, b_theta=None,
                               b_l_between=None, entry_steps=None, cells=0,
                               detail=f"the step h = {h_hi:.4g} is too long for the grid "
                               "(|theta| + 2h < pi/2 is needed)")
    tables = build_tables(fn, settings, l_extent=l_ext, theta_extent=th_ext,
                          l_cells_per_h=128 * resolution, theta_cells_per_h=16 * resolution)
    grid = {"w_l": tables.w_l, "w_theta": tables.w_theta, "n_l": tables.n_l,
            "n_theta": tables.n_theta, "queue": settings.queue_length}
    lim = (int(math.floor(limit[0] / tables.w_l)), int(math.floor(limit[1] / tables.w_theta)))
    pts = _seed(delta, settings)
    ii = np.floor(pts[:, 0] / tables.w_l).astype(np.int64) + tables.n_l
    jj = np.floor(pts[:, 1] / tables.w_theta).astype(np.int64) + tables.n_theta
    qs = pts[:, 2].astype(np.int64)
    base = dict(settings=settings, domain=tuple(domain), grid=grid)
    if not len(ii):
        return BandCertificate(status=Status.INCONCLUSIVE, b_l=None, b_theta=None,
                               b_l_between=None, entry_steps=None, cells=0,
                               detail="the nominal law has no tail inside the band limit",
                               **base)  # type: ignore[arg-type]
    band, why = closure(tables, (qs, jj, ii), limit=lim)
    if band is None:
        return BandCertificate(status=Status.INCONCLUSIVE, b_l=None, b_theta=None,
                               b_l_between=None, entry_steps=None, cells=0,
                               detail=why, **base)  # type: ignore[arg-type]
    J, I = 2 * tables.n_theta, 2 * tables.n_l
    b_l0, b_th0 = _extent(tables, band)
    near = (min(2 * b_l0, limit[0]), min(2 * b_th0, limit[1]))
    steps, info = attraction(tables, band, domain, max_steps=int(math.ceil(max_time / h_hi)),
                             stall=int(math.ceil(2.0 / h_hi)), near=near)
    stalled = info.pop("stalled", None)
    if stalled is not None:  # absorb the slow boxes near the band: B := closure(B u boxes)
        sq, sj, si = cast("tuple[np.ndarray, np.ndarray, np.ndarray]", stalled)
        old = (band // (I * J), (band // I) % J, band % I)
        seed2 = tuple(np.concatenate([o, n]) for o, n in zip(old, (sq, sj, si), strict=True))
        band, why = closure(tables, seed2, limit=lim)  # type: ignore[arg-type]
        if band is None:
            return BandCertificate(status=Status.INCONCLUSIVE, b_l=None, b_theta=None,
                                   b_l_between=None, entry_steps=None, cells=0,
                                   detail="attraction stalled and " + why,
                                   **base)  # type: ignore[arg-type]
    b_l, b_th = _extent(tables, band)
    between = b_l + h_hi * math.sin(min(b_th + h_hi * (1 + tables.eps), math.pi / 2)) * (1 + 1e-9)
    status = Status.PROVED if steps is not None else Status.INCONCLUSIVE
    detail = ("invariant (forward closure) and attractive from the domain" if steps is not None
              else f"invariant, attraction undecided: {info.get('reason')}")
    return BandCertificate(status=status, b_l=b_l, b_theta=b_th, b_l_between=between,
                           entry_steps=steps, cells=int(len(band)), detail=detail, keys=band,
                           undecided={} if steps is not None else info,
                           **base)  # type: ignore[arg-type]
