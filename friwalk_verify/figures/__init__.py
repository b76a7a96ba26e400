"""The paper's figures, regenerated from the toolkit's own computations (issue 6).

Each figure has a pure function computing its data (a frozen result object the tests check)
and a plot function taking that result and an optional ``ax``.  :func:`make_figures` writes
every figure as PNG and PDF with byte-identical output (:mod:`friwalk_verify._plot`).

===================  ==========================================  ===========================
name                 data                                        module
===================  ==========================================  ===========================
``rf``               frames, ``l``, ``theta``, ``theta_d``       :mod:`.rf`
``PhasePortBicchi``  trajectories A-F, ``delta = pi/3``          :mod:`.approach`
``PhasePortTurning`` Turning curves, Straight line               :mod:`.turning`
``Boundaries``       sigma_R/L/N/P and the partition             :mod:`.partition`
``VarDelta``         phase portrait, ``pi/2 tanh(l)``            :mod:`.following`
``ExampleStab``      an infeasible delta: Cartesian + phase      :mod:`.following`
``PathVehicle``      generic path from ``(1, 5, 0)``             :mod:`.path_run`
``Errors``           ``l(t)``, ``theta_tilde(t)`` of that run    :mod:`.path_run`
===================  ==========================================  ===========================

Not in the paper: ``BrakeAuthority`` (:mod:`.brake_authority`), the turning radius and time
to lock against ``b_max`` on the dynamic model (:mod:`friwalk_verify.brakes`).

Layer 8, beside ``ci`` and ``sweep`` (which it does not import). May import: everything
below it (ground floor up to ``optimal``); matplotlib inside the plot functions.
"""

from __future__ import annotations

import functools
import importlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["FIGURES", "EXTRA_FIGURES", "FigureSpec", "make_figures"]


@dataclass(frozen=True, kw_only=True)
class FigureSpec:
    """Where a figure's compute and plot functions live, and what they need."""

    name: str
    module: str
    compute: str
    plot: str

    def functions(self) -> tuple[Callable[[], Any], Callable[..., Any]]:
        """The compute and plot functions."""
        mod = importlib.import_module(f"friwalk_verify.figures.{self.module}")
        return getattr(mod, self.compute), getattr(mod, self.plot)


#: Every figure of the paper, in the paper's order.
FIGURES: dict[str, FigureSpec] = {
    s.name: s
    for s in (
        FigureSpec(name="rf", module="rf", compute="frames_figure", plot="plot_frames"),
        FigureSpec(name="PhasePortBicchi", module="approach", compute="approach_portrait",
                   plot="plot_approach_portrait"),
        FigureSpec(name="PhasePortTurning", module="turning", compute="turning_portrait",
                   plot="plot_turning_portrait"),
        FigureSpec(name="Boundaries", module="partition", compute="boundary_partition",
                   plot="plot_boundary_partition"),
        FigureSpec(name="VarDelta", module="following", compute="var_delta_portrait",
                   plot="plot_var_delta"),
        FigureSpec(name="ExampleStab", module="following", compute="example_stab",
                   plot="plot_example_stab"),
        FigureSpec(name="PathVehicle", module="path_run", compute="path_run",
                   plot="plot_path_vehicle"),
        FigureSpec(name="Errors", module="path_run", compute="path_run", plot="plot_path_errors"),
    )
}


#: Figures that are not in the paper but belong with it (drawn by default too).
EXTRA_FIGURES: dict[str, FigureSpec] = {
    "BrakeAuthority": FigureSpec(name="BrakeAuthority", module="brake_authority",
                                 compute="brake_authority", plot="plot_brake_authority"),
}


def _specs() -> dict[str, FigureSpec]:
    return {**FIGURES, **EXTRA_FIGURES}


def make_figures(
    out_dir: str | Path, names: Iterable[str] | None = None
) -> dict[str, tuple[Path, Path]]:
    """Write the figures ``names`` (default: all) into ``out_dir`` as PNG and PDF.

    Returns
    -------
    dict
        Figure name -> ``(png_path, pdf_path)``.

    Raises
    ------
    InvalidArgument
        For an unknown figure name.
    """
    from friwalk_verify._plot import save
    from friwalk_verify.errors import InvalidArgument

    specs = _specs()
    wanted = list(specs) if names is None else list(names)
    for name in wanted:
        if name not in specs:
            raise InvalidArgument("figure", name, "one of " + ", ".join(specs))
    cache: dict[tuple[str, str], Any] = {}
    out: dict[str, tuple[Path, Path]] = {}
    for name in wanted:
        spec = specs[name]
        compute, plot = spec.functions()
        key = (spec.module, spec.compute)
        if key not in cache:
            cache[key] = compute()
        result = cache[key]
        out[name] = save(functools.partial(plot, result), Path(out_dir), name)
    return out
