r"""The result of the closed-loop certificate (the ``closed_loop`` object of ``check``).

:class:`ClosedLoopCertificate` says what was decided, how, on which set, and -- when
undecided -- where, why and what to try; :func:`reach_region` is the set of the claim.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from friwalk_verify.outcomes import Outcome, Serialised, Status

__all__ = ["ClosedLoopCertificate", "reach_region", "not_decided", "METHOD", "EFFORT",
           "MAX_EFFORT"]

#: Default work budget (``effort``) of the box cover, in arc enclosures: it decides
#: pi/2*tanh(2*l) (about 1,250) with room; the wall-clock timeout is only a backstop, so the
#: answer is the same on every machine.
EFFORT = 2500
#: Largest accepted effort (a run of about an hour on one core).
MAX_EFFORT = 200_000

METHOD = (
    "interval arithmetic (python-flint arb): certified manifold cells, closed-form arc "
    "enclosures to the first switching surface, certified refutations"
)


@dataclass(frozen=True, kw_only=True)
class ClosedLoopCertificate(Serialised):
    """Outcome of :func:`certify_closed_loop` (the ``closed_loop`` object of ``check``).

    Attributes
    ----------
    status : Status
        ``PROVED`` (every start of the domain converges), ``REFUTED`` (certified
        counterexample) or ``INCONCLUSIVE`` (see ``undecided_boxes`` and ``detail``).
    method : str
        How it was decided (``"lemma"`` or ``"box cover"`` is named in ``detail``).
    domain : (float, float)
        :math:`[\\tilde l_{lo}, \\tilde l_{hi}]`; headings cover :math:`[-\\pi, \\pi)`.
    region : (float, float)
        The reach region :math:`R` of the claim.
    ball : float
        Radius ε of the ball :math:`|\\tilde l| \\le \\varepsilon` on the manifold.
    boxes_decided, boxes_undecided : int
        Start boxes of :math:`D` decided / left undecided (the lemma decides :math:`D` as one box).
    manifold_cells : int
        Certified cells of the manifold.
    basin : (float, float) or None
        Sliding basin of the origin on :math:`M`.
    reaching_time_bound : float or None
        Certified bound of the normalised time τ to reach the basin on :math:`M`.
    ball_time_bound : float or None
        Certified bound of τ from the start to the ball (reaching + sliding).
    switch_bound : int or None
        Bound on the switching events before sliding to the origin.
    counterexample : mapping or None
        For ``REFUTED``: ``kind`` (``"equilibrium"`` or ``"leaves region"``), the start, and
        the certified values.
    undecided_boxes : tuple of (l_lo, l_hi, theta_lo, theta_hi)
        Start boxes left undecided (at most 200 listed, by :func:`certify_closed_loop`;
        ``boxes_undecided`` counts them all).
    detail : str
        One or two sentences naming the argument and the set of the claim.
    elapsed : float
        Seconds taken.
    effort, evaluations : int
        The work budget (arc enclosures) and the work done.
    backstop : bool
        The wall-clock backstop fired before the work budget was spent (then which boxes are
        undecided depends on the machine's speed).
    undecided_regions : tuple of (l_lo, l_hi, theta_lo, theta_hi)
        The undecided boxes grouped into a few ranges (a cover of them).
    reasons : mapping of str to int
        Why nodes of the transition graph were left undecided, by step.
    proved_subdomain : (float, float) or None
        For ``INCONCLUSIVE``: the widest :math:`[a, b] \\subseteq` domain whose every start
        box was decided: every start in :math:`[a, b] \\times [-\\pi, \\pi)` is proved to stay
        in ``region`` and converge.
    suggestion : str
        For ``INCONCLUSIVE``: what to try.
    """

    status: Status
    method: str
    domain: tuple[float, float]
    region: tuple[float, float]
    ball: float
    boxes_decided: int = 0
    boxes_undecided: int = 0
    manifold_cells: int = 0
    basin: tuple[float, float] | None = None
    reaching_time_bound: float | None = None
    ball_time_bound: float | None = None
    switch_bound: int | None = None
    counterexample: Mapping[str, Any] | None = None
    undecided_boxes: tuple[tuple[float, float, float, float], ...] = field(default=())
    detail: str = ""
    elapsed: float = 0.0
    kappa_max: float = 0.0
    effort: int = EFFORT
    evaluations: int = 0
    backstop: bool = False
    undecided_regions: tuple[tuple[float, float, float, float], ...] = field(default=())
    reasons: Mapping[str, int] = field(default_factory=dict)
    proved_subdomain: tuple[float, float] | None = None
    suggestion: str = ""

    #: The ``closed_loop`` object of ``check``: the fields and the claim, in this order.
    JSON_FIELDS = ("status", "method", "claim", "kappa_max", "domain", "region", "ball",
                   "boxes_decided", "boxes_undecided", "manifold_cells", "basin",
                   "reaching_time_bound", "ball_time_bound", "switch_bound", "counterexample",
                   "undecided_boxes", "detail", "_elapsed_ms", "effort", "evaluations",
                   "backstop", "undecided_regions", "_sorted_reasons", "proved_subdomain",
                   "suggestion")
    JSON_KEYS = {"_elapsed_ms": "elapsed", "_sorted_reasons": "reasons"}

    def outcome(self) -> Outcome:
        """The certificate as an :class:`~friwalk_verify.outcomes.Outcome`."""
        return Outcome(
            status=self.status, method=self.method, counterexample=self.counterexample,
            detail=self.detail,
        )

    @property
    def claim(self) -> str:
        """What a proof claims, in words (the ``claim`` key of the JSON)."""
        return ("every start in domain x [-pi, pi) stays in region x [-pi, pi) and converges "
                "to the origin (exact semantics; paths: "
                + (f"every path with |kappa| <= {self.kappa_max:g}" if self.kappa_max else
                   "straight") + ")")

    @property
    def _elapsed_ms(self) -> float:
        """``elapsed`` to the millisecond (the ``elapsed`` key of the JSON)."""
        return round(self.elapsed, 3)

    @property
    def _sorted_reasons(self) -> dict[str, int]:
        """``reasons`` by name (the ``reasons`` key of the JSON)."""
        return dict(sorted(self.reasons.items()))


def reach_region(domain: tuple[float, float]) -> tuple[float, float]:
    """The reach region :math:`R = [\\min(\\tilde l_{lo}, 0) - 2, \\max(\\tilde l_{hi}, 0) + 2]`.

    A turning arc is a circle of normalised radius 1, so no start of the domain leaves
    :math:`R` before it reaches the manifold under the one-revolution lemma (h.3).
    """
    return (min(float(domain[0]), 0.0) - 2.0, max(float(domain[1]), 0.0) + 2.0)


def not_decided(
    domain: tuple[float, float], *, kappa_max: float = 0.0, detail: str, ball: float = 1e-3
) -> ClosedLoopCertificate:
    """The inconclusive certificate of a closed loop that was not attempted (``detail``: why)."""
    lo, hi = float(domain[0]), float(domain[1])
    return ClosedLoopCertificate(
        status=Status.INCONCLUSIVE, method=METHOD, domain=(lo, hi),
        region=reach_region((lo, hi)), ball=ball, kappa_max=kappa_max, detail=detail,
    )
