"""Outcomes are data: every claim the toolkit makes says how it was obtained.

A check returns an :class:`Outcome`: a :class:`Status` (proved / refuted / inconclusive /
sampled evidence / not run), the method that produced it, an optional margin and, for a
refutation, the counterexample.  Exceptions are for misuse and bugs only.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Status", "Outcome"]


class Status(enum.Enum):
    """How much a claim is worth.

    * ``PROVED``: symbolic proof, or an interval-arithmetic certificate;
    * ``REFUTED``: a concrete counterexample is attached;
    * ``ARGUED``: a human argument written in the proof, not machine-checked (never counted
      as proved);
    * ``INCONCLUSIVE``: neither; the ``detail`` says why;
    * ``SAMPLED``: evidence from samples or simulation, never a proof;
    * ``NOT_RUN``: the check was not run (the ``detail`` says why).
    """

    PROVED = "proved"
    REFUTED = "refuted"
    ARGUED = "argued"
    INCONCLUSIVE = "inconclusive"
    SAMPLED = "sampled evidence"
    NOT_RUN = "not run"


def _plain(value: Any) -> Any:
    """Turn numpy scalars/arrays and nested containers into JSON-ready Python values."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):
        return _plain(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, enum.Enum):
        return value.value
    return value


@dataclass(frozen=True, kw_only=True)
class Outcome:
    """The result of one check.

    Attributes
    ----------
    status : Status
        The verdict.
    method : str
        How it was obtained, e.g. ``"symbolic (sympy simplify)"`` or
        ``"interval arithmetic (python-flint arb), branch and bound"``.
    margin : float or None
        A signed margin where meaningful (positive = satisfied with room), else ``None``.
    counterexample : mapping or None
        For ``REFUTED``: the point (and values there) that refutes the claim.
    detail : str
        One or two sentences: why inconclusive, what was sampled, what the margin means.
    extra : mapping
        Further data (e.g. a sampled cross-check).
    scope : str
        The set on which a proved claim holds, e.g. ``"[-10, 10] \\ {0}"`` or
        ``"[-10, 10] (origin by the Taylor argument)"`` (empty: not stated).
    """

    status: Status
    method: str
    margin: float | None = None
    counterexample: Mapping[str, Any] | None = None
    detail: str = ""
    extra: Mapping[str, Any] = field(default_factory=dict)
    scope: str = ""

    def __post_init__(self) -> None:
        if self.status is Status.REFUTED and self.counterexample is None:
            raise ValueError("a REFUTED outcome must carry its counterexample")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (``status`` is the enum's string value)."""
        return {
            "status": self.status.value,
            "method": self.method,
            "margin": _plain(self.margin),
            "counterexample": _plain(self.counterexample),
            "detail": self.detail,
            **({"extra": _plain(self.extra)} if self.extra else {}),
            **({"scope": self.scope} if self.scope else {}),
        }
