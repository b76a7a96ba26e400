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
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["FIGURES", "EXTRA_FIGURES", "FigureSpec", "make_figures"]


#: A figure's compute function (no arguments: the data) and plot function (data, ``ax``).
Functions = tuple[Callable[[], Any], Callable[..., Any]]


@functools.cache
def _functions() -> dict[str, Functions]:
    """Name -> compute and plot functions of every figure (imports the figure modules, which
    only drawing needs: the names alone stay cheap for the CLI's help)."""
    from friwalk_verify.figures import (
        approach,
        brake_authority,
        following,
        partition,
        path_run,
        rf,
        turning,
    )

    return {
        "rf": (rf.frames_figure, rf.plot_frames),
        "PhasePortBicchi": (approach.approach_portrait, approach.plot_approach_portrait),
        "PhasePortTurning": (turning.turning_portrait, turning.plot_turning_portrait),
        "Boundaries": (partition.boundary_partition, partition.plot_boundary_partition),
        "VarDelta": (following.var_delta_portrait, following.plot_var_delta),
        "ExampleStab": (following.example_stab, following.plot_example_stab),
        "PathVehicle": (path_run.path_run, path_run.plot_path_vehicle),
        "Errors": (path_run.path_run, path_run.plot_path_errors),
        "BrakeAuthority": (brake_authority.brake_authority, brake_authority.plot_brake_authority),
    }


@dataclass(frozen=True, kw_only=True)
class FigureSpec:
    """A figure by name; :meth:`functions` gives its compute and plot functions."""

    name: str

    def functions(self) -> Functions:
        """The compute and plot functions (the module is imported on the first call)."""
        return _functions()[self.name]


#: Every figure of the paper, in the paper's order.
FIGURES: dict[str, FigureSpec] = {
    name: FigureSpec(name=name)
    for name in ("rf", "PhasePortBicchi", "PhasePortTurning", "Boundaries", "VarDelta",
                 "ExampleStab", "PathVehicle", "Errors")
}

#: Figures that are not in the paper but belong with it (drawn by default too).
EXTRA_FIGURES: dict[str, FigureSpec] = {"BrakeAuthority": FigureSpec(name="BrakeAuthority")}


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
    cache: dict[Callable[[], Any], Any] = {}  # PathVehicle and Errors draw one run
    out: dict[str, tuple[Path, Path]] = {}
    for name in wanted:
        compute, plot = specs[name].functions()
        if compute not in cache:
            cache[compute] = compute()
        result = cache[compute]
        out[name] = save(functools.partial(plot, result), Path(out_dir), name)
    return out
