r"""Figure ``PhasePortTurning``: the Turning-state curves and the Straight-state line.

Each Turning curve is computed by the closed-form flow
:func:`~friwalk_verify.model.kinematics.arc_flow`
through ``(l_0, 0)``, a full turn long, so that its first integral holds:

.. math::

    \text{Turn Right: } \sigma_R = \tilde l + 1 - \cos\tilde\theta = \tilde l_0, \qquad
    \text{Turn Left: } \sigma_L = \tilde l - 1 + \cos\tilde\theta = \tilde l_0

(eq. ``Boundary``).  The Straight state is the approach line ``theta_tilde = -sign(l) delta``
(:func:`~friwalk_verify.conventions.approach_heading`) for a generic ``delta``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.conventions import TURN_DEMAND, Action, approach_heading, wrap_angle
from friwalk_verify.model.kinematics import arc_flow
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["TurningPortrait", "turning_portrait", "plot_turning_portrait", "plot_wrapped"]


@dataclass(frozen=True, kw_only=True, repr=False)
class TurningPortrait(Serialised, ArrayFields):
    """Data of Fig. ``PhasePortTurning``.

    Attributes
    ----------
    levels : tuple of float
        ``l_0`` of each curve (the paper's ``{-4, -2, 0, 2, 4}``).
    right, left : tuple of ndarray, each shape (K, 2)
        Turn Right / Turn Left curves through ``(l_0, 0)``, columns ``(l_tilde, theta_tilde)``
        with ``theta_tilde`` wrapped; ordered in time.
    delta : float
        The generic approach angle of the Straight line.
    straight : ndarray, shape (2, 2, 2)
        The two half-lines ``theta = -delta`` (``l > 0``) and ``theta = +delta`` (``l < 0``),
        each as two end points.
    """

    levels: tuple[float, ...]
    right: tuple[np.ndarray, ...]
    left: tuple[np.ndarray, ...]
    delta: float
    straight: np.ndarray

    #: The JSON (curves as lists).
    JSON_FIELDS = ("levels", "delta", "right", "left", "straight")


def turning_portrait(
    *, levels: tuple[float, ...] = (-4.0, -2.0, 0.0, 2.0, 4.0), delta: float = math.pi / 4,
    l_max: float = 5.0, points: int = 721,
) -> TurningPortrait:
    """Compute Fig. ``PhasePortTurning`` (curves from ``arc_flow``, one full turn each)."""
    tau = np.linspace(0.0, 2.0 * math.pi, points)
    curves = {}
    for action in (Action.TURN_RIGHT, Action.TURN_LEFT):
        u = TURN_DEMAND[action]
        start = -u * math.pi  # start at theta = +pi (right) or -pi (left): one sweep of theta
        l0 = [lv + u * (1.0 - math.cos(start)) for lv in levels]  # on the curve through (lv, 0)
        out = []
        for l_start in l0:
            l, th = arc_flow(l_start, start, u, tau)
            out.append(np.column_stack([l, wrap_angle(th)]))
        curves[action] = tuple(out)
    down = float(approach_heading(delta))
    straight = np.array([[[0.0, down], [l_max, down]], [[-l_max, -down], [0.0, -down]]])
    return TurningPortrait(levels=tuple(float(v) for v in levels),
                           right=curves[Action.TURN_RIGHT], left=curves[Action.TURN_LEFT],
                           delta=float(delta), straight=straight)


def plot_wrapped(ax: Any, curve: np.ndarray, **kw: Any) -> list[Any]:
    """Plot a (l, theta) curve, breaking it where theta wraps."""
    jumps = np.nonzero(np.abs(np.diff(curve[:, 1])) > math.pi)[0] + 1
    lines = []
    for piece in np.split(curve, jumps):
        lines += ax.plot(piece[:, 0], piece[:, 1], **kw)
        kw.pop("label", None)
    return lines


def plot_turning_portrait(result: TurningPortrait, ax: Any = None) -> Any:
    """Draw Fig. ``PhasePortTurning``; returns the axes."""
    from friwalk_verify._plot import new_axes

    ax = new_axes(ax)
    for i, curve in enumerate(result.right):
        plot_wrapped(ax, curve, color="tab:blue", label="Turn Right" if i == 0 else None)
    for i, curve in enumerate(result.left):
        plot_wrapped(ax, curve, color="tab:orange", label="Turn Left" if i == 0 else None)
    for k, seg in enumerate(result.straight):
        ax.plot(seg[:, 0], seg[:, 1], "k--",
                label=rf"Straight, $\delta={result.delta:.2f}$" if k == 0 else None)
    ax.set_xlim(-6.0, 6.0)
    ax.set_ylim(-math.pi, math.pi)
    ax.set_xlabel(r"$\tilde l$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    levels = ", ".join(f"{v:g}" for v in result.levels)
    ax.set_title(r"Turning state, $\tilde l_0 \in \{" + levels + r"\}$")
    ax.legend(loc="upper right", fontsize=7)
    return ax
