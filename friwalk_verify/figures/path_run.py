r"""Figures ``PathVehicle`` and ``Errors``: the controlled walker on a generic path.

One run of :func:`friwalk_verify.hybrid.simulation.simulate_path` (the Cartesian unicycle on the
canned :func:`~friwalk_verify.model.paths.generic_path`, sampled data at 50 Hz,
``delta = pi/2 tanh(l)``) from the paper's start pose ``(x, y, theta) = (1, 5, 0)`` (Sec.
"Simulations Results").  The generic path is the toolkit's assumption: the paper does not give
it.

* ``PathVehicle``: the path, the walker's trajectory and its final pose, circled (dashed);
* ``Errors``: ``l(t)`` (m) and ``theta_tilde(t)`` (rad) until the walker stops at the path's
  end.  The fast oscillations are the switching between Turning and Go Straight (paper).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["PathRun", "path_run", "plot_path_vehicle", "plot_path_errors"]


@dataclass(frozen=True, kw_only=True, repr=False)
class PathRun(Serialised, ArrayFields):
    """Data of Figs. ``PathVehicle`` and ``Errors``.

    Attributes
    ----------
    delta : str
        The approach function.
    start : (x, y, theta)
        Start pose (m, rad).
    path_xy : ndarray, shape (K, 2)
        Points of the path (m).
    t : ndarray, shape (T,)
        Times (s) until the walker stops (or the run ends).
    poses : ndarray, shape (T, 3)
        ``(x, y, theta)``.
    l, theta_tilde : ndarray, shape (T,)
        Distance to the path (m, positive on the left) and heading error (rad).
    trajectory : PathTrajectory
        The simulator's result (band, switches, stop).
    """

    JSON_FIELDS = ("delta", "start", "final_pose", "trajectory")

    delta: str
    start: tuple[float, float, float]
    path_xy: np.ndarray
    t: np.ndarray
    poses: np.ndarray
    l: np.ndarray
    theta_tilde: np.ndarray
    trajectory: Any

    @property
    def final_pose(self) -> tuple[float, float, float]:
        """The pose where the walker ends (circled in ``PathVehicle``)."""
        x, y, th = (float(v) for v in self.poses[-1])
        return x, y, th

    def summary(self) -> str:
        """One paragraph for notebooks."""
        from friwalk_verify._format import human

        tr = self.trajectory
        return (f"delta = {self.delta}; from {self.start}; converged: {tr.converged}; "
                f"final band (l, theta) = ({tr.band[0]:.4f}, {tr.band[1]:.4f}) (normalised); "
                f"{tr.switches} switches; stopped at t = {human(tr.stop_time)} s; "
                f"final pose = {tuple(round(v, 3) for v in self.final_pose)}")


def path_run(
    *, delta: str = "pi/2*tanh(l)", pose: tuple[float, float, float] | None = None,
    max_time: float | None = None, sample_rate: float = 50.0,
) -> PathRun:
    """Simulate the walker on the generic path (see the module docstring)."""
    from friwalk_verify.hybrid.simulation import simulate_path
    from friwalk_verify.model.approach_function import check_approach_function
    from friwalk_verify.model.canned import PAPER_START_POSE
    from friwalk_verify.model.paths import generic_path

    fn = check_approach_function(delta)
    start = PAPER_START_POSE if pose is None else pose
    path = generic_path()
    tr = simulate_path(delta=fn, path=path, pose=start, sample_rate=sample_rate,
                       max_time=max_time)
    moving = ~np.isnan(tr.demands)
    end = int(np.count_nonzero(moving)) + 1  # samples up to (and including) the Stop pose
    s = np.linspace(0.0, path.length, 2001)
    px, py, _ = path.pose(s)
    x0, y0, th0 = (float(v) for v in start)
    return PathRun(delta=fn.text, start=(x0, y0, th0), path_xy=np.column_stack([px, py]),
                   t=tr.t[:end], poses=tr.poses[:end], l=tr.frenet[:end, 1],
                   theta_tilde=tr.frenet[:end, 2], trajectory=tr)


def plot_path_vehicle(result: PathRun, ax: Any = None) -> Any:
    """Draw Fig. ``PathVehicle``; returns the axes."""
    from matplotlib.patches import Circle

    from friwalk_verify._plot import new_axes

    ax = new_axes(ax, size=(5.0, 4.0))
    ax.plot(*result.path_xy.T, color="tab:green", lw=2.0, label="path")
    ax.plot(result.poses[:, 0], result.poses[:, 1], "k-", lw=0.9, label="walker")
    ax.plot(*result.start[:2], "ko", ms=3)
    x, y, _ = result.final_pose
    ax.add_patch(Circle((x, y), 1.2, fill=False, ls="--", color="tab:red", lw=1.2))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    from friwalk_verify._plot import math_label
    from friwalk_verify.model.expression import parse_expression

    delta_tex = (math_label(parse_expression(result.delta)) or f"${result.delta}$")[1:-1]

    ax.set_title(rf"Controlled trajectory from $(1, 5, 0)$, $\delta = {delta_tex}$",
                 fontsize=8)
    ax.legend(loc="lower right", fontsize=7)
    return ax


def plot_path_errors(result: PathRun, ax: Any = None) -> tuple[Any, Any]:
    """Draw Fig. ``Errors``: (a) ``l(t)``, (b) ``theta_tilde(t)``; returns both axes."""
    from friwalk_verify._plot import new_axes

    ax_l, ax_t = new_axes(ax, ncols=2)
    ax_l.plot(result.t, result.l, "k-", lw=0.8)
    ax_l.axhline(0.0, color="0.6", lw=0.6)
    ax_l.set_xlabel("t (s)")
    ax_l.set_ylabel("l (m)")
    ax_l.set_title("(a) distance to the path")
    ax_t.plot(result.t, result.theta_tilde, "k-", lw=0.8)
    ax_t.axhline(0.0, color="0.6", lw=0.6)
    ax_t.set_xlabel("t (s)")
    ax_t.set_ylabel(r"$\tilde\theta$ (rad)")
    ax_t.set_title(r"(b) heading error")
    return ax_l, ax_t
