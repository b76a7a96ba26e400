"""Figures of ``friwalk-verify check --report``: δ(l̃), u_eq(l̃) and the closed-loop phase portrait.

Each ``plot_*`` takes the report (and sampled curves from
:func:`friwalk_verify.check.verify.check_curves`), draws on an optional ``ax`` and returns it.
Titles name the δ and the outcome in words; PNG, PDF or SVG output is deterministic
(:func:`friwalk_verify._atomic.figure_bytes`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from friwalk_verify._atomic import figure_bytes
from friwalk_verify._plot import figure_axes

if TYPE_CHECKING:
    from friwalk_verify.certify.closed_loop.result import ClosedLoopCertificate

__all__ = ["plot_delta", "plot_turn_demand", "plot_report_phase_portrait", "write_report"]


def delta_title(report: Any) -> str:
    """``δ(l̃) = …`` as mathtext (sympy's LaTeX), or the plain expression if mathtext cannot."""
    from friwalk_verify._plot import math_label
    from friwalk_verify.model.expression import parse_expression

    label = math_label(parse_expression(report.expression))
    if label is None:
        return f"delta(l) = {report.expression}"
    return r"$\delta(\tilde{l}) = " + label[1:]


#: The closed-loop certificate's status in words, for the titles.
_CLOSED_LOOP_WORDS = {"proved": "convergence proved", "refuted": "convergence refuted",
                      "inconclusive": "convergence undecided"}


def verdict_words(report: Any) -> str:
    """``"verified: convergence proved"`` and the like: the outcome in words, for a title."""
    closed = getattr(report, "closed_loop", None)
    status = "inconclusive" if closed is None else closed.status.value
    return f"{report.verdict}: {_CLOSED_LOOP_WORDS.get(status, 'convergence undecided')}"


def feasibility_words(report: Any) -> str:
    """``"feasible: max |u_eq| <= 0.836 (certified)"`` or the infeasible stretches, in mathtext."""
    bound = report.turn_demand_bound
    shown = "" if bound is None or not np.isfinite(bound) else f"{bound:.3f}"
    if report.feasible:
        return rf"feasible: $\max|u_{{eq}}| \leq {shown}$ (certified)"
    n = len(report.infeasible_intervals)
    if n:
        return f"infeasible on {n} interval{'s' * (n != 1)} of " + r"$\tilde l$ (certified)"
    return "feasibility not decided"


def plot_delta(report: Any, curves: Mapping[str, np.ndarray], ax: Any = None) -> Any:
    """δ(l̃) over the domain, with the bounds ±π of the hypothesis ``bounded``."""
    ax = figure_axes(ax)
    ax.plot(curves["l"], curves["delta"], color="C0", label=r"$\delta(\tilde l)$")
    for y in (np.pi, -np.pi):
        ax.axhline(y, color="0.6", lw=0.8, ls="--",
                   label=r"$\pm\pi$: bound of $|\delta|$ (hypothesis bounded)" if y > 0 else None)
    lo, hi = report.domain
    ax.text(hi, np.pi, r"$+\pi$", ha="right", va="bottom", fontsize="small", color="0.4")
    ax.text(hi, -np.pi, r"$-\pi$", ha="right", va="top", fontsize="small", color="0.4")
    ax.set_ylim(-1.15 * np.pi, 1.15 * np.pi)
    ax.set_xlabel(r"$\tilde l = l/R$")
    ax.set_ylabel(r"$\delta$ (rad)")
    ax.set_title(f"{delta_title(report)}\nverdict {verdict_words(report)}", fontsize="medium")
    ax.legend(loc="upper left", fontsize="small")
    return ax


def plot_turn_demand(report: Any, curves: Mapping[str, np.ndarray], ax: Any = None) -> Any:
    """u_eq(l̃) with the feasible band ±1 and the certified infeasible intervals shaded."""
    ax = figure_axes(ax)
    ax.axhspan(-1.0, 1.0, color="C2", alpha=0.12, label="feasible band $|u| \\leq 1$")
    for i, (a, b) in enumerate(report.infeasible_intervals):
        ax.axvspan(a, b, color="C3", alpha=0.25, label="infeasible (certified)" if i == 0 else None)
    ax.plot(curves["l"], curves["u_eq"], color="C0", label=r"$u_{eq}(\tilde l)$")
    ax.axhline(report.turn_demand_bound, color="C1", lw=0.8, ls=":", label="certified bound")
    ax.axhline(-report.turn_demand_bound, color="C1", lw=0.8, ls=":")
    ax.set_xlabel(r"$\tilde l = l/R$")
    ax.set_ylabel(r"$u_{eq} = \omega R / v$")
    title = f"turn demand of {delta_title(report)}\n{feasibility_words(report)}"
    if report.curvature:
        title += ("; worst case over the sign of the curvature, "
                  f"$|c| \\leq {report.curvature:g}$ 1/m")
    ax.set_title(title, fontsize="medium")
    ax.legend(loc="best", fontsize="small")
    return ax


def plot_report_phase_portrait(
    report: Any,
    curves: Mapping[str, np.ndarray],
    trajectories: list[np.ndarray] | None = None,
    ax: Any = None,
) -> Any:
    """The manifold θ̃ = −δ(l̃), the Controlled branches σ_R = 0, σ_L = 0 and trajectories.

    When the closed-loop certificate (``report.closed_loop``) leaves start boxes undecided,
    they are shaded, with a legend entry (:func:`_undecided_boxes`).
    """
    ax = figure_axes(ax)
    theta = np.linspace(-np.pi, np.pi, 721)
    right = theta > 0
    ax.plot(np.cos(theta[right]) - 1, theta[right], color="0.5", lw=0.8, label=r"$\sigma_R=0$")
    ax.plot(1 - np.cos(theta[~right]), theta[~right], color="0.3", lw=0.8, label=r"$\sigma_L=0$")
    ax.plot(
        curves["l"], -curves["delta"], color="C0", lw=2, label=r"$\tilde\theta=-\delta(\tilde l)$"
    )
    _undecided_boxes(ax, getattr(report, "closed_loop", None))
    for k, ys in enumerate(trajectories or []):
        ys = np.asarray(ys, dtype=float)
        wraps = np.flatnonzero(np.abs(np.diff(ys[:, 1])) > np.pi) + 1  # break at heading wraps
        drawn = np.insert(ys, wraps, np.nan, axis=0)
        ax.plot(drawn[:, 0], drawn[:, 1], color="C3", lw=0.7, alpha=0.8,
                label="simulated trajectories (sampled evidence)" if k == 0 else None)
        ax.plot(ys[0, 0], ys[0, 1], "o", color="C3", ms=3.5,
                label="start points" if k == 0 else None)
        _arrow(ax, ys)
    ax.set_xlim(*phase_limits(report, trajectories))
    ax.set_ylim(-np.pi, np.pi)
    ax.set_xlabel(r"$\tilde l = l/R$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    n = len(trajectories or [])
    title = (f"closed loop of {delta_title(report)}: {verdict_words(report)}\n"
             + (f"{n} simulated runs (sampled evidence), arrows give the direction of travel"
                if trajectories else "(no simulator: manifold and branches only)"))
    ax.set_title(title, fontsize="small")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="x-small")
    return ax


def phase_limits(report: Any, trajectories: list[np.ndarray] | None) -> tuple[float, float]:
    """The l̃ range of the phase portrait: the trajectories' (starts included) and the undecided
    boxes', with a margin of a tenth, at least [-1, 1], within the domain (else the domain)."""
    lo, hi = (float(x) for x in report.domain)
    points = [np.asarray(ys, dtype=float)[:, 0] for ys in trajectories or [] if len(ys)]
    closed = getattr(report, "closed_loop", None)
    boxes = () if closed is None else closed.undecided_boxes
    points += [np.asarray([b[0], b[1]], dtype=float) for b in boxes]  # shaded: in view too
    finite = (np.concatenate(points)[np.isfinite(np.concatenate(points))] if points
              else np.empty(0))
    if finite.size == 0:
        return lo, hi
    a, b = min(float(finite.min()), -1.0), max(float(finite.max()), 1.0)
    pad = 0.1 * (b - a)
    return max(lo, a - pad), min(hi, b + pad)


def _undecided_boxes(ax: Any, closed_loop: ClosedLoopCertificate | None) -> list[Any]:
    """Shade the start boxes the closed-loop certificate left undecided; return the patches.

    ``closed_loop.undecided_boxes`` lists ``(l_lo, l_hi, theta_lo, theta_hi)`` (at most 200;
    ``boxes_undecided`` counts them all, and the legend says when the list is cut).
    """
    from matplotlib.patches import Rectangle

    boxes = () if closed_loop is None else closed_loop.undecided_boxes
    total = int((closed_loop.boxes_undecided if closed_loop is not None else 0) or len(boxes))
    label = "undecided start boxes\n(closed-loop certificate"
    label += f"; {len(boxes)} of {total} drawn)" if total > len(boxes) else ")"
    patches = []
    for i, (l0, l1, t0, t1) in enumerate(boxes):
        patches.append(ax.add_patch(Rectangle(
            (l0, t0), l1 - l0, t1 - t0, facecolor="C1", edgecolor="C1", alpha=0.35, lw=0.6,
            zorder=1.5, label=label if i == 0 else None)))
    return patches


def _arrow(ax: Any, ys: np.ndarray) -> None:
    """An arrow head a quarter of the way along a trajectory, pointing the way it travels."""
    if len(ys) < 3:
        return
    i = max(1, len(ys) // 4)
    a, b = ys[i - 1], ys[min(i + 1, len(ys) - 1)]
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))) or abs(b[1] - a[1]) > np.pi:
        return
    ax.annotate("", xy=(b[0], b[1]), xytext=(a[0], a[1]),
                arrowprops={"arrowstyle": "-|>", "color": "C3", "lw": 0.8,
                            "mutation_scale": 9})


def write_report(report: Any, out_dir: Path, *, format: str = "png") -> dict[str, Path]:
    """Write ``check.md``, ``check.json`` and three figures (``format``: png, pdf or svg) into
    ``out_dir``, as a unit.

    Everything is rendered in memory first and committed by
    :func:`friwalk_verify._atomic.write_directory` with ``check.json`` as the manifest (removed
    first, written last): an interrupted run never leaves new figures beside an old report.
    """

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
            lambda ax: plot_report_phase_portrait(report, curves, trajectories, ax),
        ),
    ):
        fig = Figure(figsize=(7.6 if name == "phase_portrait" else 6.0, 3.8))
        draw(fig.subplots())
        fig.tight_layout()
        files[f"{name}.{format}"] = figure_bytes(fig, format=format, dpi=120)
    figures = {name.rsplit(".", 1)[0]: out_dir / name for name in files}
    md = report.to_markdown(figures={k: v.name for k, v in figures.items()})
    files["check.md"] = (md + "\n").encode("utf-8")
    files["check.json"] = (report.to_json() + "\n").encode("utf-8")
    write_directory(out_dir, files, manifest="check.json")
    return figures
