"""Plots of the optimal reference: ratio vs delta, and approach paths in the path frame.

Each function takes result objects (no computation beyond sampling them) and an optional ``ax``
and returns the matplotlib handles.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["plot_ratio_vs_delta", "plot_approach_paths", "write_comparison_figures"]


def plot_ratio_vs_delta(comparison: Any, *, ax: Any = None) -> dict[str, Any]:
    """Mean, median and min-max band of ``L_hybrid / L*`` against ``delta`` (degrees).

    Parameters
    ----------
    comparison : friwalk_verify.optimal.compare.Comparison
    ax : matplotlib Axes, optional
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5.0, 3.4))
    rows = [r for r in comparison.rows if r.n > 0]
    deg = np.array([math.degrees(r.delta) for r in rows])
    band = ax.fill_between(deg, [r.minimum for r in rows], [r.maximum for r in rows],
                           color="0.85", label="min-max over states")
    mean = ax.plot(deg, [r.mean for r in rows], "o-", color="C0", label="mean")[0]
    median = ax.plot(deg, [r.median for r in rows], "s--", color="C1", ms=4, label="median")[0]
    ax.axhline(1.0, color="k", lw=0.8)
    ax.axvline(90.0, color="0.4", lw=0.8, ls=":")
    ax.set_xlabel(r"approach angle $\delta$ (deg)")
    ax.set_ylabel(r"$L_{\mathrm{hybrid}} / L^\star$")
    n = comparison.states.shape[0]
    ax.set_title(f"hybrid vs optimal length, {n} states ({comparison.hybrid_source})")
    ax.legend(frameon=False, fontsize=8)
    return {"ax": ax, "band": band, "mean": mean, "median": median}


def plot_approach_paths(paths: Mapping[str, Any], *, ax: Any = None,
                        points: int = 400) -> dict[str, Any]:
    """Approach paths in the path frame ``(s_tilde, l_tilde)``; the path is the ``s`` axis.

    Parameters
    ----------
    paths : mapping of label -> DubinsLinePath
        E.g. the optimum and the hybrid manoeuvres at several ``delta``, from one state.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5.0, 3.4))
    lines = {}
    for k, (label, path) in enumerate(paths.items()):
        xy = path.sample_xy(np.linspace(0.0, path.length, points))
        style = "-" if k == 0 else "--"
        lines[label] = ax.plot(xy[:, 0], xy[:, 1], style, lw=1.6 if k == 0 else 1.1,
                               label=f"{label}: {path.length:.3f}")[0]
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(r"$\tilde s$ (along the path)")
    ax.set_ylabel(r"$\tilde l$")
    ax.legend(frameon=False, fontsize=8)
    return {"ax": ax, "lines": lines}


def write_comparison_figures(comparison: Any, paths: Mapping[str, Any], out_dir: str | Path, *,
                             example: tuple[float, float]) -> tuple[Path, Path]:
    """Write ``optimal-ratio.png`` and ``optimal-paths.png`` (``compare --plot``); their paths.

    ``paths`` are the approach paths from the state ``example``
    (:func:`friwalk_verify.optimal.compare.example_paths`); PNGs are deterministic
    (:func:`friwalk_verify._atomic.write_figure`, 120 dpi).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from friwalk_verify._atomic import write_figure

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fig = plot_ratio_vs_delta(comparison)["ax"].figure
    fig.tight_layout()
    ratio = write_figure(fig, out / "optimal-ratio.png", dpi=120)
    plt.close(fig)
    handles = plot_approach_paths(paths)
    l0, th0 = example
    handles["ax"].set_title(f"from (l~, theta~) = ({l0:g}, {th0:g}); lengths in legend")
    fig = handles["ax"].figure
    fig.tight_layout()
    approach = write_figure(fig, out / "optimal-paths.png", dpi=120)
    plt.close(fig)
    return ratio, approach
