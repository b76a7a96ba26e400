"""The cells a forward closure has reached: a set of integer cell keys with fast insertion.

Keys are ``(q J + j) I + i`` (:mod:`.certificate`); inside the band limit's window they are
kept as a bitmap (one byte a cell) when the window is at most 64 M cells, else as a sorted
array.  Both give the same answer; the bitmap avoids sorting the growing set at every step.
"""

from __future__ import annotations

import numpy as np

from friwalk_verify.certify.band.step_map import StepTables

__all__ = ["Visited", "sorted_unique"]


def sorted_unique(a: np.ndarray) -> np.ndarray:
    """``np.unique`` of an integer array by sorting (numpy's hash-based unique is slower here)."""
    a = np.sort(a)
    return a[np.concatenate([[True], a[1:] != a[:-1]])] if len(a) else a


class Visited:
    """The cells reached so far: a bitmap over the band limit's window when it is small enough,
    else a sorted key array."""

    def __init__(self, t: StepTables, irange: tuple[int, int], jrange: tuple[int, int]) -> None:
        self.I, self.J = 2 * t.n_l, 2 * t.n_theta
        self.i0, self.ni = irange[0], irange[1] - irange[0]
        self.j0, self.nj = jrange[0], jrange[1] - jrange[0]
        size = 4 ** t.settings.queue_length * self.ni * self.nj
        self.bitmap = np.zeros(size, bool) if size <= 64_000_000 else None
        self.sorted = np.zeros(0, np.int64)
        self.count = 0

    def _window(self, keys: np.ndarray) -> np.ndarray:
        i = keys % self.I - self.i0
        j = (keys // self.I) % self.J - self.j0
        return (keys // (self.I * self.J) * self.nj + j) * self.ni + i

    def add(self, keys: np.ndarray) -> np.ndarray:
        """Record ``keys`` (inside the window); return the new ones, sorted and unique."""
        if self.bitmap is not None:
            w = self._window(keys)
            fresh = ~self.bitmap[w]
            new = sorted_unique(keys[fresh])
            self.bitmap[self._window(new)] = True
        else:
            new = sorted_unique(keys)
            pos = np.clip(np.searchsorted(self.sorted, new), 0, max(len(self.sorted) - 1, 0))
            if len(self.sorted):
                new = new[self.sorted[pos] != new]
            self.sorted = np.sort(np.concatenate([self.sorted, new]))
        self.count += len(new)
        return new

    def keys(self) -> np.ndarray:
        """Sorted keys of every recorded cell."""
        if self.bitmap is None:
            return self.sorted
        w = np.flatnonzero(self.bitmap)
        i = w % self.ni + self.i0
        j = (w // self.ni) % self.nj + self.j0
        q = w // (self.ni * self.nj)
        return np.sort((q * self.J + j) * self.I + i)
