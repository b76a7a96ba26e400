r"""Backward motion ``v < 0``: the regions reverted (paper, end of "Generalised Hybrid Solution").

In normalised time ``tau = |v| t / R`` a walker moving backwards obeys ``l' = -sin theta`` and
``theta' = -u`` (``u = omega R / v`` is fixed by which wheel is locked).  In the mirrored
coordinates ``(l_r, theta_r) = (-l, theta)`` this is the forward model with the action mirrored
(Turn Right <-> Turn Left):

.. math:: l_r' = \sin\theta_r, \qquad \theta_r' = -u = u_r .

So the backward controller is the forward one applied to ``(-l, theta)`` with left and right
swapped: every region of the partition is reflected ``l -> -l`` with its turn reversed, and the
path-following law steers to ``theta = +delta(l)`` for an odd ``delta``.  (The paper only says
"the regions reverted"; this is the precise statement.)
"""

from __future__ import annotations

import numpy as np

from friwalk_verify.conventions import Action

__all__ = ["mirror_states", "mirror_action"]

_MIRROR = {Action.TURN_LEFT: Action.TURN_RIGHT, Action.TURN_RIGHT: Action.TURN_LEFT,
           Action.GO_STRAIGHT: Action.GO_STRAIGHT, Action.STOP: Action.STOP}


def mirror_states(states: np.ndarray) -> np.ndarray:
    """``(l, theta) -> (-l, theta)`` for an array ``(..., 2)`` (an involution)."""
    out = np.array(states, dtype=float, copy=True)
    out[..., 0] = -out[..., 0]
    return out


def mirror_action(action: Action) -> Action:
    """Turn Right <-> Turn Left; Go Straight and Stop unchanged."""
    return _MIRROR[action]
