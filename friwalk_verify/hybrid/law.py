r"""The path-following law: one turn demand of the state, shared by both semantics.

The walker is steered to the approach manifold ``M = {theta = -delta(l)}``
(:func:`~friwalk_verify.conventions.approach_heading`).  With the wrapped heading error

.. math:: e(\tilde l, \tilde\theta) = \operatorname{wrap}(\tilde\theta + \delta(\tilde l))
          \in [-\pi, \pi)

the law (paper, "Following the Path", theorem ``th:StabProof``) is

.. math:: u = \begin{cases} -1 & 0 < e < \pi \quad\text{(Turn Right)}\\
                            +1 & -\pi \le e < 0 \quad\text{(Turn Left)}\\
                            u_{eq}(\tilde l) & e = 0,\ |u_{eq}| < 1 \quad\text{(sliding)}
          \end{cases}

``wrap`` maps ``pi`` to ``-pi``, so on the *anti-manifold* ``A = {e = -pi}``
(``theta = pi - delta(l)``) the law turns left.  On ``M`` the Filippov solution slides with the
equivalent control

.. math:: u_{eq} = \delta'(\tilde l)\sin\delta(\tilde l)
          + \frac{\kappa\cos\delta}{1-\kappa\tilde l}

(``kinematics.turn_demand_on_manifold``).  Along any motion ``e' = u + delta'(l) sin(theta)``
(straight path), hence

* on ``M`` (``sin theta = -sin delta``): ``e' = u - u_eq``.  Where ``|u_eq| < 1`` both sides
  point into ``M`` (sliding); where ``|u_eq| > 1`` the flow crosses ``M`` transversally and the
  law switches to ``u = sign(u_eq)``;
* on ``A`` (``sin theta = sin delta``): ``e' = u + u_eq``.  Where ``|u_eq| < 1`` both sides
  point away from ``A`` (repelling: a motion never reaches it, and one starting on it leaves
  with ``u = +1``); where ``|u_eq| > 1`` the flow crosses ``A`` transversally, the wrapped error
  jumps between ``-pi`` and ``pi`` and the law again switches to ``u = sign(u_eq)``.

The exact semantics (:mod:`~friwalk_verify.hybrid.exact`) is the Filippov solution of this law:
on an arc with demand ``u`` the two guards are the signed functions of
:func:`arc_guard_value` (``M`` and ``A``), crossing times root-found.  The sampled semantics
(:mod:`~friwalk_verify.hybrid.sampled`) is the same law under zero-order hold
(:func:`held_demand`).  There is one law; no hysteresis variant is kept.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from friwalk_verify.conventions import wrap_angle
from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import turn_demand_on_manifold

__all__ = ["LAW_NAME", "heading_error", "equivalent_control", "held_demand",
           "crossing_demand", "arc_guard_value", "ARC_REGION"]

#: The name of the one path-following law (reported with results).
LAW_NAME = "bang-bang"

#: On an arc with demand ``u`` the guard value ``a = u E`` (``E`` the unwrapped error) stays in
#: ``[-pi, 0)``; it leaves through ``a = 0`` (``M``) or ``a = -pi`` (``A``).
ARC_REGION = (-math.pi, 0.0)


def heading_error(delta: ApproachFunction, l: npt.ArrayLike, theta: npt.ArrayLike) -> np.ndarray:
    """``e = wrap(theta + delta(l))`` in ``[-pi, pi)``: positive left of the manifold.

    Examples
    --------
    >>> from friwalk_verify.model.canned import paper_delta
    >>> float(heading_error(paper_delta(), 0.0, math.pi))
    -3.141592653589793
    """
    l = np.asarray(l, dtype=float)
    return wrap_angle(np.asarray(theta, dtype=float) + compiled(delta).value(l))


def equivalent_control(delta: ApproachFunction, l: npt.ArrayLike) -> np.ndarray:
    """``u_eq(l) = delta'(l) sin(delta(l))`` on a straight path (``kinematics``)."""
    value, slope = compiled(delta).value_and_slope(np.asarray(l, dtype=float))
    return turn_demand_on_manifold(value, slope)


def held_demand(error: npt.ArrayLike, ueq: npt.ArrayLike | None = None) -> np.ndarray:
    """The action the law commands at a state with error ``e``: ``-1``, ``0`` or ``+1``.

    ``-1`` where ``e > 0``, ``+1`` where ``e < 0`` (so ``e = -pi`` turns left).  On ``M``
    (``e = 0`` exactly) the Filippov demand ``u_eq`` is not an action; the held action is the
    one nearest to it, ``rint(clip(u_eq, -1, 1))`` (Go Straight when ``|u_eq| < 1/2``, the
    turn ``sign(u_eq)`` where ``M`` is infeasible).  Without ``ueq``, ``e = 0`` holds ``0``.

    Examples
    --------
    >>> held_demand(np.array([0.3, -0.3, -np.pi, 0.0]), np.array([0.0, 0.0, 0.0, 1.5]))
    array([-1.,  1.,  1.,  1.])
    """
    e = np.asarray(error, dtype=float)
    on = e == 0.0
    u = np.where(e > 0.0, -1.0, 1.0)
    if np.any(on):
        near = 0.0 if ueq is None else np.rint(np.clip(np.asarray(ueq, dtype=float), -1, 1))
        u = np.where(on, near, u)
    return u


def crossing_demand(ueq: npt.ArrayLike) -> np.ndarray:
    """The demand after a transversal crossing of ``M`` or ``A`` (``|u_eq| > 1``): ``sign(u_eq)``.

    At ``M`` the flow crosses from the side whose demand is ``-sign(u_eq)``; at ``A`` likewise
    (``e' = u + u_eq`` has the sign of ``u_eq`` on both sides); either way the law switches to
    ``sign(u_eq)``.
    """
    return np.where(np.asarray(ueq, dtype=float) > 0.0, 1.0, -1.0)


def arc_guard_value(u: npt.ArrayLike, unwrapped_error: npt.ArrayLike) -> np.ndarray:
    r"""The signed guard of an arc with demand ``u = +-1``: ``a = u E``.

    ``E`` is the error unwrapped along the arc.  The arc is valid while ``a`` lies in
    ``[-pi, 0)`` (the law commands ``u`` there); the guard of ``M`` fires when ``a`` reaches 0
    from below, the guard of ``A`` when ``a`` falls below ``-pi``.  Along an arc of demand
    ``u``

    .. math:: a(\tau) = a_0 + \tau + u\,(\delta(\tilde l(\tau)) - \delta(\tilde l_0)),\qquad
              a'(\tau) = 1 + u\,\delta'(\tilde l)\sin\tilde\theta,

    and ``a(2 pi) = a_0 + 2 pi >= pi``, so some guard fires within one revolution.
    """
    return np.asarray(u, dtype=float) * np.asarray(unwrapped_error, dtype=float)
