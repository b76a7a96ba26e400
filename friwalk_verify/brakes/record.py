r"""The state of the braked walker and the record of a run (:func:`.dynamics.advance`).

:class:`DynamicState` is the Cartesian pose, the two wheel speeds and which wheels are held;
:class:`DynamicRecord` samples it over time (poses ``(T, 3)`` in m and rad, wheel speeds
``(T, 2)`` in rad/s); :func:`concatenate` joins consecutive records.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from friwalk_verify.brakes.rolling import body_velocity
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["DynamicState", "DynamicRecord", "concatenate"]


@dataclass(frozen=True, kw_only=True)
class DynamicState:
    """An instant of the dynamic model (SI units: s, m, rad, rad/s)."""

    t: float
    x: float
    y: float
    theta: float
    wheel_speeds: tuple[float, float]
    held: tuple[bool, bool] = (False, False)
    distance: float = 0.0  #: travelled distance ``int |v| dt`` (m), exact per event-free piece


@dataclass(frozen=True, kw_only=True, repr=False)
class DynamicRecord(Serialised, ArrayFields):
    """A sampled run of the dynamic model.

    Attributes
    ----------
    ts : ndarray, shape (T,)
        Times in s.
    poses : ndarray, shape (T, 3)
        ``(x, y, theta)`` in m and rad.
    wheel_speeds : ndarray, shape (T, 2)
        ``(alpha_dot_r, alpha_dot_l)`` in rad/s.
    held : ndarray of bool, shape (T, 2)
        Whether each wheel is held.
    """

    JSON_FIELDS = ("ts", "poses", "wheel_speeds", "held")

    ts: np.ndarray
    poses: np.ndarray
    wheel_speeds: np.ndarray
    held: np.ndarray

    def velocity(self, params: WalkerParameters) -> tuple[np.ndarray, np.ndarray]:
        """``(v, omega)`` at every sample."""
        return body_velocity(self.wheel_speeds, params)


def concatenate(records: list[DynamicRecord]) -> DynamicRecord:
    """Join consecutive records, dropping each repeated first sample."""
    parts = [records[0]] + [
        DynamicRecord(ts=r.ts[1:], poses=r.poses[1:], wheel_speeds=r.wheel_speeds[1:],
                      held=r.held[1:])
        for r in records[1:]
    ]
    return DynamicRecord(
        ts=np.concatenate([p.ts for p in parts]),
        poses=np.concatenate([p.poses for p in parts]),
        wheel_speeds=np.concatenate([p.wheel_speeds for p in parts]),
        held=np.concatenate([p.held for p in parts]),
    )
