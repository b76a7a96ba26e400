r"""An obligation: one named piece of the paper, derived, decided and rendered into ``proofs/``.

An :class:`Obligation` groups :class:`Result` objects (its sub-results).  Each result carries its
own :class:`~friwalk_verify.outcomes.Status`; the obligation's status summarises them
(:func:`summarise`).  A ``REFUTED`` result whose ``paper_statement`` flag is set is a *finding
about the paper* (a statement printed in the paper that does not hold), never a failure of the
toolkit.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from friwalk_verify.outcomes import Serialised, Status, to_dict

__all__ = ["Result", "Obligation", "summarise", "STATUS_ORDER"]

#: Display order of statuses (also the order of the counts in the index table).
STATUS_ORDER: tuple[Status, ...] = (
    Status.PROVED,
    Status.ARGUED,
    Status.REFUTED,
    Status.INCONCLUSIVE,
    Status.SAMPLED,
    Status.NOT_RUN,
)


@dataclass(frozen=True, kw_only=True)
class Result:
    r"""One decided statement inside an obligation.

    Attributes
    ----------
    id : str
        Short id, unique inside the obligation, e.g. ``"a.3"``.
    title : str
        One line.
    statement : str
        The statement, Markdown with LaTeX math (``$...$`` / ``$$...$$``).
    status : Status
        The verdict.
    method : str
        How it was decided, e.g. ``"sympy: simplify(lhs - rhs) == 0"``.
    steps : tuple of str
        Derivation steps (Markdown with LaTeX), in order.
    counterexample : tuple of (str, str)
        For ``REFUTED``: the point and the values there, as ``(name, value)`` text pairs.
    why : str
        For ``INCONCLUSIVE`` / ``SAMPLED``: why it is not a proof; otherwise an optional note.
    paper_statement : bool
        ``True`` when the statement is the paper's, as printed (a refutation is a finding).
    """

    id: str
    title: str
    statement: str
    status: Status
    method: str
    steps: tuple[str, ...] = ()
    counterexample: tuple[tuple[str, str], ...] = ()
    why: str = ""
    paper_statement: bool = False

    @classmethod
    def from_identity(cls, *, holds: Any, why: str, **fields: Any) -> Result:
        """A result decided by a symbolic identity or sign check.

        ``PROVED`` when the check ``holds`` (e.g. ``simplify(lhs - rhs) == 0``); otherwise
        ``INCONCLUSIVE`` with ``why``: a check that did not succeed is undecided, never a
        refutation (that needs a counterexample).  ``fields`` are the other attributes.

        Examples
        --------
        >>> Result.from_identity(holds=True, why="did not simplify", id="x.1", title="t",
        ...                      statement="s", method="sympy").status.value
        'proved'
        >>> r = Result.from_identity(holds=False, why="did not simplify", id="x.1", title="t",
        ...                          statement="s", method="sympy")
        >>> r.status.value, r.why
        ('inconclusive', 'did not simplify')
        """
        holds = bool(holds)
        return cls(status=Status.PROVED if holds else Status.INCONCLUSIVE,
                   why="" if holds else why, **fields)

    @classmethod
    def from_witness(
        cls,
        *,
        refuted: Any,
        counterexample: tuple[tuple[str, str], ...],
        why: str = "",
        holds: Any = False,
        **fields: Any,
    ) -> Result:
        """A statement (usually the paper's) checked at a witness point.

        ``PROVED`` when ``holds`` (an identity settled it); else ``REFUTED`` with the
        ``counterexample`` when the witness ``refuted`` it; else ``INCONCLUSIVE`` with ``why``
        (one point that does not refute a statement cannot prove it).  The counterexample is
        kept only for a refutation and ``why`` only for an inconclusive result.

        Examples
        --------
        >>> text = dict(id="x.1", title="t", statement="s", method="m", why="one point")
        >>> [Result.from_witness(refuted=r, counterexample=(("l", "1"),), **text).status.value
        ...  for r in (True, False)]
        ['refuted', 'inconclusive']
        >>> r = Result.from_witness(holds=True, refuted=True, counterexample=(("l", "1"),), **text)
        >>> r.status.value, r.counterexample, r.why
        ('proved', (), '')
        """
        holds = bool(holds)
        refuted = not holds and bool(refuted)
        status = (Status.PROVED if holds else Status.REFUTED if refuted else Status.INCONCLUSIVE)
        return cls(status=status, counterexample=counterexample if refuted else (),
                   why=why if status is Status.INCONCLUSIVE else "", **fields)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (``status`` is the enum's string value; the counterexample a
        ``{name: value}`` object)."""
        return {**to_dict(self), "counterexample": dict(self.counterexample)}

    def __post_init__(self) -> None:
        if self.status is Status.REFUTED and not self.counterexample:
            raise ValueError(f"result {self.id}: a REFUTED result must carry its counterexample")
        if self.status is Status.INCONCLUSIVE and not self.why:
            raise ValueError(f"result {self.id}: an INCONCLUSIVE result must say why")
        if self.status is Status.ARGUED and not (self.steps and self.why):
            raise ValueError(
                f"result {self.id}: an ARGUED result must write its argument (steps) and say "
                "why it is not machine-checked (why)"
            )


def summarise(statuses: Iterable[Status]) -> Status:
    """The status of an obligation from those of its results.

    ``REFUTED`` if any result is refuted (some statement, usually the paper's as printed, does
    not hold), else ``INCONCLUSIVE`` if any is, else ``ARGUED`` if any result rests on a human
    argument only (an obligation is never *proved* through one), else ``PROVED`` if at least
    one result is proved (sampled results are then cross-checks), else ``SAMPLED``;
    ``NOT_RUN`` for no results.
    """
    present = set(statuses)
    if not present:
        return Status.NOT_RUN
    order = (Status.REFUTED, Status.INCONCLUSIVE, Status.ARGUED, Status.PROVED, Status.SAMPLED)
    for status in order:
        if status in present:
            return status
    return Status.NOT_RUN


@dataclass(frozen=True, kw_only=True)
class Obligation(Serialised):
    r"""A named obligation (issue 2, item 3): statement, derivation, verdicts.

    Attributes
    ----------
    id : str
        The obligation id, also its file name in ``proofs/`` (``<id>.md``).
    title : str
        One line.
    label : str
        The paper's equation/theorem label(s) it concerns, e.g. ``"eq:kin"``.
    statement : str
        What is derived, Markdown with LaTeX math.
    steps : tuple of str
        The shared derivation steps (Markdown with LaTeX).
    results : tuple of Result
        The decided sub-results.
    method : str
        The overall method (each result states its own).
    """

    id: str
    title: str
    label: str
    statement: str
    steps: tuple[str, ...]
    results: tuple[Result, ...]
    method: str

    #: The JSON object: the fields and the summary :attr:`status` (results by their ``to_dict``).
    JSON_FIELDS = ("id", "title", "label", "statement", "status", "method", "steps", "results")

    def __post_init__(self) -> None:
        ids = [r.id for r in self.results]
        if len(set(ids)) != len(ids):
            raise ValueError(f"obligation {self.id}: duplicate result ids {ids}")

    @property
    def status(self) -> Status:
        """The summary status (:func:`summarise` of the results)."""
        return summarise(r.status for r in self.results)

    @property
    def counts(self) -> str:
        """E.g. ``"4 proved, 1 refuted"`` (in :data:`STATUS_ORDER`)."""
        count = Counter(r.status for r in self.results)
        return ", ".join(f"{count[s]} {s.value}" for s in STATUS_ORDER if count[s])

    @property
    def findings(self) -> tuple[Result, ...]:
        """The refuted statements of the paper."""
        return tuple(
            r for r in self.results if r.paper_statement and r.status is Status.REFUTED
        )

    @property
    def argued(self) -> tuple[Result, ...]:
        """The results that rest on a human argument, not on a machine check."""
        return tuple(r for r in self.results if r.status is Status.ARGUED)

    def result(self, result_id: str) -> Result:
        """The result with id ``result_id`` (``KeyError`` if absent)."""
        for r in self.results:
            if r.id == result_id:
                return r
        raise KeyError(result_id)
