r"""Closed-form length of the approach automaton at a constant approach angle ``delta``.

A cross-check of the simulator (issue #4) on a straight path, in the normalised units of
:mod:`friwalk_verify.conventions`.  For ``l_tilde > 0`` the approach line is
``theta_tilde = -delta`` (:func:`~friwalk_verify.conventions.approach_heading`) and the
manoeuvre is (paper, Sec. "Hybrid Solution", trajectories E, F and B of
``fig:PhasePortBicchi``):

1. **Turning**: turn at the limit towards ``theta_tilde = -delta``, in the direction whose whole
   manoeuvre is shorter (ties to Turn Right);
2. **Straight**: go straight along the approach line down to the corner point
   ``(1 - cos(delta), -delta)``, where the zero set of ``sigma_L`` (eq. ``Boundary``) meets it;
3. **Controlled**: Turn Left along ``sigma_L = 0`` to the origin (a rotation of ``delta``).

If a right turn meets ``sigma_L = 0`` (at a heading in ``[-delta, 0]``) before the approach
heading, the automaton switches straight to Controlled (Turning - Controlled, trajectory B).
``l_tilde < 0`` is the mirror image ``(l, theta) -> (-l, -theta)``.  The length of a full
Turning - Straight - Controlled manoeuvre is

.. math::

    L = |e| + \frac{\tilde l_a - (1 - \cos\delta)}{\sin\delta} + \delta,\qquad
    \tilde l_a = \tilde l - \frac{\cos\delta - \cos\tilde\theta}{u_1},

with ``|e|`` the Turning rotation in direction ``u_1``.  States from which these two
words do not apply (near the path, where the walker would cross it before its final turn) are
outside this closed form: :func:`hybrid_approach_path` returns ``None`` there.
"""

from __future__ import annotations

import math

from friwalk_verify.boundaries import sigma_left, sigma_negative
from friwalk_verify.conventions import approach_heading, wrap_angle
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.optimal.dubins_line import DubinsLinePath, check_state

__all__ = ["hybrid_approach_path", "check_approach_angle"]


def check_approach_angle(delta: float) -> float:
    """A constant approach angle in ``(0, pi)`` (rad), as a float."""
    if isinstance(delta, bool) or not isinstance(delta, int | float):
        raise InvalidArgument("delta", delta, "a real approach angle in (0, pi) rad")
    if not 0.0 < float(delta) < math.pi:
        raise InvalidArgument("delta", delta, "an approach angle in (0, pi) rad")
    return float(delta)


def _turn_to(u: int, theta: float, target: float) -> float:
    t = math.fmod(u * (target - theta), 2.0 * math.pi)
    t = t + 2.0 * math.pi if t < 0.0 else t
    return 0.0 if 2.0 * math.pi - t < 1e-12 else t


def _left_side(l: float, theta: float, delta: float) -> DubinsLinePath | None:
    """The manoeuvre for ``l > 0`` (approach heading ``-delta``, final Turn Left)."""
    target = float(approach_heading(delta))
    corner = 1.0 - math.cos(delta)
    plans = []
    # Turn Right: C_L = {sigma_L = 0, theta in [-delta, 0]} may be met before the approach line.
    turn = _turn_to(-1, theta, target)
    hit = (1.0 + math.cos(theta) - l) / 2.0
    theta1 = -math.acos(hit) if abs(hit) <= 1.0 else math.nan
    if target <= theta1 <= 0.0 and _turn_to(-1, theta, theta1) <= turn:
        plans.append(((-1, 1), (_turn_to(-1, theta, theta1), -theta1)))
    else:
        l_a = l + math.cos(target) - math.cos(theta)
        if l_a >= corner - 1e-12:
            plans.append(((-1, 0, 1), (turn, max(l_a - corner, 0.0) / math.sin(delta), delta)))
    # Turn Left: the approach line is the only target if sigma_L >= 0 and sigma_N > 0.
    if sigma_left(l, theta) >= -1e-12 and sigma_negative(l, theta, delta) > 0.0:
        l_a = l - math.cos(target) + math.cos(theta)
        straight = max(l_a - corner, 0.0) / math.sin(delta)
        plans.append(((1, 0, 1), (_turn_to(1, theta, target), straight, delta)))
    if not plans:
        return None
    controls, durations = min(plans, key=lambda p: (math.fsum(p[1]), -p[0][0]))
    return DubinsLinePath(l=l, theta=theta, controls=controls, durations=durations)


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
    delta = check_approach_angle(delta)
    if l == 0.0:
        raise InvalidArgument("l", l, "a non-zero distance (the approach side is sign(l))")
    if l > 0.0:
        return _left_side(l, theta, delta)
    mirror = _left_side(-l, float(wrap_angle(-theta)), delta)
    if mirror is None:
        return None
    controls = tuple(-u for u in mirror.controls)
    return DubinsLinePath(l=l, theta=theta, controls=controls, durations=mirror.durations)
