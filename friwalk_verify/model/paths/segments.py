r"""Path segments: straight lines, circular arcs and clothoids (paper, Sec. "Problem Formulation").

Every segment is parametrised by its arc length ``s in [0, length]`` (m) from a start pose
``(x0, y0, theta0)`` and has an affine curvature (conventions: ``c > 0`` turns left)

.. math:: c(s) = c_0 + (c_1 - c_0)\,s/L,\qquad
          \theta_d(s) = \theta_0 + c_0 s + (c_1 - c_0)\frac{s^2}{2L},\qquad
          (x, y)(s) = (x_0, y_0) + \int_0^s (\cos\theta_d, \sin\theta_d)\,d\sigma .

A line has ``c_0 = c_1 = 0``, an arc ``c_0 = c_1 = 1/radius`` (signed), a clothoid ``c_0 != c_1``.
Lines and arcs use their closed forms; the clothoid's Fresnel integral is evaluated by a
24-point Gauss-Legendre rule on each (sub)interval of length at most ``1/(1 + max|c|)`` — exact
to rounding for the heading changes of a walking path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from friwalk_verify.errors import InvalidArgument, check_finite

__all__ = ["Segment", "Line", "Arc", "Clothoid"]

_X, _W = np.polynomial.legendre.leggauss(24)
_X, _W = 0.5 * (_X + 1.0), 0.5 * _W


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) \
            or value <= 0:
        raise InvalidArgument(name, value, "a positive finite number (m)")
    return float(value)




@dataclass(frozen=True, kw_only=True)
class Segment:
    """A segment with affine curvature ``c0 -> c1`` (1/m) over ``length`` (m)."""

    length: float
    c0: float
    c1: float

    def curvature(self, s: np.ndarray) -> np.ndarray:
        """``c(s)`` (1/m) at local arc length ``s``."""
        return self.c0 + (self.c1 - self.c0) * np.asarray(s, dtype=float) / self.length

    def heading(self, s: np.ndarray, theta0: float) -> np.ndarray:
        """``theta_d(s)`` (rad, not wrapped)."""
        s = np.asarray(s, dtype=float)
        return theta0 + self.c0 * s + (self.c1 - self.c0) * s * s / (2.0 * self.length)

    def position(self, s: np.ndarray, x0: float, y0: float, theta0: float
                 ) -> tuple[np.ndarray, np.ndarray]:
        """``(x, y)(s)`` (m) from the start pose."""
        s = np.asarray(s, dtype=float)
        if self.c0 == self.c1:
            c = self.c0
            if c == 0.0:
                return x0 + s * math.cos(theta0), y0 + s * math.sin(theta0)
            th = theta0 + c * s
            return (x0 + (np.sin(th) - math.sin(theta0)) / c,
                    y0 - (np.cos(th) - math.cos(theta0)) / c)
        pieces = max(1, int(math.ceil(self.length * (1.0 + max(abs(self.c0), abs(self.c1))))))
        flat = s.ravel()
        x = np.full(flat.shape, x0)
        y = np.full(flat.shape, y0)
        for k in range(pieces):
            a = np.minimum(flat, self.length * k / pieces)
            b = np.minimum(flat, self.length * (k + 1) / pieces)
            nodes = a[:, None] + (b - a)[:, None] * _X[None, :]
            th = self.heading(nodes, theta0)
            x += ((b - a)[:, None] * _W * np.cos(th)).sum(axis=1)
            y += ((b - a)[:, None] * _W * np.sin(th)).sum(axis=1)
        return x.reshape(s.shape), y.reshape(s.shape)


def Line(length: float) -> Segment:  # noqa: N802 - a constructor named for the paper's noun
    """A straight segment of ``length`` m."""
    return Segment(length=_positive("length", length), c0=0.0, c1=0.0)


def Arc(radius: float, angle: float) -> Segment:  # noqa: N802
    """A circular arc of ``radius`` m turning by ``angle`` rad (``> 0`` left, ``< 0`` right)."""
    r = _positive("radius", radius)
    a = check_finite("angle", angle)
    if a == 0:
        raise InvalidArgument("angle", angle, "a non-zero turning angle (rad)")
    c = math.copysign(1.0 / r, a)
    return Segment(length=r * abs(a), c0=c, c1=c)


def Clothoid(length: float, c0: float, c1: float) -> Segment:  # noqa: N802
    """A clothoid of ``length`` m with curvature going linearly from ``c0`` to ``c1`` (1/m)."""
    return Segment(length=_positive("length", length), c0=check_finite("c0", c0),
                   c1=check_finite("c1", c1))
