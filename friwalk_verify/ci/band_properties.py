r"""The certified-band properties of a project file: ``band_within``, ``tolerates_delay``,
``min_rate`` (issue 15).

Each calls :func:`friwalk_verify.certify.band.search.certify_band` (interval-certified, so a
pass is **proved**; a band that cannot be certified is a failure, reported *inconclusive*):

* ``band_within = {max = B, rate = f}``: the band at ``f`` Hz is proved and its lateral width
  ``b_l R <= B`` m;
* ``tolerates_delay = {min = d, rate = f, band_limit = L}``: with input delay ``d`` s the band
  is proved within ``|l| <= L`` m;
* ``min_rate = {max = f, band_limit = L}``: at ``f`` Hz the band is proved within ``L`` m.

The walker's speed is ``|params.speed|``; a candidate's curvature bound enters as the set-valued
path curvature of the certificate.
"""

from __future__ import annotations

from typing import Any

from friwalk_verify.ci.config import Candidate, Requirement
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.outcomes import Status

__all__ = ["evaluate"]

_METHOD = "friwalk_verify.certify.band.search.certify_band (interval-certified)"


def evaluate(name: str, candidate: Candidate, req: Requirement,
             params: WalkerParameters) -> dict[str, Any]:
    """Keyword arguments of the ``PropertyResult`` of one band property."""
    from friwalk_verify.certify.band.search import DEFAULT_LIMIT, certify_band
    from friwalk_verify.certify.band.step_map import BandSettings

    assert req.bound is not None and req.sample_rate is not None
    R = params.turning_radius
    v = abs(params.speed)
    rate = req.bound if name == "min_rate" else req.sample_rate
    delay = req.bound if name == "tolerates_delay" else 0.0
    settings = BandSettings(rate=rate, speed=(v, v), delay=delay,
                            curvature=candidate.curvature or 0.0, params=params)
    limit_m = req.band_limit if name != "band_within" else min(0.15, max(req.bound * 2, 0.02))
    assert limit_m is not None
    cert = certify_band(candidate.delta, settings, limit=(limit_m / R, DEFAULT_LIMIT[1]))
    proved = cert.status is Status.PROVED
    width = cert.b_l * R if cert.b_l is not None else None
    if name == "band_within":
        passed = proved and width is not None and width <= req.bound
        measured: Any = width if proved else "not certified"
        text = f"{width:.4g}" if proved and width is not None else "not certified"
    else:
        passed = proved
        measured = "certified" if proved else "not certified"
        text = measured + (f" (|l| <= {width:.3g} m)" if proved and width is not None else "")
    detail = (f"{rate:g} Hz, delay {delay:g} s, speed {v:g} m/s: band |l| <= "
              f"{'n/a' if width is None else format(width, '.4g')} m, |theta| <= "
              f"{'n/a' if cert.b_theta is None else format(cert.b_theta, '.4g')} rad, entry "
              f"within {cert.entry_steps} samples; {cert.detail}")
    return {"measured": measured, "measured_text": text, "passed": bool(passed), "error": False,
            "status": Status.PROVED if proved else Status.INCONCLUSIVE, "method": _METHOD,
            "detail": detail}
