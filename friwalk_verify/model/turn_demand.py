r"""The one sampled worst-case turn demand of an approach function (a second route, never a proof).

On the approach manifold ``theta_tilde = -delta(l_tilde)`` the equivalent control is
(:func:`friwalk_verify.model.kinematics.turn_demand_on_manifold`, eq. ``kin``)

.. math::

    u_{eq}(\tilde l, \kappa) = \delta'(\tilde l)\,\sin\delta(\tilde l)
        + \frac{\kappa\cos\delta(\tilde l)}{1-\kappa\tilde l},

feasible where ``|u_eq| <= 1`` (paper: ``|delta_dot| <= v/R`` in the proof of ``th:StabProof``).
For a path whose curvature is only bounded, ``|c| <= K`` (``kappa = K R``), the worst case is
taken over the sign of the curvature, ``kappa in {+K R, -K R}``; the straight path
(``kappa = 0``) is always included.  Where ``1 - kappa |l_tilde| <= 0`` the Frenet frame is
singular (the walker is beyond the centre of curvature) and only the straight value counts.

:func:`worst_turn_demand` gives the signed worst case at each point; :func:`max_turn_demand`
its maximum modulus on a uniform grid of a domain.  A sampled maximum is a *lower* bound of the
true one: evidence to cross-check a certified bound (``certify.feasibility``), never a
certificate.

Layer 1 (model): imports the ground floor and :mod:`.kinematics` only.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from friwalk_verify.model.kinematics import turn_demand_on_manifold

__all__ = ["worst_turn_demand", "max_turn_demand"]


def worst_turn_demand(delta: Any, l: npt.ArrayLike, kappa: float = 0.0) -> np.ndarray:
    """Signed ``u_eq`` of largest modulus over ``kappa in {0, +kappa, -kappa}`` at each ``l``.

    Parameters
    ----------
    delta : ApproachFunction
        Anything with vectorised ``value(l)`` and ``slope(l)``.
    l : array_like
        Normalised distances ``l_tilde``.
    kappa : float
        Normalised curvature bound ``K R >= 0`` (:func:`friwalk_verify.conventions.
        normalise_curvature`); ``0`` for a straight path.

    Returns
    -------
    ndarray
        ``u_eq`` at each ``l`` (NaN where ``delta`` is undefined); singular-frame points
        (``1 - kappa |l| <= 0``) carry the straight-path value.

    Examples
    --------
    >>> from friwalk_verify.model.approach_function import ApproachFunction
    >>> af = ApproachFunction.parse("pi/2*tanh(l)")
    >>> float(worst_turn_demand(af, 0.0, 0.5))
    0.5
    """
    l = np.asarray(l, dtype=float)
    with np.errstate(all="ignore"):  # an unbounded slope at a point is a NaN / inf, not an error
        d, s = delta.value(l), delta.slope(l)
        u = np.asarray(turn_demand_on_manifold(d, s), dtype=float)
        if kappa:
            regular = 1.0 - abs(kappa) * np.abs(l) > 0.0
            for k in (kappa, -kappa):
                uk = np.where(regular, turn_demand_on_manifold(d, s, l, k), u)
                u = np.where(np.abs(uk) > np.abs(u), uk, u)
    return u


def max_turn_demand(delta: Any, domain: tuple[float, float], kappa: float = 0.0, *,
                    n: int = 100_001) -> tuple[float, float]:
    """``max |u_eq|`` of :func:`worst_turn_demand` on ``n`` uniform points of ``domain``.

    Returns
    -------
    (float, float)
        The maximum and the ``l_tilde`` where it is attained (the first such point); both NaN if
        ``u_eq`` is NaN everywhere.  NaN points (``delta`` undefined) are ignored; an infinite
        ``u_eq`` (an unbounded slope hit by a sample) is the maximum, ``inf``.

    Examples
    --------
    >>> from friwalk_verify.model.approach_function import ApproachFunction
    >>> peak, at = max_turn_demand(ApproachFunction.parse("pi/2*tanh(l)"), (-5, 5), n=10_001)
    >>> round(peak, 4), round(abs(at), 2)
    (0.8355, 0.58)
    """
    l = np.linspace(domain[0], domain[1], n)
    worst = np.abs(worst_turn_demand(delta, l, kappa))
    defined = ~np.isnan(worst)
    if not np.any(defined):
        return math.nan, math.nan
    i = int(np.argmax(np.where(defined, worst, -np.inf)))
    return float(worst[i]), float(l[i])
