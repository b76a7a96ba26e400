r"""Pure rolling: how the two rear-wheel speeds, the body velocity and the wheel torques relate.

With pure rolling and no lateral slip the wheel speeds ``z = (alpha_dot_r, alpha_dot_l)``
(rad/s; right wheel at body ``y = -d/2``) *are* the velocity state of the walker:

.. math::

    v = \frac{r(\dot\alpha_r + \dot\alpha_l)}{2},\qquad
    \omega = \frac{r(\dot\alpha_r - \dot\alpha_l)}{d},
    \qquad\text{i.e. } (v, \omega) = S z,\;
    S = \begin{bmatrix} r/2 & r/2\\ r/d & -r/d \end{bmatrix}.

The paper's eq. ``f2t`` (``F = (tau_r + tau_l)/r``, ``N = (tau_r - tau_l) d / (2r)``) is exactly
the virtual-work dual of this map, ``tau = S^T (F, N)``.  The paper writes the body dynamics
(eq. ``kin``: ``m v_dot = F``, ``J omega_dot = N``) and the wheel dynamics
(``J_w alpha_ddot = tau``) separately; under pure rolling they are one mechanical system, and
Lagrange's equations in the wheel angles give

.. math::

    M \ddot\alpha = \tau,\qquad
    M = S^T \operatorname{diag}(m, J)\, S + J_w I
      = J_w I + \frac{m r^2}{4}\begin{bmatrix}1&1\\1&1\end{bmatrix}
              + \frac{J r^2}{d^2}\begin{bmatrix}1&-1\\-1&1\end{bmatrix},

which reduces to eq. ``kin`` with eq. ``f2t`` when ``J_w -> 0`` and otherwise adds the wheels'
inertia to the body's: effective mass ``m + 2 J_w / r^2`` and yaw inertia
``J + J_w d^2 / (2 r^2)``.  Here ``tau = tau^h + tau^b - b_w z`` (eq. ``WheelDynFinal3``).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from friwalk_verify.conventions import WalkerParameters

__all__ = [
    "rolling_map",
    "mass_matrix",
    "body_velocity",
    "wheel_speeds",
    "body_wrench",
    "hub_torques",
]


def rolling_map(params: WalkerParameters) -> np.ndarray:
    """The pure-rolling map ``S``: ``(v, omega) = S (alpha_dot_r, alpha_dot_l)``; shape (2, 2)."""
    r, d = params.wheel_radius, params.axle_length
    return np.array([[r / 2.0, r / 2.0], [r / d, -r / d]])


def mass_matrix(params: WalkerParameters) -> np.ndarray:
    """Generalised inertia ``M = S^T diag(m, J) S + J_w I`` in the wheel angles (kg·m²)."""
    s = rolling_map(params)
    return s.T @ np.diag([params.mass, params.yaw_inertia]) @ s + params.wheel_inertia * np.eye(2)


def body_velocity(z: npt.ArrayLike, params: WalkerParameters) -> tuple[np.ndarray, np.ndarray]:
    """``(v, omega)`` (m/s, rad/s) from wheel speeds ``z`` of shape ``(..., 2)`` (right, left)."""
    z = np.asarray(z, dtype=float)
    r, d = params.wheel_radius, params.axle_length
    return r * (z[..., 0] + z[..., 1]) / 2.0, r * (z[..., 0] - z[..., 1]) / d


def wheel_speeds(v: npt.ArrayLike, omega: npt.ArrayLike, params: WalkerParameters) -> np.ndarray:
    """Wheel speeds ``(alpha_dot_r, alpha_dot_l)`` (rad/s) for a body velocity; shape (..., 2).

    Examples
    --------
    >>> p = WalkerParameters()
    >>> wheel_speeds(p.speed, -p.turning_limit, p)  # Turn Right at the limit: right wheel still
    array([ 0., 10.])
    """
    v = np.asarray(v, dtype=float)
    omega = np.asarray(omega, dtype=float)
    r, d = params.wheel_radius, params.axle_length
    return np.stack([(v + omega * d / 2.0) / r, (v - omega * d / 2.0) / r], axis=-1)


def body_wrench(tau: npt.ArrayLike, params: WalkerParameters) -> tuple[np.ndarray, np.ndarray]:
    """Force ``F`` (N) and torque ``N`` (N·m) from wheel torques (paper, eq. ``f2t``)."""
    tau = np.asarray(tau, dtype=float)
    r, d = params.wheel_radius, params.axle_length
    return (tau[..., 0] + tau[..., 1]) / r, (tau[..., 0] - tau[..., 1]) * d / (2.0 * r)


def hub_torques(
    force: npt.ArrayLike, torque: npt.ArrayLike, params: WalkerParameters
) -> np.ndarray:
    """Hub torques ``(tau^h_r, tau^h_l)`` (N·m) of a handle force and yaw torque (eq. ``f2t``
    inverted): ``tau^h_r = r (F/2 + N/d)``, ``tau^h_l = r (F/2 - N/d)``; shape (..., 2)."""
    force = np.asarray(force, dtype=float)
    torque = np.asarray(torque, dtype=float)
    r, d = params.wheel_radius, params.axle_length
    return np.stack([r * (force / 2.0 + torque / d), r * (force / 2.0 - torque / d)], axis=-1)
