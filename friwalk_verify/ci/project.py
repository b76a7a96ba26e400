r"""The data model of a project file: its candidates and the properties each requires.

Frozen records built by :mod:`friwalk_verify.ci.config` from a validated ``friwalk.toml`` (or the
``[tool.friwalk-verify]`` table of ``pyproject.toml``): a :class:`ProjectConfig` holds
:class:`Candidate` objects, each with its :class:`Requirement` list.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["PROPERTIES", "BOOLEAN_PROPERTIES", "LOWER_BOUNDED", "BAND_KEYS",
           "SAMPLED_PROPERTIES", "Requirement", "Candidate", "ProjectConfig"]


#: The properties a candidate may require, in the order they are evaluated and reported.
PROPERTIES: Final[tuple[str, ...]] = (
    "verified",
    "feasible",
    "turn_demand_margin",
    "converged_fraction",
    "switching_rate",
    "length_ratio",
    "band_within",
    "tolerates_delay",
    "min_rate",
    "tolerates_speed",
    "tolerates_curvature",
)
#: Properties required as ``true`` / ``false`` (no bound).
BOOLEAN_PROPERTIES: Final = ("verified", "feasible")
#: Properties whose bound is a minimum (the others' is a maximum).
LOWER_BOUNDED: Final = ("turn_demand_margin", "converged_fraction", "tolerates_delay",
                        "tolerates_speed", "tolerates_curvature")
#: Band properties (certified, friwalk_verify.certify.band.certificate): extra keys they accept.
BAND_KEYS: Final[dict[str, tuple[str, ...]]] = {
    "band_within": ("rate",),
    "tolerates_delay": ("rate", "band_limit"),
    "min_rate": ("band_limit",),
    "tolerates_speed": ("rate", "band_limit"),
    "tolerates_curvature": ("rate", "band_limit"),
}
#: Properties measured on sampled initial states (``samples``, ``seed``, ranges).
SAMPLED_PROPERTIES: Final = ("converged_fraction", "switching_rate", "length_ratio")


# --------------------------------------------------------------------------------------------
# The data model
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class Requirement:
    """One required property of a candidate.

    Attributes
    ----------
    name : str
        One of :data:`PROPERTIES`.
    bound : float or None
        ``None`` for ``verified`` / ``feasible``; a minimum for ``turn_demand_margin`` and
        ``converged_fraction``; a maximum for ``switching_rate`` (steady-state switches per
        second in sampled-data mode, at most ``sample_rate``) and ``length_ratio`` (path length
        to convergence over the minimum length, ``optimal.dubins_line``); ``band_within``: a
        maximum certified lateral band in m at ``sample_rate``; ``tolerates_delay``: a delay in
        s at which the band must be certified; ``min_rate``: a rate in Hz at which the band
        must be certified; ``tolerates_speed``: a top walking speed in m/s up to which (from
        the walker's speed) the band must be certified for every speed in the range, free
        within a sample; ``tolerates_curvature``: a path curvature bound in 1/m at which the
        band must be certified (all within ``band_limit`` m).
    samples, seed : int
        Sample size and seed of the sampled properties (``0`` / unused otherwise).
    sample_rate : float or None
        Controller sample rate in Hz, for ``switching_rate``.
    l_range, theta_range : tuple of float or None
        Box the initial states ``(l_tilde, theta_tilde)`` are drawn from (sampled properties);
        default: the candidate's domain and ``[-pi, pi)``.
    line : int or None
        Where the requirement is written, for messages.
    timeout : float or None
        Time budget (s) of this property (its table's ``timeout``, else the candidate's);
        undecided in time means inconclusive.
    """

    name: str
    bound: float | None = None
    samples: int = 0
    seed: int = 0
    sample_rate: float | None = None
    l_range: tuple[float, float] | None = None
    theta_range: tuple[float, float] | None = None
    band_limit: float | None = None
    line: int | None = None
    timeout: float | None = None

    @property
    def lower(self) -> bool:
        """Whether the bound is a minimum (else a maximum, or none)."""
        return self.name in LOWER_BOUNDED

    def bound_text(self) -> str:
        """``"verified"``, ``">= 0.1"``, ``"<= 2"``: the requirement as a table cell."""
        if self.name == "verified":
            return "verified"
        if self.name == "feasible":
            return "feasible"
        return f"{'>=' if self.lower else '<='} {self.bound:g}"

    def initial_states(self) -> np.ndarray:
        """Initial states ``(samples, 2)``, uniform in the box ``l_range x theta_range``.

        Deterministic: :func:`friwalk_verify.model.sampling.sample_initial_states` with
        ``design="uniform"`` (``numpy.random.default_rng(seed)``).
        """
        from friwalk_verify.model.sampling import sample_initial_states

        assert self.l_range is not None and self.theta_range is not None
        return sample_initial_states(self.samples, seed=self.seed, domain_l=self.l_range,
                                     domain_theta=self.theta_range, design="uniform")


@dataclass(frozen=True, kw_only=True)
class Candidate:
    """A named approach function and what CI requires of it.

    Attributes
    ----------
    name : str
        Unique within the project.
    delta : ApproachFunction
        ``delta(l_tilde)``; the walker is steered to ``theta_tilde = -delta`` (conventions).
    domain : tuple of float
        ``(low, high)``, the ``l_tilde`` interval of the claims.
    curvature : float or None
        Bound ``|c| <= curvature`` (1/m) on the path curvature (normalised ``kappa = c R``);
        ``None`` is a straight path.
    expect : str
        ``"pass"``, or ``"fail"`` when at least one requirement is expected to fail.
    requirements : tuple of Requirement
        In the order of :data:`PROPERTIES`.
    """

    name: str
    delta: ApproachFunction
    domain: tuple[float, float]
    curvature: float | None
    expect: str
    requirements: tuple[Requirement, ...]
    line: int | None = None


@dataclass(frozen=True, kw_only=True)
class ProjectConfig:
    """A whole project file, validated."""

    source: str
    params: WalkerParameters
    seed: int
    samples: int
    candidates: tuple[Candidate, ...]
