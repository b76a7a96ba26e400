r"""The fixed prose of an obligation, kept apart from the code that decides it.

Every obligation has a catalogue ``statements/<id>.toml`` beside the module that derives it:
its title, paper label, statement, setting and method, and for each result its title,
statement, method, the reason given when the check does not decide it (``why``), the
argument of a result that is only argued (``steps``), and whether it is the paper's own
statement (``paper_statement``).  The deriving code supplies only what it computes (the verdict,
the computed steps, a counterexample, a text that quotes a computed value) and :class:`Prose`
joins the two into :class:`~friwalk_verify.derivations.obligation.Result` and
:class:`~friwalk_verify.derivations.obligation.Obligation` objects, with one rule each:
:meth:`Prose.identity` (:meth:`Result.from_identity`), :meth:`Prose.witness`
(:meth:`Result.from_witness`) and :meth:`Prose.result` (a status the code decides).

A field given both by the catalogue and by the code, a result of the catalogue that the code
does not build, or one that the code builds and the catalogue does not describe, is a wiring
bug: it raises ``ValueError`` when the obligation is derived.  The catalogues are package data
(``pyproject.toml``), read with :mod:`tomllib`; their text is Markdown with LaTeX, as in
``proofs/``, in TOML literal strings (backslashes as written), a long text wrapped over lines
that are stripped and joined by one space (:func:`catalogue_text`).
"""

from __future__ import annotations

import functools
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib.resources import files
from types import MappingProxyType
from typing import Any

from friwalk_verify.derivations.obligation import Obligation, Result

__all__ = ["Prose", "prose", "catalogue_text"]

#: The keys a catalogue may give an obligation and each of its results.
OBLIGATION_KEYS = frozenset({"title", "label", "statement", "steps", "method", "results"})
RESULT_KEYS = frozenset({"title", "statement", "method", "why", "steps", "paper_statement"})


def catalogue_text(value: Any) -> Any:
    r"""A catalogue value as the obligation types hold it: a text written over several lines is
    one line (each line stripped, joined by one space); an array of steps is a tuple.

    Examples
    --------
    >>> catalogue_text("On a straight path\n  $u = 0$."), catalogue_text(["a", "b\nc"])
    ('On a straight path $u = 0$.', ('a', 'b c'))
    """
    if isinstance(value, list):
        return tuple(catalogue_text(v) for v in value)
    if isinstance(value, str):
        return " ".join(line.strip() for line in value.split("\n"))
    return value


@dataclass(frozen=True)
class Prose:
    """The catalogue of one obligation (see the module docstring).

    Attributes
    ----------
    obligation_id : str
        The obligation's id (also the catalogue's file name).
    fields : mapping
        The obligation's own texts (``title``, ``label``, ``statement``, ``steps``, ``method``).
    results : mapping
        Result id -> that result's texts.
    """

    obligation_id: str
    fields: Mapping[str, Any]
    results: Mapping[str, Mapping[str, Any]]

    def _fields(self, result_id: str, computed: dict[str, Any]) -> dict[str, Any]:
        if result_id not in self.results:
            raise ValueError(f"{self.obligation_id}: no text for result {result_id!r}")
        text = self.results[result_id]
        both = sorted(set(text) & set(computed))
        if both:
            raise ValueError(f"{self.obligation_id}/{result_id}: {both} given twice")
        return {"id": result_id, **{k: catalogue_text(v) for k, v in text.items()}, **computed}

    def identity(self, result_id: str, *, holds: Any, **computed: Any) -> Result:
        """:meth:`Result.from_identity` with this result's texts: proved when ``holds``."""
        fields = self._fields(result_id, computed)
        return Result.from_identity(holds=holds, **{"why": "", **fields})

    def witness(self, result_id: str, *, refuted: Any, **computed: Any) -> Result:
        """:meth:`Result.from_witness` with this result's texts (``holds``,
        ``counterexample`` and computed texts among ``computed``)."""
        return Result.from_witness(refuted=refuted, **self._fields(result_id, computed))

    def result(self, result_id: str, *, status: Any, **computed: Any) -> Result:
        """A result whose ``status`` the code decides, with this result's texts."""
        return Result(status=status, **self._fields(result_id, computed))

    def obligation(self, *, results: tuple[Result, ...], **computed: Any) -> Obligation:
        """The obligation of these ``results``: one for each result text of the catalogue."""
        built = [r.id for r in results]
        if sorted(built) != sorted(self.results):
            raise ValueError(f"{self.obligation_id}: results {built} do not match the "
                             f"catalogue's {sorted(self.results)}")
        own = {k: catalogue_text(v) for k, v in self.fields.items()}
        both = sorted(set(own) & set(computed))
        if both:
            raise ValueError(f"{self.obligation_id}: {both} given twice")
        return Obligation(id=self.obligation_id, results=results,
                          **{"steps": (), **own, **computed})


@functools.cache
def prose(obligation_id: str, package: str = "friwalk_verify.derivations") -> Prose:
    """The catalogue ``statements/<obligation_id>.toml`` of ``package`` (read once).

    Examples
    --------
    >>> text = prose("c-manoeuvres")
    >>> text.fields["label"], sorted(text.results)
    ('fig:PhasePortTurning', ['c.1', 'c.2', 'c.3'])
    """
    path = files(package).joinpath("statements", f"{obligation_id}.toml")
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    results = data.pop("results", {})
    unknown = sorted(set(data) - OBLIGATION_KEYS) + sorted(
        f"{rid}.{k}" for rid, text in results.items() for k in set(text) - RESULT_KEYS)
    if unknown:
        raise ValueError(f"{path}: unknown keys {unknown}")
    return Prose(obligation_id, MappingProxyType(data),
                 MappingProxyType({k: MappingProxyType(v) for k, v in results.items()}))
