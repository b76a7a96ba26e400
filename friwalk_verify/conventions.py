r"""Sign conventions, units, the action set and the walker's parameters: written once, here.

Every other module imports these names; none restates them. The page ``docs/conventions.md``
is the prose version of this module.

Frames and signs (paper, Sec. "Vehicle Dynamic Model", eq. ``kin``)
--------------------------------------------------------------------
::

            Y_w
             ^            path, direction of travel  ------->  (Frenet X axis, angle theta_d)
             |       . - - - - - - - - - - - - - - - - - - - - - - - - - - .
             |       ^ l > 0  (left of the path's direction of travel)
             |       |
             |       o  walker: mid-point of the rear axle, heading theta
             |        \
             |         theta_tilde = theta - theta_d  > 0 counter-clockwise
             +---------------------------------> X_w

* ``W = {O_w, X_w, Y_w, Z_w}`` is right-handed, ``Z_w`` out of the plane; angles are positive
  counter-clockwise.
* ``theta_tilde = theta - theta_d`` (rad), wrapped to ``[-pi, pi)`` by :func:`wrap_angle`.
* ``l`` (m) is the signed distance along the Frenet ``Y`` axis: **positive on the left** of the
  path's direction of travel.  The kinematics are the paper's, unchanged:
  ``l_dot = v sin(theta_tilde)``.
* ``c(s) = d theta_d / ds`` (1/m) is **positive for a left (counter-clockwise) turn**.

Normalised units (paper, Sec. "Hybrid Solution")
-------------------------------------------------
``l_tilde = l / R``, ``s_tilde = s / R``, ``tau = v t / R`` and ``kappa = c R``.  In these units
the unicycle on a path reads

.. math::

    \frac{d\tilde l}{d\tau} = \sin\tilde\theta, \qquad
    \frac{d\tilde\theta}{d\tau} = u - \frac{\kappa\cos\tilde\theta}{1-\kappa\tilde l}, \qquad
    \frac{d\tilde s}{d\tau} = \frac{\cos\tilde\theta}{1-\kappa\tilde l},

with the **turn demand** ``u = omega R / v``: the walker's own yaw rate in units of the turning
limit ``v/R``.  Turning at the limit is ``u = +-1``; on a straight path ``d theta_tilde/d tau = u``.

The approach angle delta (where the paper is loose)
---------------------------------------------------
The paper writes both "the robot turns until ``theta_tilde = delta``" and the example
``delta(l_tilde) = pi/2 tanh(l_tilde)`` with the hypothesis ``l_tilde delta(l_tilde) > 0``.
With ``l_dot = v sin(theta_tilde)`` a walker on the left (``l > 0``) approaches the path only
with ``theta_tilde < 0``.  The one reading under which the paper's example is stabilising is:

    **the walker is steered to the heading** ``theta_tilde = -delta(l_tilde)``.

So ``delta`` has the sign of ``l_tilde`` and is the angle *towards* the path.  For the approach
phase with a constant approach angle ``delta in (0, pi)`` the approach line is
``theta_tilde = -sign(l_tilde) delta``.  :func:`approach_heading` is the one place this sign is
applied.  Under it ``pi/2 tanh(l_tilde)`` is stabilising and its negation is destabilising.

Trajectory array layout
-----------------------
* time stamps ``ts``: shape ``(T,)``, normalised time ``tau`` unless a name says seconds;
* path-frame states ``ys``: shape ``(T, 2)``, columns ``(l_tilde, theta_tilde)``;
* Cartesian poses: shape ``(T, 3)``, columns ``(x, y, theta)`` in metres and radians;
* batches put the batch axis first: ``(N, ...)``; initial states are ``(N, 2)``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, fields
from typing import Final

import numpy as np
import numpy.typing as npt

from friwalk_verify.errors import InvalidArgument

__all__ = [
    "Action",
    "BrakeCommand",
    "WalkerParameters",
    "TURN_DEMAND",
    "ACTION_FROM_TURN_DEMAND",
    "ANGLE_LOW",
    "ANGLE_HIGH",
    "wrap_angle",
    "approach_heading",
    "brake_command",
    "normalise_distance",
    "normalise_time",
    "normalise_curvature",
    "normalise_step",
]

#: The interval into which every heading error is wrapped: ``[ANGLE_LOW, ANGLE_HIGH)``.
ANGLE_LOW: Final[float] = -math.pi
ANGLE_HIGH: Final[float] = math.pi


class Action(enum.Enum):
    """The four bang-bang actions of the FriWalk (paper, eq. ``BangBangBrake``).

    The value of each member is its name; :data:`TURN_DEMAND` gives its turn demand.
    """

    GO_STRAIGHT = "GO_STRAIGHT"
    TURN_RIGHT = "TURN_RIGHT"
    TURN_LEFT = "TURN_LEFT"
    STOP = "STOP"


#: Turn demand ``u = omega R / v`` of each moving action (paper, Sec. "Hybrid Solution":
#: Turn Right is ``omega_tilde = -v/R``, Turn Left ``+v/R``).  STOP has no turn demand: the
#: walker does not move, so it is absent here on purpose.
TURN_DEMAND: Final[dict[Action, int]] = {
    Action.GO_STRAIGHT: 0,
    Action.TURN_RIGHT: -1,
    Action.TURN_LEFT: +1,
}

#: The inverse of :data:`TURN_DEMAND`: the moving action of each turn demand ``-1, 0, +1``.
ACTION_FROM_TURN_DEMAND: Final[dict[int, Action]] = {u: a for a, u in TURN_DEMAND.items()}


@dataclass(frozen=True, kw_only=True)
class BrakeCommand:
    """Brake coefficients of both rear wheels (paper, eqs. ``Brakes``, ``Brakes2``).

    Attributes
    ----------
    b_right, b_left : float
        Viscous brake coefficients ``b^b`` in N·m·s/rad, each in ``[0, b_max]``.
    c_right, c_left : float
        Holding coefficients ``c^b`` (dimensionless), each in ``[0, 1]``.
    """

    b_right: float
    c_right: float
    b_left: float
    c_left: float


@dataclass(frozen=True, kw_only=True)
class WalkerParameters:
    """Physical parameters of a rollator-sized FriWalk.

    The paper gives none of these numbers; every default is an **assumption** for a typical
    rollator, stated here once.  ``turning_radius`` is derived, never set: ``R = d/2`` (paper,
    Sec. "Braking System").

    Attributes
    ----------
    wheel_radius : float
        Rear wheel radius ``r`` in m (assumed 0.1 m).
    axle_length : float
        Rear axle length ``d`` in m (assumed 0.6 m, so ``R = 0.3 m``).
    mass : float
        Mass ``m`` of the walker in kg (assumed 10 kg).
    yaw_inertia : float
        Moment of inertia ``J`` about ``Z_w`` in kg·m² (assumed 0.8 kg·m²).
    wheel_inertia : float
        Equivalent wheel inertia ``J_w`` in kg·m² (assumed 0.005 kg·m²).
    rolling_friction : float
        Viscous rolling resistance ``b_w`` in N·m·s/rad (assumed 0.01).
    max_brake_friction : float
        Maximum viscous brake coefficient ``b_max`` in N·m·s/rad (assumed 5.0).
    speed : float
        Walking speed ``v`` in m/s (assumed 0.5 m/s); must be non-zero, may be negative
        (backward motion).
    """

    wheel_radius: float = 0.1
    axle_length: float = 0.6
    mass: float = 10.0
    yaw_inertia: float = 0.8
    wheel_inertia: float = 0.005
    rolling_friction: float = 0.01
    max_brake_friction: float = 5.0
    speed: float = 0.5

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise InvalidArgument(f.name, value, "a real number")
            if not math.isfinite(value):
                raise InvalidArgument(f.name, value, "a finite number")
            if f.name == "speed":
                if value == 0.0:
                    raise InvalidArgument(f.name, value, "a non-zero speed in m/s")
            elif f.name == "rolling_friction":
                if value < 0.0:
                    raise InvalidArgument(f.name, value, "a non-negative coefficient")
            elif value <= 0.0:
                raise InvalidArgument(f.name, value, "a positive number")

    @property
    def turning_radius(self) -> float:
        """Turning radius ``R = d/2`` in m (a locked wheel is the centre of the circle)."""
        return self.axle_length / 2.0

    @property
    def turning_limit(self) -> float:
        """Largest yaw rate ``|v|/R`` in rad/s."""
        return abs(self.speed) / self.turning_radius

    def to_dict(self) -> dict[str, float]:
        """The parameters, plus the derived ``turning_radius``, as plain floats."""
        out = {f.name: float(getattr(self, f.name)) for f in fields(self)}
        out["turning_radius"] = self.turning_radius
        return out


def wrap_angle(angle: npt.ArrayLike) -> np.ndarray:
    """Wrap angles (rad) to ``[-pi, pi)``.

    .. math:: \\operatorname{wrap}(a) = ((a + \\pi) \\bmod 2\\pi) - \\pi

    Examples
    --------
    >>> float(wrap_angle(3 * np.pi / 2))
    -1.5707963267948966
    >>> float(wrap_angle(np.pi))
    -3.141592653589793
    """
    x = np.asarray(angle, dtype=float) + math.pi
    if x.ndim == 0:
        return np.mod(x, 2.0 * math.pi) - math.pi
    # np.mod is the identity on [0, 2 pi) (fmod is exact): only the angles outside pay for it
    outside = np.flatnonzero(~((x >= 0.0) & (x < 2.0 * math.pi)))
    if outside.size:
        x.flat[outside] = np.mod(x.flat[outside], 2.0 * math.pi)
    x -= math.pi
    return x


def approach_heading(delta: npt.ArrayLike) -> np.ndarray:
    """The heading error the walker is steered to for an approach angle ``delta``.

    .. math:: \\tilde\\theta_{\\mathrm{ref}} = -\\delta(\\tilde l)

    This is the one place the sign of ``delta`` is applied (see the module docstring).

    Examples
    --------
    >>> float(approach_heading(np.pi / 2 * np.tanh(1.0)))  # left of the path: head right
    -1.1963...
    """
    return -np.asarray(delta, dtype=float)


def brake_command(action: Action, params: WalkerParameters) -> BrakeCommand:
    """Brake coefficients for an action (paper, eq. ``BangBangBrake``).

    Turn Right locks the right wheel, Turn Left the left one, Stop both, Go Straight none.
    """
    b = params.max_brake_friction
    right = action in (Action.TURN_RIGHT, Action.STOP)
    left = action in (Action.TURN_LEFT, Action.STOP)
    return BrakeCommand(
        b_right=b if right else 0.0,
        c_right=1.0 if right else 0.0,
        b_left=b if left else 0.0,
        c_left=1.0 if left else 0.0,
    )


def normalise_distance(l: npt.ArrayLike, params: WalkerParameters) -> np.ndarray:
    """``l_tilde = l / R`` (dimensionless) from a distance in m."""
    return np.asarray(l, dtype=float) / params.turning_radius


def normalise_time(t: npt.ArrayLike, params: WalkerParameters) -> np.ndarray:
    """``tau = |v| t / R`` (dimensionless) from a time in s."""
    return np.asarray(t, dtype=float) * abs(params.speed) / params.turning_radius


def normalise_curvature(c: npt.ArrayLike, params: WalkerParameters) -> np.ndarray:
    """``kappa = c R`` (dimensionless) from a curvature in 1/m."""
    return np.asarray(c, dtype=float) * params.turning_radius


def normalise_step(sample_rate: float, params: WalkerParameters) -> float:
    """``h = |v| / (f R)`` (dimensionless): the normalised time of one sample period ``1/f``.

    Examples
    --------
    >>> normalise_step(50.0, WalkerParameters())  # 0.5 m/s, R = 0.3 m
    0.03333333333333333
    """
    return abs(params.speed) / (sample_rate * params.turning_radius)
