r"""The one initial-state sampler: deterministic states ``(l_tilde, theta_tilde)`` for batch runs.

``sample_initial_states(n, seed=s, domain_l=(lo, hi), domain_theta=(a, b), design=...)`` returns
an ``(n, 2)`` array (columns ``(l_tilde, theta_tilde)``, :mod:`friwalk_verify.conventions`); the
same arguments always give the same array.  Three designs, each used where its statistics are the
point:

* ``"grid_sobol"`` (default; ``simulate_batch(sample=n)``): a ``g x g`` grid with
  ``g = floor(sqrt(n/2))`` (cell centres, so the grid avoids the measure-zero boundaries
  ``theta = +-pi``), then ``n - g^2`` scrambled Sobol' points
  (the points of ``scipy.stats.qmc.Sobol(d=2, seed=seed)``, drawn as a power-of-two block and
  truncated, computed by :func:`~friwalk_verify.model.sobol.scrambled_sobol` without importing
  ``scipy.stats``);
* ``"uniform"`` (``ci`` properties, the simulation evidence of ``check``): i.i.d. uniform in the
  box, ``numpy.random.default_rng(seed).uniform(low, high, size=(n, 2))``;
* ``"two_sided"`` (``compare``, ``optimal``): ``|l_tilde|`` uniform in ``domain_l`` (which must
  satisfy ``0 <= lo``) on a random side, heading uniform in ``domain_theta`` (draws: side, then
  ``|l|``, then heading, from ``default_rng(seed)``).

Layer 1 (model): imports the ground floor and :mod:`.sobol` only.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from friwalk_verify.errors import InvalidArgument, check_domain

__all__ = ["sample_initial_states", "DESIGNS"]

#: The designs of :func:`sample_initial_states`.
DESIGNS = ("grid_sobol", "uniform", "two_sided")


def _check_seed(seed: Any) -> int | np.random.SeedSequence:
    if isinstance(seed, np.random.SeedSequence):
        return seed
    return _check_count("seed", seed, 0)


#: Largest number of initial states drawn at once.
MAX_SAMPLES = 1_000_000


def _check_count(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        expected = "a positive integer" if low == 1 else "a non-negative integer"
        raise InvalidArgument(name, value, expected)
    return int(value)


def sample_initial_states(n: int, *, seed: int | np.random.SeedSequence = 0,
                          domain_l: tuple[float, float] = (-10.0, 10.0),
                          domain_theta: tuple[float, float] = (-math.pi, math.pi),
                          design: str = "grid_sobol") -> np.ndarray:
    """``n`` deterministic initial states over ``domain_l x domain_theta`` (module docstring).

    Parameters
    ----------
    n : int
        Number of states, ``>= 1``.
    seed : int or numpy.random.SeedSequence
        Seed of the Sobol' scrambling or of ``numpy.random.default_rng``, ``>= 0`` (a
        ``SeedSequence`` gives independent streams per block, as in ``sweep``).
    domain_l, domain_theta : (float, float)
        The box (normalised ``l_tilde``, rad); for ``"two_sided"``, ``domain_l`` bounds ``|l|``.
    design : {"grid_sobol", "uniform", "two_sided"}

    Returns
    -------
    ndarray (n, 2)
        Columns ``(l_tilde, theta_tilde)``.

    Examples
    --------
    >>> s = sample_initial_states(8, seed=1)
    >>> s.shape, bool(np.all(np.abs(s[:, 0]) <= 10))
    ((8, 2), True)
    >>> u = sample_initial_states(4, seed=2, domain_l=(-3, 3), design="uniform")
    >>> bool(np.array_equal(u, np.random.default_rng(2).uniform([-3, -math.pi], [3, math.pi],
    ...                                                          size=(4, 2))))
    True
    """
    n = _check_count("n", n, 1)
    if n > MAX_SAMPLES:  # bounded memory: the states are allocated at once
        raise InvalidArgument("n", n, f"a positive integer, at most {MAX_SAMPLES}")
    seed = _check_seed(seed)
    if design not in DESIGNS:
        raise InvalidArgument("design", design, "one of " + ", ".join(map(repr, DESIGNS)))
    llo, lhi = check_domain("domain_l", domain_l)
    tlo, thi = check_domain("domain_theta", domain_theta)
    if design == "uniform":
        rng = np.random.default_rng(seed)
        return rng.uniform([llo, tlo], [lhi, thi], size=(n, 2))
    if design == "two_sided":
        if llo < 0.0:
            raise InvalidArgument("domain_l", domain_l, "0 <= lo < hi (a range of |l|)")
        rng = np.random.default_rng(seed)
        side = rng.choice([-1.0, 1.0], n)
        return np.column_stack([side * rng.uniform(llo, lhi, n), rng.uniform(tlo, thi, n)])
    g = int(math.isqrt(n // 2))
    parts = []
    if g > 0:
        cl = llo + (np.arange(g) + 0.5) * (lhi - llo) / g
        ct = tlo + (np.arange(g) + 0.5) * (thi - tlo) / g
        L, T = np.meshgrid(cl, ct, indexing="ij")
        parts.append(np.column_stack([L.ravel(), T.ravel()]))
    rest = n - g * g
    if rest > 0:
        from friwalk_verify.model.sobol import scrambled_sobol

        m = int(math.ceil(math.log2(rest)))
        pts = scrambled_sobol(m, seed)[:rest]  # = scipy.stats.qmc.Sobol, without scipy.stats
        parts.append(np.column_stack([llo + (lhi - llo) * pts[:, 0],
                                      tlo + (thi - tlo) * pts[:, 1]]))
    return np.vstack(parts)
