r"""A planned path: segments joined with continuous position and tangent, and the projection.

:class:`Path` chains :class:`~friwalk_verify.model.paths.segments.Segment` objects from a start
pose; by construction each segment starts at the previous one's end pose, so position and
tangent are continuous (curvature may jump where a line meets an arc; use a clothoid to avoid it).

:meth:`Path.project` maps Cartesian poses to the Frenet quantities the controller sees
(conventions: ``l > 0`` on the left, ``theta_tilde = wrap(theta - theta_d)``):

1. the nearest of a dense set of path samples (spacing ``<= sample_spacing``);
2. Newton on the orthogonality condition ``f(s) = (p - c(s)) . t(s) = 0`` with
   ``f'(s) = -1 + c(s) (p - c(s)) . n(s)``, clamped to ``[0, length]``;
3. ``l = (p - c(s)) . n(s)``, ``n = (-sin theta_d, cos theta_d)``.

The projection is unique while ``|l| < 1/max|c|`` near the path; far from a curved path the
nearest sample decides among several local minima.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from friwalk_verify.conventions import wrap_angle
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.paths.segments import Segment

__all__ = ["Path", "check_pose", "MAX_POSE_XY", "MAX_POSE_THETA"]

#: Largest start pose accepted (m, rad): beyond, the projection on a path overflows, and a
#: heading is not resolved in double precision (the straight path's ``|theta| <= 1000``).
MAX_POSE_XY = 1e6
MAX_POSE_THETA = 1e3


def check_pose(pose: object, *, name: str = "pose") -> tuple[float, float, float]:
    """A start pose ``(x, y, theta)`` (m, m, rad) as floats: finite, ``|x|, |y| <=``
    :data:`MAX_POSE_XY`, ``|theta| <=`` :data:`MAX_POSE_THETA`; else
    :class:`~friwalk_verify.errors.InvalidArgument` naming ``name``.

    Examples
    --------
    >>> check_pose((1, 5, 0))
    (1.0, 5.0, 0.0)
    >>> check_pose((1e300, 0.0, 0.0))
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: pose=(1e+300, 0.0, 0.0): expected |x|, |y| <= 1e+06 m ...
    """
    try:
        x, y, th = (float(v) for v in pose)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise InvalidArgument(name, pose, "(x, y, theta) in m and rad") from None
    if not all(math.isfinite(v) for v in (x, y, th)):
        raise InvalidArgument(name, pose, "finite (x, y, theta)")
    if max(abs(x), abs(y)) > MAX_POSE_XY or abs(th) > MAX_POSE_THETA:
        raise InvalidArgument(name, pose, f"|x|, |y| <= {MAX_POSE_XY:g} m and |theta| <= "
                              f"{MAX_POSE_THETA:g} rad")
    return x, y, th


@dataclass(frozen=True)
class Path:
    """Segments from a start pose ``start = (x0, y0, theta0)`` (m, rad).

    Examples
    --------
    >>> from friwalk_verify.model.paths.segments import Line, Arc
    >>> p = Path((Line(2.0), Arc(1.0, math.pi / 2)))
    >>> [round(float(v), 12) for v in p.pose(p.length)]
    [3.0, 1.0, 1.570796326795]
    >>> s, l, th, c = p.project(1.0, 0.5, 0.2)
    >>> [round(float(v), 12) for v in (s, l, th, c)]
    [1.0, 0.5, 0.2, 0.0]
    """

    segments: tuple[Segment, ...]
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sample_spacing: float = 0.02
    _starts: np.ndarray = field(init=False, repr=False, compare=False)
    _poses: np.ndarray = field(init=False, repr=False, compare=False)
    _samples: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        segs = tuple(self.segments)
        if not segs or not all(isinstance(s, Segment) for s in segs):
            raise InvalidArgument("segments", self.segments, "a non-empty sequence of Segment")
        if len(self.start) != 3 or not all(math.isfinite(float(v)) for v in self.start):
            raise InvalidArgument("start", self.start, "a finite pose (x, y, theta)")
        object.__setattr__(self, "segments", segs)
        starts = np.concatenate([[0.0], np.cumsum([s.length for s in segs])])
        poses = [tuple(float(v) for v in self.start)]
        for seg in segs:
            x0, y0, th0 = poses[-1]
            x, y = seg.position(np.array(seg.length), x0, y0, th0)
            poses.append((float(x), float(y), float(seg.heading(np.array(seg.length), th0))))
        object.__setattr__(self, "_starts", starts)
        object.__setattr__(self, "_poses", np.array(poses))
        n = max(2, int(math.ceil(starts[-1] / self.sample_spacing)) + 1)
        s = np.linspace(0.0, starts[-1], n)
        x, y, _ = self.pose(s)
        object.__setattr__(self, "_samples", np.column_stack([s, x, y]))

    @classmethod
    def from_segments(cls, segments: Sequence[Segment], start: tuple[float, float, float] = (
            0.0, 0.0, 0.0)) -> Path:
        """Build a path from segments and a start pose."""
        x0, y0, th0 = (float(v) for v in start)
        return cls(tuple(segments), (x0, y0, th0))

    @property
    def length(self) -> float:
        """Total arc length (m)."""
        return float(self._starts[-1])

    def _locate(self, s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        i = np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0, len(self.segments) - 1)
        return i, s - self._starts[i]

    def curvature(self, s: npt.ArrayLike) -> np.ndarray:
        """``c(s)`` (1/m), clamped to the ends."""
        i, u = self._locate(s)
        out = np.empty(np.shape(u))
        for k in self._present(i):
            m = i == k
            out[m] = self.segments[k].curvature(u[m])
        return out

    def _present(self, i: np.ndarray) -> list[int]:
        """The segment indices that occur in ``i`` (one, for a single pose in a simulation)."""
        if i.size == 1:
            return [int(i.flat[0])]
        return [int(k) for k in np.unique(i)]

    def pose(self, s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(x, y, theta_d)`` at arc length ``s`` (clamped to ``[0, length]``)."""
        i, u = self._locate(s)
        x, y, th = (np.empty(np.shape(u)) for _ in range(3))
        for k in self._present(i):
            m = i == k
            seg = self.segments[k]
            x0, y0, th0 = self._poses[k]
            x[m], y[m] = seg.position(u[m], x0, y0, th0)
            th[m] = seg.heading(u[m], th0)
        return x, y, th

    def project(self, x: npt.ArrayLike, y: npt.ArrayLike, theta: npt.ArrayLike, *,
                s_guess: npt.ArrayLike | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(s, l, theta_tilde, curvature)`` of poses (vectorised; see the module docstring).

        ``s_guess`` (a previous projection of a nearby pose, as in a simulation) replaces the
        global nearest-sample search by a warm start.
        """
        px, py = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        shape = px.shape
        px, py = px.ravel(), py.ravel()
        if s_guess is None:
            samples = self._samples
            best = np.empty(px.shape, dtype=int)
            for a in range(0, len(px), 2048):  # chunks bound the (n, samples) distance matrix
                d2 = (px[a:a + 2048, None] - samples[None, :, 1]) ** 2 + (
                    py[a:a + 2048, None] - samples[None, :, 2]) ** 2
                best[a:a + 2048] = np.argmin(d2, axis=1)
            s = samples[best, 0]
            iterations = 8
        else:
            s = np.broadcast_to(np.asarray(s_guess, dtype=float), shape).ravel().copy()
            iterations = 4
        for _ in range(iterations):
            cx, cy, th = self.pose(s)
            c = self.curvature(s)
            dx, dy = px - cx, py - cy
            tx, ty = np.cos(th), np.sin(th)
            along = dx * tx + dy * ty
            normal = -dx * ty + dy * tx
            denom = 1.0 - c * normal
            step = np.where(np.abs(denom) > 1e-9, along / np.where(denom == 0, 1, denom), along)
            s = np.clip(s + step, 0.0, self.length)
        cx, cy, th = self.pose(s)
        l = -(px - cx) * np.sin(th) + (py - cy) * np.cos(th)
        theta_tilde = wrap_angle(np.broadcast_to(np.asarray(theta, dtype=float), shape).ravel()
                                 - th)
        c = self.curvature(s)
        return (s.reshape(shape), l.reshape(shape), theta_tilde.reshape(shape), c.reshape(shape))
