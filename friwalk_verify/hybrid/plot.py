"""Plots of a simulated run: the walker in the plane, the phase portrait, ``l(t)`` and ``theta(t)``.

Each ``plot_*`` takes a :class:`~friwalk_verify.hybrid.simulation.Trajectory`, draws on an optional
``ax`` and returns it; :func:`write_simulation_figures` writes deterministic PNGs
(:func:`friwalk_verify._atomic.write_figure`).  Straight path along the ``x`` axis, normalised
units.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from friwalk_verify._atomic import write_figure
from friwalk_verify._plot import figure_axes

__all__ = ["plot_plane", "plot_run_phase_portrait", "plot_run_errors", "plot_path_trajectory",
           "write_simulation_figures"]


def _unwrapped_breaks(ts: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(ts, values)`` with NaN inserted where a wrapped angle jumps by more than π, so that
    the line is broken at the wrap instead of drawn as a vertical jump."""
    jumps = np.flatnonzero(np.abs(np.diff(values)) > math.pi) + 1
    return (np.insert(np.asarray(ts, dtype=float), jumps, np.nan),
            np.insert(np.asarray(values, dtype=float), jumps, np.nan))


def plot_plane(traj: Any, ax: Any = None) -> Any:
    """The walker's path in the plane (``x`` along the path, ``y = l``), normalised units."""
    ax = figure_axes(ax)
    xy = traj.positions()
    ax.axhline(0.0, color="0.3", lw=1.0, label="path")
    ax.plot(xy[:, 0], xy[:, 1], color="C0", lw=1.4, label="walker")
    ax.plot(xy[:1, 0], xy[:1, 1], "o", color="C0")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(r"$x/R$")
    ax.set_ylabel(r"$\tilde l = l/R$")
    start = f"({traj.initial[0]:.4g}, {traj.initial[1]:.4g})"
    outcome = (f"converged, length {traj.length:.4g}" if traj.converged else
               f"did not converge by $\\tau$ = {float(traj.ts[-1]):.4g}")
    ax.set_title(f"walker path from $(\\tilde l, \\tilde\\theta)$ = {start}, "
                 f"{traj.semantics} semantics:\n{outcome} (sampled evidence)", fontsize="medium")
    ax.legend(loc="best")
    return ax


def plot_run_phase_portrait(traj: Any, ax: Any = None, *, approach_angle: float | None = None,
                            delta: Any = None) -> Any:
    """``(l, theta)`` with the boundary functions (eq. ``Boundary``) or the manifold ``-delta``."""
    from friwalk_verify.model.boundary_functions import (
        sigma_left,
        sigma_negative,
        sigma_positive,
        sigma_right,
    )

    ax = figure_axes(ax)
    l_min, l_max = float(np.min(traj.ys[:, 0])), float(np.max(traj.ys[:, 0]))
    if traj.semantics == "sampled":  # zoom on the manoeuvre: the band is tiny next to +-3
        pad = max(0.15 * (l_max - l_min), 0.1)
        lo, hi = l_min - pad, l_max + pad
    else:
        lo, hi = min(-3.0, l_min - 0.5), max(3.0, l_max + 0.5)
    L, T = np.meshgrid(np.linspace(lo, hi, 400), np.linspace(-math.pi, math.pi, 300))
    curves = [(sigma_right(L, T), "C3", r"$\sigma_R=0$"), (sigma_left(L, T), "C2",
                                                              r"$\sigma_L=0$")]
    if approach_angle is not None:
        curves += [(sigma_negative(L, T, approach_angle), "C4", r"$\sigma_N=0$"),
                   (sigma_positive(L, T, approach_angle), "C1", r"$\sigma_P=0$")]
        for sgn in (1, -1):
            ax.axhline(sgn * approach_angle, color="0.5", ls="--", lw=0.8,
                       label=r"$\tilde\theta=\pm\delta$" if sgn > 0 else None)
    for values, color, label in curves:
        ax.contour(L, T, values, levels=[0.0], colors=[color], linewidths=0.9)
        ax.plot([], [], color=color, lw=0.9, label=label)
    if delta is not None:
        ls = np.linspace(lo, hi, 400)
        ax.plot(ls, -delta.value(ls), color="k", ls="--", lw=0.9, label=r"$-\delta(\tilde l)$")
    y = traj.ys.copy()
    jumps = np.flatnonzero(np.abs(np.diff(y[:, 1])) > math.pi) + 1
    for k, part in enumerate(np.split(y, jumps)):
        ax.plot(part[:, 0], part[:, 1], color="C0", lw=1.4,
                label=f"trajectory ({traj.semantics})" if k == 0 else None)
    ax.plot(y[:1, 0], y[:1, 1], "o", color="C0", label="start")
    i = max(1, len(y) // 5)
    if len(y) > 2 and abs(y[i + 1, 1] - y[i - 1, 1]) < math.pi:  # direction of travel
        ax.annotate("", xy=(y[i + 1, 0], y[i + 1, 1]), xytext=(y[i - 1, 0], y[i - 1, 1]),
                    arrowprops={"arrowstyle": "-|>", "color": "C0", "mutation_scale": 10})
    if traj.semantics == "sampled":
        t_lo, t_hi = float(np.min(y[:, 1])), float(np.max(y[:, 1]))
        pad = max(0.15 * (t_hi - t_lo), 0.05)
        ax.set_ylim(max(-math.pi, t_lo - pad), min(math.pi, t_hi + pad))
    else:
        ax.set_ylim(-math.pi, math.pi)
    ax.set_xlim(lo, hi)
    ax.axhline(math.pi, color="0.7", lw=0.6)
    ax.axhline(-math.pi, color="0.7", lw=0.6)
    ax.set_xlabel(r"$\tilde l = l/R$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    start = f"({traj.initial[0]:.3g}, {traj.initial[1]:.3g})"
    ax.set_title(f"phase portrait from {start}, {traj.semantics} semantics", fontsize="medium")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=7)
    return ax


def plot_run_errors(traj: Any, axes: Any = None) -> Any:
    """``l(t)`` and ``theta(t)`` against normalised time (two stacked axes)."""
    if axes is None:
        from matplotlib.figure import Figure

        axes = Figure(figsize=(6.0, 4.4)).subplots(2, 1, sharex=True)
    a, b = axes
    a.plot(traj.ts, traj.ys[:, 0], color="C0", label=r"$\tilde l$")
    a.set_ylabel(r"$\tilde l = l/R$")
    b.plot(*_unwrapped_breaks(traj.ts, traj.ys[:, 1]), color="C1",
           label=r"$\tilde\theta$, wrapped to $[-\pi, \pi)$")
    b.set_ylabel(r"$\tilde\theta$ (rad)")
    b.set_xlabel(r"$\tau = v t / R$")
    for ax in axes:
        ax.axhline(0.0, color="0.6", lw=0.8)
        for k, t in enumerate(traj.switch_times[:50]):
            ax.axvline(t, color="0.85", lw=0.6, label="switch instants" if k == 0 else None)
        ax.legend(loc="upper right", fontsize=7)
    a.set_title(f"distance and heading errors ({traj.semantics} semantics)", fontsize="medium")
    return axes


def plot_path_trajectory(run: Any, path: Any, ax: Any = None) -> Any:
    """A :class:`~friwalk_verify.hybrid.curved.PathTrajectory` on its :class:`Path` (m)."""
    ax = figure_axes(ax, size=(6.0, 4.6))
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
                       ("phase", lambda: plot_run_phase_portrait(
                           traj, approach_angle=approach_angle, delta=delta)),
                       ("errors", lambda: plot_run_errors(traj))):
        handle = draw()
        fig = (handle[0] if isinstance(handle, np.ndarray) else handle).figure
        fig.tight_layout()
        path = out / f"{prefix}-{name}.png"
        write_figure(fig, path, dpi=110)
        files.append(path)
    return files
