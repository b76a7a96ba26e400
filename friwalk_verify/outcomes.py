"""Outcomes are data: every claim the toolkit makes says how it was obtained.

The one outcome vocabulary of the package (ground floor; imports nothing of ours):

* :class:`Status` -- how one claim was obtained (proved / refuted / inconclusive / sampled
  evidence / not run); an :class:`Outcome` carries it with the method, a margin and, for a
  refutation, the counterexample;
* :class:`Verdict` -- the verdict of ``verify`` on a whole δ (verified / refuted / inconclusive);
* :class:`PropertyOutcome` -- a ``ci`` property under its candidate's expectation (passed /
  failed / xfailed / xpassed / error, pytest's words);
* the exit codes of the ``friwalk-verify`` command (:data:`EXIT_OK` ... :data:`EXIT_INTERRUPTED`);
* the one serialisation of results: :func:`json_ready` and :func:`to_dict` (the fields of a
  frozen dataclass, enums by value, nested results by their own ``to_dict``), and the mixin
  :class:`Serialised` that gives a result class its ``to_dict()``.

Exceptions are for misuse and bugs only.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

__all__ = [
    "Status",
    "Outcome",
    "Verdict",
    "PropertyOutcome",
    "EXIT_OK",
    "EXIT_REFUTED",
    "EXIT_INPUT_ERROR",
    "EXIT_INCONCLUSIVE",
    "EXIT_INTERNAL_ERROR",
    "EXIT_INTERRUPTED",
    "JSON_SCHEMA_VERSION",
    "SCHEMA_NAMES",
    "json_schema",
    "json_ready",
    "to_dict",
    "Serialised",
]

#: Exit status: success, verified, every required property holds.
EXIT_OK = 0
#: Exit status: refuted, or a required property failed.
EXIT_REFUTED = 1
#: Exit status: bad input (one line on stderr, no traceback; argparse's own code too).
EXIT_INPUT_ERROR = 2
#: Exit status: inconclusive (neither proved nor refuted).
EXIT_INCONCLUSIVE = 3
#: Exit status: internal error, a bug (an unexpected exception; ``EX_SOFTWARE`` of sysexits.h).
EXIT_INTERNAL_ERROR = 70
#: Exit status: interrupted by the user (Ctrl-C; 128 + SIGINT, as a shell reports it).
EXIT_INTERRUPTED = 130

#: Version of the JSON outputs of ``check``, ``simulate`` and ``ci`` (the ``schema_version``
#: key; schemas shipped in the package, :func:`json_schema`).  A new optional key keeps it; a
#: removed or renamed key, or a changed meaning, bumps it.
JSON_SCHEMA_VERSION = "1"

#: Names of the JSON Schemas shipped in ``friwalk_verify/schemas/NAME.json``: the outputs of
#: ``check --json``, ``ci --json FILE`` and ``simulate --json``.
SCHEMA_NAMES = ("check", "ci", "design", "robustness", "simulate")


def json_schema(name: str) -> str:
    """The text of the JSON Schema (draft 2020-12) of one output, as installed with the package.

    Found with :mod:`importlib.resources`, so it works from a wheel as from the checkout.

    Parameters
    ----------
    name : str
        One of :data:`SCHEMA_NAMES`.

    Raises
    ------
    ValueError
        ``name`` is not one of :data:`SCHEMA_NAMES`.

    Examples
    --------
    >>> import json
    >>> json.loads(json_schema("check"))["properties"]["schema_version"]["const"]
    '1'
    """
    from importlib.resources import files

    if name not in SCHEMA_NAMES:
        raise ValueError(f"schema name={name!r}: expected one of {', '.join(SCHEMA_NAMES)}")
    return (files("friwalk_verify") / "schemas" / f"{name}.json").read_text(encoding="utf-8")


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


class Verdict(enum.StrEnum):
    """The verdict of :func:`friwalk_verify.verify` on one δ (a ``str``, so JSON is unchanged).

    * ``VERIFIED``: every stability obligation is proved;
    * ``REFUTED``: one of them is refuted (with its counterexample);
    * ``INCONCLUSIVE``: otherwise.

    Examples
    --------
    >>> Verdict("verified") is Verdict.VERIFIED, Verdict.REFUTED == "refuted"
    (True, True)
    >>> Verdict.INCONCLUSIVE.exit_code
    3
    """

    VERIFIED = "verified"
    REFUTED = "refuted"
    INCONCLUSIVE = "inconclusive"

    @property
    def exit_code(self) -> int:
        """The command's exit status for this verdict (0, 1 or 3)."""
        return {Verdict.VERIFIED: EXIT_OK, Verdict.REFUTED: EXIT_REFUTED}.get(
            self, EXIT_INCONCLUSIVE)

    @property
    def status(self) -> Status:
        """The :class:`Status` of a claim resting on this verdict (verified is proved)."""
        return {Verdict.VERIFIED: Status.PROVED, Verdict.REFUTED: Status.REFUTED}.get(
            self, Status.INCONCLUSIVE)


class PropertyOutcome(enum.StrEnum):
    """A ``ci`` property under its candidate's ``expect`` (pytest's words; a ``str``).

    ``PASSED`` and ``FAILED`` under ``expect = "pass"``; ``XFAILED`` (failed, as expected) and
    ``XPASSED`` (every property of an expected-to-fail candidate passed) under
    ``expect = "fail"``; ``ERROR`` when the property could not be evaluated, never a pass.
    """

    PASSED = "passed"
    FAILED = "failed"
    XFAILED = "xfailed"
    XPASSED = "xpassed"
    ERROR = "error"


def json_ready(value: Any) -> Any:
    """Turn numpy scalars/arrays, nested containers and results (anything with a ``to_dict``)
    into JSON-ready Python values."""
    if isinstance(value, Mapping):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_ready(v) for v in value]
    if callable(getattr(value, "to_dict", None)):
        return json_ready(value.to_dict())
    if hasattr(value, "tolist"):
        return json_ready(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None  # JSON has no infinity or NaN: null (each field documents what it means)
    if isinstance(value, enum.Enum):
        return value.value
    return value


def to_dict(result: Any, names: Sequence[str] | None = None) -> dict[str, Any]:
    """The JSON-ready dict of a dataclass: the fields ``names`` (default: every field, in
    declaration order), each through :func:`json_ready`.

    Examples
    --------
    >>> @dataclass(frozen=True)
    ... class Claim:
    ...     status: Status
    ...     where: tuple[float, float]
    ...     why: Outcome
    >>> to_dict(Claim(Status.PROVED, (0.0, math.inf), Outcome(status=Status.PROVED, method="m")))
    {'status': 'proved', 'where': [0.0, None], 'why': {'status': 'proved', 'method': 'm', ...}}
    >>> to_dict(Claim(Status.REFUTED, (1.0, 2.0), None), ["where"])
    {'where': [1.0, 2.0]}
    """
    keys = [f.name for f in fields(result)] if names is None else names
    return {k: json_ready(getattr(result, k)) for k in keys}


class Serialised:
    """Mixin of a result dataclass: ``to_dict()`` is :func:`to_dict` of :attr:`JSON_FIELDS`."""

    #: The fields serialised, in order (``None``: every field).
    JSON_FIELDS: ClassVar[tuple[str, ...] | None] = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (:func:`friwalk_verify.outcomes.to_dict` of :attr:`JSON_FIELDS`)."""
        return to_dict(self, self.JSON_FIELDS)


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
            "margin": json_ready(self.margin),
            "counterexample": json_ready(self.counterexample),
            "detail": self.detail,
            **({"extra": json_ready(self.extra)} if self.extra else {}),
            **({"scope": self.scope} if self.scope else {}),
        }
