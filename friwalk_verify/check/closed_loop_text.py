"""The closed-loop certificate as bullet lines (the Markdown report and ``check``'s text)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["closed_loop_lines", "fmt_value"]


def fmt_value(value: Any) -> str:
    """A value of the report for people: floats to 9 digits, ``None`` as a dash."""
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.9g}"
    if isinstance(value, Mapping):
        return ", ".join(f"{k}={fmt_value(v)}" for k, v in value.items())
    if isinstance(value, list | tuple):
        return "[" + ", ".join(fmt_value(v) for v in value) + "]"
    return str(value)


def closed_loop_lines(closed: Mapping[str, Any] | None) -> list[str]:
    """Bullet lines describing the closed-loop certificate (Markdown and text)."""
    if not closed:
        return ["* not run"]
    lo, hi = closed["domain"]
    lines = [
        f"* status: **{closed['status']}**: {closed['detail']}",
        f"* claim: every start in l̃ ∈ [{lo:g}, {hi:g}], θ̃ ∈ [-π, π) stays in l̃ ∈ "
        f"[{closed['region'][0]:g}, {closed['region'][1]:g}] and converges to the origin "
        + ("(exact semantics; every path with |κ| ≤ "
           f"{closed['kappa_max']:g}, normalised)" if closed.get("kappa_max") else
           "(exact semantics, straight path)"),
        f"* start boxes decided / undecided: {closed['boxes_decided']} / "
        f"{closed['boxes_undecided']}; manifold cells: {closed['manifold_cells']}",
    ]
    if closed.get("reaching_time_bound") is not None:
        lines.append(
            f"* reaching the manifold: τ ≤ {fmt_value(closed['reaching_time_bound'])}; the ball "
            f"|l̃| ≤ {closed['ball']:g} on it: τ ≤ {fmt_value(closed['ball_time_bound'])}; "
            f"switches ≤ {closed['switch_bound']}"
        )
    if "effort" in closed:
        lines.append(f"* work: {closed['evaluations']} of the effort of {closed['effort']} arc "
                     "enclosures" + ("; the wall-clock backstop fired first (machine-dependent)"
                                     if closed.get("backstop") else ""))
    counter = closed.get("counterexample")
    if counter:
        robust = f", {counter['stability']}" if counter.get("stability") else ""
        lines.append(f"* counterexample ({counter['kind']}{robust}): "
                     f"l̃ = {fmt_value(counter['l'])}, θ̃ = {fmt_value(counter['theta'])}")
        for other in counter.get("others") or ():
            lines.append(f"* also an equilibrium ({other['stability']}) at l̃ in "
                         f"{fmt_value(other['l'])}")
    if closed.get("status") == "inconclusive" and closed.get("proved_subdomain"):
        a, b = closed["proved_subdomain"]
        lines.append(f"* proved on the subdomain l̃ ∈ [{a:.6g}, {b:.6g}] (every start there "
                     "converges; its start boxes are all decided)")
    if closed.get("largest_proved_gain"):
        gain = closed["largest_proved_gain"]
        lines.append(f"* proved for δ(k·l̃) with k = {gain['k']:g} (each k tried certified: "
                     + ", ".join(f"{t['k']:g} {t['status']}" for t in gain["tried"]) + ")")
    if closed.get("suggestion"):
        lines.append(f"* what to try: {closed['suggestion'].removeprefix('try ')}")
    return lines
