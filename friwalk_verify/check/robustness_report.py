"""The robustness report: JSON is the machine truth, Markdown is rendered from that JSON."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, ClassVar

from friwalk_verify._format import human
from friwalk_verify.outcomes import JSON_SCHEMA_VERSION, Serialised

__all__ = ["RobustnessReport"]


def _g(value: Any) -> str:
    """4 significant digits (every digit of a tiny value: ``floor=0``); ``None`` as a dash."""
    return "—" if value is None else human(value, digits=4, floor=0)

@dataclass(frozen=True, kw_only=True)
class RobustnessReport(Serialised):
    """Result of :func:`friwalk_verify.check.robustness.robustness`.

    Attributes
    ----------
    certificate : dict
        The band certificate at the given settings (``BandCertificate.to_dict()``).
    evidence : dict
        Sampled evidence at the same settings.
    margins : dict
        Name -> margin bracket (``Margin.to_dict()``).
    curves : dict
        ``rate`` / ``delay`` -> rows of certified and simulated band (the figure's points).
    """

    delta: str
    settings: dict[str, Any]
    certificate: dict[str, Any]
    evidence: dict[str, Any]
    margins: dict[str, dict[str, Any]]
    evidence_at_margins: dict[str, dict[str, Any]]
    curves: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    band_limit_m: float = 0.0
    domain: tuple[float, float] = (0.0, 0.0)
    certificates: int = 0
    elapsed_s: float = 0.0

    @property
    def status(self) -> str:
        """The band certificate's status at the given settings."""
        return str(self.certificate["status"])

    #: The version of the ``robustness --json`` output.
    schema_version: ClassVar[str] = JSON_SCHEMA_VERSION
    #: The ``robustness --json`` object (the machine truth).
    JSON_FIELDS = ("schema_version", "delta", "settings", "status", "certificate", "evidence",
                   "margins", "evidence_at_margins", "curves", "band_limit_m", "domain",
                   "certificates", "elapsed_s")

    def to_json(self) -> str:
        """:meth:`to_dict` as JSON text."""
        return json.dumps(self.to_dict(), indent=2, sort_keys=True)

    def to_markdown(self) -> str:
        """Markdown rendered from :meth:`to_dict` only."""
        d = self.to_dict()
        s, c, ev = d["settings"], d["certificate"], d["evidence"]
        lines = [f"# Robustness of delta = {d['delta']}", "",
                 f"Settings: {s['rate_hz']:g} Hz, speed {s['speed_m_s'][0]:g}–"
                 f"{s['speed_m_s'][1]:g} m/s (h = {_g(s['h'][1])}), delay {s['delay_s']:g} s, "
                 f"noise l {s['noise_l_m']:g} m, noise θ {s['noise_theta_rad']:g} rad, "
                 f"curvature |c| <= {s['curvature_per_m']:g} 1/m.", "",
                 f"## Certified band: {c['status']}", ""]
        band = c.get("band")
        dom = d["domain"]
        if band:
            entry = c.get("entry_steps")
            lines += [
                f"- invariant: one sample step maps B ({c['cells']} cells, with the pending "
                "commands) into B",
                f"- attraction: every start with |l̃| <= {dom[0]:g}, |θ̃| <= {dom[1]:g} (any "
                "pending commands) is in B "
                + (f"within {entry} samples ({_g(c['entry_time_s'])} s)" if entry is not None
                   else f"— undecided ({c['detail']})"),
                f"- the band is B's extent: at the samples |l̃| <= {_g(band['l'])} "
                f"({_g(band['l_m'] * 100)} cm), |θ̃| <= {_g(band['theta'])} rad; between samples "
                f"|l̃| <= {_g(band['l_between_samples'])} "
                f"({_g(band['l_between_samples'] * d['settings']['turning_radius_m'] * 100)} cm)"
                "; the bounding box itself is not claimed invariant",
                f"- method: {c['method']}"]
        else:
            lines.append(f"- {c['detail']}")
        lines += ["", "Sampled evidence (same settings, "
                  f"{ev['starts']} seeded starts, {ev['noise_model']} noise, tail "
                  f"{_g(ev['tail_s'])} s of {_g(ev['duration_s'])} s): |l̃| <= "
                  f"{_g(ev['band']['l'])}, |θ̃| <= {_g(ev['band']['theta'])}; "
                  f"{_g(ev['switches_per_s'])} switches/s, {_g(ev['switches_per_m'])} "
                  f"switches/m, {_g(ev['brake_commands_per_s'])} brake lock commands/s.", ""]
        if d["margins"]:
            lines += [f"## Margins (band limit {_g(d['band_limit_m'] * 100)} cm, |θ̃| <= 0.35)",
                      "", "Certified up to a (proved); not certified at b (the proof gives up: "
                      "the loop may still hold). Observed failure: the smallest value at which "
                      "an adversary (decision-edge and pumping noise, both full delay queues, "
                      "speed switching, the path bending away) drove a simulated tail out of "
                      "the band limit — sampled evidence.", "",
                      "| margin | certified up to a | not certified at b | observed failure "
                      "(sampled evidence) | simulated band at a (l̃, θ̃) |",
                      "| --- | --- | --- | --- | --- |"]
            for name, m in d["margins"].items():
                u = m["unit"]  # the JSON carries each margin's unit (Margin.to_dict)
                at = d["evidence_at_margins"].get(name)
                sim = (f"{_g(at['band']['l'])}, {_g(at['band']['theta'])}" if at else "—")
                cert = f"{_g(m['certified'])} {u}" if m["certified"] is not None else "none"
                fails = (f"{_g(m['not_certified'])} {u}" if m["not_certified"] is not None
                         else f"— (certified at the search end {_g(m['search_end'])} {u})")
                ob = m.get("observed")
                if ob is None:
                    seen = "not searched"
                elif ob["failure"] is None:
                    seen = f"none up to {_g(ob['search_end'])} {u}"
                else:
                    b = ob["band_at_failure"]
                    seen = (f"{_g(ob['failure'])} {u} (holds at {_g(ob['holds_at'])}; "
                            f"l̃ {_g(b['l'])}, θ̃ {_g(b['theta'])})")
                lines.append(f"| {name} | {cert} | {fails} | {seen} | {sim} |")
            lines.append("")
        for name, rows in d["curves"].items():
            lines += [f"Band versus {name}:", "", f"| {name} | status | certified l̃ | "
                      "certified θ̃ | simulated l̃ | simulated θ̃ |",
                      "| --- | --- | --- | --- | --- | --- |"]
            lines += [f"| {_g(r[name])} | {r['status']} | {_g(r['certified_l'])} | "
                      f"{_g(r['certified_theta'])} | {_g(r['simulated_l'])} | "
                      f"{_g(r['simulated_theta'])} |" for r in rows]
            lines.append("")
        lines.append(f"{d['certificates']} certificates in {d['elapsed_s']:.1f} s.")
        return "\n".join(lines) + "\n"
