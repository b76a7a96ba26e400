"""The trade-off figure of ``design``: objective and band against the gain, every member marked.

Top panel: the certified objective of each member against the swept parameter (one line per
value of the other parameter), marked *proved* (filled), *refuted* (cross) or *inconclusive*
(open, on the "not certified" strip), with each line's feasibility limit ``k*`` (dotted) and the
reference design (grey line).  Bottom panel: the certified band, with the band limit (red).
The chosen member is a star.  It takes a :class:`~.result.DesignResult` and computes nothing.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["plot_design", "write_design_figure", "write_design_report"]


def _axis(result: Any) -> tuple[str, str | None]:
    """The swept parameter (the gain, else the last) and the parameter of the lines."""
    names = [p["name"] for p in result.family["parameters"]]
    x = result.family["gain"] or names[-1]
    others = [n for n in names if n != x]
    return x, (others[0] if others else None)


def plot_design(result: Any, axes: Any = None) -> Any:
    """Two panels (objective, band) against the swept parameter; returns the axes."""
    if axes is None:
        from matplotlib.figure import Figure

        axes = tuple(Figure(figsize=(9.5, 6.4)).subplots(2, 1, sharex=True))
    top, bottom = axes
    x, line = _axis(result)
    groups: dict[str, list[Any]] = {}
    for m in result.members:
        groups.setdefault(m.values.get(line, "-") if line else "-", []).append(m)
    proved_y = [m.objective for m in result.members if m.objective is not None]
    ref = result.reference
    if ref is not None and ref.objective is not None:
        proved_y.append(ref.objective)
    hi = max(proved_y) if proved_y else 1.0
    strip = hi * 1.08  # "not certified" strip above every certified value
    unit = "s" if result.unit == "s" else "m"
    scale = 100.0 if unit == "m" else 1.0
    for c, (key, ms) in enumerate(groups.items()):
        color = f"C{c}"
        label = f"{line} = {key}" if line else result.family["template"]
        pts = [(m.numbers[x], m.objective * scale) for m in ms if m.objective is not None]
        if pts:
            top.plot(*zip(*pts, strict=True), "-", color=color, label=label)
        for m in ms:
            xv = m.numbers[x]
            if m.status == "proved" and m.objective is not None:
                top.plot(xv, m.objective * scale, "o", color=color)
            elif m.status == "refuted":
                top.plot(xv, strip * scale * (1 - 0.012 * c), "x", color=color, ms=8, mew=2)
            else:
                top.plot(xv, strip * scale * (1 - 0.012 * c), "o", color=color, mfc="none",
                         ms=7)
            if m.band_m is not None:
                bottom.plot(xv, m.band_m * 100, "o", color=color,
                            mfc=color if m.accepted else "none")
        bpts = [(m.numbers[x], m.band_m * 100) for m in ms if m.band_m is not None]
        if bpts:
            bottom.plot(*zip(*bpts, strict=True), "-", color=color, lw=0.8)
        gain = result.gains.get(f"{line}={key}" if line else "-")
        if gain and gain.get("status") == "proved":
            for ax in (top, bottom):
                ax.axvline(gain["k_feasible"], color=color, ls=":", lw=1.2)
            bottom.text(gain["k_feasible"], 0.02, f" k* = {gain['k_feasible']:.5g}", color=color,
                        fontsize=7, rotation=90, transform=bottom.get_xaxis_transform(),
                        va="bottom")
    best = result.best
    if best is not None and best.objective is not None:
        top.plot(best.numbers[x], best.objective * scale, "*", color="k", ms=16, mfc="gold",
                 label=f"chosen: {best.delta}", zorder=5)
        if best.band_m is not None:
            bottom.plot(best.numbers[x], best.band_m * 100, "*", color="k", ms=16, mfc="gold",
                        zorder=5)
    if ref is not None and ref.objective is not None:
        top.axhline(ref.objective * scale, color="0.5", lw=1.0,
                    label=f"reference {ref.delta} (proved)")
    top.axhline(strip * scale * 0.975, color="0.8", lw=0.6)
    top.text(0.01, 0.995, "not certified (open: inconclusive, x: refuted)",
             transform=top.transAxes, fontsize=7, va="top")
    top.plot([], [], ":", color="0.3", label="feasibility limit k* (proved)")
    top.plot([], [], "o", color="0.3", label="closed loop proved")
    ylabel = ("certified time to the ball (s)" if unit == "s"
              else "certified band (cm)")
    top.set_ylabel(ylabel)
    top.set_ylim(top=strip * scale * 1.03)
    top.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    top.set_title(f"design: {result.family['template']}, objective {result.objective} "
                  "(lower is better)", fontsize=9)
    limit = result.requirements.band_limit * 100
    bottom.axhline(limit, color="C3", ls="--", label=f"band limit {limit:g} cm")
    bottom.plot([], [], "o", color="0.3", mfc="none", label="band proved, member rejected")
    if not result.budget.get("all_bands", True):
        bottom.text(0.01, 0.98, "band certified where needed only (members that could be "
                    "chosen); --all-bands: every proved member", transform=bottom.transAxes,
                    fontsize=7, va="top")
    bottom.set_ylabel("certified band |l| (cm)")
    bottom.set_xlabel(f"parameter {x}")
    bottom.set_ylim(0.0, max(limit * 1.3, *(m.band_m * 130 for m in result.members
                                            if m.band_m is not None)))
    bottom.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return axes


def write_design_figure(result: Any, path: str | Path) -> Path:
    """Write the trade-off figure as a deterministic PNG at ``path``."""
    from friwalk_verify._atomic import write_directory
    from friwalk_verify._plot import png_bytes, style

    path = Path(path)
    with style():
        axes = plot_design(result)
        png = png_bytes(axes[0].figure)
    write_directory(path.parent, {path.name: png}, manifest=path.name)
    return path


def write_design_report(result: Any, out_dir: str | Path) -> dict[str, Path]:
    """Write ``design.json``, ``design.md``, ``friwalk.toml`` and ``design.png`` as a unit
    (``design.json`` is the manifest, written last)."""
    from friwalk_verify._atomic import write_directory
    from friwalk_verify._plot import png_bytes, style

    out = Path(out_dir)
    with style():
        axes = plot_design(result)
        png = png_bytes(axes[0].figure)
    files = {"design.png": png, "design.md": result.to_markdown().encode("utf-8"),
             "friwalk.toml": result.toml_fragment().encode("utf-8"),
             "design.json": result.to_json().encode("utf-8")}
    write_directory(out, files, manifest="design.json")
    return {k.split(".")[1] if k != "design.md" else "markdown": out / k for k in files}
