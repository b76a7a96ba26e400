r"""The four boundary functions of the approach automaton (paper, eq. ``Boundary``), numerically.

.. math::

    \sigma_R = \tilde l + 1 - \cos\tilde\theta,\qquad
    \sigma_L = \tilde l - 1 + \cos\tilde\theta,

    \sigma_N = \tilde l + 1 - 2\cos\delta + \cos\tilde\theta,\qquad
    \sigma_P = \tilde l - 1 + 2\cos\delta - \cos\tilde\theta

``sigma_R`` is constant along Turn Right and ``sigma_L`` along Turn Left; their zero sets pass
through the origin.  ``sigma_N`` is constant along Turn Left, ``sigma_P`` along Turn Right; their
zero sets pass through the corner points ``(cos(delta) - 1, +-delta)`` and
``(1 - cos(delta), +-delta)``.  These facts are proved in the obligation ``boundaries``; here they
are only evaluated.  ``delta`` is the constant approach angle in ``(0, pi)``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["sigma_right", "sigma_left", "sigma_negative", "sigma_positive"]


def sigma_right(l: npt.ArrayLike, theta: npt.ArrayLike) -> np.ndarray:
    """``sigma_R(l, theta) = l + 1 - cos(theta)`` (paper, eq. ``Boundary``)."""
    return np.asarray(l, dtype=float) + 1.0 - np.cos(theta)


def sigma_left(l: npt.ArrayLike, theta: npt.ArrayLike) -> np.ndarray:
    """``sigma_L(l, theta) = l - 1 + cos(theta)`` (paper, eq. ``Boundary``)."""
    return np.asarray(l, dtype=float) - 1.0 + np.cos(theta)


def sigma_negative(l: npt.ArrayLike, theta: npt.ArrayLike, delta: float) -> np.ndarray:
    """``sigma_N(l, theta, delta) = l + 1 - 2 cos(delta) + cos(theta)`` (eq. ``Boundary``)."""
    return np.asarray(l, dtype=float) + 1.0 - 2.0 * np.cos(delta) + np.cos(theta)


def sigma_positive(l: npt.ArrayLike, theta: npt.ArrayLike, delta: float) -> np.ndarray:
    """``sigma_P(l, theta, delta) = l - 1 + 2 cos(delta) - cos(theta)`` (eq. ``Boundary``)."""
    return np.asarray(l, dtype=float) - 1.0 + 2.0 * np.cos(delta) - np.cos(theta)
