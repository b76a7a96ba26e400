r"""The approach automaton, constant approach angle (paper, Sec. "Generalised Hybrid Solution").

States Turning, Straight and Controlled (:class:`~friwalk_verify.hybrid.modes.Mode`); forward
motion ``v > 0`` on a straight path, normalised units (:mod:`friwalk_verify.conventions`):
``l' = sin(theta)``, ``theta' = u``, ``u in {-1 (Turn Right), 0 (Go Straight), +1 (Turn Left)}``.
``delta in (0, pi)`` is constant; the walker is steered to the approach line
``theta = -sign(l) delta`` (:func:`~friwalk_verify.conventions.approach_heading`).  Every
manoeuvre is a subsequence of Turning -> Straight -> Controlled, computed in closed form and
vectorised (:func:`plan_approach`), and ends *at* the origin in finite time.

Invariants (``eq:Boundary``): ``sigma_R`` and ``sigma_P`` are constant along Turn Right,
``sigma_L`` and ``sigma_N`` along Turn Left; ``sigma_R - sigma_P = sigma_N - sigma_L =
2 (1 - cos delta) > 0``.  The corners ``Q+ = (1 - cos delta, -delta)`` (on ``sigma_L = 0``) and
``Q- = (cos delta - 1, +delta)`` (on ``sigma_R = 0``) end the Straight state.

Two guard rules (``rule=``)
---------------------------
**"paper" (default): the paper's partition read literally.**

* light grey ``{sigma_R > 0, sigma_P < 0}`` (trajectory B): Turn Right until ``sigma_L = 0``,
  at ``theta = -arccos(1 - sigma_R/2)``, then Controlled Turn Left into the origin;
* dark grey ``{sigma_L < 0, sigma_N > 0}`` (C): Turn Left until ``sigma_R = 0``, at
  ``theta = +arccos(1 + sigma_L/2)``, then Controlled Turn Right;
* elsewhere (region E, with F/A/D its degenerate cases): Turning at the limit onto the own
  side's approach line ``theta = -sign(l) delta``, Straight along it to the corner, Controlled
  by ``delta``.  The Straight length is ``sigma_P/sin delta`` (``l > 0``, Turn Right),
  ``sigma_L/sin delta`` (``l > 0``, Turn Left), ``-sigma_R/sin delta`` (``l < 0``, Turn Right)
  or ``-sigma_N/sin delta`` (``l < 0``, Turn Left); a direction applies iff its length is
  ``>= 0`` (the corner is not behind).  For ``l > 0`` turning right

  .. math::

      L = (\tilde\theta + \delta) \bmod 2\pi + \sigma_P/\sin\delta + \delta .

Where the paper is silent the choice is documented: where a state is in both grey bands, or
both directions apply in E, the shorter manoeuvre is taken, ties (within ``1e-9``) to light
grey / Turn Right; on the path (``l = 0``) both approach lines count as the own side.
*No state off the origin lacks a manoeuvre* (the feared case "near the path heading away,
corner behind" does not occur): for ``l > 0`` either ``sigma_P >= 0`` (Turn Right applies) or
``sigma_P < 0 < sigma_R`` (light grey, as ``sigma_R = l + 1 - cos theta > 0``); for ``l < 0``
either ``sigma_R <= 0`` or ``sigma_N > 0 > sigma_L`` (dark grey); for ``l = 0, theta != 0``
``sigma_R > 0 > sigma_L`` and either a band or ``sigma_P >= 0`` holds.  Numerically, boundary
values within ``1e-12`` are taken as zero (so a state on ``sigma_R = 0`` flies one Controlled
arc, not a ``1e-8`` blip), and where ``sigma_R = sigma_L = 0`` to that tolerance (within about
``1.4e-6`` of the origin, where all regions meet and the literal reading would loop a full
circle) the plan of the "shortest" rule is used; so is it, as a guard, for any state without
a literal plan.  The light-grey plan's final turn ``arccos(1 - sigma_R/2)`` is below ``delta``
(``sigma_R < 2 (1 - cos delta)`` there), so the paper rule never approaches more steeply than
``delta``; read literally the grey bands also contain states past the Controlled circle,
from which the Turning state loops almost a full circle (e.g. ``(-0.916, -2)`` at
``delta = pi/3``: 5.73 where region E's manoeuvre would be 5.63).
:func:`friwalk_verify.optimal.approach_length.hybrid_approach_path` is the independent scalar
implementation of this rule; the tests check the two agree.

**"shortest": the minimum-length extension (not the paper's automaton).** The Turning state's
guard is the target whose Turning - Straight - Controlled manoeuvre is shortest, over the
approach half-lines ``S+ = {theta = -delta, sigma_P >= 0}``, ``S- = {theta = +delta,
sigma_R <= 0}`` of *both* sides and the *whole* Controlled circles ``C_L = {sigma_L = 0}`` and
``C_R = {sigma_R = 0}`` (final turns up to ``2 pi``).  Along Turn Right the targets are ``S+``
(iff ``sigma_P >= 0``), ``S-`` (iff ``sigma_R <= 0``) and ``C_L`` at
``theta = -+arccos(1 - sigma_R/2)`` (iff ``0 <= sigma_R <= 4``); along Turn Left ``S+``
(iff ``sigma_L >= 0``), ``S-`` (iff ``sigma_N <= 0``) and ``C_R`` at
``theta = +-arccos(1 + sigma_L/2)`` (iff ``-4 <= sigma_L <= 0``).  Ties within ``1e-9`` go to
the plan with fewer segments.  The choice is consistent along the manoeuvre (a state feedback).

Findings
--------
* ``delta = pi/2``, rule "shortest": the length equals the Dubins-to-line optimum on every
  sampled state (``tests/test_sim_dubins_reference.py``, independent Dubins words).
* ``delta = pi/2``, rule "paper": the paper's claim (after Balluchi et al.) that this is the
  minimum-length approach is **refuted near the path**: where the optimum ends with a turn of
  more than ``pi`` the half-circle Controlled branches cannot fly it, e.g. from
  ``(-0.839, -2.191)`` the automaton flies Turn Right 4.98 then Controlled Turn Left 0.89
  (5.874) while the optimum is 4.909 (final turn 4.50 rad).  Every disagreeing sampled state
  has that characterisation (tested).
* ``delta < pi/2``, rule "shortest" turns past the approach heading onto a Controlled circle
  (approaching more steeply than ``delta``) where the paper prescribes Turning - Straight -
  Controlled, e.g. ``(2.5819, -0.9176)`` at ``delta = pi/3``: paper 3.456 (R-S-L along
  ``theta = -pi/3``), shortest 3.241 (R-L).  ``delta`` exists to limit that steepness, so the
  default is "paper".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from friwalk_verify.conventions import ACTION_FROM_TURN_DEMAND, Action, wrap_angle
from friwalk_verify.errors import InvalidArgument, check_approach_angle
from friwalk_verify.hybrid.modes import Mode
from friwalk_verify.model.boundary_functions import (
    sigma_left,
    sigma_negative,
    sigma_positive,
    sigma_right,
)
from friwalk_verify.outcomes import ArrayFields

__all__ = ["ApproachPlan", "RULES", "check_rule", "plan_approach",
           "plan_segments"]

_TWO_PI = 2.0 * math.pi
#: Angles within this of a full turn are taken as zero (a state exactly on a target).
_ANGLE_TOL = 1e-12
#: Boundary-function values within this are taken as zero (a state exactly on a branch).
_SIGMA_TOL = 1e-12
#: Plans whose lengths differ by less than this are ties (see the module docstring).
_TIE = 1e-9


@dataclass(frozen=True, kw_only=True, repr=False)
class ApproachPlan(ArrayFields):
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
    return np.where((a > _TWO_PI - _ANGLE_TOL) | (a < _ANGLE_TOL), 0.0, a)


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


RULES = ("paper", "shortest")


def check_rule(rule: str) -> str:
    """The approach rule, ``"paper"`` or ``"shortest"``, or :class:`InvalidArgument`."""
    if rule not in RULES:
        raise InvalidArgument("rule", rule, "'paper' or 'shortest'")
    return rule


def _snap(x: np.ndarray) -> np.ndarray:
    return np.where(np.abs(x) <= _SIGMA_TOL, 0.0, x)


def _paper_candidates(l: np.ndarray, th: np.ndarray, delta: float
                      ) -> list[tuple[Any, ...]]:
    """The paper's partition read literally, as ``(u, turn, straight, ctrl demand, ctrl angle)``
    candidates, ``inf`` where a candidate does not apply (see the module docstring)."""
    sd = math.sin(delta)
    inf = np.full(l.shape, np.inf)
    ones = np.ones(l.shape, dtype=int)
    zeros = np.zeros(l.shape)
    s_r, s_l = _snap(sigma_right(l, th)), _snap(sigma_left(l, th))
    s_n, s_p = _snap(sigma_negative(l, th, delta)), _snap(sigma_positive(l, th, delta))
    light = (s_r > 0) & (s_p < 0)
    dark = (s_l < 0) & (s_n > 0)
    rest = ~light & ~dark
    # light grey: Turn Right (sigma_R invariant) until sigma_L = 0 at theta = -star, then
    # Controlled Turn Left by star; dark grey: the mirror image.
    star_r = np.arccos(np.clip(1.0 - s_r / 2.0, -1.0, 1.0))
    star_l = np.arccos(np.clip(1.0 + s_l / 2.0, -1.0, 1.0))
    cands: list[tuple[Any, ...]] = [
        (-1, np.where(light, _to_go(th + star_r), inf), zeros, ones, star_r),
        (+1, np.where(dark, _to_go(star_l - th), inf), zeros, -ones, star_l),
    ]
    # elsewhere (region E): Turning onto the own side's approach line theta = -side delta,
    # Straight to the corner, Controlled by delta; on the path (l = 0) both sides are own.
    # The Straight lengths are sigma_P, sigma_L (side +1, Turn Right / Left) and -sigma_R,
    # -sigma_N (side -1, Turn Right / Left), over sin(delta), each invariant along its turn.
    plus, minus = rest & (l >= 0), rest & (l <= 0)
    dd = np.full(l.shape, delta)
    for u, ok, straight, target, side in (
            (-1, plus, s_p, -delta, 1), (+1, plus, s_l, -delta, 1),
            (-1, minus, -s_r, delta, -1), (+1, minus, -s_n, delta, -1)):
        valid = ok & (straight >= 0)
        cands.append((u, np.where(valid, _to_go(u * (target - th)), inf),
                      np.maximum(straight, 0.0) / sd, side * ones, dd))
    return cands


def _shortest(l: np.ndarray, th: np.ndarray, delta: float) -> tuple[np.ndarray, ...]:
    """The "shortest" rule's choice (see :func:`_pick`)."""
    cands: list[tuple[Any, ...]] = [(-1, *c) for c in _candidates(l, th, delta, -1)]
    cands += [(+1, *c) for c in _candidates(l, th, delta, +1)]
    return _pick(cands, l.shape, "shortest")


def _pick(cands: list[tuple[Any, ...]], shape: tuple[int, ...], rule: str
          ) -> tuple[np.ndarray, ...]:
    """The chosen candidate's ``(direction, turn, straight, ctrl demand, ctrl angle)``."""
    totals = np.stack([np.broadcast_to(a + s + ca, shape) for _, a, s, _, ca in cands])
    best = np.min(totals, axis=0)
    if rule == "shortest":
        # among the plans within _TIE of the shortest, the one with fewest segments
        counts = np.stack([np.broadcast_to(_segment_count(a, s, ca), shape)
                           for _, a, s, _, ca in cands])
        score = np.where(totals <= best + _TIE, counts, 99)
    else:
        # the shorter of the applicable plans; ties (within _TIE) to the first listed, i.e.
        # light before dark and Turn Right before Turn Left
        score = np.where(totals <= best + _TIE, 0, 1)
    pick = np.argmin(score, axis=0)

    def take(k: int) -> np.ndarray:
        return np.choose(pick, [np.broadcast_to(np.asarray(c[k]), shape) for c in cands])

    return tuple(take(k) for k in range(5)) + (best,)


def plan_approach(l: npt.ArrayLike, theta: npt.ArrayLike, approach_angle: float, *,
                  rule: str = "paper") -> ApproachPlan:
    r"""The approach automaton's manoeuvre from each state, in closed form (vectorised).

    Parameters
    ----------
    l, theta : array_like
        Normalised distance and heading error (rad; wrapped internally), same shape.
    approach_angle : float
        Constant ``delta in (0, pi)``.
    rule : {"paper", "shortest"}
        The guard rule (see the module docstring): the paper's partition read literally
        (default), or the shortest Turning - Straight - Controlled plan over whole circles.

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
    rule = check_rule(rule)
    l = np.asarray(l, dtype=float)
    th = wrap_angle(theta)
    l, th = np.broadcast_arrays(l, th)
    if rule == "paper":
        picked = tuple(np.array(x) for x in _pick(_paper_candidates(l, th, delta), l.shape,
                                                    "paper"))
        # the origin's neighbourhood, where sigma_R = sigma_L = 0 to _SIGMA_TOL (all regions
        # meet; |l| <= 1e-12, |theta| <~ 1.4e-6), and any state without a literal manoeuvre
        # (none exists off the origin, see the module docstring): the shortest plan
        fallback = ~np.isfinite(picked[5]) | (
            (_snap(sigma_right(l, th)) == 0) & (_snap(sigma_left(l, th)) == 0))
        if np.any(fallback):
            sub = _shortest(l[fallback], th[fallback], delta)
            for full, part in zip(picked, sub, strict=True):
                full[fallback] = part
    else:
        picked = _shortest(l, th, delta)
    direction, turn_angle, straight, ctrl_demand, ctrl_angle, _ = picked
    straight = np.where(straight > _SIGMA_TOL, straight, 0.0)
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




def plan_segments(plan: ApproachPlan, index: int = 0) -> list[tuple[Mode, Action, float, int]]:
    """The non-empty segments ``(mode, action, duration, turn demand)`` of one state's plan."""
    out: list[tuple[Mode, Action, float, int]] = []
    ta = float(np.ravel(plan.turn_angle)[index])
    td = int(np.ravel(plan.turn_demand)[index])
    st = float(np.ravel(plan.straight_length)[index])
    ca = float(np.ravel(plan.control_angle)[index])
    cd = int(np.ravel(plan.control_demand)[index])
    if ta > 0:
        out.append((Mode.TURNING, ACTION_FROM_TURN_DEMAND[td], ta, td))
    if st > 0:
        out.append((Mode.STRAIGHT, Action.GO_STRAIGHT, st, 0))
    if ca > 0:
        out.append((Mode.CONTROLLED, ACTION_FROM_TURN_DEMAND[cd], ca, cd))
    return out
