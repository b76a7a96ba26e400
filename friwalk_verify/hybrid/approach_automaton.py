r"""The approach automaton, constant approach angle (paper, Sec. "Generalised Hybrid Solution").

States Turning, Straight and Controlled (:class:`~friwalk_verify.hybrid.modes.Mode`); forward
motion ``v > 0`` on a straight path, normalised units (:mod:`friwalk_verify.conventions`):
``l' = sin(theta)``, ``theta' = u``, ``u in {-1 (Turn Right), 0 (Go Straight), +1 (Turn Left)}``.
``delta in (0, pi)`` is constant; the walker is steered to the approach line
``theta = -sign(l) delta`` (:func:`~friwalk_verify.conventions.approach_heading`).

The partition, stated precisely from the boundary functions (``eq:Boundary``)
------------------------------------------------------------------------------
``sigma_R`` is invariant along Turn Right, ``sigma_L`` (and ``sigma_N``) along Turn Left,
``sigma_P`` along Turn Right.  Write ``Q+ = (1 - cos delta, -delta)`` and
``Q- = (cos delta - 1, +delta)`` (the corner points, where ``sigma_P = 0`` resp. ``sigma_N = 0``
meet the approach lines).

* **Controlled** (final turn into the origin): the whole circles ``C_L = {sigma_L = 0}`` (Turn
  Left; the turn left to the origin is ``(-theta) mod 2 pi``) and ``C_R = {sigma_R = 0}`` (Turn
  Right; ``theta mod 2 pi``).  The paper draws only the halves ``theta in (-pi, 0)`` of ``C_L`` and
  ``(0, pi)`` of ``C_R`` (final turns up to ``pi``); the minimum-length manoeuvre for
  ``delta = pi/2`` needs the whole circles (final turns up to ``2 pi``), e.g. from
  ``(l, theta) = (-1.235, -3.013)`` the shortest manoeuvre is Turn Left 0.78 then Controlled Turn
  Right 4.05 (total 4.834; with only the half circles it is 5.070).
* **Straight**: the approach half-lines ``S+ = {theta = -delta, sigma_P >= 0}`` (``l >= 1 - cos
  delta``; Go Straight until ``sigma_L = 0`` at ``Q+``, length ``sigma_P/sin delta``) and
  ``S- = {theta = +delta, sigma_R <= 0}`` (until ``sigma_R = 0`` at ``Q-``, length
  ``-sigma_R/sin delta``).
* **Turning**: everywhere else.  Along Turn Right (``c = sigma_R`` fixed, ``theta`` decreasing)
  the targets are ``S+`` (reachable iff ``sigma_P >= 0``), ``S-`` (iff ``sigma_R <= 0``) and
  ``C_L`` at ``theta = -+arccos(1 - sigma_R/2)`` (iff ``0 <= sigma_R <= 4``).  Along Turn Left
  (``c = sigma_L``, ``theta`` increasing): ``S+`` (iff ``sigma_L >= 0``), ``S-`` (iff
  ``sigma_N <= 0``) and ``C_R`` at ``theta = +-arccos(1 + sigma_L/2)`` (iff
  ``-4 <= sigma_L <= 0``).  Every state has a target in each direction, so every manoeuvre is
  finite.  The Turning state's guard is the target whose Turning - Straight - Controlled
  manoeuvre is shortest (ties within ``1e-9`` go to the plan with fewer segments); the choice
  is consistent along the manoeuvre, so the automaton is a state feedback.

So the paper's light-grey region (trajectory ``B``, Turn Right then Controlled Left) is where
the chosen plan is Turn Right onto ``C_L`` (inside the band ``{sigma_R > 0, sigma_P < 0}``), the
dark-grey region (``C``) where it is Turn Left onto ``C_R`` (inside ``{sigma_L < 0, sigma_N > 0}``),
``A``/``D`` start on ``C_R``/``C_L``, ``F`` on ``S+``/``S-`` and ``E`` everywhere else.  The total
length of the generic manoeuvre ``E`` from ``l > 0`` turning right onto ``S+`` is

.. math::

    L = \underbrace{(\tilde\theta + \delta) \bmod 2\pi}_{\text{Turning}}
      + \underbrace{\frac{\tilde l_1 - 1 + \cos\delta}{\sin\delta}}_{\text{Straight}}
      + \underbrace{\delta}_{\text{Controlled}},
    \qquad \tilde l_1 = \tilde l + \cos\delta - \cos\tilde\theta \;(\sigma_R\ \text{invariant}).

Every manoeuvre ends *at* the origin in finite time (this is exact, not asymptotic).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from friwalk_verify.boundaries import sigma_left, sigma_negative, sigma_positive, sigma_right
from friwalk_verify.conventions import Action
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.modes import Mode

__all__ = ["ApproachPlan", "check_approach_angle", "plan_approach", "plan_segments"]

_TWO_PI = 2.0 * math.pi
#: Angles within this of a full turn are taken as zero (a state exactly on a target).
_ANGLE_TOL = 1e-12
#: Boundary-function values within this are taken as zero (a state exactly on a branch).
_SIGMA_TOL = 1e-12
#: Plans whose lengths differ by less than this are ties (see the module docstring).
_TIE = 1e-9


def check_approach_angle(approach_angle: float) -> float:
    """The approach angle as a float in ``(0, pi)``, or :class:`InvalidArgument`."""
    if isinstance(approach_angle, bool) or not isinstance(approach_angle, int | float):
        raise InvalidArgument("approach_angle", approach_angle, "a real number in (0, pi)")
    value = float(approach_angle)
    if not (0.0 < value < math.pi):
        raise InvalidArgument("approach_angle", approach_angle, "a number in (0, pi)")
    return value


@dataclass(frozen=True, kw_only=True)
class ApproachPlan:
    """The Turning - Straight - Controlled manoeuvre from each of ``N`` states (arrays ``(N,)``).

    Attributes
    ----------
    turn_demand : ndarray of int
        Turn demand of the Turning segment, ``-1`` (right) or ``+1`` (left); ``0`` if absent.
    turn_angle, straight_length, control_angle : ndarray
        Lengths (normalised) of the three segments, each ``>= 0``.
    control_demand : ndarray of int
        Turn demand of the Controlled segment (``+1`` ends on ``C_L``, ``-1`` on ``C_R``).
    """

    turn_demand: np.ndarray
    turn_angle: np.ndarray
    straight_length: np.ndarray
    control_demand: np.ndarray
    control_angle: np.ndarray

    @property
    def length(self) -> np.ndarray:
        """Total normalised length (= normalised time, as ``|v| = 1``) to the origin."""
        return self.turn_angle + self.straight_length + self.control_angle


def _to_go(angle: np.ndarray) -> np.ndarray:
    a = np.mod(angle, _TWO_PI)
    return np.where(a > _TWO_PI - _ANGLE_TOL, 0.0, a)


def _candidates(l: np.ndarray, th: np.ndarray, delta: float, u: int
                ) -> list[tuple[np.ndarray, ...]]:
    """Targets along Turn Right (``u = -1``) or Turn Left (``u = +1``), as
    ``(turn angle, straight length, control demand, control angle)``; ``inf`` where invalid."""
    sd = math.sin(delta)
    inf = np.full(l.shape, np.inf)
    ones = np.ones(l.shape, dtype=int)
    zeros = np.zeros(l.shape)
    if u == -1:
        c = sigma_right(l, th)
        sp = sigma_positive(l, th, delta)
        # Going down in theta: S+ at -delta, S- at +delta, the circle sigma_L = 0 at +-theta*.
        plus = (np.where(sp >= -_SIGMA_TOL, _to_go(th + delta), inf), np.maximum(sp, 0.0) / sd,
                ones, np.full(l.shape, delta))
        minus = (np.where(c <= _SIGMA_TOL, _to_go(th - delta), inf), np.maximum(-c, 0.0) / sd,
                 -ones, np.full(l.shape, delta))
        ok = (c >= -_SIGMA_TOL) & (c <= 4.0 + _SIGMA_TOL)
        star = np.arccos(np.clip(1.0 - c / 2.0, -1.0, 1.0))
        branch = [(np.where(ok, _to_go(th - t), inf), zeros, ones, _to_go(-t))
                  for t in (-star, star)]
    else:
        c = sigma_left(l, th)
        sn = sigma_negative(l, th, delta)
        plus = (np.where(c >= -_SIGMA_TOL, _to_go(-delta - th), inf), np.maximum(c, 0.0) / sd,
                ones, np.full(l.shape, delta))
        minus = (np.where(sn <= _SIGMA_TOL, _to_go(delta - th), inf), np.maximum(-sn, 0.0) / sd,
                 -ones, np.full(l.shape, delta))
        ok = (c <= _SIGMA_TOL) & (c >= -4.0 - _SIGMA_TOL)
        star = np.arccos(np.clip(1.0 + c / 2.0, -1.0, 1.0))
        branch = [(np.where(ok, _to_go(t - th), inf), zeros, -ones, _to_go(t))
                  for t in (star, -star)]
    return [*branch, plus, minus]


def _segment_count(angle: np.ndarray, straight: np.ndarray, ctrl: np.ndarray) -> np.ndarray:
    return (angle > 0).astype(int) + (straight > 0) + (ctrl > 0)


def plan_approach(l: npt.ArrayLike, theta: npt.ArrayLike, approach_angle: float) -> ApproachPlan:
    r"""The approach automaton's manoeuvre from each state, in closed form (vectorised).

    Parameters
    ----------
    l, theta : array_like
        Normalised distance and heading error (rad; wrapped internally), same shape.
    approach_angle : float
        Constant ``delta in (0, pi)``.

    Returns
    -------
    ApproachPlan
        Arrays of the same shape as ``l``.

    Examples
    --------
    >>> p = plan_approach(5.0, 0.0, math.pi / 2)   # Turn Right pi/2, go 3, Turn Left pi/2
    >>> [round(float(x), 12) for x in (p.turn_angle, p.straight_length, p.control_angle)]
    [1.570796326795, 3.0, 1.570796326795]
    """
    delta = check_approach_angle(approach_angle)
    l = np.asarray(l, dtype=float)
    th = np.mod(np.asarray(theta, dtype=float) + math.pi, _TWO_PI) - math.pi
    l, th = np.broadcast_arrays(l, th)
    cands: list[tuple[Any, ...]] = [(-1, *c) for c in _candidates(l, th, delta, -1)]
    cands += [(+1, *c) for c in _candidates(l, th, delta, +1)]
    totals = np.stack([a + s + ca for _, a, s, _, ca in cands])
    counts = np.stack([_segment_count(a, s, ca) for _, a, s, _, ca in cands])
    best = np.min(totals, axis=0)
    # among the plans within _TIE of the shortest, the one with fewest segments (then the first)
    score = np.where(totals <= best + _TIE, counts, 99)
    pick = np.argmin(score, axis=0)
    take = lambda k: np.choose(pick, [np.broadcast_to(c[k], l.shape) for c in cands])  # noqa: E731
    direction, turn_angle, straight, ctrl_demand, ctrl_angle = (take(k) for k in range(5))
    turn_demand = np.where(turn_angle > 0, direction, 0)
    # A Turning segment that ends at the origin, or runs on into a Controlled turn the same
    # way, is itself the Controlled segment: the state already lies on C_R / C_L.
    ctrl_demand = np.where(ctrl_angle > 0, ctrl_demand, turn_demand)
    merge = (turn_angle > 0) & (straight == 0) & (turn_demand == ctrl_demand)
    ctrl_angle = np.where(merge, ctrl_angle + turn_angle, ctrl_angle)
    turn_angle = np.where(merge, 0.0, turn_angle)
    turn_demand = np.where(merge, 0, turn_demand)
    return ApproachPlan(
        turn_demand=turn_demand.astype(int),
        turn_angle=turn_angle,
        straight_length=straight,
        control_demand=np.where(ctrl_angle > 0, ctrl_demand, 0).astype(int),
        control_angle=ctrl_angle,
    )


_ACTION = {-1: Action.TURN_RIGHT, 0: Action.GO_STRAIGHT, 1: Action.TURN_LEFT}


def plan_segments(plan: ApproachPlan, index: int = 0) -> list[tuple[Mode, Action, float, int]]:
    """The non-empty segments ``(mode, action, duration, turn demand)`` of one state's plan."""
    out: list[tuple[Mode, Action, float, int]] = []
    ta = float(np.ravel(plan.turn_angle)[index])
    td = int(np.ravel(plan.turn_demand)[index])
    st = float(np.ravel(plan.straight_length)[index])
    ca = float(np.ravel(plan.control_angle)[index])
    cd = int(np.ravel(plan.control_demand)[index])
    if ta > 0:
        out.append((Mode.TURNING, _ACTION[td], ta, td))
    if st > 0:
        out.append((Mode.STRAIGHT, Action.GO_STRAIGHT, st, 0))
    if ca > 0:
        out.append((Mode.CONTROLLED, _ACTION[cd], ca, cd))
    return out
