"""Outcomes are data: every claim the toolkit makes says how it was obtained.

The one outcome vocabulary of the package (ground floor; imports nothing of ours):

* :class:`Status` -- how one claim was obtained (proved / refuted / inconclusive / sampled
  evidence / not run); an :class:`Outcome` carries it with the method, a margin and, for a
  refutation, the counterexample;
* :class:`Verdict` -- the verdict of ``verify`` on a whole δ (verified / refuted / inconclusive);
* :class:`SolverStatus` -- how a numerical optimisation ended (the optimal wing's OCP and
  LP results: ``optimal``, a check of the solution that failed, or the solver's own word);
* :class:`PropertyOutcome` -- a ``ci`` property under its candidate's expectation (passed /
  failed / xfailed / xpassed / error, pytest's words);
* the exit codes of the ``friwalk-verify`` command (:data:`EXIT_OK` ... :data:`EXIT_BROKEN_PIPE`);
* the one serialisation of results: :func:`json_ready` and :func:`to_dict` (the fields of a
  frozen dataclass, enums by value, nested results by their own ``to_dict``), and the mixin
  :class:`Serialised` that gives a result class its ``to_dict()``;
* the one ``repr`` of a result that holds arrays: the mixin :class:`ArrayFields` (an array by
  its dtype and shape, not its values).

Exceptions are for misuse and bugs only.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Collection, Mapping, Sequence
from dataclasses import MISSING, dataclass, field, fields
from typing import Any, ClassVar

__all__ = [
    "Status",
    "Outcome",
    "Verdict",
    "PropertyOutcome",
    "SolverStatus",
    "EXIT_OK",
    "EXIT_REFUTED",
    "EXIT_INPUT_ERROR",
    "EXIT_INCONCLUSIVE",
    "EXIT_INTERNAL_ERROR",
    "EXIT_INTERRUPTED",
    "EXIT_BROKEN_PIPE",
    "JSON_SCHEMA_VERSION",
    "SCHEMA_NAMES",
    "json_schema",
    "json_ready",
    "to_dict",
    "Serialised",
    "ArrayFields",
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
#: Exit status: the reader of stdout went away (``... | head -1``; 128 + SIGPIPE), silently.
EXIT_BROKEN_PIPE = 141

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


class SolverStatus(enum.StrEnum):
    """How a numerical optimisation ended (a ``str``, so JSON is unchanged).

    * ``OPTIMAL``: the solver succeeded and every check of the solution passed;
    * a check of a solution the solver accepted failed: ``DEFECT_CHECK_FAILED`` (the exact
      rollout of the controls misses the origin), ``TUBE_CONSTRAINT_ACTIVE``,
      ``TERMINAL_CHECK_FAILED`` (curved paths);
    * the synthesis stopped before its LP: ``INFEASIBLE_AT_ORIGIN``, ``INFEASIBLE_AFTER_REPAIR``,
      ``EXPRESSION_TOO_LONG``;
    * otherwise the solver's own word, IPOPT's return status (``Maximum_Iterations_Exceeded``,
      ...) or cvxpy's (``infeasible``, ...).  A word not listed here is kept as it is (a
      pseudo-member whose value is that word), never replaced.

    A solved problem is numerical evidence, never a proof.

    Examples
    --------
    >>> SolverStatus("optimal") is SolverStatus.OPTIMAL
    True
    >>> str(SolverStatus("Diverging_Iterates")), SolverStatus("infeasible").name
    ('Diverging_Iterates', 'INFEASIBLE')
    """

    OPTIMAL = "optimal"
    DEFECT_CHECK_FAILED = "Defect_Check_Failed"
    TUBE_CONSTRAINT_ACTIVE = "Tube_Constraint_Active"
    TERMINAL_CHECK_FAILED = "Terminal_Check_Failed"
    INFEASIBLE_AT_ORIGIN = "infeasible_at_origin"
    INFEASIBLE_AFTER_REPAIR = "infeasible_after_repair"
    EXPRESSION_TOO_LONG = "expression_too_long"
    MAXIMUM_ITERATIONS_EXCEEDED = "Maximum_Iterations_Exceeded"
    INFEASIBLE_PROBLEM_DETECTED = "Infeasible_Problem_Detected"
    RESTORATION_FAILED = "Restoration_Failed"
    INFEASIBLE = "infeasible"
    UNBOUNDED = "unbounded"

    @classmethod
    def _missing_(cls, value: object) -> SolverStatus | None:
        """A solver's word not listed: a pseudo-member with that value."""
        if not isinstance(value, str):
            return None
        member = str.__new__(cls, value)
        member._name_ = value
        member._value_ = value
        return member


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


def _at_default(result: Any, name: str, value: Any) -> bool:
    """``value`` is ``None`` or the default of the field ``name`` (an optional key is then
    left out)."""
    if value is None:
        return True
    for f in fields(result):
        if f.name == name:
            if f.default is not MISSING:
                return bool(value == f.default)
            if f.default_factory is not MISSING:
                return bool(value == f.default_factory())
    return False


def to_dict(result: Any, names: Sequence[str] | None = None, *,
            keys: Mapping[str, str] | None = None,
            optional: Collection[str] = ()) -> dict[str, Any]:
    """The JSON-ready dict of a dataclass: the attributes ``names`` (default: every field, in
    declaration order; a property may be named too), each through :func:`json_ready`, under
    the key ``keys.get(name, name)``; an attribute of ``optional`` is left out when it is
    ``None`` or at its default.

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
    >>> to_dict(Claim(Status.REFUTED, (1.0, 2.0), None), keys={"where": "at"}, optional=["why"])
    {'status': 'refuted', 'at': [1.0, 2.0]}
    """
    attributes = [f.name for f in fields(result)] if names is None else names
    renamed = keys or {}
    out: dict[str, Any] = {}
    for name in attributes:
        value = getattr(result, name)
        if name not in optional or not _at_default(result, name, value):
            out[renamed.get(name, name)] = json_ready(value)
    return out


class Serialised:
    """Mixin of a result dataclass: ``to_dict()`` is :func:`to_dict` of its tables.

    :attr:`JSON_FIELDS` names the attributes serialised, in order (fields, or properties for
    derived values); :attr:`JSON_KEYS` renames some; :attr:`JSON_OPTIONAL` are left out when
    ``None`` or at their default; :attr:`JSON_OPTIONS` maps a keyword of ``to_dict`` to the
    attributes it adds (``to_dict(samples=True)``: the time series too).

    Examples
    --------
    >>> @dataclass(frozen=True)
    ... class Run(Serialised):
    ...     JSON_FIELDS = ("n", "twice")
    ...     JSON_KEYS = {"n": "count"}
    ...     JSON_OPTIONS = {"samples": ("ts",)}
    ...     n: int
    ...     ts: tuple[float, ...]
    ...     @property
    ...     def twice(self) -> int:
    ...         return 2 * self.n
    >>> Run(3, (0.0, 0.5)).to_dict(), Run(3, (0.0, 0.5)).to_dict(samples=True)
    ({'count': 3, 'twice': 6}, {'count': 3, 'twice': 6, 'ts': [0.0, 0.5]})
    """

    #: The attributes serialised, in order (``None``: every field).
    JSON_FIELDS: ClassVar[tuple[str, ...] | None] = None
    #: JSON keys of the attributes whose key is not their name.
    JSON_KEYS: ClassVar[Mapping[str, str]] = {}
    #: Attributes left out of the JSON when ``None`` or at their default.
    JSON_OPTIONAL: ClassVar[frozenset[str]] = frozenset()
    #: Keyword options of ``to_dict``: each adds its attributes when true.
    JSON_OPTIONS: ClassVar[Mapping[str, tuple[str, ...]]] = {}

    def to_dict(self, **options: bool) -> dict[str, Any]:
        """JSON-ready (:func:`friwalk_verify.outcomes.to_dict` of :attr:`JSON_FIELDS`, plus
        the attributes of the :attr:`JSON_OPTIONS` that are true)."""
        for name in options:
            if name not in self.JSON_OPTIONS:
                raise TypeError(f"to_dict() got an unexpected keyword argument {name!r}")
        names = ([f.name for f in fields(self)]  # type: ignore[arg-type]
                 if self.JSON_FIELDS is None else list(self.JSON_FIELDS))
        names += [n for name, on in options.items() if on for n in self.JSON_OPTIONS[name]]
        return to_dict(self, names, keys=self.JSON_KEYS, optional=self.JSON_OPTIONAL)


@dataclass(frozen=True, kw_only=True)
class Outcome(Serialised):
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

    #: ``extra`` and ``scope`` appear in the JSON only when set.
    JSON_OPTIONAL = frozenset({"extra", "scope"})

    def __post_init__(self) -> None:
        if self.status is Status.REFUTED and self.counterexample is None:
            raise ValueError("a REFUTED outcome must carry its counterexample")


def _summary(value: Any) -> str:
    """``repr`` of a value; an array (anything with a ``shape`` and a ``dtype``) by those."""
    shape, dtype = getattr(value, "shape", None), getattr(value, "dtype", None)
    if isinstance(shape, tuple) and dtype is not None:
        return f"<{type(value).__name__} {dtype} {shape}>"
    return repr(value)


class ArrayFields:
    """Mixin of a dataclass that holds arrays: its ``repr`` shows an array by its dtype and
    shape, not its values; every other field by its own ``repr``, and a field declared
    ``field(repr=False)`` not at all.

    Declare the dataclass ``repr=False`` (or the generated ``__repr__`` replaces this one);
    ``tests/test_architecture.py`` checks it for every dataclass that shows an array field.

    Examples
    --------
    >>> import numpy as np
    >>> @dataclass(frozen=True, repr=False)
    ... class Run(ArrayFields):
    ...     n: int
    ...     ts: np.ndarray
    ...     ys: np.ndarray | None = None
    >>> Run(3, np.zeros(3))
    Run(n=3, ts=<ndarray float64 (3,)>, ys=None)
    """

    def __repr__(self) -> str:
        shown = (f"{f.name}={_summary(getattr(self, f.name))}"
                 for f in fields(self) if f.repr)  # type: ignore[arg-type]
        return f"{type(self).__qualname__}({', '.join(shown)})"
