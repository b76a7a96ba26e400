r"""Figures ``VarDelta`` and ``ExampleStab``: the path-following law with a state-dependent delta.

Both are simulated by :func:`friwalk_verify.hybrid.simulation.simulate` (exact semantics: arcs in
closed form, the Filippov sliding motion on the manifold ``theta = -delta(l)``).

* ``VarDelta``: ``delta = pi/2 tanh(l)`` (feasible, max ``|u_eq| ~ 0.8355``) from a grid of
  starts; every run converges to the origin and, once on the manifold, stays on it
  (theorem ``th:StabProof``).
* ``ExampleStab``: ``delta = pi/2 tanh(2 l)`` (infeasible: max ``|u_eq| ~ 1.67`` near
  ``|l| ~ 0.29``): the walker leaves the manifold where ``|u_eq| > 1``, turns at the limit and
  re-enters it closer to the path; the Cartesian trajectory on the straight path
  (``x = R int cos(theta) d tau``, ``y = R l``) and the phase portrait with delta overlaid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.conventions import approach_heading
from friwalk_verify.model.approach_function import ApproachFunction, check_approach_function
from friwalk_verify.model.canned import PAPER_DELTA_TEXT
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = [
    "PhasePortrait",
    "var_delta_portrait",
    "plot_var_delta",
    "StabExample",
    "example_stab",
    "plot_example_stab",
    "VAR_DELTA_STARTS",
]

#: Starts of ``VarDelta``: ``l in {-4, -2, 2, 4}`` times ``theta in {-pi/2, 0, pi/2}``.
VAR_DELTA_STARTS: tuple[tuple[float, float], ...] = tuple(
    (l, th) for l in (-4.0, -2.0, 2.0, 4.0) for th in (-math.pi / 2, 0.0, math.pi / 2)
)


@dataclass(frozen=True, kw_only=True, repr=False)
class PhasePortrait(Serialised, ArrayFields):
    """Data of Fig. ``VarDelta``: runs of the law for one delta plus the manifold curve."""

    JSON_FIELDS = ("delta", "runs")

    delta: str
    runs: tuple[Any, ...]
    manifold_l: np.ndarray
    manifold_theta: np.ndarray


def _manifold(fn: ApproachFunction, l_max: float) -> tuple[np.ndarray, np.ndarray]:
    l = np.linspace(-l_max, l_max, 801)
    return l, approach_heading(fn.value(l))


def var_delta_portrait(
    *, delta: ApproachFunction | str = PAPER_DELTA_TEXT,
    starts: tuple[tuple[float, float], ...] = VAR_DELTA_STARTS,
) -> PhasePortrait:
    """Simulate the law from each start (exact semantics)."""
    from friwalk_verify.hybrid.simulation import simulate

    fn = check_approach_function(delta)
    runs = tuple(simulate(delta=fn, l=l, theta=th) for l, th in starts)
    ml, mt = _manifold(fn, 5.0)
    return PhasePortrait(delta=fn.text, runs=runs, manifold_l=ml, manifold_theta=mt)


def plot_var_delta(result: PhasePortrait, ax: Any = None) -> Any:
    """Draw Fig. ``VarDelta``; returns the axes."""
    from friwalk_verify._plot import new_axes
    from friwalk_verify.figures.turning import plot_wrapped

    ax = new_axes(ax)
    ax.plot(result.manifold_l, result.manifold_theta, color="tab:green", lw=2.0,
            label=r"$\tilde\theta = -\delta(\tilde l)$")
    for i, run in enumerate(result.runs):
        plot_wrapped(ax, np.asarray(run.ys), color="k", lw=0.9,
                      label="trajectories" if i == 0 else None)
        ax.plot(run.ys[0, 0], run.ys[0, 1], "o", color="k", ms=2.5)
    ax.set_xlim(-6.0, 6.0)
    ax.set_ylim(-math.pi, math.pi)
    ax.set_xlabel(r"$\tilde l$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    ax.set_title(r"$\delta(\tilde l) = \frac{\pi}{2}\tanh(\tilde l)$")
    ax.legend(loc="upper right", fontsize=7)
    return ax


@dataclass(frozen=True, kw_only=True, repr=False)
class StabExample(Serialised, ArrayFields):
    """Data of Fig. ``ExampleStab``.

    Attributes
    ----------
    delta : str
        The infeasible approach function.
    run : Trajectory
        The simulated run.
    cartesian : ndarray, shape (T, 2)
        ``(x, y)`` in m on the straight path along ``X_w`` (trapezoidal ``int cos theta``).
    manifold_l, manifold_theta : ndarray
        The curve ``theta = -delta(l)``.
    max_turn_demand : float
        ``max |u_eq|`` on the plotted range (> 1: infeasible).
    radius : float
        ``R`` (m) used for the Cartesian view.
    """

    JSON_FIELDS = ("delta", "run", "max_turn_demand")

    delta: str
    run: Any
    cartesian: np.ndarray
    manifold_l: np.ndarray
    manifold_theta: np.ndarray
    max_turn_demand: float
    radius: float


def example_stab(
    *, delta: ApproachFunction | str = "pi/2*tanh(2*l)", start: tuple[float, float] = (3.0, 0.0)
) -> StabExample:
    """Simulate the infeasible example and its Cartesian trajectory."""
    from friwalk_verify.conventions import WalkerParameters
    from friwalk_verify.hybrid.simulation import simulate
    from friwalk_verify.model.turn_demand import worst_turn_demand

    fn = check_approach_function(delta)
    run = simulate(delta=fn, l=start[0], theta=start[1], points_per_segment=400)
    ts, ys = np.asarray(run.ts), np.asarray(run.ys)
    big_r = WalkerParameters().turning_radius
    c = np.cos(ys[:, 1])
    x = np.concatenate([[0.0], np.cumsum(0.5 * (c[1:] + c[:-1]) * np.diff(ts))]) * big_r
    ml, mt = _manifold(fn, 4.0)
    u = worst_turn_demand(fn, ml)
    return StabExample(delta=fn.text, run=run, cartesian=np.column_stack([x, ys[:, 0] * big_r]),
                       manifold_l=ml, manifold_theta=mt, max_turn_demand=float(np.max(np.abs(u))),
                       radius=big_r)


def plot_example_stab(result: StabExample, ax: Any = None) -> tuple[Any, Any]:
    """Draw Fig. ``ExampleStab`` (a) Cartesian, (b) phase portrait; returns both axes."""
    from friwalk_verify._plot import new_axes
    from friwalk_verify.figures.turning import plot_wrapped

    ax_xy, ax_ph = new_axes(ax, ncols=2)
    xy = result.cartesian
    ax_xy.axhline(0.0, color="tab:green", lw=2.0, label="path")
    ax_xy.plot(xy[:, 0], xy[:, 1], "k-", label="walker")
    ax_xy.set_xlabel("x (m)")
    ax_xy.set_ylabel("y (m)")
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.set_title("(a) vehicle trajectory")
    ax_xy.legend(loc="upper right", fontsize=7)
    ax_ph.plot(result.manifold_l, result.manifold_theta, color="tab:green", lw=2.0,
               label=r"$\tilde\theta = -\delta(\tilde l)$")
    plot_wrapped(ax_ph, np.asarray(result.run.ys), color="k", label="trajectory")
    ax_ph.set_xlabel(r"$\tilde l$")
    ax_ph.set_ylabel(r"$\tilde\theta$ (rad)")
    from friwalk_verify._plot import math_label
    from friwalk_verify.model.expression import parse_expression

    delta_tex = (math_label(parse_expression(result.delta)) or f"${result.delta}$")[1:-1]

    ax_ph.set_title(rf"(b) phase portrait, $\delta = {delta_tex}$, "
                    rf"max$|u_{{eq}}| = {result.max_turn_demand:.2f}$", fontsize=8)
    ax_ph.legend(loc="upper right", fontsize=7)
    return ax_xy, ax_ph
