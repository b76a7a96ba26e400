"""Plots of a simulated run: the walker in the plane, the phase portrait, ``l(t)`` and ``theta(t)``.

Each ``plot_*`` takes a :class:`~friwalk_verify.hybrid.simulation.Trajectory`, draws on an optional
``ax`` and returns it; :func:`write_simulation_figures` writes deterministic PNGs
(``metadata={"Software": None}``).  Straight path along the ``x`` axis, normalised units.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["plot_plane", "plot_phase_portrait", "plot_errors", "plot_path_trajectory",
           "write_simulation_figures"]


def _axes(ax: Any, size: tuple[float, float] = (6.0, 3.6)) -> Any:
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=size).subplots()


def plot_plane(traj: Any, ax: Any = None) -> Any:
    """The walker's path in the plane (``x`` along the path, ``y = l``), normalised units."""
    ax = _axes(ax)
    xy = traj.positions()
    ax.axhline(0.0, color="0.3", lw=1.0, label="path")
    ax.plot(xy[:, 0], xy[:, 1], color="C0", lw=1.4, label="walker")
    ax.plot(xy[:1, 0], xy[:1, 1], "o", color="C0")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(r"$x/R$")
    ax.set_ylabel(r"$\tilde l = l/R$")
    ax.set_title(f"trajectory ({traj.semantics}); converged: {traj.converged}")
    ax.legend(loc="best")
    return ax


def plot_phase_portrait(traj: Any, ax: Any = None, *, approach_angle: float | None = None,
                        delta: Any = None) -> Any:
    """``(l, theta)`` with the boundary functions (eq. ``Boundary``) or the manifold ``-delta``."""
    from friwalk_verify.model.boundary_functions import (
        sigma_left,
        sigma_negative,
        sigma_positive,
        sigma_right,
    )

    ax = _axes(ax)
    lo = min(-3.0, float(np.min(traj.ys[:, 0])) - 0.5)
    hi = max(3.0, float(np.max(traj.ys[:, 0])) + 0.5)
    L, T = np.meshgrid(np.linspace(lo, hi, 400), np.linspace(-math.pi, math.pi, 300))
    curves = [(sigma_right(L, T), "C3", r"$\sigma_R=0$"), (sigma_left(L, T), "C2",
                                                              r"$\sigma_L=0$")]
    if approach_angle is not None:
        curves += [(sigma_negative(L, T, approach_angle), "C4", r"$\sigma_N=0$"),
                   (sigma_positive(L, T, approach_angle), "C1", r"$\sigma_P=0$")]
        for sgn in (1, -1):
            ax.axhline(sgn * approach_angle, color="0.5", ls="--", lw=0.8)
    for values, color, label in curves:
        ax.contour(L, T, values, levels=[0.0], colors=[color], linewidths=0.9)
        ax.plot([], [], color=color, lw=0.9, label=label)
    if delta is not None:
        ls = np.linspace(lo, hi, 400)
        ax.plot(ls, -delta.value(ls), color="k", ls="--", lw=0.9, label=r"$-\delta(\tilde l)$")
    y = traj.ys.copy()
    jumps = np.flatnonzero(np.abs(np.diff(y[:, 1])) > math.pi) + 1
    for part in np.split(y, jumps):
        ax.plot(part[:, 0], part[:, 1], color="C0", lw=1.4)
    ax.plot(y[:1, 0], y[:1, 1], "o", color="C0", label="start")
    ax.set_xlim(lo, hi)
    ax.set_ylim(-math.pi, math.pi)
    ax.set_xlabel(r"$\tilde l$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=7)
    return ax


def plot_errors(traj: Any, axes: Any = None) -> Any:
    """``l(t)`` and ``theta(t)`` against normalised time (two stacked axes)."""
    if axes is None:
        from matplotlib.figure import Figure

        axes = Figure(figsize=(6.0, 4.4)).subplots(2, 1, sharex=True)
    a, b = axes
    a.plot(traj.ts, traj.ys[:, 0], color="C0")
    a.set_ylabel(r"$\tilde l$")
    b.plot(traj.ts, traj.ys[:, 1], color="C1")
    b.set_ylabel(r"$\tilde\theta$ (rad)")
    b.set_xlabel(r"$\tau = v t / R$")
    for ax in axes:
        ax.axhline(0.0, color="0.6", lw=0.8)
        for t in traj.switch_times[:50]:
            ax.axvline(t, color="0.85", lw=0.6)
    return axes


def plot_path_trajectory(run: Any, path: Any, ax: Any = None) -> Any:
    """A :class:`~friwalk_verify.hybrid.curved.PathTrajectory` on its :class:`Path` (m)."""
    ax = _axes(ax, (6.0, 4.6))
    x, y, _ = path.pose(np.linspace(0.0, path.length, 1500))
    ax.plot(x, y, color="0.3", lw=1.0, label="path")
    ax.plot(run.poses[:, 0], run.poses[:, 1], color="C0", lw=1.2, label="walker")
    ax.plot(run.poses[:1, 0], run.poses[:1, 1], "o", color="C0")
    if run.stopped:
        ax.plot(run.poses[-1:, 0], run.poses[-1:, 1], "s", color="C3", label="Stop")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="best")
    return ax


def write_simulation_figures(traj: Any, out_dir: str | Path, *, approach_angle: float | None = None,
                             delta: Any = None, prefix: str = "simulate") -> list[Path]:
    """Write ``<prefix>-plane.png``, ``-phase.png`` and ``-errors.png``; return their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for name, draw in (("plane", lambda: plot_plane(traj)),
                       ("phase", lambda: plot_phase_portrait(traj, approach_angle=approach_angle,
                                                             delta=delta)),
                       ("errors", lambda: plot_errors(traj))):
        handle = draw()
        fig = (handle[0] if isinstance(handle, np.ndarray) else handle).figure
        fig.tight_layout()
        path = out / f"{prefix}-{name}.png"
        fig.savefig(path, dpi=110, metadata={"Software": None})
        files.append(path)
    return files
