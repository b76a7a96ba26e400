"""Figures of ``friwalk-verify check --report``: δ(l̃), u_eq(l̃) and the closed-loop phase portrait.

Each ``plot_*`` takes the report (and sampled curves from
:func:`friwalk_verify.check.verify.check_curves`), draws on an optional ``ax`` and returns it.
PNG output is deterministic (``metadata={"Software": None}``).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["plot_delta", "plot_turn_demand", "plot_phase_portrait", "write_report"]


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=(6.0, 3.6)).subplots()


def plot_delta(report: Any, curves: Mapping[str, np.ndarray], ax: Any = None) -> Any:
    """δ(l̃) over the domain, with the bounds ±π of the hypothesis ``bounded``."""
    ax = _axes(ax)
    ax.plot(curves["l"], curves["delta"], color="C0", label=r"$\delta(\tilde l)$")
    for y in (np.pi, -np.pi):
        ax.axhline(y, color="0.6", lw=0.8, ls="--")
    ax.set_xlabel(r"$\tilde l = l/R$")
    ax.set_ylabel(r"$\delta$ (rad)")
    ax.set_title(f"approach function {report.expression}")
    ax.legend(loc="best")
    return ax


def plot_turn_demand(report: Any, curves: Mapping[str, np.ndarray], ax: Any = None) -> Any:
    """u_eq(l̃) with the feasible band ±1 and the certified infeasible intervals shaded."""
    ax = _axes(ax)
    ax.axhspan(-1.0, 1.0, color="C2", alpha=0.12, label="feasible band $|u| \\leq 1$")
    for i, (a, b) in enumerate(report.infeasible_intervals):
        ax.axvspan(a, b, color="C3", alpha=0.25, label="infeasible (certified)" if i == 0 else None)
    ax.plot(curves["l"], curves["u_eq"], color="C0", label=r"$u_{eq}(\tilde l)$")
    ax.axhline(report.turn_demand_bound, color="C1", lw=0.8, ls=":", label="certified bound")
    ax.axhline(-report.turn_demand_bound, color="C1", lw=0.8, ls=":")
    ax.set_xlabel(r"$\tilde l = l/R$")
    ax.set_ylabel(r"$u_{eq} = \omega R / v$")
    ax.legend(loc="best", fontsize="small")
    return ax


def plot_phase_portrait(
    report: Any,
    curves: Mapping[str, np.ndarray],
    trajectories: list[np.ndarray] | None = None,
    ax: Any = None,
) -> Any:
    """The manifold θ̃ = −δ(l̃), the Controlled branches σ_R = 0, σ_L = 0 and trajectories."""
    ax = _axes(ax)
    theta = np.linspace(-np.pi, np.pi, 721)
    right = theta > 0
    ax.plot(np.cos(theta[right]) - 1, theta[right], color="0.5", lw=0.8, label=r"$\sigma_R=0$")
    ax.plot(1 - np.cos(theta[~right]), theta[~right], color="0.3", lw=0.8, label=r"$\sigma_L=0$")
    ax.plot(
        curves["l"], -curves["delta"], color="C0", lw=2, label=r"$\tilde\theta=-\delta(\tilde l)$"
    )
    for ys in trajectories or []:
        ys = np.asarray(ys, dtype=float)
        wraps = np.flatnonzero(np.abs(np.diff(ys[:, 1])) > np.pi) + 1  # break at heading wraps
        ys = np.insert(ys, wraps, np.nan, axis=0)
        ax.plot(ys[:, 0], ys[:, 1], color="C3", lw=0.7, alpha=0.8)
    ax.set_xlim(*report.domain)
    ax.set_ylim(-np.pi, np.pi)
    ax.set_xlabel(r"$\tilde l$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    title = "closed loop" if trajectories else "closed loop (no simulator: manifold only)"
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize="small")
    return ax


def write_report(report: Any, out_dir: Path) -> dict[str, Path]:
    """Write ``check.md``, ``check.json`` and three PNG figures into ``out_dir``, as a unit.

    Everything is rendered in memory first and committed by
    :func:`friwalk_verify._atomic.write_directory` with ``check.json`` as the manifest (removed
    first, written last): an interrupted run never leaves new figures beside an old report.
    """
    import io

    from matplotlib.figure import Figure

    from friwalk_verify._atomic import write_directory
    from friwalk_verify.check.verify import check_curves, check_phase_trajectories

    out_dir = Path(out_dir)
    curves = check_curves(report)
    trajectories = check_phase_trajectories(report)
    files: dict[str, bytes] = {}
    for name, draw in (
        ("delta", lambda ax: plot_delta(report, curves, ax)),
        ("turn_demand", lambda ax: plot_turn_demand(report, curves, ax)),
        (
            "phase_portrait",
            lambda ax: plot_phase_portrait(report, curves, trajectories, ax),
        ),
    ):
        fig = Figure(figsize=(6.0, 3.8))
        draw(fig.subplots())
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=120, metadata={"Software": None})
        files[f"{name}.png"] = buffer.getvalue()
    figures = {name[: -len(".png")]: out_dir / name for name in files}
    md = report.to_markdown(figures={k: v.name for k, v in figures.items()})
    files["check.md"] = (md + "\n").encode("utf-8")
    files["check.json"] = (report.to_json() + "\n").encode("utf-8")
    write_directory(out_dir, files, manifest="check.json")
    return figures
