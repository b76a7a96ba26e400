r"""Certified ultimate band of the sampled path follower: invariant and attractive.

For a ``delta``, a controller rate and the disturbances of :class:`~.band_map.BandSettings`
this module certifies a set ``B`` (a union of grid cells in ``(l_tilde, theta_tilde)`` times
the pending-command queue) with

* **invariance**: one sample step maps ``B`` into ``B``.  ``B`` is the forward closure of a seed
  set under the cell map: every cell's one-step image is enclosed
  (:func:`~.band_map.build_tables`), the sampled decision is taken per cell (a cell on which
  ``e`` may have either sign takes both branches), and every grid cell the enclosure touches is
  added until nothing new is reached.  Then ``F(B) subset B`` by construction.  A closure that
  leaves the grid (the band limit) is *inconclusive*;
* **attraction**: every start of the compact domain ``D`` (with any pending commands) enters
  ``B`` within ``N`` steps.  ``D`` is covered by boxes that are pushed forward exactly (heading
  on the lattice, ``l`` as outward-rounded float intervals, no re-gridding), splitting into both
  branches where the decision is undecided; boxes of the same heading cell and queue whose ``l``
  intervals overlap are replaced by their union (a box's ``l`` interval only ever grows, so
  this is sound).  A box is done when it lies inside
  ``B``; the largest step count is ``N``.  Boxes that leave the grid or outlive the step budget
  are reported as the undecided set.

**What the band promises.**  ``B`` is invariant and every start of ``D`` enters ``B`` within
``N`` samples.  The reported numbers are ``B``'s extent: at the sample instants
``|l| <= b_l``, ``|theta| <= b_theta`` (the bounding box of ``B``), and between samples
``|l| <= b_l_between``.  The bounding box itself is *not* claimed invariant (a start in the
box but outside ``B`` may leave the box before it enters ``B``); only ``B`` is.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from friwalk_verify.certify.band.step_map import CODE, BandSettings, StepTables
from friwalk_verify.certify.band.visited import Visited, sorted_unique
from friwalk_verify.outcomes import ArrayFields, Serialised, Status

__all__ = ["BandCertificate", "closure", "attraction", "RangeTable", "decide"]

#: The promise of a proved band certificate, in words (text, JSON and ``ci`` say the same).
PROMISE = ("B is invariant (one sample step maps B into B) and every start of the domain, with "
           "any pending commands, is in B within {N} samples; the band is B's extent: at the "
           "samples |l~| <= {b_l:.4g}, |theta~| <= {b_theta:.4g} rad, between samples "
           "|l~| <= {between:.4g}; the bounding box itself is not claimed invariant")

_DOWN = -np.inf
_UP = np.inf


class RangeTable:
    """Range minimum/maximum over index intervals (sparse table, vectorised queries)."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray) -> None:
        self.mins = [lo]
        self.maxs = [hi]
        k = 1
        while 2 * k <= len(lo):
            self.mins.append(np.minimum(self.mins[-1][:-k], self.mins[-1][k:]))
            self.maxs.append(np.maximum(self.maxs[-1][:-k], self.maxs[-1][k:]))
            k *= 2

    def query(self, i0: np.ndarray, i1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(min lo[i0..i1], max hi[i0..i1])`` for each pair (inclusive)."""
        n = i1 - i0 + 1
        level = np.floor(np.log2(np.maximum(n, 1))).astype(int)
        out_lo = np.empty(len(i0))
        out_hi = np.empty(len(i0))
        for k in np.unique(level):
            s = level == k
            span = 1 << int(k)
            a, b = i0[s], i1[s] - span + 1
            out_lo[s] = np.minimum(self.mins[k][a], self.mins[k][b])
            out_hi[s] = np.maximum(self.maxs[k][a], self.maxs[k][b])
        return out_lo, out_hi


def _sum_down(*xs: np.ndarray) -> np.ndarray:
    out = xs[0]
    for x in xs[1:]:
        out = np.nextafter(out + x, _DOWN)
    return out


def _sum_up(*xs: np.ndarray) -> np.ndarray:
    out = xs[0]
    for x in xs[1:]:
        out = np.nextafter(out + x, _UP)
    return out


def decide(t: StepTables, rt: RangeTable, jj: np.ndarray, i0: np.ndarray,
           i1: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which actions the sampled law may hold on heading cell ``jj``, ``l`` cells ``i0..i1``.

    ``e = theta + delta(l)`` over the cells widened by the noise; Turn Right (``-1``) is
    possible where ``e > 0`` is, Turn Left (``+1``) where ``e < 0`` is, and Go Straight (``0``,
    the held action on ``M`` where ``|u_eq| < 1/2``) where ``e = 0`` is; on ``M`` the law may
    also hold ``+-1``, which the two others cover because ``e = 0`` lies in the closed range.
    Returns ``(minus, plus, zero)`` boolean arrays.
    """
    d_lo, d_hi = rt.query(i0, i1)
    e_lo = _sum_down(t.theta_lo[jj], np.full(len(jj), -t.noise_theta), d_lo)
    e_hi = _sum_up(t.theta_hi[jj], np.full(len(jj), t.noise_theta), d_hi)
    zero = (e_lo <= 0) & (e_hi >= 0)
    return (e_hi > 0) | zero, (e_lo < 0) | zero, zero


def _commands(t: StepTables, q: np.ndarray, u: int) -> tuple[np.ndarray, np.ndarray]:
    """``(pair index c, new queue)`` for decision ``u`` with pending commands ``q``.

    ``q`` holds two bits per pending command (:data:`~.band_map.CODE`), the most recent in the
    lowest bits: digit ``t - 1`` is ``u_{k-t}``.  Step ``k`` applies ``a = u_{k-m-1}`` for
    ``rho h`` and ``b = u_{k-m}`` for the rest.
    """
    m, rho = t.settings.delay_split
    nq = t.settings.queue_length
    code = CODE[u]
    if nq == 0:
        a = b = np.full(len(q), code)
    else:
        b = np.full(len(q), code) if m == 0 else (q >> (2 * (m - 1))) & 3
        a = (q >> (2 * (nq - 1))) & 3 if rho > 0 else b
    newq = ((q << 2) | code) & ((1 << (2 * nq)) - 1)
    return 3 * a + b, newq


def _images(t: StepTables, rt: RangeTable, q: np.ndarray, jj: np.ndarray, i0: np.ndarray,
            i1: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> Iterator[tuple[np.ndarray, ...]]:
    """One sample of the boxes ``(q, jj, [lo, hi])`` (``l`` cells ``i0..i1``) under each action
    the law may hold there: ``(pair c, new queue, jj, lo', hi')``, ``l`` rounded outward."""
    for u, ok in zip((-1, 1, 0), decide(t, rt, jj, i0, i1), strict=True):
        if ok.any():
            c, nq = _commands(t, q[ok], u)
            j0 = jj[ok]
            yield (c, nq, j0, np.nextafter(lo[ok] + t.dl_lo[c, j0], _DOWN),
                   np.nextafter(hi[ok] + t.dl_hi[c, j0], _UP))


def _expand(q: np.ndarray, jlo: np.ndarray, jhi: np.ndarray, ilo: np.ndarray,
            ihi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All ``(q, j, i)`` in the given index ranges."""
    nj = jhi - jlo + 1
    ni = ihi - ilo + 1
    total = nj * ni
    rep = np.repeat(np.arange(len(q)), total)
    start = np.repeat(np.cumsum(total) - total, total)
    off = np.arange(int(total.sum())) - start
    return q[rep], jlo[rep] + off // ni[rep], ilo[rep] + off % ni[rep]


def closure(t: StepTables, seed: tuple[np.ndarray, np.ndarray, np.ndarray], *,
            limit: tuple[int, int], max_cells: int = 3_000_000) -> tuple[np.ndarray | None, str]:
    """Forward closure of the seed cells ``(q, jj, ii)`` under the cell map.

    ``limit = (n_l, n_theta)``: the closure must stay in the cells ``-n_l <= i < n_l``,
    ``-n_theta <= j < n_theta`` (the band limit).  Returns the sorted keys
    ``(q * J + jj) * I + ii`` of ``B``, or ``None`` with the reason when the closure leaves the
    limit or exceeds ``max_cells``.
    """
    J, I = 2 * t.n_theta, 2 * t.n_l
    i_min, i_max = t.n_l - limit[0], t.n_l + limit[0]
    j_min, j_max = t.n_theta - limit[1], t.n_theta + limit[1]
    rt = RangeTable(t.delta_lo, t.delta_hi)
    edges = (np.arange(I + 1) - t.n_l) * t.w_l
    seen = Visited(t, (i_min, i_max), (j_min, j_max))
    if ((seed[2] < i_min).any() or (seed[2] >= i_max).any() or (seed[1] < j_min).any()
            or (seed[1] >= j_max).any()):
        return None, "the forward closure leaves the band limit"
    frontier = seen.add(sorted_unique((seed[0] * J + seed[1]) * I + seed[2]))
    while len(frontier):
        ii = frontier % I
        jj = (frontier // I) % J
        q = frontier // (I * J)
        new = []
        for c, nq, j0, lo, hi in _images(t, rt, q, jj, ii, ii, edges[ii], edges[ii + 1]):
            ilo = np.floor(lo / t.w_l).astype(np.int64) + t.n_l
            ihi = np.ceil(hi / t.w_l).astype(np.int64) - 1 + t.n_l
            jlo, jhi = j0 + t.shift_lo[c], j0 + t.shift_hi[c]
            if ((ilo < i_min).any() or (ihi >= i_max).any() or (jlo < j_min).any()
                    or (jhi >= j_max).any()):
                return None, "the forward closure leaves the band limit"
            qq, j2, i2 = _expand(nq, jlo, jhi, ilo, ihi)
            new.append((qq * J + j2) * I + i2)
        keys = np.concatenate(new) if new else np.zeros(0, np.int64)
        frontier = seen.add(keys)
        if seen.count > max_cells:
            return None, f"the forward closure exceeds {max_cells} cells"
    return seen.keys(), ""


def _merge(t: StepTables, q: np.ndarray, jj: np.ndarray, lo: np.ndarray,
           hi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Union of overlapping ``l`` intervals within each ``(q, jj)`` group (a superset: sound).

    The boxes are sorted by one integer key, the group and the ``l`` cell of ``lo`` (one
    ``argsort`` instead of a three-key ``lexsort``); a sweep with the running maximum of ``hi``
    joins each box to the previous component when its ``lo`` is below that maximum, and each
    component becomes ``[min lo, max hi]``, a superset of its boxes.  Within one ``l`` cell the
    order of ``lo`` is not sorted, so two boxes may be joined across a gap inside that cell:
    the union then touches no cell that its boxes do not.
    """
    I = 2 * t.n_l
    cell = np.clip(np.floor(lo / t.w_l).astype(np.int64) + t.n_l + 1, 0, I + 1)
    g = q * (2 * t.n_theta) + jj
    order = np.argsort(g * (I + 2) + cell)
    q, jj, lo, hi, g = q[order], jj[order], lo[order], hi[order], g[order]
    group = np.concatenate([[True], g[1:] != g[:-1]])
    gid = np.cumsum(group) - 1
    # segmented running maximum of hi as one running maximum of hi + 4 gid (|hi| < 2); lo is
    # offset alike, so a rounding of the offsets can only join boxes (a superset: sound)
    off = 4.0 * gid
    run = np.maximum.accumulate(hi + off)
    start = group.copy()
    start[1:] |= (lo[1:] + off[1:]) > run[:-1]
    idx = np.flatnonzero(start)
    if not len(idx):
        return q, jj, lo, hi
    return q[idx], jj[idx], np.minimum.reduceat(lo, idx), np.maximum.reduceat(hi, idx)


def _chop(q: np.ndarray, jj: np.ndarray, lo: np.ndarray, hi: np.ndarray,
          width: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Cut each ``l`` interval into ``ceil(len/width)`` pieces sharing their edges."""
    n = np.maximum(1, np.ceil((hi - lo) / width)).astype(np.int64)
    if (n == 1).all():
        return q, jj, lo, hi
    rep = np.repeat(np.arange(len(q)), n)
    k = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
    nn, a, b = n[rep], lo[rep], hi[rep]
    left = np.where(k == 0, a, np.clip(a + (b - a) * (k / nn), a, b))
    right = np.where(k == nn - 1, b, np.clip(a + (b - a) * ((k + 1) / nn), a, b))
    return q[rep], jj[rep], left, right


def attraction(t: StepTables, band: np.ndarray, domain: tuple[float, float], *,
               max_steps: int, stall: int, near: tuple[float, float] | None = None,
               box_cells: int = 16,
               max_boxes: int = 2_000_000) -> tuple[int | None, dict[str, object]]:
    """Steps within which every start of ``|l| <= domain[0], |theta| <= domain[1]`` enters ``B``.

    Returns ``(N, info)``; ``N`` is ``None`` when some boxes are undecided (``info`` says which).
    When the number of boxes outside ``B`` has not fallen for ``stall`` steps and all of them lie
    in the box ``|l| <= near[0]``, ``|theta| <= near[1]``, the search stops
    and ``info["stalled"]`` holds the cells ``(q, jj, ii)`` covering them: the caller may add
    them to the seed of ``B`` (the start then enters the new closure at step ``N``).
    """
    J, I = 2 * t.n_theta, 2 * t.n_l
    nq = t.settings.queue_length
    digits = np.arange(4 ** nq)
    valid = np.ones(len(digits), bool)
    for k in range(nq):  # pending commands at the start: any of the three actions
        valid &= ((digits >> (2 * k)) & 3) != 3
    queues = digits[valid]
    Q = len(queues)
    rt = RangeTable(t.delta_lo, t.delta_hi)
    dl, dth = domain
    i_lo, i_hi = -int(math.ceil(dl / t.w_l)), int(math.ceil(dl / t.w_l))
    starts = np.arange(i_lo, i_hi, box_cells)
    lo0 = starts * t.w_l
    hi0 = np.minimum(starts + box_cells, i_hi) * t.w_l
    j_lo = int(math.floor(-dth / t.w_theta)) - 1 + t.n_theta
    j_hi = int(math.ceil(dth / t.w_theta)) + t.n_theta
    if i_lo + t.n_l < 0 or i_hi > t.n_l or j_lo < 0 or j_hi > J:
        return None, {"reason": "the domain is larger than the grid"}
    jj_all = np.arange(j_lo, j_hi)
    q = np.repeat(queues, len(jj_all) * len(lo0))
    jj = np.tile(np.repeat(jj_all, len(lo0)), Q)
    lo = np.tile(lo0, Q * len(jj_all))
    hi = np.tile(hi0, Q * len(jj_all))
    pieces = len(q)
    best, best_step = len(q) + 1, 0
    merged = len(q)
    for step in range(max_steps + 1):
        i0 = np.floor(lo / t.w_l).astype(np.int64) + t.n_l
        i1 = np.ceil(hi / t.w_l).astype(np.int64) - 1 + t.n_l
        out = (i0 < 0) | (i1 >= I) | (jj < 0) | (jj >= J)
        if out.any():
            return None, {"reason": "boxes leave the grid", "step": step,
                          "undecided_boxes": int(out.sum()),
                          "undecided_box": _bbox(t, jj[out], lo[out], hi[out])}
        base = (q * J + jj) * I
        count = np.searchsorted(band, base + i1, "right") - np.searchsorted(band, base + i0)
        keep = count < i1 - i0 + 1
        q, jj, lo, hi, i0, i1 = q[keep], jj[keep], lo[keep], hi[keep], i0[keep], i1[keep]
        if not len(q):
            return step, {"boxes": pieces}
        if len(q) < best:
            best, best_step = len(q), step
        elif step - best_step >= stall and near is not None and bool(
                (np.abs(lo) <= near[0]).all() and (np.abs(hi) <= near[0]).all()
                and (np.abs(t.theta_lo[jj]) <= near[1]).all()
                and (np.abs(t.theta_hi[jj]) <= near[1]).all()):
            cells = _expand(q, jj, jj, i0, i1)
            return step, {"boxes": pieces, "stalled": cells, "stalled_boxes": int(len(q)),
                          "stalled_box": _bbox(t, jj, lo, hi)}
        if step == max_steps:
            break
        q, jj, lo, hi = _chop(q, jj, lo, hi, box_cells * t.w_l)
        i0 = np.floor(lo / t.w_l).astype(np.int64) + t.n_l
        i1 = np.ceil(hi / t.w_l).astype(np.int64) - 1 + t.n_l
        parts = []
        for c, new_q, j0, nlo, nhi in _images(t, rt, q, jj, i0, i1, lo, hi):
            for s in range(int((t.shift_hi - t.shift_lo).max()) + 1):
                sel = t.shift_lo[c] + s <= t.shift_hi[c]
                parts.append((new_q[sel], j0[sel] + t.shift_lo[c][sel] + s, nlo[sel], nhi[sel]))
        q, jj, lo, hi = (np.concatenate([p[k] for p in parts]) for k in range(4))
        if len(q) > 1.3 * merged:  # union of overlapping boxes when their number has grown
            q, jj, lo, hi = _merge(t, q, jj, lo, hi)
            merged = len(q)
        pieces += len(q)
        if len(q) > max_boxes:
            return None, {"reason": f"more than {max_boxes} boxes", "step": step}
    return None, {"reason": f"boxes still outside the band after {max_steps} steps",
                  "step": max_steps, "undecided_boxes": int(len(q)),
                  "undecided_box": _bbox(t, jj, lo, hi)}


def _bbox(t: StepTables, jj: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> dict[str, float]:
    return {"l_min": float(lo.min()), "l_max": float(hi.max()),
            "theta_min": float(t.theta_lo[jj].min()), "theta_max": float(t.theta_hi[jj].max())}


@dataclass(frozen=True, kw_only=True, repr=False)
class BandCertificate(Serialised, ArrayFields):
    """The outcome of one band certificate (normalised units unless a name says otherwise).

    Attributes
    ----------
    status : Status
        ``PROVED`` when ``B`` is invariant and attracts the domain; else ``INCONCLUSIVE``.
    b_l, b_theta : float or None
        Extent of ``B`` at the sample instants (``|l_tilde| <= b_l``, rad): its bounding box,
        which is not itself claimed invariant.
    b_l_between : float or None
        Extent of ``B`` between samples: ``|l_tilde| <= b_l_between`` along every trajectory
        from ``B`` (the number ``band_within`` checks).
    entry_steps : int or None
        Every start of ``domain`` is in ``B`` after at most this many samples.
    cells : int
        Cells of ``B`` (with the queue of pending commands).
    keys : ndarray or None
        Sorted cell keys ``(q J + j + n_theta) I + i + n_l`` of ``B`` (``grid`` gives ``w_l``,
        ``w_theta``, ``n_l``, ``n_theta``); not serialised.
    """

    status: Status
    settings: BandSettings
    domain: tuple[float, float]
    b_l: float | None
    b_theta: float | None
    b_l_between: float | None
    entry_steps: int | None
    cells: int
    grid: dict[str, float]
    detail: str = ""
    undecided: dict[str, object] = field(default_factory=dict)
    keys: np.ndarray | None = field(default=None, compare=False)
    method: str = ("interval enclosure (python-flint arb, outward-rounded floats) of the "
                   "closed-form one-step map over a cell cover; forward closure for invariance, "
                   "exact box propagation for attraction")

    @property
    def holds(self) -> bool:
        """The band is proved (invariant and attractive)."""
        return self.status is Status.PROVED

    @property
    def entry_time(self) -> float | None:
        """Entry-time bound in seconds (``entry_steps / rate``)."""
        return None if self.entry_steps is None else self.entry_steps / self.settings.rate

    @property
    def promise(self) -> str:
        """What a proved certificate promises, in words (empty unless proved)."""
        if not self.holds or self.b_l is None:
            return ""
        return PROMISE.format(N=self.entry_steps, b_l=self.b_l, b_theta=self.b_theta,
                              between=self.b_l_between)

    @property
    def _band_json(self) -> dict[str, object] | None:
        """The band block of the JSON, normalised and in metres (``None`` without a band)."""
        R, between = self.settings.params.turning_radius, self.b_l_between
        return None if self.b_l is None else {
            "l": self.b_l, "theta": self.b_theta, "l_m": self.b_l * R, "l_between_samples": between,
            "l_between_samples_m": None if between is None else between * R,
            "meaning": "extent of the invariant set B (not itself invariant)"}

    #: The JSON object; lengths also in metres (``domain`` as ``{"l": .., "theta": ..}``).
    JSON_FIELDS = ("status", "method", "detail", "settings", "_domain_json", "_band_json",
                   "promise", "entry_steps", "entry_time", "cells", "grid", "undecided")
    JSON_KEYS = {"_domain_json": "domain", "_band_json": "band", "entry_time": "entry_time_s"}

    @property
    def _domain_json(self) -> dict[str, float]:
        return {"l": self.domain[0], "theta": self.domain[1]}
