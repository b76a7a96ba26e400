r"""The settings and the result of the δ synthesis (:func:`.synthesis.synthesize_delta`).

:class:`SynthesisSettings` fixes the LP's grid and solver; :class:`SynthesisResult` holds the
optimal knots, the exported text of δ, the sampled and certified turn demand, and the
verification outcome (proved only by the interval certificate of ``check``, never by the LP).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import ArrayFields, Outcome, Serialised, SolverStatus, Status

__all__ = ["SynthesisSettings", "SynthesisResult"]


@dataclass(frozen=True, kw_only=True)
class SynthesisSettings:
    """Grid and objective of the synthesis.

    Attributes
    ----------
    knots : int
        Number of knots on ``[0, L]``, spaced quadratically (``x_j = L (j/n)^2``): dense near
        the origin, where ``delta`` rises fastest.
    delta_max : float
        Upper bound on ``delta`` (rad), in ``(0, pi/2]``: ``pi/2`` (perpendicular) is the
        fastest approach rate ``|l'| = sin(delta)``.
    tail_gap : float
        Where the LP saturates at ``delta_max``, the export rises linearly from
        ``delta_max - tail_gap`` to ``delta_max`` over ``[0, L]`` instead (rad), so that
        ``delta' > 0`` strictly.
    solver : str
        cvxpy solver name; the default HiGHS (simplex) returns a vertex, so few slope changes.
    """

    knots: int = 31
    tail_gap: float = 0.02
    delta_max: float = math.pi / 2
    solver: str = "HIGHS"

    def __post_init__(self) -> None:
        if isinstance(self.knots, bool) or not isinstance(self.knots, int) or not (
            2 <= self.knots <= 2000
        ):
            raise InvalidArgument("knots", self.knots, "an integer in [2, 2000]")
        if not 0.0 < self.delta_max <= math.pi / 2:
            raise InvalidArgument("delta_max", self.delta_max, "an angle in (0, pi/2] rad")


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)  # holds arrays: no elementwise ==
class SynthesisResult(Serialised, ArrayFields):
    """Result of :func:`synthesize_delta`.

    Attributes
    ----------
    status : SolverStatus
        ``OPTIMAL``, or a failure (then ``text`` is ``None``): the cvxpy problem status,
        ``INFEASIBLE_AT_ORIGIN``, ``INFEASIBLE_AFTER_REPAIR`` (a piece of the exported
        function cannot meet the bound) or ``EXPRESSION_TOO_LONG``.
    text : str or None
        The synthesised ``delta`` as an expression accepted by ``friwalk-verify check``.
    knots, cos_delta : ndarray
        The LP's knots ``x_j`` and optimal values ``c_j`` of ``cos(delta(x_j))``.
    tan_half : ndarray
        Knot values ``T_j = tan(delta_j/2)`` of the exported function (after the repair sweep).
    objective, exported_objective : float or None
        ``sum_j w_j c_j`` of the LP optimum and of the exported function at the knots (the
        repair can only raise it).
    margin, kappa_max : float
        Required margin and normalised curvature bound.
    max_sampled_turn_demand : float
        ``max |u_eq|`` of the exported expression on a dense grid (a check, not a proof).
    verification : Outcome
        The certified feasibility verdict from :func:`friwalk_verify.check.verify.verify`
        (``NOT_RUN`` if not requested or unavailable).
    report : Any
        The ``VerificationReport`` itself, if run.
    """

    status: SolverStatus
    text: str | None
    knots: np.ndarray
    cos_delta: np.ndarray
    tan_half: np.ndarray
    margin: float
    kappa_max: float
    domain: tuple[float, float]
    objective: float | None
    exported_objective: float | None
    max_sampled_turn_demand: float | None
    verification: Outcome
    report: Any = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> bool:
        """LP optimal and (if run) the certified turn demand bound within ``1 - margin``."""
        return self.status is SolverStatus.OPTIMAL and self.verification.status in (
            Status.PROVED, Status.NOT_RUN)

    #: The JSON object (``text`` is its ``delta`` key; not the report).
    JSON_FIELDS = ("status", "text", "knots", "cos_delta", "tan_half", "margin", "kappa_max",
                   "domain", "objective", "exported_objective", "max_sampled_turn_demand",
                   "verification")
    JSON_KEYS = {"text": "delta"}
