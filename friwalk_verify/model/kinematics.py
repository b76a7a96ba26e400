r"""Normalised unicycle kinematics in the path frame, and its closed-form manoeuvres.

Conventions (signs, units, layout) are those of :mod:`friwalk_verify.conventions`.  The symbolic
derivation of these formulas, and their numeric cross-check against the Cartesian unicycle, are
the obligations ``a-frenet-model`` and ``c-manoeuvres`` in :mod:`friwalk_verify.derivations`.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["frenet_rhs", "arc_flow", "turn_demand_on_manifold"]


def frenet_rhs(
    l: npt.ArrayLike, theta: npt.ArrayLike, u: npt.ArrayLike, kappa: npt.ArrayLike = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Right-hand side of the normalised Frenet model (paper, eq. ``kin``).

    .. math::

        \tilde l' = \sin\tilde\theta,\quad
        \tilde\theta' = u - \frac{\kappa\cos\tilde\theta}{1-\kappa\tilde l},\quad
        \tilde s' = \frac{\cos\tilde\theta}{1-\kappa\tilde l}

    Parameters
    ----------
    l, theta : array_like
        Normalised distance ``l_tilde`` and heading error ``theta_tilde`` (rad).
    u : array_like
        Turn demand ``omega R / v``.
    kappa : array_like
        Normalised path curvature ``c(s) R`` at the projection point.

    Returns
    -------
    (dl, dtheta, ds) : tuple of ndarray
        Derivatives with respect to normalised time ``tau``.
    """
    l = np.asarray(l, dtype=float)
    theta = np.asarray(theta, dtype=float)
    kappa = np.asarray(kappa, dtype=float)
    ds = np.cos(theta) / (1.0 - kappa * l)
    return np.sin(theta), np.asarray(u, dtype=float) - kappa * ds, ds


def arc_flow(
    l0: npt.ArrayLike, theta0: npt.ArrayLike, u: npt.ArrayLike, tau: npt.ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    r"""Exact flow of one manoeuvre on a straight path, for a time ``tau`` (vectorised).

    For ``u = +-1`` (a circle of radius ``R``) and ``u = 0`` (a line):

    .. math::

        \tilde\theta(\tau) = \tilde\theta_0 + u\tau,\qquad
        \tilde l(\tau) = \begin{cases}
            \tilde l_0 - \bigl(\cos\tilde\theta(\tau) - \cos\tilde\theta_0\bigr)/u & u = \pm 1\\
            \tilde l_0 + \tau\sin\tilde\theta_0 & u = 0
        \end{cases}

    The heading is **not** wrapped, so that the flow is continuous in ``tau``.

    Examples
    --------
    >>> l, th = arc_flow(0.0, 0.0, 1, np.pi)   # half a left circle: two radii to the left
    >>> round(float(l), 12), round(float(th), 12)
    (2.0, 3.14159265359)
    """
    l0 = np.asarray(l0, dtype=float)
    theta0 = np.asarray(theta0, dtype=float)
    u = np.asarray(u, dtype=float)
    tau = np.asarray(tau, dtype=float)
    theta = theta0 + u * tau
    turning = u != 0.0
    safe_u = np.where(turning, u, 1.0)
    l_turn = l0 - (np.cos(theta) - np.cos(theta0)) / safe_u
    l_line = l0 + tau * np.sin(theta0)
    return np.where(turning, l_turn, l_line), theta


def turn_demand_on_manifold(
    delta: npt.ArrayLike, slope: npt.ArrayLike, l: npt.ArrayLike = 0.0, kappa: npt.ArrayLike = 0.0
) -> np.ndarray:
    r"""Equivalent (sliding) control on the approach manifold ``theta_tilde = -delta(l_tilde)``.

    .. math::

        u_{eq}(\tilde l) = \delta'(\tilde l)\,\sin\delta(\tilde l)
            + \frac{\kappa\cos\delta(\tilde l)}{1-\kappa\tilde l}

    On a straight path (``kappa = 0``) this is ``-d cos(delta)/d l_tilde``; the manifold is
    feasible where ``|u_eq| <= 1`` (obligation ``feasibility``; paper: ``|delta_dot| <= v/R``).

    Parameters
    ----------
    delta, slope : array_like
        ``delta(l_tilde)`` and ``delta'(l_tilde)``.
    l, kappa : array_like
        Normalised distance and path curvature (only used for ``kappa != 0``).
    """
    delta = np.asarray(delta, dtype=float)
    slope = np.asarray(slope, dtype=float)
    kappa = np.asarray(kappa, dtype=float)
    l = np.asarray(l, dtype=float)
    if kappa.ndim == l.ndim == 0 and kappa == 0.0 and np.isfinite(l) and max(
            delta.ndim, slope.ndim) > 0:
        # a straight path: the curvature term is +-0 (NaN only where sin delta is NaN too), so
        # it can change the sum only where that is zero (its sign); cos is taken there only
        out = slope * np.sin(delta)
        zero = np.flatnonzero(out == 0.0)
        if zero.size:
            d = np.broadcast_to(delta, out.shape).flat[zero]
            out.flat[zero] = out.flat[zero] + kappa * np.cos(d) / (1.0 - kappa * l)
        return out
    return slope * np.sin(delta) + kappa * np.cos(delta) / (1.0 - kappa * l)
