r"""Figure ``PhasePortBicchi``: trajectories A-F of the approach automaton for ``delta = pi/3``.

Each trajectory is simulated by :func:`friwalk_verify.hybrid.simulation.simulate` (exact semantics,
closed-form arcs) from a start chosen by the boundary functions (eq. ``Boundary``):

* **A** on ``sigma_R = 0`` (``theta > 0``): Controlled only, Turn Right;
* **B** in the light region (:func:`~friwalk_verify.figures.partition.light_region`):
  Turn Right, then Controlled Turn Left;
* **C** the mirror of B: Turn Left, then Controlled Turn Right;
* **D** the mirror of A, on ``sigma_L = 0``: Controlled Turn Left;
* **E** a generic start: Turning (right) - Straight - Controlled (left);
* **F** on the dashed approach line ``theta = -delta``: Straight - Controlled (left).

E and F start at ``l = 4.5``, beyond ``sigma_R = 4``, where the circle ``sigma_L = 0`` cannot be
reached by one turn: there the manoeuvre is the paper's under any rule the automaton may use
to choose among its targets (:mod:`friwalk_verify.hybrid.approach_automaton`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.outcomes import Serialised

__all__ = ["ApproachPortrait", "approach_portrait", "plot_approach_portrait", "PAPER_STARTS"]

_C2 = math.cos(2.0)
_D = math.pi / 3

#: The start of each labelled trajectory for ``delta = pi/3`` (see the module docstring).
PAPER_STARTS: dict[str, tuple[float, float]] = {
    "A": (_C2 - 1.0, 2.0),
    "B": (_C2 - 0.5, 2.0),
    "C": (0.5 - _C2, -2.0),
    "D": (1.0 - _C2, -2.0),
    "E": (4.5, 1.0),
    "F": (4.5, -_D),
}

#: The manoeuvres the theory gives for each start.
EXPECTED_SEGMENTS: dict[str, tuple[str, ...]] = {
    "A": ("TURN_RIGHT",),
    "B": ("TURN_RIGHT", "TURN_LEFT"),
    "C": ("TURN_LEFT", "TURN_RIGHT"),
    "D": ("TURN_LEFT",),
    "E": ("TURN_RIGHT", "GO_STRAIGHT", "TURN_LEFT"),
    "F": ("GO_STRAIGHT", "TURN_LEFT"),
}


@dataclass(frozen=True, kw_only=True)
class ApproachPortrait(Serialised):
    """Data of Fig. ``PhasePortBicchi``.

    Attributes
    ----------
    delta : float
        The approach angle.
    trajectories : dict[str, Trajectory]
        Label -> the simulated run (:class:`friwalk_verify.hybrid.simulation.Trajectory`).
    """

    delta: float
    trajectories: dict[str, Any]


def approach_portrait(
    *, delta: float = _D, starts: dict[str, tuple[float, float]] | None = None
) -> ApproachPortrait:
    """Simulate trajectories A-F of the approach automaton (exact semantics)."""
    from friwalk_verify.hybrid.simulation import simulate

    starts = PAPER_STARTS if starts is None else starts
    runs = {k: simulate(approach_angle=delta, l=l, theta=th, points_per_segment=200)
            for k, (l, th) in starts.items()}
    return ApproachPortrait(delta=float(delta), trajectories=runs)


_STYLE = {"A": ("-", 1.2), "B": ("-.", 1.2), "C": ("--", 2.2), "D": (":", 2.2),
          "E": ("-", 2.2), "F": ("-.", 2.2)}


def plot_approach_portrait(result: ApproachPortrait, ax: Any = None) -> Any:
    """Draw Fig. ``PhasePortBicchi`` (line styles as in the paper's caption); returns the axes."""
    from friwalk_verify._plot import new_axes
    from friwalk_verify.figures.turning import plot_wrapped

    ax = new_axes(ax)
    d = result.delta
    ax.plot([1.0 - math.cos(d), 5.0], [-d, -d], color="0.6", lw=0.8)
    ax.plot([-5.0, math.cos(d) - 1.0], [d, d], color="0.6", lw=0.8)
    for label, tr in result.trajectories.items():
        style, width = _STYLE.get(label, ("-", 1.2))
        ys = np.asarray(tr.ys)
        plot_wrapped(ax, ys, color="k", ls=style, lw=width, label=label)
        ax.plot(ys[0, 0], ys[0, 1], "o", color="k", ms=3)
        ax.annotate(label, (ys[0, 0], ys[0, 1]), textcoords="offset points", xytext=(4, 4))
    ax.plot([0.0], [0.0], "k*", ms=7)
    ax.set_xlim(-6.0, 6.0)
    ax.set_ylim(-math.pi, math.pi)
    ax.set_xlabel(r"$\tilde l$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    ax.set_title(r"Approach automaton, $\delta = \pi/3$")
    ax.legend(loc="lower left", fontsize=7, ncol=2)
    return ax
