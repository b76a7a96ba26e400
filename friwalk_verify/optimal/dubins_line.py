r"""The minimum-length path of a Dubins car from ``(l_tilde, theta_tilde)`` to a straight path.

The walker (paper, eq. ``kin``, normalised units of :mod:`friwalk_verify.conventions`) moves by

.. math::

    \tilde l' = \sin\tilde\theta, \qquad \tilde\theta' = u, \qquad |u| \le 1,

and must reach the path ``l_tilde = 0`` with its heading aligned, ``theta_tilde = 0 (mod 2 pi)``;
the end point along the path is free.  At unit speed length equals time.

Pontryagin's principle with ``H = 1 + p_l sin(theta) + p_theta u`` gives ``p_l`` constant and
``p_theta' = -p_l cos(theta)``.  Hence (i) bang arcs ``u = +-1``, (ii) singular (straight) arcs
only where ``cos(theta) = 0`` -- perpendicular to the path -- and (iii) every switch happens at
the same ``sin(theta) = -1/p_l``, so consecutive switch headings satisfy
``theta_2 = pi - theta_1``.  Along an arc with ``u = +-1`` the quantity
``I_u = l + u cos(theta)`` is invariant (``I_{+1} = sigma_L + 1``, ``I_{-1} = sigma_R - 1``,
eq. ``Boundary``), and the last arc ends at the origin iff ``I_u = u``.  This gives the extremal
words in closed form:

* ``C``: one arc, on ``sigma_L = 0`` (left) or ``sigma_R = 0`` (right);
* ``CC``: ``cos(theta_1) = (u_1 l + cos(theta) + 1)/2``;
* ``CCC`` (middle arc from ``theta_1`` to ``pi - theta_1``):
  ``cos(theta_1) = (u_1 l + cos(theta) - 1)/4``;
* ``CSC`` with the straight at ``theta = +-pi/2`` (Balluchi et al.'s perpendicular approach).

:func:`dubins_to_line` returns the shortest candidate; every candidate's end point is recomputed
by the exact flow (:func:`friwalk_verify.model.kinematics.arc_flow`) and discarded unless it lands
on the origin.  The candidate set is complete only if no other extremal is shorter; the tests check
this by a second route (point-to-point Dubins words minimised over the end point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.conventions import wrap_angle
from friwalk_verify.errors import InvalidArgument, check_finite
from friwalk_verify.model.kinematics import arc_flow
from friwalk_verify.outcomes import Serialised

__all__ = ["DubinsLinePath", "dubins_to_line", "candidate_paths", "check_state"]

TWO_PI = 2.0 * math.pi
#: End-point tolerance for accepting a candidate word (normalised units).
END_TOLERANCE = 1e-9
_LETTER = {1: "L", -1: "R", 0: "S"}


def check_state(l: Any, theta: Any) -> tuple[float, float]:
    """Validate a path-frame state; return ``(l, wrap_angle(theta))`` as floats."""
    l, theta = check_finite("l", l), check_finite("theta", theta)
    if not -math.pi <= theta < math.pi:
        theta = float(wrap_angle(theta))
    return float(l), theta


@dataclass(frozen=True, kw_only=True)
class DubinsLinePath(Serialised):
    """A concatenation of unit-radius arcs and straight segments ending on the path, aligned.

    Attributes
    ----------
    l, theta : float
        Initial state ``(l_tilde, theta_tilde)``, ``theta`` wrapped to ``[-pi, pi)``.
    controls : tuple of int
        Turn demand of each segment: ``+1`` Turn Left, ``-1`` Turn Right, ``0`` Go Straight.
    durations : tuple of float
        Normalised duration (= length) of each segment, ``>= 0``.
    """

    l: float
    theta: float
    controls: tuple[int, ...]
    durations: tuple[float, ...]

    @property
    def word(self) -> str:
        """The Dubins word of the non-empty segments, e.g. ``"RSL"``, ``"LR"``, ``""``."""
        pairs = zip(self.controls, self.durations, strict=True)
        return "".join(_LETTER[u] for u, t in pairs if t > 0.0)

    @property
    def length(self) -> float:
        """Total normalised length (= time at unit speed)."""
        return float(math.fsum(self.durations))

    @property
    def switch_times(self) -> np.ndarray:
        """Normalised times at which the control changes, shape ``(len(controls) - 1,)``."""
        return np.cumsum(self.durations)[:-1]

    def end_state(self) -> tuple[float, float]:
        """``(l, theta)`` at the end by the exact flow; ``theta`` is not wrapped."""
        l, th = self.l, self.theta
        for u, t in zip(self.controls, self.durations, strict=False):
            l_arr, th_arr = arc_flow(l, th, u, t)
            l, th = float(l_arr), float(th_arr)
        return l, th

    def control_at(self, t: np.ndarray) -> np.ndarray:
        """Turn demand at normalised times ``t`` (right-continuous), shape of ``t``."""
        t = np.asarray(t, dtype=float)
        edges = np.cumsum(self.durations)
        index = np.clip(np.searchsorted(edges, t, side="right"), 0, len(self.controls) - 1)
        return np.asarray(self.controls, dtype=float)[index]

    def sample(self, ts: np.ndarray) -> np.ndarray:
        """Exact states at times ``ts`` (clipped to ``[0, length]``), shape ``(T, 2)``."""
        ts = np.clip(np.asarray(ts, dtype=float), 0.0, self.length)
        out = np.empty((ts.size, 2))
        start = 0.0
        l, th = self.l, self.theta
        edges = np.cumsum(self.durations)
        for k, (u, t) in enumerate(zip(self.controls, self.durations, strict=False)):
            last = k == len(self.controls) - 1
            mask = (ts >= start) & ((ts < edges[k]) | last)
            li, thi = arc_flow(l, th, u, ts[mask] - start)
            out[mask, 0], out[mask, 1] = li, thi
            l_arr, th_arr = arc_flow(l, th, u, t)
            l, th, start = float(l_arr), float(th_arr), float(edges[k])
        return out

    def sample_xy(self, ts: np.ndarray) -> np.ndarray:
        """Cartesian points ``(s_tilde, l_tilde)`` at times ``ts``, starting at ``s = 0``.

        The path is the ``s`` axis; ``s' = cos(theta)``, so on an arc
        ``s = s_0 + (sin(theta_0 + u t) - sin(theta_0))/u``.  Shape ``(T, 2)``.
        """
        ts = np.clip(np.asarray(ts, dtype=float), 0.0, self.length)
        ys = self.sample(ts)
        out = np.empty((ts.size, 2))
        out[:, 1] = ys[:, 0]
        edges = np.concatenate([[0.0], np.cumsum(self.durations)])
        s0, th0 = 0.0, self.theta
        for k, (u, t) in enumerate(zip(self.controls, self.durations, strict=False)):
            last = k == len(self.controls) - 1
            mask = (ts >= edges[k]) & ((ts < edges[k + 1]) | last)
            dt = ts[mask] - edges[k]
            if u == 0:
                out[mask, 0] = s0 + dt * math.cos(th0)
                s0, th0 = s0 + t * math.cos(th0), th0
            else:
                out[mask, 0] = s0 + (np.sin(th0 + u * dt) - math.sin(th0)) / u
                s0, th0 = s0 + (math.sin(th0 + u * t) - math.sin(th0)) / u, th0 + u * t
        return out

    #: The JSON summary (``word`` and ``length`` are derived).
    JSON_FIELDS = ("l", "theta", "word", "controls", "durations", "length")


def _turn(u: int, start: float, end: float) -> float:
    """Duration of an arc with turn demand ``u`` from heading ``start`` to ``end (mod 2 pi)``."""
    t = math.fmod(u * (end - start), TWO_PI)
    if t < 0.0:
        t += TWO_PI
    return 0.0 if TWO_PI - t < 1e-12 else t


def _words(l: float, theta: float) -> list[tuple[tuple[int, ...], tuple[float, ...]]]:
    out: list[tuple[tuple[int, ...], tuple[float, ...]]] = []
    c0 = math.cos(theta)
    for u1 in (1, -1):
        # C: one arc ending at the origin.
        out.append(((u1,), (_turn(u1, theta, 0.0),)))
        # CC: arc u1 to theta_1, then arc -u1 on the final boundary curve.
        cos1 = (u1 * l + c0 + 1.0) / 2.0
        if abs(cos1) <= 1.0:
            for th1 in (math.acos(cos1), -math.acos(cos1)):
                out.append(((u1, -u1), (_turn(u1, theta, th1), _turn(-u1, th1, 0.0))))
        # CCC: switches at theta_1 and pi - theta_1 (same sin, Pontryagin).
        cos1 = (u1 * l + c0 - 1.0) / 4.0
        if abs(cos1) <= 1.0:
            for th1 in (math.acos(cos1), -math.acos(cos1)):
                th2 = math.pi - th1
                durations = (_turn(u1, theta, th1), _turn(-u1, th1, th2), _turn(u1, th2, 0.0))
                out.append(((u1, -u1, u1), durations))
        # CSC with the straight perpendicular to the path.
        for phi in (math.pi / 2.0, -math.pi / 2.0):
            for u2 in (1, -1):
                l1 = l + u1 * c0  # end of the first arc (cos(phi) = 0)
                straight = (u2 - l1) / math.sin(phi)
                if straight >= -1e-12:
                    durations = (_turn(u1, theta, phi), max(straight, 0.0), _turn(u2, phi, 0.0))
                    out.append(((u1, 0, u2), durations))
    return out


def candidate_paths(l: float, theta: float) -> tuple[DubinsLinePath, ...]:
    """Every Pontryagin-extremal word (C, CC, CCC, CSC) that ends on the path, aligned.

    Candidates are sorted by length; each one's end point was recomputed by the exact flow and
    lies within ``END_TOLERANCE`` of the origin (mod ``2 pi`` in heading).
    """
    l, theta = check_state(l, theta)
    found = []
    for controls, durations in _words(l, theta):
        path = DubinsLinePath(l=l, theta=theta, controls=controls, durations=durations)
        l_end, th_end = path.end_state()
        if abs(l_end) <= END_TOLERANCE and abs(float(wrap_angle(th_end))) <= END_TOLERANCE:
            found.append(path)
    found.sort(key=lambda p: (p.length, p.word))
    return tuple(found)


#: Largest |l_tilde| (and |theta|, rad) of the closed form; the simulator has the same limit.
MAX_ABS_L = 1e3


def dubins_to_line(l: float, theta: float) -> DubinsLinePath:
    """The minimum-length approach to a straight path, in closed form.

    Parameters
    ----------
    l, theta : float
        Initial ``(l_tilde, theta_tilde)``; ``theta`` in rad, wrapped to ``[-pi, pi)``.

    Returns
    -------
    DubinsLinePath
        The shortest Pontryagin extremal (see the module docstring).

    Examples
    --------
    >>> p = dubins_to_line(5.0, 0.0)   # far left, parallel: turn right, go straight, turn left
    >>> p.word, round(p.length, 12), round(5.0 - 2.0 + math.pi, 12)
    ('RSL', 6.14159265359, 6.14159265359)
    """
    l, theta = check_finite("l", l), check_finite("theta", theta)
    if abs(l) > MAX_ABS_L or abs(theta) > MAX_ABS_L:
        raise InvalidArgument("l/theta", (l, theta), f"|l|, |theta| <= {MAX_ABS_L:g} (beyond, "
                              "the extremals cannot be resolved in double precision)")
    candidates = candidate_paths(l, theta)
    if not candidates:  # pragma: no cover - the C/CC/CSC family always covers the plane
        raise RuntimeError(f"no extremal word found from l={l}, theta={theta}")
    return candidates[0]
