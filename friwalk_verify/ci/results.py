r"""The results of ``friwalk-verify ci``: one :class:`PropertyResult` per property of a candidate,
gathered into a :class:`CandidateResult` per candidate and a :class:`ProjectResult` per file.

Each serialises to the ``ci --json`` objects (non-finite numbers become ``"inf"``/``null``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from friwalk_verify.outcomes import JSON_SCHEMA_VERSION, PropertyOutcome, Serialised, Status

__all__ = ["PropertyResult", "CandidateResult", "ProjectResult"]


@dataclass(frozen=True, kw_only=True)
class PropertyResult(Serialised):
    """One property of one candidate.

    Attributes
    ----------
    candidate, name : str
        The candidate and the property (one of ``project_config.PROPERTIES``).
    measured : float, str or None
        The measured value (``None`` when it could not be measured).
    measured_text, bound : str
        Both as table cells, e.g. ``"0.1645"`` and ``">= 0.1"``.
    passed : bool
        Whether the requirement holds (``False`` for an error).
    error : bool
        The property could not be evaluated (missing module, a solver or simulator failure).
    status : Status
        How ``measured`` was obtained.
    method, detail : str
        The routine(s) used, and one or two sentences of context (counterexample, sample).
    outcome : PropertyOutcome or str
        A :class:`~friwalk_verify.outcomes.PropertyOutcome` (a ``str``): ``"passed"``,
        ``"failed"``, ``"xfailed"`` (failed in an expected-to-fail candidate), ``"xpassed"`` (in
        an expected-to-fail candidate none of whose properties failed), or ``"error"``; ``""``
        until set by :func:`~friwalk_verify.ci.properties.evaluate_candidate`.
    """

    candidate: str
    name: str
    measured: float | str | None
    measured_text: str
    bound: str
    passed: bool
    error: bool
    status: Status
    method: str
    detail: str = ""
    line: int | None = None
    outcome: PropertyOutcome | str = ""

    #: The ``ci --json`` object of a property (``name`` is its ``property`` key).
    JSON_FIELDS = ("candidate", "name", "measured", "bound", "passed", "error", "status", "method",
                   "detail", "outcome")
    JSON_KEYS = {"name": "property"}


@dataclass(frozen=True, kw_only=True)
class CandidateResult(Serialised):
    """All properties of one candidate, and its verdict under ``expect``.

    ``ok`` is ``True`` when no property errored and either ``expect == "pass"`` and every
    property passed, or ``expect == "fail"`` and at least one failed (strict, like pytest's
    ``xfail(strict=True)``).
    """

    name: str
    expect: str
    delta: str
    properties: tuple[PropertyResult, ...]

    #: The ``ci --json`` object of a candidate (properties by their ``to_dict``).
    JSON_FIELDS = ("name", "delta", "expect", "ok", "properties")

    @property
    def ok(self) -> bool:
        if any(p.error for p in self.properties):
            return False
        failed = any(not p.passed for p in self.properties)
        return failed if self.expect == "fail" else not failed


@dataclass(frozen=True, kw_only=True)
class ProjectResult(Serialised):
    """Every candidate of a project file; ``ok`` when every candidate is."""

    source: str
    candidates: tuple[CandidateResult, ...]

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.candidates)

    @property
    def properties(self) -> tuple[PropertyResult, ...]:
        return tuple(p for c in self.candidates for p in c.properties)

    #: The version of the ``ci --json`` output.
    schema_version: ClassVar[str] = JSON_SCHEMA_VERSION
    #: The ``ci --json`` object.
    JSON_FIELDS = ("schema_version", "source", "ok", "candidates")
