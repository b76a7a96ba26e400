r"""Models of the user's push on the handles: a handle force ``F^h`` and a yaw torque ``N^h``.

The push reaches the wheels as hub torques through eq. ``f2t`` inverted
(:func:`friwalk_verify.brakes.rolling.hub_torques`).  Two models:

* :class:`ConstantPush` -- a constant force along the heading and a constant yaw torque;
* :class:`NoisyPush` -- the same plus seeded Ornstein-Uhlenbeck noise on both, sampled exactly on
  a fixed time grid and held between grid points, so the same seed gives the same push whatever
  times it is queried at;
* :class:`WalkingPush` -- a user who keeps walking: the walking force plus a proportional push
  on the speed error, saturated (a feedback user; the first two ignore the walker's speed).

Every model has ``wrench_at(t, v)`` (the push at time ``t`` when the walker moves at ``v``).

:func:`walking_force` is the force that keeps a free walker at the walking speed ``v`` of
:class:`~friwalk_verify.conventions.WalkerParameters` against rolling resistance alone.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument, check_finite, check_integer, check_real

__all__ = ["ConstantPush", "NoisyPush", "WalkingPush", "Push", "walking_force"]


def walking_force(params: WalkerParameters) -> float:
    r"""Handle force (N) whose free-rolling steady state is the walking speed ``v``.

    Each hub gets ``r F / 2``; a free wheel settles at ``alpha_dot = r F / (2 b_w)``, so
    ``v = r^2 F / (2 b_w)`` and

    .. math:: F_0 = \frac{2 b_w v}{r^2}.

    Examples
    --------
    >>> round(walking_force(WalkerParameters()), 12)   # 2 * 0.01 * 0.5 / 0.1**2 N
    1.0
    """
    if params.rolling_friction <= 0.0:
        raise InvalidArgument(
            "params.rolling_friction", params.rolling_friction, "a positive b_w (else no push"
            " keeps a steady walking speed)"
        )
    if params.speed <= 0.0:
        raise InvalidArgument("params.speed", params.speed, "a forward (positive) speed")
    return 2.0 * params.rolling_friction * params.speed / params.wheel_radius**2


@dataclass(frozen=True, kw_only=True)
class ConstantPush:
    """A constant push.

    Attributes
    ----------
    force : float
        Handle force along the heading, N (positive forward).
    torque : float
        Yaw torque about ``Z_w``, N·m (positive = the user steers left).
    """

    force: float
    torque: float = 0.0

    def __post_init__(self) -> None:
        check_finite("force", self.force)
        check_finite("torque", self.torque)

    def wrench(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``(F^h(t), N^h(t))`` in N and N·m, broadcast to the shape of ``t`` (s)."""
        t = np.asarray(t, dtype=float)
        return np.full(t.shape, float(self.force)), np.full(t.shape, float(self.torque))

    def wrench_at(self, t: float, v: float) -> tuple[float, float]:
        """``(F^h, N^h)`` at time ``t`` (s); the speed ``v`` is ignored."""
        return float(self.force), float(self.torque)

    def describe(self) -> str:
        """One line for reports."""
        return f"constant push F={self.force:.4g} N, N={self.torque:.4g} N·m"


@dataclass(frozen=True, kw_only=True)
class NoisyPush:
    r"""A constant push plus seeded Ornstein-Uhlenbeck noise, held on a grid of ``step`` s.

    On the grid ``t_k = k * step`` the noise obeys the exact OU recursion
    ``n_{k+1} = a n_k + sqrt(1 - a^2) sigma xi_k`` with ``a = exp(-step / correlation_time)``
    and ``n_0 = 0``; ``xi_k`` are standard normals from ``numpy.random.default_rng(seed)``.

    Attributes
    ----------
    force, torque : float
        Mean force (N) and yaw torque (N·m).
    force_std, torque_std : float
        Stationary standard deviations of the noise (N, N·m).
    correlation_time : float
        OU correlation time, s.
    step : float
        Grid spacing, s.
    horizon : float
        Longest time (s) that may be queried; the sequence is drawn once for it.
    seed : int
        Seed of the generator.
    """

    force: float
    torque: float = 0.0
    force_std: float = 0.0
    torque_std: float = 0.0
    correlation_time: float = 0.5
    step: float = 0.01
    horizon: float = 60.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("force", "torque"):
            check_finite(name, getattr(self, name))
        for name in ("force_std", "torque_std"):
            check_real(name, getattr(self, name), low=0.0, expected="a non-negative deviation")
        for name in ("correlation_time", "step", "horizon"):
            check_real(name, getattr(self, name), low=0.0, open_low=True,
                       expected="a positive time in s")
        check_integer("seed", self.seed, 0, expected="a non-negative integer")

    @functools.cached_property
    def _noise(self) -> np.ndarray:
        from scipy.signal import lfilter

        n = int(math.ceil(self.horizon / self.step)) + 1
        xi = np.zeros((n, 2))
        xi[1:] = np.random.default_rng(self.seed).standard_normal((n - 1, 2))
        a = math.exp(-self.step / self.correlation_time)
        out = lfilter([math.sqrt(1.0 - a * a)], [1.0, -a], xi, axis=0)
        return out * np.array([self.force_std, self.torque_std])

    def wrench(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``(F^h(t), N^h(t))`` in N and N·m for times ``t`` in ``[0, horizon]`` s."""
        t = np.asarray(t, dtype=float)
        if np.any(t < 0.0) or np.any(t > self.horizon):
            raise InvalidArgument("t", float(np.max(np.abs(t))), f"times in [0, {self.horizon}] s")
        k = np.floor(t / self.step + 1e-9).astype(int)
        noise = self._noise[k]
        return self.force + noise[..., 0], self.torque + noise[..., 1]

    def wrench_at(self, t: float, v: float) -> tuple[float, float]:
        """``(F^h, N^h)`` at time ``t`` (s); the speed ``v`` is ignored."""
        f, n = self.wrench(np.array(float(t)))
        return float(f), float(n)

    def describe(self) -> str:
        """One line for reports."""
        return (
            f"noisy push F={self.force:.4g}±{self.force_std:.3g} N, "
            f"N={self.torque:.4g}±{self.torque_std:.3g} N·m (OU, T={self.correlation_time} s, "
            f"seed {self.seed})"
        )


@dataclass(frozen=True, kw_only=True)
class WalkingPush:
    r"""A user who keeps walking at ``speed``: ``F = clip(F_0 + gain (speed - v), 0, max_force)``.

    Attributes
    ----------
    speed : float
        The user's walking speed, m/s (> 0).
    base_force : float
        ``F_0``, N: the force that holds ``speed`` against rolling resistance alone
        (:func:`walking_force`).
    gain : float
        N per m/s of speed deficit (>= 0).
    max_force : float
        Saturation, N.
    torque : float
        Constant yaw torque, N·m.
    noise : NoisyPush or None
        Added to the push (use ``force=0, torque=0`` for pure noise): a walking user whose
        force and steering fluctuate.
    """

    speed: float
    base_force: float
    gain: float = 20.0
    max_force: float = 40.0
    torque: float = 0.0
    noise: NoisyPush | None = None

    def __post_init__(self) -> None:
        for name in ("speed", "max_force"):
            if check_finite(name, getattr(self, name)) <= 0.0:
                raise InvalidArgument(name, getattr(self, name), "a positive number")
        for name in ("base_force", "gain"):
            if check_finite(name, getattr(self, name)) < 0.0:
                raise InvalidArgument(name, getattr(self, name), "a non-negative number")
        check_finite("torque", self.torque)
        if self.noise is not None and not isinstance(self.noise, NoisyPush):
            raise InvalidArgument("noise", self.noise, "a NoisyPush or None")

    @classmethod
    def for_walker(cls, params: WalkerParameters, **kw: Any) -> WalkingPush:
        """The user walking at ``params.speed`` (``base_force`` from :func:`walking_force`)."""
        return cls(speed=params.speed, base_force=walking_force(params), **kw)

    def wrench(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The push at the user's own speed (no deficit): ``(F_0, N)``."""
        t = np.asarray(t, dtype=float)
        return np.full(t.shape, float(self.base_force)), np.full(t.shape, float(self.torque))

    def wrench_at(self, t: float, v: float) -> tuple[float, float]:
        """``(F^h, N^h)`` when the walker moves at ``v`` (m/s)."""
        force = self.base_force + self.gain * (self.speed - float(v))
        torque = float(self.torque)
        if self.noise is not None:
            df, dn = self.noise.wrench(np.array(float(t)))
            force, torque = force + float(df), torque + float(dn)
        return float(min(max(force, 0.0), self.max_force)), torque

    def describe(self) -> str:
        """One line for reports."""
        text = (f"walking user v={self.speed:.3g} m/s, F={self.base_force:.3g} N + "
                f"{self.gain:.3g}·(v deficit), ≤{self.max_force:.3g} N, N={self.torque:.3g} N·m")
        if self.noise is not None:
            text += (f", noise ±{self.noise.force_std:.3g} N ±{self.noise.torque_std:.3g} N·m "
                     f"(seed {self.noise.seed})")
        return text


Push = ConstantPush | NoisyPush | WalkingPush
