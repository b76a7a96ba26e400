r"""Figure ``rf``: the vehicle-to-path configuration and the frames (paper, Fig. ``rf``).

The path is a circle arc of radius ``radius`` turning left (curvature ``c = 1/radius > 0``),
starting at ``O_w`` along ``X_w``.  The walker's Frenet coordinates are computed from its
Cartesian pose by projecting onto the circle (closed form), not restated:

.. math::

    s = \rho\,\operatorname{atan2}(q_x - C_x, C_y - q_y),\qquad
    l = \rho - \lvert q - C\rvert,\qquad \tilde\theta = \operatorname{wrap}(\theta - \theta_d),

with centre ``C = (0, rho)``, so ``l > 0`` on the left of the direction of travel
(:mod:`friwalk_verify.conventions`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.conventions import wrap_angle
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["FramesFigure", "frames_figure", "project_on_circle", "plot_frames"]


def project_on_circle(x: float, y: float, theta: float, radius: float) -> tuple[float, ...]:
    """``(s, l, theta_d, theta_tilde)`` of a pose w.r.t. the left-turning circle path."""
    cx, cy = 0.0, radius
    s = radius * math.atan2(x - cx, cy - y)
    l = radius - math.hypot(x - cx, y - cy)
    theta_d = s / radius
    return s, l, theta_d, float(wrap_angle(theta - theta_d))


@dataclass(frozen=True, kw_only=True, repr=False)
class FramesFigure(Serialised, ArrayFields):
    """Data of Fig. ``rf``.

    Attributes
    ----------
    path : ndarray, shape (K, 2)
        Points of the path (m).
    radius : float
        Path radius (m); curvature ``1/radius``.
    pose : (x, y, theta)
        The walker (m, rad).
    foot : (x, y)
        The Frenet origin (projection of the walker on the path).
    s, l, theta_d, theta_tilde : float
        Frenet coordinates of the walker.
    """

    JSON_FIELDS = ("radius", "pose", "foot", "s", "l", "theta_d", "theta_tilde")

    path: np.ndarray
    radius: float
    pose: tuple[float, float, float]
    foot: tuple[float, float]
    s: float
    l: float
    theta_d: float
    theta_tilde: float


def frames_figure(
    *, radius: float = 6.0, pose: tuple[float, float, float] = (2.9, 2.8, 0.15)
) -> FramesFigure:
    """Compute Fig. ``rf``: project ``pose`` on the circle path of ``radius`` (m)."""
    s, l, theta_d, theta_tilde = project_on_circle(*pose, radius)
    phi = np.linspace(0.0, 1.15, 200)
    path = np.column_stack([radius * np.sin(phi), radius * (1.0 - np.cos(phi))])
    foot = (radius * math.sin(theta_d), radius * (1.0 - math.cos(theta_d)))
    x, y, theta = (float(v) for v in pose)
    return FramesFigure(path=path, radius=radius, pose=(x, y, theta), foot=foot,
                        s=s, l=l, theta_d=theta_d, theta_tilde=theta_tilde)


def _arrow(ax: Any, start: tuple[float, float], vec: tuple[float, float], label: str,
           color: str) -> None:
    ax.annotate("", xy=(start[0] + vec[0], start[1] + vec[1]), xytext=start,
                arrowprops={"arrowstyle": "->", "color": color, "lw": 1.2})
    ax.text(start[0] + 1.12 * vec[0], start[1] + 1.12 * vec[1], label, color=color,
            ha="center", va="center")


def plot_frames(result: FramesFigure, ax: Any = None) -> Any:
    """Draw Fig. ``rf``; returns the axes."""
    from matplotlib.patches import Arc, Polygon

    from friwalk_verify._plot import new_axes

    ax = new_axes(ax, size=(5.0, 4.0))
    ax.plot(*result.path.T, "k-", lw=1.6, label="path")
    _arrow(ax, (0.0, 0.0), (1.0, 0.0), "$X_w$", "k")
    _arrow(ax, (0.0, 0.0), (0.0, 1.0), "$Y_w$", "k")
    ax.text(-0.15, -0.2, r"$\langle W\rangle$", ha="right")
    fx, fy = result.foot
    td = result.theta_d
    t_vec = (math.cos(td), math.sin(td))
    n_vec = (-math.sin(td), math.cos(td))
    _arrow(ax, (fx, fy), (0.7 * t_vec[0], 0.7 * t_vec[1]), "$X$", "tab:blue")
    _arrow(ax, (fx, fy), (0.7 * n_vec[0], 0.7 * n_vec[1]), "$Y$", "tab:blue")
    x, y, th = result.pose
    ax.plot([fx, x], [fy, y], ":", color="tab:red")
    ax.text(fx + 0.6 * (x - fx) + 0.15, fy + 0.6 * (y - fy) + 0.05, "$l$", color="tab:red")
    # the walker: a rectangle behind the handles, rear axle through (x, y)
    c, s_ = math.cos(th), math.sin(th)
    body = [(x + c * a - s_ * b, y + s_ * a + c * b) for a, b in
            ((-0.1, -0.35), (0.6, -0.35), (0.6, 0.35), (-0.1, 0.35))]
    ax.add_patch(Polygon(body, closed=True, fill=False, color="tab:green"))
    ax.plot([x], [y], "o", color="tab:green", ms=3)
    _arrow(ax, (x, y), (1.1 * c, 1.1 * s_), "", "tab:green")
    ax.plot([x, x + 1.0], [y, y], "--", color="0.5", lw=0.8)
    ax.add_patch(Arc((x, y), 1.2, 1.2, theta1=0.0, theta2=math.degrees(th), color="tab:green"))
    ax.text(x + 0.75, y + 0.1, r"$\theta$", color="tab:green")
    ax.plot([fx, fx + 1.0], [fy, fy], "--", color="0.5", lw=0.8)
    ax.add_patch(Arc((fx, fy), 1.4, 1.4, theta1=0.0, theta2=math.degrees(td), color="tab:blue"))
    ax.text(fx + 0.85, fy + 0.1, r"$\theta_d$", color="tab:blue")
    ax.text(x - 0.4, y + 0.8, rf"$\tilde\theta = \theta - \theta_d = {result.theta_tilde:.2f}$",
            color="tab:green")
    ax.set_aspect("equal")
    ax.set_xlim(-0.6, 6.0)
    ax.set_ylim(-0.6, 4.4)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Vehicle-to-path configuration and frames")
    return ax
