r"""The user's walker and requirements, validated once (the input of :func:`~.run.design`).

Everything is in physical units (m, m/s, Hz, s, rad, 1/m) except the domain of starts, which
is in the normalised :math:`\tilde l = l / R` of the closed-loop certificate (conventions.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument, check_domain, check_finite
from friwalk_verify.model.controller_settings import ControllerSettings

__all__ = ["DesignRequirements"]


@dataclass(frozen=True, kw_only=True)
class DesignRequirements(ControllerSettings):
    """What the design must satisfy.

    Attributes
    ----------
    turning_radius : float
        ``R`` in m (the rear axle is ``2R`` long).
    rate, speed, delay, noise_l, noise_theta, curvature
        The controller rate and the disturbances, the six settings of
        :class:`~friwalk_verify.model.controller_settings.ControllerSettings` (units and defaults
        there), checked by :meth:`band_settings`.
    band_limit : float
        How far from the path the walker may stray once on it, m (``0 < limit <= R/2``).
    domain : (float, float)
        Starts :math:`\\tilde l \\in [lo, hi]` (normalised), every heading.
    """

    #: The JSON (and ``friwalk.toml``) order: the walker, its settings, the requirements.
    JSON_FIELDS = ("turning_radius", "speed", "rate", "delay", "noise_l", "noise_theta",
                   "curvature", "band_limit", "domain")

    turning_radius: float = 0.3
    band_limit: float = 0.02
    domain: tuple[float, float] = (-10.0, 10.0)

    def __post_init__(self) -> None:
        R = check_finite("turning_radius", self.turning_radius)
        if not 0.05 <= R <= 5.0:
            raise InvalidArgument("turning_radius", self.turning_radius, "R in [0.05, 5] m")
        try:
            lo, hi = (float(v) for v in self.speed)
        except (TypeError, ValueError):
            raise InvalidArgument("speed", self.speed, "a pair (v_lo, v_hi) in m/s") from None
        object.__setattr__(self, "speed", (lo, hi))
        lo_d, hi_d = check_domain("domain", self.domain, limit=1e3)
        if not lo_d < 0 < hi_d:
            raise InvalidArgument("domain", self.domain, "an interval of l~ containing 0 "
                                  "(the path itself)")
        object.__setattr__(self, "domain", (lo_d, hi_d))
        limit = check_finite("band_limit", self.band_limit)
        if not 0 < limit <= 0.5 * R:
            raise InvalidArgument("band_limit", self.band_limit,
                                  f"a lateral limit in (0, R/2 = {0.5 * R:g}] m")
        settings = self.band_settings()  # rate, speed, delay, noise, curvature checked there
        if settings.noise_l >= limit:
            raise InvalidArgument("band_limit", self.band_limit,
                                  f"a limit above the noise on l ({self.noise_l:g} m): the "
                                  "requirements contradict each other")
        kappa = self.curvature * R
        big = max(-self.region[0], self.region[1])  # the reach region of the closed-loop claim
        if kappa * big >= 1.0:
            raise InvalidArgument("curvature", self.curvature,
                                  f"a bound with K*R*(max|l~| + 2) < 1 on the domain "
                                  f"[{lo_d:g}, {hi_d:g}] (K < {1 / (R * big):.3g} 1/m), or a "
                                  "smaller domain: the path frame is singular")

    @property
    def params(self) -> WalkerParameters:
        """The walker (``axle_length = 2R``, ``speed = v_hi``)."""
        return WalkerParameters(axle_length=2.0 * self.turning_radius, speed=self.speed[1])

    @property
    def kappa(self) -> float:
        """Normalised curvature bound ``K R``."""
        return self.curvature * self.turning_radius

    @property
    def region(self) -> tuple[float, float]:
        """The reach region of the closed-loop claim (the domain widened by 2 each side)."""
        from friwalk_verify.certify.closed_loop.certificate import reach_region

        return reach_region(self.domain)

    def band_settings(self) -> Any:
        """The :class:`~friwalk_verify.certify.band.step_map.BandSettings` of the band."""
        from friwalk_verify.certify.band.step_map import BandSettings

        return BandSettings(**self.controller_settings(), params=self.params)

    def seconds(self, tau: float | None) -> float | None:
        """Normalised time ``tau`` in seconds at the lowest speed, ``tau R / v_lo``."""
        if tau is None or not math.isfinite(tau):
            return None
        return tau * self.turning_radius / self.speed[0]

