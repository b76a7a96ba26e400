r"""The robustness study: certified band, certified margins and sampled evidence beside them.

:func:`robustness` answers, for a ``delta`` and controller settings, the two questions of the
walker as built:

* how close to the path the sampled controller keeps the walker, **proved**
  (:func:`~friwalk_verify.certify.band.search.certify_band`);
* how much input delay, measurement error, speed, path curvature and how low a rate it
  tolerates before the band fails.  Each **margin** is a bisection on certificates and is
  reported as "certified up to ``a``; not certified at ``b``": the band is *proved* at ``a``;
  at ``b`` the proof gave up (the closure leaves the band limit, or attraction is undecided),
  which is not a failure of the loop.  ``b = None``: still certified at the search end.
  Beside it, the **observed failure** (:mod:`.robustness_observed`): the smallest disturbance
  at which an adversary that plays the disturbances within their bounds drives a simulated
  trajectory out of the band limit -- **sampled evidence**.

Beside each certificate: batch simulations (:func:`~friwalk_verify.hybrid.disturbed.
simulate_disturbed`) at the same settings, worst-case noise model, which are **sampled
evidence**: band, switches per second and per metre, brake lock commands per second.
"""

from __future__ import annotations

import dataclasses
import multiprocessing as mp
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.certify.band.certificate import BandCertificate
from friwalk_verify.certify.band.search import DEFAULT_DOMAIN, DEFAULT_LIMIT, certify_band
from friwalk_verify.certify.band.step_map import MAX_QUEUE, BandSettings
from friwalk_verify.check.robustness_observed import observed_failure, with_value
from friwalk_verify.check.robustness_report import RobustnessReport
from friwalk_verify.errors import InvalidArgument, check_finite
from friwalk_verify.hybrid.disturbed import Disturbances, simulate_disturbed
from friwalk_verify.model.approach_function import ApproachFunction, as_approach_function
from friwalk_verify.outcomes import ArrayFields, Serialised, Status

__all__ = ["robustness", "Margin", "sampled_evidence", "band_curve", "margin_search"]

#: Margins searched by default (fields of :class:`BandSettings`; ``speed`` is the top of the
#: speed range, its bottom kept).
MARGINS = ("delay", "noise_l", "noise_theta", "rate", "speed", "curvature")
#: Unit of each margin.
UNITS = {"delay": "s", "noise_l": "m", "noise_theta": "rad", "rate": "Hz", "speed": "m/s",
         "curvature": "1/m"}


@dataclass(frozen=True, kw_only=True)
class Margin(Serialised):
    """A margin: certified up to ``certified``, not certified at ``not_certified``.

    Attributes
    ----------
    name : str
        ``delay`` (s), ``noise_l`` (m), ``noise_theta`` (rad), ``rate`` (Hz), ``speed`` (top of
        the speed range, m/s) or ``curvature`` (1/m).
    certified : float or None
        The band is proved at this value (``None``: not even at the given settings).
    not_certified : float or None
        The proof gives up at this value (``None``: still proved at the search end); the loop
        may still hold there (see ``observed``).
    search_end : float
        The far end of the certificate search.
    observed : dict or None
        The observed failure (:func:`~.robustness_observed.observed_failure`, sampled
        evidence), or ``None`` when not searched.
    """

    name: str
    certified: float | None
    not_certified: float | None
    search_end: float
    evaluations: int
    reason: str = ""
    observed: dict[str, Any] | None = None

    @property
    def unit(self) -> str:
        """The unit of the margin (``s``, ``m``, ``rad``, ``Hz``, ...)."""
        return UNITS[self.name]

    #: The JSON object: the fields, with the unit.
    JSON_FIELDS = ("name", "certified", "not_certified", "search_end", "evaluations", "reason",
                   "observed", "unit")


def _changed(settings: BandSettings, name: str, value: float) -> BandSettings:
    """``settings`` with its field ``name`` set to ``value``."""
    changes: dict[str, Any] = {name: value}
    return dataclasses.replace(settings, **changes)


def _holds(cert: BandCertificate) -> bool:
    return cert.holds


def _certificate(delta: ApproachFunction, s: BandSettings, *, domain: tuple[float, float],
                 limit: tuple[float, float],
                 cache: dict[Any, BandCertificate]) -> BandCertificate:
    """One band certificate, cached by its settings (the same settings are certified once)."""
    key = (s, tuple(domain), tuple(limit))
    if key not in cache:
        cache[key] = certify_band(delta, s, domain=domain, limit=limit)
    return cache[key]


def margin_search(delta: ApproachFunction, base: BandSettings, name: str, *, end: float,
                  steps: int, domain: tuple[float, float], limit: tuple[float, float],
                  cache: dict[Any, BandCertificate]) -> Margin:
    """Bisect ``name`` between its value in ``base`` and ``end`` on band certificates."""

    def cert(value: float) -> BandCertificate:
        return _certificate(delta, with_value(base, name, value), domain=domain, limit=limit,
                            cache=cache)

    start = float(base.speed[1] if name == "speed" else getattr(base, name))
    evaluations = 1
    if not _holds(cert(start)):
        return Margin(name=name, certified=None, not_certified=start, search_end=end,
                      evaluations=evaluations, reason=cert(start).detail)
    evaluations += 1
    if _holds(cert(end)):
        return Margin(name=name, certified=end, not_certified=None, search_end=end,
                      evaluations=evaluations, reason="holds at the search end")
    good, bad = start, end
    for _ in range(steps):
        mid = float(np.sqrt(good * bad)) if name == "rate" else 0.5 * (good + bad)
        evaluations += 1
        if _holds(cert(mid)):
            good = mid
        else:
            bad = mid
    return Margin(name=name, certified=good, not_certified=bad, search_end=end,
                  evaluations=evaluations, reason=cert(bad).detail)


def sampled_evidence(delta: ApproachFunction, settings: BandSettings, *,
                     domain: tuple[float, float], sample: int, seed: int,
                     noise_model: str = "worst",
                     memo: dict[Any, dict[str, Any]] | None = None) -> dict[str, Any]:
    """Batch simulation at ``settings`` from ``sample`` seeded starts of ``domain``.

    ``memo`` (optional) keeps the results of one study: the same settings are simulated once.
    """
    key = (settings, tuple(domain), sample, seed, noise_model)
    if memo is not None and key in memo:
        return memo[key]
    rng = np.random.default_rng(seed)
    states = np.column_stack([rng.uniform(-domain[0], domain[0], sample),
                              rng.uniform(-domain[1], domain[1], sample)])
    dist = Disturbances.of(settings, noise_model=noise_model, seed=seed, params=settings.params)
    run = simulate_disturbed(delta, states, dist)
    out = {"status": Status.SAMPLED.value, "starts": sample, "seed": seed,
            "noise_model": noise_model, "duration_s": run.steps / settings.rate,
            "tail_s": run.tail_steps / settings.rate,
            "band": {"l": float(run.band[:, 0].max()), "theta": float(run.band[:, 1].max()),
                     "l_m": float(run.band[:, 0].max()) * settings.params.turning_radius},
            "switches_per_s": float(run.switch_rate_s.mean()),
            "switches_per_m": float(run.switch_rate_m.mean()),
            "brake_commands_per_s": float(run.brake_rate_s.mean())}
    if memo is not None:
        memo[key] = out
    return out


def band_curve(delta: ApproachFunction, base: BandSettings, name: str,
               values: tuple[float, ...], *, domain: tuple[float, float],
               limit: tuple[float, float], sample: int, seed: int,
               cache: dict[Any, BandCertificate],
               memo: dict[Any, dict[str, Any]] | None = None) -> list[dict[str, Any]]:
    """Certified and simulated band at each value of ``name`` (the figure's points)."""
    rows = []
    for value in values:
        s = with_value(base, name, value)
        c = _certificate(delta, s, domain=domain, limit=limit, cache=cache)
        sim = sampled_evidence(delta, s, domain=domain, sample=sample, seed=seed, memo=memo)
        rows.append({name: value, "status": c.status.value, "certified_l": c.b_l,
                     "certified_theta": c.b_theta, "simulated_l": sim["band"]["l"],
                     "simulated_theta": sim["band"]["theta"]})
    return rows


def robustness(delta: ApproachFunction | str, settings: BandSettings | None = None, *,
               domain: tuple[float, float] = DEFAULT_DOMAIN,
               band_limit: float = 0.02,
               margins: tuple[str, ...] = MARGINS, bisection_steps: int = 3,
               curves: bool = True, sample: int = 200, seed: int = 0,
               observed: bool = True, workers: int = 1) -> RobustnessReport:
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
        Which margins to search (subset of :data:`MARGINS`).
    bisection_steps : int
        Halvings of each margin bracket (certificates and observed failure alike).
    curves : bool
        Compute the band-vs-rate and band-vs-delay points of the figure.
    sample, seed : int
        Batch size and seed of the sampled evidence.
    observed : bool
        Search the observed failure beside each margin (adversarial simulation).
    workers : int
        Processes for the margins and curves (forked; ``1``: this process).  The report does
        not depend on it (each part is deterministic), only the wall time does.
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
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= 64:
        raise InvalidArgument("workers", workers, "an integer in [1, 64]")
    limit = (band_limit / R, DEFAULT_LIMIT[1])
    cache: dict[Any, BandCertificate] = {}
    memo: dict[Any, dict[str, Any]] = {}
    cert = _certificate(delta, settings, domain=domain, limit=limit, cache=cache)
    evidence = sampled_evidence(delta, settings, domain=domain, sample=sample, seed=seed,
                                memo=memo)
    curvature_cap = 0.49 / R
    ends = {"delay": min(0.075, (MAX_QUEUE - 2) / settings.rate),
            "noise_l": 0.02, "noise_theta": 0.1, "rate": 10.0,
            "speed": max(2.0, settings.speed[1]), "curvature": min(1.0, curvature_cap)}
    # the adversary's search ends: well beyond the certificates' (the simulator has no queue cap)
    far = {"delay": 0.4, "noise_l": 0.05, "noise_theta": 0.3, "rate": 2.0, "speed": 5.0,
           "curvature": curvature_cap}
    rng = np.random.default_rng(seed)
    study = _Study(delta=delta, settings=settings, domain=(domain[0], domain[1]), limit=limit,
                   steps=int(bisection_steps), sample=int(sample), seed=seed,
                   observed=observed, ends=ends, far=far,
                   starts=np.column_stack([rng.uniform(-domain[0], domain[0], 4),
                                           rng.uniform(-domain[1], domain[1], 4)]))
    parts = [("margin", name) for name in margins] + (
        [("curve", "rate"), ("curve", "delay")] if curves else [])
    outs = _run_parts(study, parts, cache, memo, int(workers))
    found = {name: out[0] for (kind, name), out in zip(parts, outs, strict=True)
             if kind == "margin"}
    at_margin = {name: out[1] for (kind, name), out in zip(parts, outs, strict=True)
                 if kind == "margin" and out[1] is not None}
    rows = {name: out[0] for (kind, name), out in zip(parts, outs, strict=True)
            if kind == "curve"}
    keys = set(cache).union(*(out[2] for out in outs))
    return RobustnessReport(delta=delta.text, settings=settings.to_dict(),
                            certificate=cert.to_dict(), evidence=evidence,
                            margins={k: v.to_dict() for k, v in found.items()},
                            evidence_at_margins=at_margin, curves=rows,
                            band_limit_m=band_limit, domain=(domain[0], domain[1]),
                            certificates=len(keys),
                            elapsed_s=time.perf_counter() - t0)


@dataclass(frozen=True, kw_only=True, repr=False)
class _Study(ArrayFields):
    """The fixed inputs of one study's parts (a margin with its observed failure, a curve)."""

    delta: ApproachFunction
    settings: BandSettings
    domain: tuple[float, float]
    limit: tuple[float, float]
    steps: int
    sample: int
    seed: int
    observed: bool
    ends: dict[str, float]
    far: dict[str, float]
    starts: np.ndarray


def _part(st: _Study, kind: str, name: str, cache: dict[Any, BandCertificate],
          memo: dict[Any, dict[str, Any]]) -> tuple[Any, Any, set[Any]]:
    """One part: ``(Margin, evidence at it, keys)`` or ``(curve rows, None, keys)``."""
    s0 = st.settings
    kw: dict[str, Any] = {"domain": st.domain, "limit": st.limit}
    if kind == "curve":
        if name == "rate":
            values = tuple(sorted({round(s0.rate * k, 6) for k in (0.4, 0.6, 1.0, 1.5)}))
        else:
            top = st.ends["delay"] * 0.6
            values = tuple(round(s0.delay + top * k / 4, 6) for k in range(5))
        rows = band_curve(st.delta, s0, name, values, sample=st.sample, seed=st.seed,
                          cache=cache, memo=memo, **kw)
        return rows, None, set(cache)
    m = margin_search(st.delta, s0, name, end=st.ends[name], steps=st.steps, cache=cache, **kw)
    if st.observed:
        origin = m.certified if m.certified is not None else (
            s0.speed[1] if name == "speed" else float(getattr(s0, name)))
        if (name == "rate") == (st.far[name] < origin):
            m = dataclasses.replace(m, observed=observed_failure(
                st.delta, s0, name, start=origin, end=st.far[name], limit=st.limit,
                starts=st.starts, seed=st.seed, steps=st.steps))
    at = None
    if m.certified is not None:
        at = sampled_evidence(st.delta, with_value(s0, name, m.certified), domain=st.domain,
                              sample=st.sample, seed=st.seed, memo=memo)
    return m, at, set(cache)


#: The study and its caches as a forked worker inherits them (set just before the fork).
_FORKED: tuple[Any, ...] | None = None


def _forked_part(index: int) -> tuple[Any, Any, set[Any]]:
    assert _FORKED is not None
    st, parts, cache, memo = _FORKED
    kind, name = parts[index]
    return _part(st, kind, name, dict(cache), dict(memo))


def _run_parts(st: _Study, parts: list[tuple[str, str]], cache: dict[Any, BandCertificate],
               memo: dict[Any, dict[str, Any]], workers: int) -> list[tuple[Any, Any, set[Any]]]:
    """The parts in order, in this process or in ``workers`` forked ones (same results: each
    part is deterministic and shares only the caches of the settings certified before)."""
    if workers == 1 or len(parts) < 2 or "fork" not in mp.get_all_start_methods():
        return [_part(st, kind, name, cache, memo) for kind, name in parts]
    global _FORKED
    _FORKED = (st, parts, cache, memo)
    try:
        with ProcessPoolExecutor(max_workers=workers,
                                 mp_context=mp.get_context("fork")) as pool:
            return list(pool.map(_forked_part, range(len(parts))))
    finally:
        _FORKED = None
