r"""The answer of ``design``: every member searched, its certificates and its verdict.

A member is **accepted** when its closed loop is *proved* on the domain and its band is
*proved* within the band limit; otherwise it is rejected with the reason (refuted, infeasible,
not proved, band not certified, band over the limit).  The chosen member is the accepted one
with the lowest objective (ties: the first in search order).  Every objective value is a
certified bound (proved), never a sample.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from friwalk_verify.design.requirements import DesignRequirements
from friwalk_verify.outcomes import JSON_SCHEMA_VERSION, Serialised

__all__ = ["Member", "DesignResult", "OBJECTIVES"]

#: Objective name -> what it minimises.
OBJECTIVES = {
    "ball_time": "certified time from any start of the domain to the ball |l~| <= 1e-3 on the "
                 "path, s at the lowest speed (closed-loop certificate's ball_time_bound)",
    "band": "certified lateral band width of the sampled controller, m (band certificate)",
}


@dataclass(frozen=True, kw_only=True)
class Member(Serialised):
    """One member of the family and what was proved about it.

    Attributes
    ----------
    index : int
        Search order.
    values : dict of str to str
        Parameter name -> value text (as substituted into the template).
    delta : str
        The member's δ (the text ``check`` and ``robustness`` accept).
    feasibility : str
        ``proved feasible``, ``proved infeasible`` or ``undecided`` (``|u_eq| <= 1`` on the
        reach region, from the gain bracket).
    closed_loop : dict
        ``check``'s ``closed_loop`` object (without ``elapsed``).
    band : dict or None
        ``robustness``'s ``certificate`` object; ``None`` when not run (closed loop not proved).
    objective : float or None
        The certified objective (s or m); ``None`` when not certified.
    accepted : bool
    reason : str
        Why it is rejected (empty when accepted).
    """

    index: int
    values: dict[str, str]
    numbers: dict[str, float]
    delta: str
    feasibility: str
    closed_loop: dict[str, Any]
    band: dict[str, Any] | None
    objective: float | None
    accepted: bool
    reason: str = ""

    @property
    def status(self) -> str:
        """The closed loop's status: ``proved``, ``refuted`` or ``inconclusive``."""
        return str(self.closed_loop["status"])

    @property
    def band_m(self) -> float | None:
        """Certified lateral band in m, or ``None``."""
        if self.band is None or self.band.get("status") != "proved" or not self.band["band"]:
            return None
        return float(self.band["band"]["l_m"])

    #: The JSON object (``status`` and ``band_m`` are derived).
    JSON_FIELDS = ("index", "values", "numbers", "delta", "feasibility", "status", "closed_loop",
                   "band", "objective", "band_m", "accepted", "reason")


def _fmt(value: float | None, unit: str) -> str:
    if value is None:
        return "not certified"
    return f"{value * 100:.3g} cm" if unit == "m" else f"{value:.4g} s"


@dataclass(frozen=True, kw_only=True)
class DesignResult:
    """Outcome of :func:`~friwalk_verify.design.run.design`.

    Attributes
    ----------
    family : dict
        The family searched (:meth:`~.families.Family.to_dict`).
    requirements : DesignRequirements
    objective : str
        A key of :data:`OBJECTIVES`.
    members : tuple of Member
        Every member searched, in search order.
    gains : dict
        Per value of the non-gain parameter, the certified gain bracket (empty for a family
        without a gain).
    chosen : int or None
        Index of the chosen member; ``None``: no member satisfies the requirements.
    closest : int or None
        When nothing is chosen, the member that comes closest (fewest and smallest misses).
    reference : Member or None
        The reference design (default ``pi/2*tanh(l)``), certified the same way.
    search : str
        How the members were chosen (bisection where monotonicity is proved, grids elsewhere).
    workers : int
        Dask workers used (0: in process); not part of the answer.
    elapsed_s : float
        Wall-clock seconds; not part of the answer.
    """

    family: dict[str, Any]
    requirements: DesignRequirements
    objective: str
    members: tuple[Member, ...]
    gains: dict[str, Any]
    chosen: int | None
    closest: int | None
    reference: Member | None
    search: str
    budget: dict[str, Any] = field(default_factory=dict)
    workers: int = 0
    elapsed_s: float = 0.0

    @property
    def best(self) -> Member | None:
        """The chosen member, or ``None``."""
        return None if self.chosen is None else self.members[self.chosen]

    @property
    def unit(self) -> str:
        """Unit of the objective: ``s`` or ``m``."""
        return "m" if self.objective == "band" else "s"

    def rejected_better(self) -> tuple[Member, ...]:
        """Rejected members that are better than the chosen one or whose objective is unknown."""
        best = self.best
        return tuple(m for m in self.members if not m.accepted and (
            best is None or m.objective is None or m.objective < (best.objective or 0.0)))

    def toml_fragment(self) -> str:
        """A ``friwalk.toml`` fragment pinning the design's properties (``friwalk-verify ci``)."""
        m = self.best if self.best is not None else (
            None if self.closest is None else self.members[self.closest])
        if m is None:
            return ""
        r = self.requirements
        lines = ["# friwalk-verify design: " + ("the chosen member" if self.best is not None
                                               else "the closest member (NOT satisfying)"),
                 "[walker]", f"axle_length = {2 * r.turning_radius:g}",
                 f"speed = {r.speed[0]:g}    # ci's band properties take one speed: the lowest",
                 "", "[[candidate]]", f'name = "design-{self.family["name"]}"',
                 f'delta = "{m.delta}"', f"domain = [{r.domain[0]:g}, {r.domain[1]:g}]"]
        if r.curvature:
            lines.append(f"curvature = {r.curvature:g}")
        lines += ["", "[candidate.require]", "verified = true"]
        if m.feasibility == "proved feasible":
            lines.append("feasible = true")
        width = m.band_m
        lines.append(f"tolerates_delay = {{ min = {r.delay:g}, rate = {r.rate:g}, "
                     f"band_limit = {r.band_limit:g} }}")
        if width is not None:
            lines.append(f"band_within = {{ max = {r.band_limit:g}, rate = {r.rate:g} }}"
                         "   # without delay or noise")
        lines.append("# not expressible in ci: the noise bounds and the speed range; "
                     "design's band certificate covers them")
        return "\n".join(lines) + "\n"

    def to_dict(self, *, timing: bool = True) -> dict[str, Any]:
        """JSON-ready values (``friwalk_verify/schemas/design.json``); ``timing=False`` drops the
        machine-dependent fields (workers, elapsed), so that two runs compare equal."""
        best = self.best
        out: dict[str, Any] = {
            "schema_version": JSON_SCHEMA_VERSION, "family": self.family,
            "requirements": self.requirements.to_dict(), "objective": self.objective,
            "objective_description": OBJECTIVES[self.objective], "search": self.search,
            "budget": self.budget, "gains": self.gains,
            "members": [m.to_dict() for m in self.members],
            "chosen": self.chosen, "closest": self.closest,
            "design": None if best is None else best.to_dict(),
            "reference": None if self.reference is None else self.reference.to_dict(),
            "rejected_better": [m.index for m in self.rejected_better()],
            "toml": self.toml_fragment(), "note": self.note(),
        }
        if timing:
            out["workers"] = self.workers
            out["elapsed_s"] = round(self.elapsed_s, 3)
        return out

    def to_json(self) -> str:
        """``to_dict`` as indented JSON."""
        return json.dumps(self.to_dict(), indent=2, sort_keys=True) + "\n"

    def note(self) -> str:
        """The closing note: the design against the reference (both certified, proved)."""
        best, ref = self.best, self.reference
        if best is None:
            m = None if self.closest is None else self.members[self.closest]
            return ("no member satisfies the requirements" + (
                f"; closest: {m.delta} ({m.reason})" if m is not None else ""))
        text = f"design {best.delta}: {_fmt(best.objective, self.unit)} (proved)"
        if ref is not None:
            text += f"; reference {ref.delta}: {_fmt(ref.objective, self.unit)}" + (
                " (proved)" if ref.objective is not None else f" ({ref.reason})")
        return text

    def to_markdown(self) -> str:
        """A short human report (rendered from the same values as the JSON)."""
        r = self.requirements
        lines = [f"friwalk-verify design: family {self.family['template']} "
                 f"({len(self.members)} members), objective {self.objective}",
                 f"requirements: R = {r.turning_radius:g} m, speed {r.speed[0]:g}-{r.speed[1]:g} "
                 f"m/s, {r.rate:g} Hz, delay {r.delay:g} s, noise {r.noise_l:g} m / "
                 f"{r.noise_theta:g} rad, curvature <= {r.curvature:g} 1/m, band limit "
                 f"{r.band_limit * 100:g} cm, domain [{r.domain[0]:g}, {r.domain[1]:g}]",
                 f"search: {self.search}", "",
                 "| # | delta | feasibility | closed loop | band | objective | verdict |",
                 "| --- | --- | --- | --- | --- | --- | --- |"]
        for m in self.members:
            band = "not run" if m.band is None else (
                _fmt(m.band_m, "m") if m.band_m is not None else str(m.band["status"]))
            verdict = ("**chosen**" if m.index == self.chosen else "accepted" if m.accepted
                       else m.reason if m.reason.startswith("not chosen")
                       else f"rejected: {m.reason}")
            lines.append(f"| {m.index} | `{m.delta}` | {m.feasibility} | {m.status} | {band} | "
                         f"{_fmt(m.objective, self.unit)} | {verdict} |")
        lines += ["", self.note()]
        return "\n".join(lines) + "\n"
