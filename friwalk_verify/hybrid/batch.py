"""Deterministic initial states for batch runs: a grid plus seeded quasi-random points.

``sample_initial_states(n, seed=s, domain_l=(lo, hi))`` returns ``(n, 2)`` states
``(l_tilde, theta_tilde)``: a ``g x g`` grid with ``g = floor(sqrt(n/2))`` (cell centres, so the
grid avoids the measure-zero boundaries ``theta = +-pi``), then ``n - g^2`` scrambled Sobol'
points (``scipy.stats.qmc.Sobol(d=2, seed=seed)``, drawn as a power-of-two block and truncated).
The same arguments always give the same array.
"""

from __future__ import annotations

import math

import numpy as np

from friwalk_verify.errors import InvalidArgument

__all__ = ["sample_initial_states", "check_domain"]


def check_domain(name: str, domain: tuple[float, float]) -> tuple[float, float]:
    """A finite interval ``(lo, hi)`` with ``lo < hi`` or :class:`InvalidArgument`."""
    try:
        lo, hi = (float(x) for x in domain)
    except (TypeError, ValueError):
        raise InvalidArgument(name, domain, "a pair of numbers (lo, hi)") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InvalidArgument(name, domain, "finite numbers with lo < hi")
    return lo, hi


def sample_initial_states(n: int, *, seed: int = 0,
                          domain_l: tuple[float, float] = (-10.0, 10.0),
                          domain_theta: tuple[float, float] = (-math.pi, math.pi)) -> np.ndarray:
    """``n`` deterministic initial states over ``domain_l x domain_theta`` (see module docstring).

    Examples
    --------
    >>> s = sample_initial_states(8, seed=1)
    >>> s.shape, bool(np.all(np.abs(s[:, 0]) <= 10))
    ((8, 2), True)
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise InvalidArgument("n", n, "a positive integer")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidArgument("seed", seed, "a non-negative integer")
    llo, lhi = check_domain("domain_l", domain_l)
    tlo, thi = check_domain("domain_theta", domain_theta)
    g = int(math.isqrt(n // 2))
    parts = []
    if g > 0:
        cl = llo + (np.arange(g) + 0.5) * (lhi - llo) / g
        ct = tlo + (np.arange(g) + 0.5) * (thi - tlo) / g
        L, T = np.meshgrid(cl, ct, indexing="ij")
        parts.append(np.column_stack([L.ravel(), T.ravel()]))
    rest = n - g * g
    if rest > 0:
        from scipy.stats import qmc

        m = int(math.ceil(math.log2(rest)))
        pts = qmc.Sobol(d=2, scramble=True, seed=seed).random_base2(m)[:rest]
        parts.append(np.column_stack([llo + (lhi - llo) * pts[:, 0],
                                      tlo + (thi - tlo) * pts[:, 1]]))
    return np.vstack(parts)
