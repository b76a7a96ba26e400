r"""Figure ``BrakeAuthority`` (not in the paper): how much brake the kinematic abstraction needs.

For a grid of ``b_max`` it simulates Turn Right on the dynamic model
(:func:`friwalk_verify.brakes.turn_response`) under a straight push and under a push steering
against the turn, and plots (a) the radius error ``rho/R - 1`` reached, with the closed form
``(1+eps)/(1-eps) - 1`` as a line (second route), and (b) the time to lock within 1 %.
The assumed ``b_max`` of :class:`~friwalk_verify.conventions.WalkerParameters` is marked.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["BrakeAuthority", "brake_authority", "plot_brake_authority"]


@dataclass(frozen=True, kw_only=True, repr=False)
class BrakeAuthority(Serialised, ArrayFields):
    """Data of Fig. ``BrakeAuthority``.

    Attributes
    ----------
    brake_frictions : ndarray, shape (B,)
        Grid of ``b_max`` (N·m·s/rad).
    pushes : tuple of str
        The pushes (rows of the arrays below).
    radius_error : ndarray, shape (P, B)
        Simulated ``rho/R - 1`` at the end of a 2 s Turn Right.
    closed_form : ndarray, shape (P, B)
        Steady ``rho/R - 1`` in closed form.
    time_to_lock : ndarray, shape (P, B)
        Time (s) to ``|rho/R - 1| <= tolerance`` for good (``inf`` if never).
    fine_frictions : ndarray, shape (F,)
        A fine grid of ``b_max`` for the closed-form lines.
    fine_closed_form : ndarray, shape (P, F)
        Closed-form ``rho/R - 1`` on it.
    tolerance : float
    assumed : float
        The default ``b_max``.
    """

    brake_frictions: np.ndarray
    pushes: tuple[str, ...]
    radius_error: np.ndarray
    closed_form: np.ndarray
    time_to_lock: np.ndarray
    fine_frictions: np.ndarray
    fine_closed_form: np.ndarray
    tolerance: float
    assumed: float

    #: The JSON (``inf`` time to lock -> ``None``; not the fine closed-form curve).
    JSON_FIELDS = ("brake_frictions", "pushes", "radius_error", "closed_form", "time_to_lock",
                   "tolerance", "assumed")


def brake_authority(
    *, brake_frictions: tuple[float, ...] = (0.3, 0.6, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0),
    tolerance: float = 0.01,
) -> BrakeAuthority:
    """Simulate the grid (see the module docstring)."""
    from friwalk_verify.brakes import (
        BrakeModel,
        ConstantPush,
        steady_radius_ratio,
        turn_response,
        walking_force,
    )
    from friwalk_verify.conventions import WalkerParameters

    base = WalkerParameters()
    f0 = walking_force(base)
    pushes = (ConstantPush(force=f0), ConstantPush(force=f0, torque=f0 * base.axle_length / 8.0))
    sim = np.empty((len(pushes), len(brake_frictions)))
    closed = np.empty_like(sim)
    lock = np.empty_like(sim)
    for j, b in enumerate(brake_frictions):
        p = dataclasses.replace(base, max_brake_friction=float(b))
        for i, push in enumerate(pushes):
            r = turn_response(BrakeModel(params=p), push, tolerance=tolerance)
            sim[i, j] = r.final_radius_ratio - 1.0
            closed[i, j] = steady_radius_ratio(p, force=push.force, torque=push.torque) - 1.0
            lock[i, j] = r.time_to_lock
    fine = np.geomspace(min(brake_frictions), max(brake_frictions), 200)
    fine_closed = np.array([[steady_radius_ratio(dataclasses.replace(
        base, max_brake_friction=float(b)), force=push.force, torque=push.torque) - 1.0
        for b in fine] for push in pushes])
    return BrakeAuthority(fine_frictions=fine, fine_closed_form=fine_closed,
                          brake_frictions=np.array(brake_frictions, dtype=float),
                          pushes=tuple(p.describe() for p in pushes), radius_error=sim,
                          closed_form=closed, time_to_lock=lock, tolerance=float(tolerance),
                          assumed=base.max_brake_friction)


def plot_brake_authority(result: BrakeAuthority, ax: Any = None) -> tuple[Any, Any]:
    """Draw (a) radius error and (b) time to lock against ``b_max``; returns both axes."""
    from friwalk_verify._plot import new_axes

    ax_r, ax_t = new_axes(ax, ncols=2)
    b = result.brake_frictions
    colors = ("tab:blue", "tab:orange")
    for i, label in enumerate(result.pushes):
        c = colors[i % 2]
        ax_r.loglog(result.fine_frictions, result.fine_closed_form[i], "-", color=c, lw=0.8)
        ax_r.loglog(b, result.radius_error[i], "o", color=c, ms=4, label=label)
        ok = np.isfinite(result.time_to_lock[i])
        ax_t.loglog(b[ok], result.time_to_lock[i, ok], "o-", color=c, ms=4, label=label)
    from matplotlib.ticker import NullFormatter

    for a in (ax_r, ax_t):
        a.axvline(result.assumed, color="0.5", ls=":", lw=1.0)
        a.set_xlabel(r"$b_{max}$ (N·m·s/rad)")
        a.set_xlim(0.8 * b[0], 1.25 * b[-1])
        a.xaxis.set_minor_formatter(NullFormatter())
    ax_r.axhline(result.tolerance, color="tab:red", ls="--", lw=0.8)
    ax_r.set_ylabel(r"$\rho/R - 1$")
    ax_r.set_title("(a) turning radius reached (points) and closed form (lines)", fontsize=8)
    ax_t.set_ylabel("time to lock within 1 % (s)")
    ax_t.set_title("(b) time to lock", fontsize=8)
    ax_r.legend(loc="lower left", fontsize=6)
    return ax_r, ax_t
