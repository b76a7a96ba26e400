"""The discrete states of the hybrid controllers (paper, Sec. "Generalised Hybrid Solution").

The *actions* (what the brakes do) are :class:`friwalk_verify.conventions.Action`; the *modes*
are the automaton states that choose an action.  The approach automaton has the paper's three
states Turning, Straight and Controlled; the path-following law adds Sliding (the Filippov motion
on the approach manifold, the paper's "switching continuously between the Turning State and the
Go Straight") and Stopped (both wheels locked).
"""

from __future__ import annotations

import enum

__all__ = ["Mode", "PAPER_ORDER", "is_paper_subsequence"]


class Mode(enum.Enum):
    """A discrete state of the approach automaton or of the path-following law."""

    TURNING = "TURNING"
    STRAIGHT = "STRAIGHT"
    CONTROLLED = "CONTROLLED"
    SLIDING = "SLIDING"
    STOPPED = "STOPPED"


#: The order the paper allows for the approach automaton: Turning -> Straight -> Controlled.
PAPER_ORDER: tuple[Mode, ...] = (Mode.TURNING, Mode.STRAIGHT, Mode.CONTROLLED)


def is_paper_subsequence(modes: tuple[Mode, ...] | list[Mode]) -> bool:
    """Whether ``modes`` is a subsequence of Turning -> Straight -> Controlled (each at most once).

    Examples
    --------
    >>> is_paper_subsequence([Mode.TURNING, Mode.CONTROLLED])
    True
    >>> is_paper_subsequence([Mode.STRAIGHT, Mode.TURNING])
    False
    """
    position = 0
    for mode in modes:
        while position < len(PAPER_ORDER) and PAPER_ORDER[position] is not mode:
            position += 1
        if position == len(PAPER_ORDER):
            return False
        position += 1
    return True
