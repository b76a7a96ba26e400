r"""Figures of a sweep: converged fraction, max turn demand and band against the swept quantity.

:func:`plot_sweep` takes a :class:`~friwalk_verify.sweep.result.SweepResult` and draws three
panels over ``config.x`` (a δ parameter, ``rate`` or ``speed``), one line per combination of
the other axes; it computes nothing.  The turn-demand panel shows the certified bound of
``check`` when the sweep ran it (else the sampled maximum) and the limit ``|u_eq| = 1``.
:func:`write_figures` saves ``sweep.png``/``sweep.pdf`` with the deterministic
:func:`friwalk_verify._plot.save`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from friwalk_verify._plot import new_axes, save
from friwalk_verify.sweep.result import SweepResult

__all__ = ["plot_sweep", "write_figures"]

_AXIS_COLUMN = {"rate": "rate_hz", "speed": "speed_mps"}
_LABEL = {"rate_hz": "controller rate (Hz)", "speed_mps": "speed $v$ (m/s)"}


def _groups(result: SweepResult) -> dict[tuple[tuple[str, Any], ...], list[dict[str, Any]]]:
    """Rows grouped by every swept axis except ``x`` (in row order)."""
    cfg = result.config
    x = _AXIS_COLUMN.get(cfg.x, cfg.x)
    axes = [n for n, _ in cfg.parameters] + (["rate_hz"] if cfg.mode == "sampled" else []) + [
        "speed_mps"]
    others = [a for a in axes if a != x]
    groups: dict[tuple[tuple[str, Any], ...], list[dict[str, Any]]] = {}
    for rec in result.records():
        groups.setdefault(tuple((a, rec[a]) for a in others), []).append(rec)
    return groups


def _delta_title(delta: str) -> str:
    """``δ(l̃) = pi/2*tanh(k*l)``: the family's text as given (its parameters are names the
    allow-list parser does not know, and user text is never handed to ``sympify``)."""
    return r"$\delta(\tilde l)$ = " + delta.replace("$", "")


def plot_sweep(result: SweepResult, ax: Any = None) -> tuple[Any, Any, Any]:
    """Draw the three panels on ``ax`` (three axes) or on a new figure; return the axes."""
    cfg = result.config
    x = _AXIS_COLUMN.get(cfg.x, cfg.x)
    axes = new_axes(ax, ncols=3, size=(3.6, 3.0))
    demand = "turn_demand_bound" if cfg.check else "turn_demand_max"
    panels = (("converged_fraction", "converged fraction (of the states)", None),
              (demand, r"$\max|u_{eq}|$ (certified bound)" if cfg.check
               else r"$\max|u_{eq}|$ (sampled)", 1.0),
              ("band_theta_max", r"band: $\max|\tilde\theta|$ (rad, solid), "
               r"$\max|\tilde l|$ ($l/R$, dashed)" if cfg.mode == "sampled"
               else "band (sampled mode only)", None))
    for a, (col, label, limit) in zip(axes, panels, strict=True):
        for key, recs in _groups(result).items():
            xs = [r[x] for r in recs]
            ys = [r[col] if isinstance(r[col], int | float) else math.nan for r in recs]
            name = ", ".join(f"{k.split('_')[0]}={v:g}" for k, v in key) or None
            (line,) = a.plot(xs, ys, marker="o", label=name)
            if col == "band_theta_max" and cfg.mode == "sampled":  # the l half of the band
                a.plot(xs, [r["band_l_max"] for r in recs], marker="s", ls="--",
                       color=line.get_color(), label="_l")
        if limit is not None:
            a.axhline(limit, color="k", lw=0.8, ls="--")
        a.set_xlabel(_LABEL.get(x, x))
        a.set_ylabel(label)
    axes[0].set_ylim(-0.03, 1.03)
    if any(line.get_label() and not line.get_label().startswith("_")
           for line in axes[0].get_lines()):
        axes[0].legend(fontsize=7)
    axes[0].set_title(_delta_title(cfg.delta), fontsize=8, loc="left")
    return axes


def write_figures(result: SweepResult, out_dir: str | Path) -> tuple[Path, Path]:
    """Save :func:`plot_sweep` as ``sweep.png`` and ``sweep.pdf`` in ``out_dir``."""
    return save(lambda: plot_sweep(result), Path(out_dir), "sweep")
