r"""What a worker runs: one certificate of one member, as plain JSON-ready values.

Each task is a pure function of its arguments (no clock, no randomness in its result), so the
search gives the same answer on one worker or many.  The calls are exactly those of ``check``
and ``robustness``, so that a user can re-derive every certificate from scratch:

* :func:`gain_task` -- :func:`~friwalk_verify.certify.theorem.gain.largest_feasible_gain` of
  the family's member at gain 1, on the reach region (the bisection on the gain);
* :func:`closed_loop_task` -- :func:`~friwalk_verify.certify.closed_loop.certificate.
  certify_closed_loop` on the domain, as :func:`friwalk_verify.verify` calls it (the
  ``closed_loop`` object of ``check``), with the box cover's work budget;
* :func:`band_task` -- :func:`~friwalk_verify.certify.band.search.certify_band` at the
  requirements' settings, as :func:`friwalk_verify.check.robustness.robustness` calls it (the
  ``certificate`` object of ``robustness``).

The certificates' wall-clock fields (``elapsed``) are dropped: they are not part of the answer.
"""

from __future__ import annotations

from typing import Any

from friwalk_verify.design.requirements import DesignRequirements

__all__ = ["gain_task", "closed_loop_task", "band_task", "CLOSED_LOOP_TIMEOUT"]

#: Wall-clock backstop of one closed-loop certificate, s (the work budget decides first).
CLOSED_LOOP_TIMEOUT = 120.0


def gain_task(text: str, req: DesignRequirements) -> dict[str, Any]:
    """Certified bracket ``[k_feasible, k_infeasible]`` of the largest feasible gain of ``text``."""
    from friwalk_verify.certify.theorem.gain import largest_feasible_gain
    from friwalk_verify.model.approach_function import as_approach_function

    cert = largest_feasible_gain(as_approach_function(text).expr, req.region,
                                 kappa_max=req.kappa)
    return {"status": cert.outcome.status.value, "k_feasible": cert.k_feasible,
            "k_infeasible": cert.k_infeasible, "region": list(req.region),
            "detail": cert.outcome.detail}


def closed_loop_task(text: str, req: DesignRequirements, effort: int
                     ) -> dict[str, Any]:
    """The closed-loop certificate of ``text`` on the domain (``check``'s ``closed_loop``)."""
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.model.approach_function import as_approach_function

    cert = certify_closed_loop(as_approach_function(text).expr, req.domain,
                               timeout=CLOSED_LOOP_TIMEOUT, kappa_max=req.kappa,
                               effort=effort)
    out = cert.to_dict()
    out.pop("elapsed", None)
    return out


def band_task(text: str, req: DesignRequirements) -> dict[str, Any]:
    """The band certificate of ``text`` at the requirements (``robustness``'s ``certificate``)."""
    from friwalk_verify.certify.band.search import DEFAULT_DOMAIN, DEFAULT_LIMIT, certify_band
    from friwalk_verify.model.approach_function import as_approach_function

    cert = certify_band(as_approach_function(text), req.band_settings(), domain=DEFAULT_DOMAIN,
                        limit=(req.band_limit / req.turning_radius, DEFAULT_LIMIT[1]))
    return cert.to_dict()
