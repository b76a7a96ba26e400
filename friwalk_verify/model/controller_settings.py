"""The six controller settings of a sampled walker: its rate and its set-valued disturbances.

One source of truth (names, units, defaults) for the three places that take them:

* :class:`friwalk_verify.certify.band.step_map.BandSettings`, which adds the walker and checks
  them against the band certificate's limits;
* :class:`friwalk_verify.hybrid.disturbed.Disturbances`, the simulator's settings, which adds
  the noise model and the seed and checks them more loosely (the observed failures of
  ``robustness`` lie beyond the certificate's limits);
* :class:`friwalk_verify.design.requirements.DesignRequirements`, which adds the requirements.

Light on purpose (no python-flint, no numpy): ``design`` reads it when it parses the user's
requirements.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from friwalk_verify.outcomes import Serialised

__all__ = ["ControllerSettings"]


@dataclass(frozen=True, kw_only=True)
class ControllerSettings(Serialised):
    """Controller rate and disturbances, in physical units (checked by each subclass).

    Attributes
    ----------
    rate : float
        Controller rate ``f`` in Hz.
    speed : tuple of float
        Walking speed range ``(v_lo, v_hi)`` in m/s, ``0 < v_lo <= v_hi <= 5`` (forward walking).
    delay : float
        Input delay ``d`` in s, ``0 <= d < MAX_QUEUE / f``.
    noise_l, noise_theta : float
        Bounds of the measurement error on ``l`` (m) and ``theta_tilde`` (rad).
    curvature : float
        Bound ``K`` (1/m) of the path curvature, ``|c(s)| <= K``.
    """

    rate: float = 50.0
    speed: tuple[float, float] = (0.5, 0.5)
    delay: float = 0.0
    noise_l: float = 0.0
    noise_theta: float = 0.0
    curvature: float = 0.0

    def controller_settings(self) -> dict[str, Any]:
        """The six settings by name (the keywords of a ``ControllerSettings`` subclass).

        Examples
        --------
        >>> ControllerSettings(rate=20.0).controller_settings()["rate"]
        20.0
        """
        return {f.name: getattr(self, f.name) for f in fields(ControllerSettings)}
