r"""Figure ``Boundaries``: the boundary functions and the partition they induce (``delta = pi/3``).

The zero sets of eq. ``Boundary`` are curves ``l_tilde = f(theta_tilde)``:

.. math::

    \sigma_R = 0:\ \tilde l = \cos\tilde\theta - 1,\quad
    \sigma_L = 0:\ \tilde l = 1 - \cos\tilde\theta,\quad
    \sigma_N = 0:\ \tilde l = 2\cos\delta - 1 - \cos\tilde\theta,\quad
    \sigma_P = 0:\ \tilde l = 1 - 2\cos\delta + \cos\tilde\theta .

The two shaded regions are those from which the approach is Turning then Controlled:

* light (**B**, Turn Right then Turn Left): between the Turn-Right arcs ``sigma_R = 0`` (through
  the origin) and ``sigma_P = 0`` (through the corner ``(1 - cos delta, -delta)``), before the
  arc meets ``sigma_L = 0``: ``sigma_R >= 0 >= sigma_P`` and (``theta >= 0`` or
  ``sigma_L >= 0``);
* dark (**C**, Turn Left then Turn Right): its mirror image under
  ``(l, theta) -> (-l, -theta)``.

The dashed approach lines ``theta = -+delta`` beyond the corners are where the approach is
Straight then Controlled (**F**).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from friwalk_verify.model.boundary_functions import (
    sigma_left,
    sigma_negative,
    sigma_positive,
    sigma_right,
)
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = [
    "BoundaryPartition",
    "boundary_partition",
    "light_region",
    "dark_region",
    "plot_boundary_partition",
]


def light_region(l: npt.ArrayLike, theta: npt.ArrayLike, delta: float) -> np.ndarray:
    """Mask of the light region (Turn Right, then Turn Left to the origin)."""
    l = np.asarray(l, dtype=float)
    theta = np.asarray(theta, dtype=float)
    band = (sigma_right(l, theta) >= 0.0) & (sigma_positive(l, theta, delta) <= 0.0)
    return band & ((theta >= 0.0) | (sigma_left(l, theta) >= 0.0))


def dark_region(l: npt.ArrayLike, theta: npt.ArrayLike, delta: float) -> np.ndarray:
    """Mask of the dark region (Turn Left, then Turn Right): the mirror of the light one."""
    l = np.asarray(l, dtype=float)
    theta = np.asarray(theta, dtype=float)
    band = (sigma_left(l, theta) <= 0.0) & (sigma_negative(l, theta, delta) >= 0.0)
    return band & ((theta <= 0.0) | (sigma_right(l, theta) <= 0.0))


@dataclass(frozen=True, kw_only=True, repr=False)
class BoundaryPartition(Serialised, ArrayFields):
    """Data of Fig. ``Boundaries``.

    Attributes
    ----------
    delta : float
        Approach angle.
    theta : ndarray, shape (K,)
        Heading errors on which the zero sets are sampled.
    zero_sets : dict[str, ndarray]
        ``"sigma_R"``, ``"sigma_L"``, ``"sigma_N"``, ``"sigma_P"`` -> ``l_tilde`` at ``theta``.
    grid_l, grid_theta : ndarray, shape (G, H)
        The grid of the region masks.
    light, dark : ndarray of bool, shape (G, H)
        The two shaded regions.
    approach_lines : ndarray, shape (2, 2, 2)
        The dashed lines ``theta = -delta`` (from ``l = 1 - cos delta``) and mirror.
    """

    delta: float
    theta: np.ndarray
    zero_sets: dict[str, np.ndarray]
    grid_l: np.ndarray
    grid_theta: np.ndarray
    light: np.ndarray
    dark: np.ndarray
    approach_lines: np.ndarray

    @property
    def _cell_area(self) -> float:
        """Area of one grid cell."""
        return float((self.grid_l[0, 1] - self.grid_l[0, 0])
                     * (self.grid_theta[1, 0] - self.grid_theta[0, 0]))

    @property
    def light_area(self) -> float:
        """Area of the light region on the grid (cells times cell area)."""
        return float(self.light.sum()) * self._cell_area

    @property
    def dark_area(self) -> float:
        """Area of the dark region on the grid (cells times cell area)."""
        return float(self.dark.sum()) * self._cell_area

    #: The JSON: zero sets and the region areas, not the masks.
    JSON_FIELDS = ("delta", "theta", "zero_sets", "light_area", "dark_area", "approach_lines")


def boundary_partition(
    *, delta: float = math.pi / 3, l_max: float = 4.0, points: int = 361, grid: int = 401
) -> BoundaryPartition:
    """Compute Fig. ``Boundaries`` for the approach angle ``delta``."""
    theta = np.linspace(-math.pi, math.pi, points)
    c = math.cos(delta)
    zero_sets = {
        "sigma_R": np.cos(theta) - 1.0,
        "sigma_L": 1.0 - np.cos(theta),
        "sigma_N": 2.0 * c - 1.0 - np.cos(theta),
        "sigma_P": 1.0 - 2.0 * c + np.cos(theta),
    }
    gl, gt = np.meshgrid(np.linspace(-l_max, l_max, grid), np.linspace(-math.pi, math.pi, grid))
    corner = 1.0 - c
    lines = np.array([[[corner, -delta], [l_max, -delta]], [[-l_max, delta], [-corner, delta]]])
    return BoundaryPartition(delta=float(delta), theta=theta, zero_sets=zero_sets, grid_l=gl,
                             grid_theta=gt, light=light_region(gl, gt, delta),
                             dark=dark_region(gl, gt, delta), approach_lines=lines)


def plot_boundary_partition(result: BoundaryPartition, ax: Any = None) -> Any:
    """Draw Fig. ``Boundaries``; returns the axes."""
    from friwalk_verify._plot import new_axes

    ax = new_axes(ax)
    ax.contourf(result.grid_l, result.grid_theta, result.light.astype(float), levels=[0.5, 1.5],
                colors=["0.85"])
    ax.contourf(result.grid_l, result.grid_theta, result.dark.astype(float), levels=[0.5, 1.5],
                colors=["0.55"])
    styles = {"sigma_R": ("tab:blue", r"$\sigma_R=0$"), "sigma_L": ("tab:orange", r"$\sigma_L=0$"),
              "sigma_N": ("tab:green", r"$\sigma_N=0$"), "sigma_P": ("tab:red", r"$\sigma_P=0$")}
    for key, (color, label) in styles.items():
        ax.plot(result.zero_sets[key], result.theta, color=color, label=label)
    for k, seg in enumerate(result.approach_lines):
        ax.plot(seg[:, 0], seg[:, 1], "k--", label="approach line" if k == 0 else None)

    ax.set_xlim(-4.0, 4.0)
    ax.set_ylim(-math.pi, math.pi)
    ax.set_xlabel(r"$\tilde l$")
    ax.set_ylabel(r"$\tilde\theta$ (rad)")
    ax.set_title(rf"Boundary functions and partition, $\delta = {result.delta:.3f}$ rad")
    from matplotlib.patches import Patch

    handles, _ = ax.get_legend_handles_labels()
    handles += [  # the two shaded regions, with the manoeuvre the automaton plans in each
        Patch(color="0.85", label=r"light: $\sigma_R>0,\ \sigma_P<0$ (Right, then Left)"),
        Patch(color="0.55", label=r"dark: $\sigma_L<0,\ \sigma_N>0$ (Left, then Right)"),
    ]
    ax.legend(handles=handles, loc="upper right", fontsize=6)
    return ax
