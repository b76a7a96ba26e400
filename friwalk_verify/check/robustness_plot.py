"""The robustness figure: band versus rate and versus delay, certified curve and simulated points.

It takes a :class:`~friwalk_verify.check.robustness_report.RobustnessReport` and computes
nothing.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["plot_band_curves", "write_robustness_report"]


def plot_band_curves(report: Any, axes: Any = None) -> Any:
    """Two panels: lateral band ``|l_tilde|`` against rate and against delay."""
    from friwalk_verify._plot import new_axes

    axes = new_axes(axes, ncols=2)
    units = {"rate": "controller rate (Hz)", "delay": "input delay (s)"}
    for ax, name in zip(axes, ("rate", "delay"), strict=True):
        rows = report.curves.get(name, [])
        xs = [r[name] for r in rows]
        cert = [(r[name], r["certified_l"]) for r in rows if r["certified_l"] is not None]
        if cert:
            ax.plot(*zip(*cert, strict=True), "o-", color="C0", label="certified band (proved)")
        ax.plot(xs, [r["simulated_l"] for r in rows], "s", color="C1", mfc="none",
                label="simulated tails (sampled evidence)")
        failed = [r[name] for r in rows if r["certified_l"] is None]
        if failed:
            ax.plot(failed, [0.0] * len(failed), "x", color="C3", label="not certified")
        ax.set_xlabel(units[name])
        ax.set_ylabel("band |l/R|")
        ax.set_ylim(bottom=0.0)
        ax.legend(fontsize=7)
    axes[0].set_title(f"delta = {report.delta}", fontsize=8)
    return axes


def write_robustness_report(report: Any, out_dir: Path) -> dict[str, Path]:
    """Write ``robustness.md``, ``robustness_band.png`` and ``robustness.json`` as a unit.

    Rendered in memory, then committed by :func:`friwalk_verify._atomic.write_directory` with
    ``robustness.json`` as the manifest (written last).
    """

    import matplotlib
    from matplotlib.figure import Figure

    from friwalk_verify._atomic import write_directory
    from friwalk_verify._plot import STYLE, png_bytes

    out = Path(out_dir)
    files: dict[str, bytes] = {}
    if report.curves:
        with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
            fig = Figure(figsize=(9.0, 3.4))
            plot_band_curves(report, tuple(fig.subplots(1, 2)))
            png = png_bytes(fig)
        files["robustness_band.png"] = png
    files["robustness.md"] = report.to_markdown().encode("utf-8")
    files["robustness.json"] = (report.to_json() + "\n").encode("utf-8")
    write_directory(out, files, manifest="robustness.json")
    paths = {"json": out / "robustness.json", "markdown": out / "robustness.md"}
    if "robustness_band.png" in files:
        paths["figure"] = out / "robustness_band.png"
    return paths
