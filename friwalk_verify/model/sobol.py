r"""Scrambled Sobol' points in two dimensions, bit-identical to ``scipy.stats.qmc.Sobol``.

``scipy.stats`` costs about 0.65 s to import; the default sampler of ``simulate --sample`` only
needs two-dimensional scrambled Sobol' points, so they are computed here with numpy alone.

Layer 1 (model): imports numpy only.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["scrambled_sobol"]

_BITS = 30


def scrambled_sobol(m: int, seed: Any) -> np.ndarray:
    """``2**m`` scrambled Sobol' points in ``[0, 1)^2``, bit-identical to scipy's.

    The construction of ``scipy.stats.qmc.Sobol(d=2, scramble=True, seed=seed)``
    (``bits = 30``): direction numbers of dimension 1 (``v_j = 2^(29 - j)``) and 2 (primitive
    polynomial ``x + 1``: ``m_j = 2 m_(j-1) XOR m_(j-1)``), linear matrix scrambling by random
    lower-triangular matrices (unit diagonal) and a random digital shift, both drawn from
    ``numpy.random.default_rng(seed)`` in scipy's order, then the Gray-code order of points.
    ``tests/test_sim_batch_sobol.py`` checks it against scipy.

    Examples
    --------
    >>> scrambled_sobol(2, 0).shape
    (4, 2)
    """
    rng = np.random.default_rng(seed)
    one = np.int64(1)
    shift = rng.integers(0, 2, size=(2, _BITS), dtype=np.uint32).astype(np.int64) @ (
        one << np.arange(_BITS, dtype=np.int64))
    ltm = np.tril(rng.integers(0, 2, size=(2, _BITS, _BITS), dtype=np.uint32)).astype(np.int64)
    ltm[:, np.arange(_BITS), np.arange(_BITS)] = 1
    j = np.arange(_BITS)
    mj = np.ones(_BITS, dtype=np.int64)
    for i in range(1, _BITS):
        mj[i] = (2 * mj[i - 1]) ^ mj[i - 1]
    sv = np.stack([one << (_BITS - 1 - j), mj << (_BITS - 1 - j)])
    pos = _BITS - 1 - j
    v = np.empty_like(sv)
    for d in range(2):
        vbits = (sv[d][:, None] >> pos[None, :]) & 1  # bit (29 - i) of v_j
        v[d] = ((vbits @ ltm[d].T) % 2) @ (one << pos)
    n = 1 << m
    k = np.arange(n, dtype=np.int64)
    gray = k ^ (k >> 1)
    quasi = np.empty((n, 2), dtype=np.int64)
    quasi[:] = shift
    for b in range(m):
        quasi ^= ((gray >> b) & 1)[:, None] * v[:, b]
    return quasi / float(1 << _BITS)
