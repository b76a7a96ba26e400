"""The text report of ``friwalk-verify check``, rendered from the report's JSON object, beside the
Markdown one (:meth:`~friwalk_verify.check.report.VerificationReport.to_markdown`).

It names the library's parameters (``timeout=``); the command names its flags.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["render_text", "SHOWN"]

#: Infeasible intervals printed in the table (all of them are in the JSON).
SHOWN = 6


def _table(rows: Sequence[tuple[str, ...]]) -> str:
    header = ("obligation", "status", "on", "method", "margin")
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = ["  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return "\n".join(line.rstrip() for line in lines)


def _num(value: object, spec: str = ".9g") -> str:
    if value is None:  # a non-finite number in the JSON
        return "n/a"
    return format(value, spec) if isinstance(value, int | float) else str(value)


def render_text(data: dict) -> str:
    """The text report of ``check`` from the JSON object of
    :meth:`~friwalk_verify.check.report.VerificationReport.to_dict` (the table, why not proved,
    the paper's printed hypothesis, the turn demand, the closed loop and the verdict)."""
    lo, hi = data["domain"]
    out = [
        f"delta(l) = {data['expression']}   domain l in [{lo:g}, {hi:g}]"
        + (f"   curvature |c| <= {data['curvature']:g} 1/m" if data["curvature"] else ""),
        "",
    ]
    from friwalk_verify.check.report import (
        counterexample_text,
        scope_notes,
        separated,
        summary_rows,
    )

    out.append(_table(summary_rows(data)))
    out += [f"  sets marked \\ {{0}}: {note}" for note in scope_notes(data)]
    notes = []
    for group in ("hypotheses", "lyapunov"):
        for name, row in data[group].items():
            if row["status"] not in ("refuted", "inconclusive"):
                continue
            if row.get("counterexample"):  # the concrete point and values, not the proof term
                claim = row["detail"].split(": ")[0]
                value = "dV/dtau" if group == "lyapunov" else "value"
                if group == "lyapunov" and " on " in claim:
                    claim = "dV/dtau < 0 on " + claim.split(" on ", 1)[1]
                notes.append(f"  {group}.{name}: {row['status']}: {claim} fails at "
                             f"{counterexample_text(row['counterexample'], value=value)}")
            else:
                notes.append(f"  {group}.{name}: {row['status']}: {row['detail']}")
    if notes:
        out += ["", "why not proved:", *notes]
    printed = data["printed_theorem"].get("printed_monotone")
    if printed:  # a finding about the paper, in a section of its own (not a row of the table)
        out += ["", "about the paper, not this design (th:StabProof as printed; the verdict does "
                "not rest on it):",
                f"  printed_monotone (-sign(l) delta' >= 0): {printed['status']}: "
                + printed["detail"].split(": ", 1)[-1]]
    out.append("")
    bound = data["turn_demand_bound"]
    out.append(
        ("turn demand: no finite bound on max |u_eq| certified; " if bound is None else
         f"turn demand: max |u_eq| <= {_num(bound)} (certified"
         + (f" on {data['feasibility']['scope']}" if data["feasibility"].get("scope") else "")
         + "); ")
        + f"best estimate {_num(data['turn_demand_max'])} at l = "
        f"{_num(data['turn_demand_argmax'], '.6g')}"
    )
    if data["infeasible_intervals"]:
        shown, n = data["infeasible_intervals"][:SHOWN], len(data["infeasible_intervals"])
        ivs = ", ".join(f"[{a:.6f}, {b:.6f}]" for a, b in shown)
        ivm = ", ".join(f"[{a:.4f}, {b:.4f}]" for a, b in data["infeasible_intervals_m"][:SHOWN])
        more = f" and {n - SHOWN} more (see --json)" if n > SHOWN else ""
        out.append(f"infeasible (|u_eq| > 1) on l in {ivs}  (= {ivm} m){more}")
    if not data.get("infeasible_intervals_complete", True):
        undecided = ", ".join(f"[{a:.6g}, {b:.6g}]" for a, b in data["undecided_intervals"][:3])
        out.append(
            "the list of infeasible intervals is incomplete"
            + (f": undecided near {undecided}" if undecided else "")
        )
    if data.get("turn_demand_undefined_at"):
        where = ", ".join(f"{x:.9g}" for x in data["turn_demand_undefined_at"])
        out.append(f"u_eq is undefined at l = {where}; the bound holds wherever it is defined")
    gain = data.get("largest_feasible_gain")
    if gain and gain.get("status") == "proved":
        k_ok, k_bad = separated(gain["k_feasible"], gain["k_infeasible"])
        out.append(f"largest feasible gain k of delta(k*l): {k_ok} (k = {k_bad} is infeasible)")
    sim = data.get("simulation") or {}
    if sim.get("counterexamples"):
        first = ", ".join(f"({a:.4f}, {b:.4f})" for a, b in sim["counterexamples"][:3])
        failed = sim.get("not_converged", len(sim["counterexamples"]))
        out.append(
            f"warning: {failed} of {sim['n']} simulated starts did not converge, e.g. "
            f"(l, theta) = {first} (sampled evidence)"
        )
    budget = data.get("budget")
    if budget:
        decided = ", ".join(budget["decided"]) or "nothing"
        out.append(f"time budget of {budget['timeout']:g} s ran out during "
                   f"{budget['exhausted_during']}; decided before: {decided} (see timeout=)")
    from friwalk_verify.check.report import closed_loop_lines, verdict_reason

    out.append("closed loop:")
    out += ["  " + line.removeprefix("* ").replace("**", "") for line in
            closed_loop_lines(data.get("closed_loop"))]
    out.append(f"verdict: {data['verdict']} ({verdict_reason(data)})   feasible: "
               f"{'yes' if data['feasible'] else 'no'}")
    return "\n".join(out)
