"""The canned "generic path" of the paper's example (Sec. "Simulations Results").

The paper shows a trajectory "for a generic path" from ``(x, y, theta) = (1, 5, 0)`` but does
not give the path.  This canned path is an **assumption**, built as the problem formulation
describes ("straight segments and circular arcs connected with clothoids"): from the origin
heading along ``X_w``, a 6 m line, a 2 m clothoid into a 3 m-radius left arc of 90 degrees, a
2 m clothoid out, a 4 m line, a 2 m clothoid into a 2.5 m-radius right arc of 60 degrees, a 2 m
clothoid out and a 30 m line.  All curvatures (<= 0.4 1/m) are far below ``1/R = 3.3 1/m``.
"""

from __future__ import annotations

import math

from friwalk_verify.model.paths.path import Path
from friwalk_verify.model.paths.segments import Arc, Clothoid, Line

__all__ = ["generic_path", "GENERIC_START_POSE"]

#: The paper's start pose ``(x, y, theta)`` (m, rad); same as ``models.PAPER_START_POSE``.
GENERIC_START_POSE = (1.0, 5.0, 0.0)


def generic_path() -> Path:
    """The canned generic path (see the module docstring); about 51 m long.

    Examples
    --------
    >>> p = generic_path()
    >>> round(p.length, 3)
    51.33
    """
    k1, k2 = 1.0 / 3.0, -1.0 / 2.5
    # the clothoids turn by c*L/2 each; the arcs make up the rest of 90 and 60 degrees
    arc1 = math.pi / 2 - 2 * (k1 * 2.0 / 2)
    arc2 = -math.pi / 3 - 2 * (k2 * 2.0 / 2)
    return Path((
        Line(6.0),
        Clothoid(2.0, 0.0, k1), Arc(3.0, arc1), Clothoid(2.0, k1, 0.0),
        Line(4.0),
        Clothoid(2.0, 0.0, k2), Arc(2.5, arc2), Clothoid(2.0, k2, 0.0),
        Line(30.0),
    ))
