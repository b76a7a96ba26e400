r"""Closed-form manoeuvre of the approach automaton at a constant approach angle ``delta``.

A cross-check of the simulator (issue #4) on a straight path, in the normalised units of
:mod:`friwalk_verify.conventions`, reading the paper's partition by the boundary functions
(eq. ``Boundary``; Sec. "Generalised Hybrid Solution", trajectories A-F of
``fig:PhasePortBicchi`` and the regions of ``fig:Boundaries``) literally:

* **light grey** ``{sigma_R > 0, sigma_P < 0}``: Turn Right until ``sigma_L = 0``, then
  Controlled (Turn Left) into the origin (trajectory B);
* **dark grey** ``{sigma_L < 0, sigma_N > 0}``: Turn Left until ``sigma_R = 0``, then Controlled
  (Turn Right) (trajectory C);
* **everywhere else** (trajectory E, with F/A/D its degenerate cases): Turning at the limit onto
  the approach line of the walker's side, ``theta_tilde = -sign(l_tilde) delta``
  (:func:`~friwalk_verify.conventions.approach_heading`), Straight along it to the corner
  ``(sign(l)(1 - cos(delta)), -sign(l) delta)``, Controlled by ``delta``.  Of the two turning
  directions the shorter manoeuvre is taken (ties to Turn Right; the paper names only Turn
  Right).  For ``l > 0`` turning right:

  .. math::

      L = \underbrace{(\tilde\theta + \delta) \bmod 2\pi}_{\text{Turning}}
        + \underbrace{\sigma_P(\tilde l, \tilde\theta, \delta)/\sin\delta}_{\text{Straight}}
        + \underbrace{\delta}_{\text{Controlled}}
        \qquad(\sigma_P \text{ is invariant along Turn Right}).

Where neither direction reaches the approach line before its corner the partition would give no
manoeuvre and :func:`hybrid_approach_path` returns ``None``; off the path (``l != 0``) this never
happens (for ``l > 0``, ``sigma_P < 0`` implies the light grey band since ``sigma_R > 0``; ``l < 0``
mirrors it; see :mod:`friwalk_verify.hybrid.approach_automaton`).  This scalar function is the
independent cross-check of the simulator's vectorised default rule
(``plan_approach(..., rule="paper")``); the two agree on every tested state.
"""

from __future__ import annotations

import math

import numpy as np

from friwalk_verify.errors import InvalidArgument, check_approach_angle
from friwalk_verify.model.boundary_functions import (
    sigma_left,
    sigma_negative,
    sigma_positive,
    sigma_right,
)
from friwalk_verify.optimal.dubins_line import DubinsLinePath, check_state

__all__ = ["hybrid_approach_path"]


def _turn_to(u: int, theta: float, target: float) -> float:
    t = math.fmod(u * (target - theta), 2.0 * math.pi)
    t = t + 2.0 * math.pi if t < 0.0 else t
    return 0.0 if 2.0 * math.pi - t < 1e-12 else t


def _controlled(u_first: int, l: float, theta: float) -> tuple[tuple[int, ...], tuple[float, ...]]:
    """Turn with ``u_first`` onto the Controlled arc of the other direction, then follow it."""
    if u_first == -1:  # sigma_R invariant; C_L at theta = -arccos(1 - sigma_R/2)
        star = math.acos(float(np.clip(1.0 - sigma_right(l, theta) / 2.0, -1.0, 1.0)))
        return (-1, 1), (_turn_to(-1, theta, -star), star)
    star = math.acos(float(np.clip(1.0 + sigma_left(l, theta) / 2.0, -1.0, 1.0)))
    return (1, -1), (_turn_to(1, theta, star), star)


def _full(l: float, theta: float, delta: float, u: int
          ) -> tuple[tuple[int, ...], tuple[float, ...]] | None:
    """Turning with ``u`` onto the own side's approach line, Straight, Controlled (region E)."""
    side = 1.0 if l > 0 else -1.0
    target = -side * delta
    l_a = l - (math.cos(target) - math.cos(theta)) / u
    straight = side * (l_a - side * (1.0 - math.cos(delta))) / math.sin(delta)
    if straight < -1e-12:
        return None  # the corner is behind: the walker would cross before its final turn
    return (u, 0, int(side)), (_turn_to(u, theta, target), max(straight, 0.0), delta)


def hybrid_approach_path(l: float, theta: float, delta: float) -> DubinsLinePath | None:
    """The approach automaton's manoeuvre at constant ``delta``, in closed form.

    Parameters
    ----------
    l, theta : float
        Initial ``(l_tilde, theta_tilde)``; ``l != 0``.
    delta : float
        Constant approach angle in ``(0, pi)`` rad.

    Returns
    -------
    DubinsLinePath or None
        The Turning - Straight - Controlled (or Turning - Controlled) manoeuvre, or ``None`` if
        the state is outside the region where these words apply (see the module docstring).

    Examples
    --------
    >>> p = hybrid_approach_path(4.0, 0.0, math.pi / 2)   # the perpendicular approach
    >>> p.word, round(p.length, 12), round(4.0 - 2.0 + math.pi, 12)
    ('RSL', 5.14159265359, 5.14159265359)
    """
    l, theta = check_state(l, theta)
    delta = check_approach_angle(delta, name="delta", reach=abs(l))
    if l == 0.0:
        raise InvalidArgument("l", l, "a non-zero distance (the approach side is sign(l))")
    s_r, s_l = sigma_right(l, theta), sigma_left(l, theta)
    plans = []
    if s_r > 0.0 and sigma_positive(l, theta, delta) < 0.0 and s_r <= 4.0:
        plans.append(_controlled(-1, l, theta))  # light grey: Turn Right, Controlled Left
    if s_l < 0.0 and sigma_negative(l, theta, delta) > 0.0 and s_l >= -4.0:
        plans.append(_controlled(1, l, theta))  # dark grey: Turn Left, Controlled Right
    if not plans:
        plans = [p for p in (_full(l, theta, delta, -1), _full(l, theta, delta, 1)) if p]
    if not plans:
        return None
    # the shorter one; ties (within 1e-9) to Turn Right
    controls, durations = min(plans, key=lambda p: (round(math.fsum(p[1]), 9), p[0][0]))
    return DubinsLinePath(l=l, theta=theta, controls=controls, durations=durations)
