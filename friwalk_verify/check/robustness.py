r"""The robustness study: certified band, certified margins and sampled evidence beside them.

:func:`robustness` answers, for a ``delta`` and controller settings, the two questions of the
walker as built:

* how close to the path the sampled controller keeps the walker, **proved**
  (:func:`~friwalk_verify.certify.band.search.certify_band`);
* how much input delay, measurement error and how low a rate it tolerates before the band
  fails.  Each **margin** is a bisection on certificates and is reported as a bracket
  ``[a, b]``: the band is *proved* at ``a`` and fails (the closure leaves the band limit, or
  attraction is undecided) at ``b``.  ``b = None`` means it still holds at the search end.

Beside each certificate: batch simulations (:func:`~friwalk_verify.hybrid.disturbed.
simulate_disturbed`) at the same settings, worst-case noise model, which are **sampled
evidence**: band, switches per second and per metre, brake lock commands per second.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.certify.band.certificate import BandCertificate
from friwalk_verify.certify.band.search import DEFAULT_DOMAIN, DEFAULT_LIMIT, certify_band
from friwalk_verify.certify.band.step_map import MAX_QUEUE, BandSettings
from friwalk_verify.check.robustness_report import RobustnessReport
from friwalk_verify.errors import InvalidArgument, check_finite
from friwalk_verify.hybrid.disturbed import Disturbances, simulate_disturbed
from friwalk_verify.model.approach_function import ApproachFunction, as_approach_function

__all__ = ["robustness", "Margin", "sampled_evidence", "band_curve", "margin_search"]

#: Margins searched by default (fields of :class:`BandSettings`).
MARGINS = ("delay", "noise_l", "noise_theta", "rate")


@dataclass(frozen=True, kw_only=True)
class Margin:
    """A margin bracket: the band is proved at ``certified`` and fails at ``fails``.

    Attributes
    ----------
    name : str
        ``delay`` (s), ``noise_l`` (m), ``noise_theta`` (rad) or ``rate`` (Hz).
    certified : float or None
        The value at which the band is proved (``None``: not even at the given settings).
    fails : float or None
        The value at which it is not (``None``: it still holds at the search end).
    search_end : float
        The far end of the search.
    """

    name: str
    certified: float | None
    fails: float | None
    search_end: float
    evaluations: int
    reason: str = ""

    def to_dict(self) -> dict[str, Any]:
        """Plain values."""
        return dataclasses.asdict(self)


def _changed(settings: BandSettings, name: str, value: float) -> BandSettings:
    """``settings`` with its field ``name`` set to ``value``."""
    changes: dict[str, Any] = {name: value}
    return dataclasses.replace(settings, **changes)


def _holds(cert: BandCertificate) -> bool:
    return cert.holds


def margin_search(delta: ApproachFunction, base: BandSettings, name: str, *, end: float,
                  steps: int, domain: tuple[float, float], limit: tuple[float, float],
                  cache: dict[Any, BandCertificate]) -> Margin:
    """Bisect ``name`` between its value in ``base`` and ``end`` on band certificates."""

    def cert(value: float) -> BandCertificate:
        s = _changed(base, name, value)
        key = (name, value)
        if key not in cache:
            cache[key] = certify_band(delta, s, domain=domain, limit=limit)
        return cache[key]

    start = float(getattr(base, name))
    evaluations = 1
    if not _holds(cert(start)):
        return Margin(name=name, certified=None, fails=start, search_end=end,
                      evaluations=evaluations, reason=cert(start).detail)
    evaluations += 1
    if _holds(cert(end)):
        return Margin(name=name, certified=end, fails=None, search_end=end,
                      evaluations=evaluations, reason="holds at the search end")
    good, bad = start, end
    for _ in range(steps):
        mid = float(np.sqrt(good * bad)) if name == "rate" else 0.5 * (good + bad)
        evaluations += 1
        if _holds(cert(mid)):
            good = mid
        else:
            bad = mid
    return Margin(name=name, certified=good, fails=bad, search_end=end,
                  evaluations=evaluations, reason=cert(bad).detail)


def sampled_evidence(delta: ApproachFunction, settings: BandSettings, *,
                     domain: tuple[float, float], sample: int, seed: int,
                     noise_model: str = "worst") -> dict[str, Any]:
    """Batch simulation at ``settings`` from ``sample`` seeded starts of ``domain``."""
    rng = np.random.default_rng(seed)
    states = np.column_stack([rng.uniform(-domain[0], domain[0], sample),
                              rng.uniform(-domain[1], domain[1], sample)])
    dist = Disturbances(rate=settings.rate, speed=settings.speed, delay=settings.delay,
                        noise_l=settings.noise_l, noise_theta=settings.noise_theta,
                        noise_model=noise_model, curvature=settings.curvature, seed=seed,
                        params=settings.params)
    run = simulate_disturbed(delta, states, dist)
    return {"status": "sampled evidence", "starts": sample, "seed": seed,
            "noise_model": noise_model, "duration_s": run.steps / settings.rate,
            "tail_s": run.tail_steps / settings.rate,
            "band": {"l": float(run.band[:, 0].max()), "theta": float(run.band[:, 1].max()),
                     "l_m": float(run.band[:, 0].max()) * settings.params.turning_radius},
            "switches_per_s": float(run.switch_rate_s.mean()),
            "switches_per_m": float(run.switch_rate_m.mean()),
            "brake_commands_per_s": float(run.brake_rate_s.mean())}


def band_curve(delta: ApproachFunction, base: BandSettings, name: str,
               values: tuple[float, ...], *, domain: tuple[float, float],
               limit: tuple[float, float], sample: int, seed: int,
               cache: dict[Any, BandCertificate]) -> list[dict[str, Any]]:
    """Certified and simulated band at each value of ``name`` (the figure's points)."""
    rows = []
    for value in values:
        s = _changed(base, name, value)
        key = (name, value)
        if key not in cache:
            cache[key] = certify_band(delta, s, domain=domain, limit=limit)
        c = cache[key]
        sim = sampled_evidence(delta, s, domain=domain, sample=sample, seed=seed)
        rows.append({name: value, "status": c.status.value, "certified_l": c.b_l,
                     "certified_theta": c.b_theta, "simulated_l": sim["band"]["l"],
                     "simulated_theta": sim["band"]["theta"]})
    return rows


def robustness(delta: ApproachFunction | str, settings: BandSettings | None = None, *,
               domain: tuple[float, float] = DEFAULT_DOMAIN,
               band_limit: float = 0.02,
               margins: tuple[str, ...] = MARGINS, bisection_steps: int = 3,
               curves: bool = True, sample: int = 200, seed: int = 0) -> RobustnessReport:
    r"""The robustness study of ``delta`` at ``settings`` (see the module docstring).

    Parameters
    ----------
    delta : ApproachFunction or str
        ``delta(l_tilde)``.
    settings : BandSettings
        Rate, speed range, delay, noise and curvature bounds (default 50 Hz, 0.5 m/s, none).
    domain : (float, float)
        Attraction domain ``(|l_tilde|, |theta_tilde|)`` of every certificate.
    band_limit : float
        Lateral band limit in m: a band wider than this (or ``|theta| > 0.35`` rad) fails.
    margins : tuple of str
        Which margins to search (subset of ``delay``, ``noise_l``, ``noise_theta``, ``rate``).
    bisection_steps : int
        Halvings of each margin bracket.
    curves : bool
        Compute the band-vs-rate and band-vs-delay points of the figure.
    sample, seed : int
        Batch size and seed of the sampled evidence.
    """
    t0 = time.perf_counter()
    delta = as_approach_function(delta)
    settings = settings or BandSettings()
    band_limit = check_finite("band_limit", band_limit)
    R = settings.params.turning_radius
    if not 0 < band_limit / R <= 0.5:
        raise InvalidArgument("band_limit", band_limit, f"a lateral limit in (0, {0.5 * R:g}] m")
    for name in margins:
        if name not in MARGINS:
            raise InvalidArgument("margins", name, f"one of {MARGINS}")
    if isinstance(bisection_steps, bool) or not 0 <= int(bisection_steps) <= 12:
        raise InvalidArgument("bisection_steps", bisection_steps, "an integer in [0, 12]")
    if isinstance(sample, bool) or not 1 <= int(sample) <= 10_000:
        raise InvalidArgument("sample", sample, "an integer in [1, 10000]")
    limit = (band_limit / R, DEFAULT_LIMIT[1])
    cache: dict[Any, BandCertificate] = {}
    cert = certify_band(delta, settings, domain=domain, limit=limit)
    evidence = sampled_evidence(delta, settings, domain=domain, sample=sample, seed=seed)
    ends = {"delay": min(0.08, (MAX_QUEUE - 2) / settings.rate),
            "noise_l": 0.02, "noise_theta": 0.1, "rate": 10.0}
    found = {}
    for name in margins:
        found[name] = margin_search(delta, settings, name, end=ends[name],
                                    steps=int(bisection_steps), domain=domain, limit=limit,
                                    cache=cache)
    at_margin = {}
    for name, m in found.items():
        if m.certified is not None:
            s = _changed(settings, name, m.certified)
            at_margin[name] = sampled_evidence(delta, s, domain=domain, sample=sample,
                                               seed=seed)
    rows: dict[str, list[dict[str, Any]]] = {}
    if curves:
        f = settings.rate
        rows["rate"] = band_curve(delta, settings, "rate",
                                  tuple(sorted({round(f * k, 6) for k in (0.4, 0.6, 1.0, 1.5)})),
                                  domain=domain, limit=limit, sample=sample, seed=seed,
                                  cache=cache)
        top = ends["delay"] * 0.6
        rows["delay"] = band_curve(delta, settings, "delay",
                                   tuple(round(settings.delay + top * k / 4, 6) for k in range(5)),
                                   domain=domain, limit=limit, sample=sample, seed=seed,
                                   cache=cache)
    return RobustnessReport(delta=delta.text, settings=settings.to_dict(),
                            certificate=cert.to_dict(), evidence=evidence,
                            margins={k: v.to_dict() for k, v in found.items()},
                            evidence_at_margins=at_margin, curves=rows,
                            band_limit_m=band_limit, domain=(domain[0], domain[1]),
                            certificates=len(cache) + 1,
                            elapsed_s=time.perf_counter() - t0)

