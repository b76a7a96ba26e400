"""The report of ``check``: JSON is the machine truth, Markdown is rendered from that JSON.

:class:`VerificationReport` is the result of :func:`friwalk_verify.check.verify.verify`; its
Markdown is rendered from ``to_dict()`` only, so the two can never disagree.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from friwalk_verify.check.closed_loop_text import closed_loop_lines
from friwalk_verify.check.closed_loop_text import fmt_value as _fmt
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.outcomes import JSON_SCHEMA_VERSION, Outcome, Verdict, json_ready

if TYPE_CHECKING:
    from friwalk_verify.certify.closed_loop.result import ClosedLoopCertificate
    from friwalk_verify.check.evidence import SimulationEvidence
    from friwalk_verify.check.gain import GainCertificate, ProvedGain

__all__ = ["VerificationReport", "counterexample_text", "render_outcome_table", "separated"]


def separated(a: float, b: float, *, digits: int = 7) -> tuple[str, str]:
    """``a`` and ``b`` printed with the fewest digits (at least ``digits``) that tell them apart.

    Examples
    --------
    >>> separated(1.1968222128131856, 1.196822452177652)
    ('1.1968222', '1.1968225')
    >>> separated(0.5, 0.75)
    ('0.5', '0.75')
    """
    for d in range(digits, 18):
        ta, tb = f"{a:.{d}g}", f"{b:.{d}g}"
        if ta != tb:
            return ta, tb
    return repr(a), repr(b)


def counterexample_text(counterexample: Mapping[str, Any], *, value: str = "value") -> str:
    """A counterexample as ``l = -0.5, delta = 0.725892``: the point first, then the values.

    ``point`` reads ``l``, and ``value`` reads as the ``value`` keyword says; a ``confirmed``
    entry (the independent high-precision re-evaluation) is summarised, not printed.

    Examples
    --------
    >>> counterexample_text({"value": 0.3070166345661188, "point": -0.25}, value="dV/dtau")
    'l = -0.25, dV/dtau = 0.307017'
    >>> counterexample_text({"l": -0.5, "delta": 0.7258919, "confirmed": "0.72589193317292292"})
    'l = -0.5, delta = 0.725892 (confirmed independently)'
    """
    parts = []
    confirmed = "confirmed" in counterexample
    items = sorted(((k, v) for k, v in counterexample.items() if k != "confirmed"),
                   key=lambda kv: kv[0] not in ("l", "point"))
    for key, number in items:
        name = {"point": "l", "value": value}.get(key, key)
        parts.append(f"{name} = {number:.6g}" if isinstance(number, float)
                     else f"{name} = {number}")
    return ", ".join(parts) + (" (confirmed independently)" if confirmed else "")


def render_outcome_table(rows: Mapping[str, Mapping[str, Any]]) -> str:
    """A Markdown table of outcome dictionaries (name → ``Outcome.to_dict()``)."""
    lines = [
        "| obligation | status | on | method | margin | counterexample |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for name, row in rows.items():
        scope = row.get("scope") or "—"
        lines.append(
            f"| {name} | {row.get('status')} | {scope.replace('|', '∣')} | "
            f"{row.get('method', '')} | {_fmt(row.get('margin'))} | "
            f"{_fmt(row.get('counterexample'))} |"
        )
    return "\n".join(lines)


@dataclass(frozen=True, kw_only=True)
class VerificationReport:
    """Everything ``friwalk-verify check`` establishes about one approach function.

    Attributes
    ----------
    expression : str
        The approach function δ(l̃) (canonical text).
    verdict : Verdict
        ``"verified"`` (closed-loop convergence proved on the domain), ``"refuted"`` (a
        certified counterexample to it) or ``"inconclusive"``; see ``closed_loop``.
    feasible : bool
        ``max |u_eq| <= 1`` on the domain is *proved* (curvature term included if given).
    domain : (float, float)
        The interval of l̃ examined.
    hypotheses, printed_theorem : mapping of str to Outcome
        The corrected and the printed reading of the theorem's hypotheses.
    lyapunov : mapping of str to Outcome
        ``manifold``, ``sigma_R``, ``sigma_L``.
    feasibility : Outcome
        The feasibility claim with its certificate.
    turn_demand_bound, turn_demand_max, turn_demand_argmax : float
        Certified upper bound of max |u_eq|, best estimate, and where it is attained.
    infeasible_intervals : tuple of (float, float)
        Every sub-interval found where |u_eq| > 1, in l̃ (a point found alone is ``(x, x)``).
    infeasible_intervals_complete : bool
        The list above is complete (every crossing of |u_eq| = 1 was resolved); when
        ``False``, ``undecided_intervals`` says where it may miss some.
    undecided_intervals : tuple of (float, float)
        Where the level set |u_eq| = 1 was not resolved.
    undefined_at : tuple of float
        Points of the domain where u_eq is undefined (confirmed by exact evaluation); the
        turn-demand bound holds wherever u_eq is defined.
    endpoint_tolerance : float
        Accuracy of those endpoints (l̃).
    largest_feasible_gain : GainCertificate or None
        The gain certificate of the family δ(k l̃)
        (:class:`~friwalk_verify.check.gain.GainCertificate`).
    curvature : float or None
        The path curvature bound K (1/m), if any.
    simulation : SimulationEvidence or None
        Simulation evidence (:class:`~friwalk_verify.check.evidence.SimulationEvidence`;
        status ``NOT_RUN`` with why when unavailable).
    parameters : mapping
        The walker's parameters (``WalkerParameters.to_dict()``).
    closed_loop : ClosedLoopCertificate or None
        The closed-loop certificate
        (:class:`~friwalk_verify.certify.closed_loop.result.ClosedLoopCertificate`).
    largest_proved_gain : ProvedGain or None
        For an inconclusive closed loop: the largest gain tried whose closed loop is proved
        (:class:`~friwalk_verify.check.gain.ProvedGain`; in the JSON, the
        ``largest_proved_gain`` key of ``closed_loop``).
    budget : mapping or None
        Set when the time budget ran out: ``timeout`` (s), ``exhausted_during`` (the stage)
        and ``decided`` (the stages finished before); the undecided obligations are
        inconclusive.
    """

    expression: str
    verdict: Verdict
    feasible: bool
    domain: tuple[float, float]
    hypotheses: Mapping[str, Outcome]
    printed_theorem: Mapping[str, Outcome]
    lyapunov: Mapping[str, Outcome]
    feasibility: Outcome
    turn_demand_bound: float
    turn_demand_max: float
    turn_demand_argmax: float
    infeasible_intervals: tuple[tuple[float, float], ...]
    endpoint_tolerance: float
    largest_feasible_gain: GainCertificate | None
    curvature: float | None
    simulation: SimulationEvidence | None
    parameters: Mapping[str, float]
    infeasible_intervals_complete: bool = True
    undecided_intervals: tuple[tuple[float, float], ...] = ()
    undefined_at: tuple[float, ...] = ()
    closed_loop: ClosedLoopCertificate | None = None
    largest_proved_gain: ProvedGain | None = None
    elapsed: Mapping[str, float] = field(default_factory=dict, compare=False)
    budget: Mapping[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``friwalk-verify check --json`` (computed keys: the schema
        version, the infeasible intervals in metres; ``largest_proved_gain`` goes inside
        ``closed_loop``)."""
        radius = float(self.parameters["turning_radius"])
        closed = None if self.closed_loop is None else self.closed_loop.to_dict()
        if closed is not None and self.largest_proved_gain is not None:
            closed["largest_proved_gain"] = self.largest_proved_gain.to_dict()
        return json_ready(
            {
                "schema_version": JSON_SCHEMA_VERSION,
                "expression": self.expression,
                "verdict": self.verdict,
                "feasible": self.feasible,
                "turn_demand_bound": self.turn_demand_bound,
                "turn_demand_max": self.turn_demand_max,
                "turn_demand_argmax": self.turn_demand_argmax,
                "infeasible_intervals": [list(iv) for iv in self.infeasible_intervals],
                "infeasible_intervals_m": [
                    [a * radius, b * radius] for a, b in self.infeasible_intervals
                ],
                "infeasible_intervals_complete": self.infeasible_intervals_complete,
                "undecided_intervals": [list(iv) for iv in self.undecided_intervals],
                "turn_demand_undefined_at": list(self.undefined_at),
                "endpoint_tolerance": self.endpoint_tolerance,
                "domain": list(self.domain),
                "curvature": self.curvature,
                "feasibility": self.feasibility.to_dict(),
                "hypotheses": {k: v.to_dict() for k, v in self.hypotheses.items()},
                "printed_theorem": {k: v.to_dict() for k, v in self.printed_theorem.items()},
                "lyapunov": {k: v.to_dict() for k, v in self.lyapunov.items()},
                "largest_feasible_gain": self.largest_feasible_gain,
                "simulation": self.simulation,
                "parameters": dict(self.parameters),
                "closed_loop": closed,
                **({"budget": dict(self.budget)} if self.budget else {}),
            }
        )

    def to_json(self, *, indent: int | None = 2) -> str:
        """Deterministic JSON (sorted keys)."""
        return json.dumps(self.to_dict(), indent=indent, sort_keys=True)

    def walker_parameters(self) -> WalkerParameters:
        """The :class:`~friwalk_verify.conventions.WalkerParameters` the report was made with."""
        return WalkerParameters(**{k: v for k, v in self.parameters.items()
                                   if k != "turning_radius"})

    def summary_rows(self) -> list[tuple[str, str, str, str, str]]:
        """``(obligation, status, on, method, margin)`` rows for the human table."""
        return summary_rows(self.to_dict())

    def to_markdown(self, *, figures: Mapping[str, str] | None = None) -> str:
        """Markdown rendered from :meth:`to_dict` (optionally linking figure files)."""
        return render_markdown(self.to_dict(), figures=figures)


#: What the printed reading is: a finding about the paper, not an obligation of the design.
PRINTED_NOTE = ("A finding about the paper, not about this design: th:StabProof as printed "
                "(monotone read as -sign(l̃)·δ' ≥ 0); the verdict does not rest on it.")


def short_scope(scope: str | None) -> str:
    """A scope without its parenthesised note (``"l in [-10, 10] \\ {0}"``), or ``"—"``."""
    return scope.split(" (")[0] if scope else "—"


def scope_notes(data: Mapping[str, Any]) -> list[str]:
    """The distinct parenthesised notes of the scopes (how the origin was handled)."""
    notes: list[str] = []
    for group in ("hypotheses", "lyapunov"):
        for row in data[group].values():
            scope = row.get("scope") or ""
            if " (" in scope:
                note = scope.split(" (", 1)[1].rstrip(")")
                if note not in notes:
                    notes.append(note)
    return notes


def summary_rows(data: Mapping[str, Any]) -> list[tuple[str, str, str, str, str]]:
    """Rows of the stdout table, from the JSON dictionary: every proved claim names its set."""
    rows: list[tuple[str, str, str, str, str]] = []

    def short(method: str) -> str:
        return method.split(",")[0].split(";")[0]

    def row_of(name: str, row: Mapping[str, Any]) -> tuple[str, str, str, str, str]:
        scope = short_scope(row.get("scope")) if row["status"] == "proved" else "—"
        return (name, row["status"], scope, short(row["method"]), _fmt(row["margin"]))

    for group, prefix in (("hypotheses", ""), ("lyapunov", "V' < 0: ")):
        for name, row in data[group].items():
            rows.append(row_of(prefix + name, row))
    rows.append(row_of("feasible |u_eq| <= 1", data["feasibility"]))
    sim = data.get("simulation")
    if sim is not None:
        rows.append(
            (
                "simulation",
                sim["status"],
                "—",
                sim.get("method", ""),
                _fmt(sim.get("converged_fraction")),
            )
        )
    return rows


def verdict_reason(data: Mapping[str, Any]) -> str:
    """Why the verdict is what it is, in words (the verdict rests on the closed loop)."""
    closed = data.get("closed_loop") or {}
    status = closed.get("status")
    if status == "proved":
        return "closed-loop convergence proved on the domain"
    if status == "refuted":
        kind = (closed.get("counterexample") or {}).get("kind", "")
        return "certified counterexample to closed-loop convergence" + (f": {kind}" if kind else "")
    return "closed-loop convergence neither proved nor refuted"


def render_markdown(data: Mapping[str, Any], *, figures: Mapping[str, str] | None = None) -> str:
    """The Markdown report of ``check`` from its JSON dictionary."""
    lo, hi = data["domain"]
    out = [
        f"# friwalk-verify check: `{data['expression']}`",
        "",
        f"**Verdict: {data['verdict']}** ({verdict_reason(data)}).  "
        f"**Feasible: {'yes' if data['feasible'] else 'no'}** on l̃ ∈ [{lo:g}, {hi:g}]"
        + (f" with path curvature |c| ≤ {data['curvature']:g} 1/m" if data["curvature"] else "")
        + ".",
        "",
        "## Turn demand on the approach manifold",
        "",
        f"* certified bound: max |u_eq| ≤ {_fmt(data['turn_demand_bound'])}"
        + (f" on {data['feasibility']['scope']}" if data["feasibility"].get("scope") else ""),
        f"* best estimate: {_fmt(data['turn_demand_max'])} at l̃ = "
        f"{_fmt(data['turn_demand_argmax'])}",
    ]
    if data["infeasible_intervals"]:
        n = len(data["infeasible_intervals"])
        out.append(
            "* infeasible (|u_eq| > 1) on l̃ ∈ "
            + ", ".join(f"[{a:.7f}, {b:.7f}]" for a, b in data["infeasible_intervals"][:20])
            + (f" and {n - 20} more" if n > 20 else "")
            + f" (endpoints ± {_fmt(data['endpoint_tolerance'])}); in metres: "
            + ", ".join(f"[{a:.6f}, {b:.6f}] m" for a, b in data["infeasible_intervals_m"][:20])
        )
    elif data.get("infeasible_intervals_complete", True):
        out.append("* no infeasible interval")
    if not data.get("infeasible_intervals_complete", True):
        undecided = data.get("undecided_intervals") or []
        out.append(
            "* the list of infeasible intervals is **incomplete**"
            + (
                ": undecided on l̃ ∈ " + ", ".join(f"[{a:.7g}, {b:.7g}]" for a, b in undecided[:20])
                if undecided
                else ""
            )
        )
    if data.get("turn_demand_undefined_at"):
        out.append(
            "* u_eq is undefined at l̃ = "
            + ", ".join(f"{x:.9g}" for x in data["turn_demand_undefined_at"])
            + " (the bound holds wherever u_eq is defined)"
        )
    gain = data.get("largest_feasible_gain")
    if gain and gain.get("status") != "proved":  # no bracket is certified: say so, and why
        out.append(
            f"* largest feasible gain k of δ(k·l̃): not certified ({gain.get('status')}: "
            f"{gain.get('detail', '')})"
        )
    elif gain:
        k_ok, k_bad = separated(gain["k_feasible"], gain["k_infeasible"])
        out.append(
            f"* largest feasible gain k of δ(k·l̃): {k_ok} "
            f"(certified feasible; {k_bad} certified infeasible)"
        )
    out += ["", "## Closed loop", "", *closed_loop_lines(data.get("closed_loop"))]
    out += [
        "",
        "## Theorem th:StabProof, corrected reading",
        "",
        render_outcome_table(data["hypotheses"]),
    ]
    out += ["", "## About the paper: its printed hypotheses", "", PRINTED_NOTE, "",
            render_outcome_table(data["printed_theorem"])]
    out += ["", "## Lyapunov decrease", "", render_outcome_table(data["lyapunov"])]
    out += ["", "## Feasibility", "", render_outcome_table({"feasible": data["feasibility"]})]
    out += ["", "## Details", ""]
    for group in ("hypotheses", "printed_theorem", "lyapunov"):
        for name, row in data[group].items():
            out.append(f"* **{group}.{name}** ({row['status']}): {row['detail']}")
    sim = data.get("simulation")
    out += ["", "## Simulation evidence", ""]
    if sim is None:
        out.append("not requested")
    else:
        out.append(f"status: {sim['status']}; {sim.get('detail', '')}")
        if sim.get("counterexamples"):
            out.append("")
            out.append("Initial states (l̃, θ̃) that did not converge (sampled, not a proof):")
            out += [f"* ({a:.6f}, {b:.6f})" for a, b in sim["counterexamples"]]
    if figures:
        out += ["", "## Figures", ""]
        out += [f"![{name}]({path})" for name, path in figures.items()]
    p = data["parameters"]
    out += [
        "",
        f"Walker: R = {p['turning_radius']:g} m, v = {p['speed']:g} m/s (assumed defaults).",
        "",
    ]
    return "\n".join(out)
