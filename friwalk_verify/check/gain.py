r"""The gain of the family δ(k·l̃): the largest feasible k, and the largest k proved.

:func:`largest_feasible_gain` brackets the largest k with max |u_eq| ≤ 1 (certified);
:func:`largest_proved_gain` is a stage of :func:`~friwalk_verify.check.verify.verify` after an
inconclusive closed loop (``closed_loop.largest_proved_gain`` of the report).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from friwalk_verify.check.domain import check_curvature_on_domain
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import check_curvature, check_domain
from friwalk_verify.model.approach_function import as_approach_function
from friwalk_verify.outcomes import Outcome, Serialised, Status

#: The largest |l| of a domain (as in :mod:`.verify` and ``synthesize``): simulate's bound
#: on |l| (``hybrid.dispatch.MAX_ABS_L``), so that every start of a verified domain can be
#: simulated.  The closed-loop certificate's manifold partition grows with the width of the
#: domain (about 8 cells per unit of l~); at 1e6 it took over 600 s and 2.6 GB before any
#: budget was checked.
DOMAIN_LIMIT = 1e3

__all__ = ["GainCertificate", "ProvedGain", "largest_proved_gain", "largest_feasible_gain",
           "gain_certificate"]


@dataclass(frozen=True, kw_only=True)
class GainCertificate(Outcome):
    """The certified bracket of the largest feasible gain ``k`` of δ(k·l̃) (the
    ``largest_feasible_gain`` object of ``check``): an
    :class:`~friwalk_verify.outcomes.Outcome` with the bracket, serialised after its fields.

    Attributes
    ----------
    k_feasible, k_infeasible : float or None
        Certified feasible / certified infeasible gains (``None`` when not bracketed).
    """

    k_feasible: float | None = None
    k_infeasible: float | None = None

    @classmethod
    def of(cls, outcome: Outcome, k_feasible: float | None,
           k_infeasible: float | None) -> GainCertificate:
        """The certificate of ``outcome`` with its bracket."""
        return cls(**{f.name: getattr(outcome, f.name) for f in fields(Outcome)},
                   k_feasible=k_feasible, k_infeasible=k_infeasible)


@dataclass(frozen=True, kw_only=True)
class ProvedGain(Serialised):
    """The largest gain ``k`` tried whose closed loop δ(k·l̃) is proved
    (``closed_loop.largest_proved_gain`` of ``check``).

    Attributes
    ----------
    k : float
        The gain.
    tried : tuple of mapping
        Every gain tried, in order: ``{"k": k, "status": "proved" | ...}``.
    detail : str
        What is claimed.
    """

    k: float
    tried: tuple[Mapping[str, Any], ...]
    detail: str


def largest_proved_gain(expr: Any, domain: tuple[float, float], done: Mapping[str, Any],
                        effort: int, timeout: float) -> ProvedGain | None:
    """For an inconclusive closed loop: the largest gain ``k`` tried for which the closed loop
    of δ(k·l̃) is *proved* (``None`` when the closed loop was decided or no k was proved).

    Starts at the certified largest feasible gain (where the one-revolution lemma applies when
    the sign hypothesis holds), then bisects ``[k, 1]`` three times, each certificate with a
    quarter of ``effort``.  Each k reported is proved for itself; monotonicity in k is not
    assumed, so untried gains between them are not claimed.
    """
    import time

    import sympy

    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.model.approach_function import l_symbol

    closed, gain_cert = done.get("closed_loop"), done.get("gain")
    if closed is None or closed.status is not Status.INCONCLUSIVE or gain_cert is None:
        return None
    k_feasible = gain_cert.k_feasible
    if not k_feasible or not 0.0 < k_feasible < 1.0:
        return None
    var = l_symbol()
    end = time.monotonic() + timeout
    tried: list[dict[str, Any]] = []

    def proved(k: float) -> bool:
        left = end - time.monotonic()
        if left <= 0.0:
            return False
        scaled = expr.subs(var, sympy.Float(repr(k), 17) * var)
        cert = certify_closed_loop(scaled, domain, effort=max(1, effort // 4), timeout=left)
        tried.append({"k": k, "status": cert.status.value})
        return cert.status is Status.PROVED

    best = None
    lo, hi = float(f"{k_feasible:.6g}"), 1.0
    if lo > k_feasible:
        lo = float(f"{k_feasible * (1 - 1e-5):.6g}")
    if proved(lo):
        best = lo
        for _ in range(3):
            mid = float(f"{0.5 * (lo + hi):.3g}")
            if not lo < mid < hi:
                break
            if proved(mid):
                best, lo = mid, mid
            else:
                hi = mid
    if best is None:
        return None
    return ProvedGain(
        k=best, tried=tuple(tried),
        detail=f"the closed loop of delta({best:g}*l) is proved on the domain (each k "
        "tried certified on its own, a quarter of the effort each)")


def gain_certificate(delta_expr: Any, domain: tuple[float, float],
                     kappa_max: float) -> GainCertificate:
    """The certified bracket of the largest feasible gain."""
    from friwalk_verify.certify.theorem.gain import largest_feasible_gain as certify_gain

    cert = certify_gain(delta_expr, domain, kappa_max=kappa_max)
    return GainCertificate.of(cert.outcome, cert.k_feasible, cert.k_infeasible)


def largest_feasible_gain(
    delta: Any,
    *,
    domain: tuple[float, float] = (-10.0, 10.0),
    curvature: float | None = None,
    params: WalkerParameters | None = None,
) -> GainCertificate:
    """The largest gain ``k`` with :math:`\\max|u_{eq}| \\le 1` for the family δ(k·l̃).

    Returns the :class:`GainCertificate`: ``status``, ``k_feasible`` (certified feasible),
    ``k_infeasible`` (certified infeasible), ``method``, ``detail`` (``to_dict()`` is the
    ``largest_feasible_gain`` object of ``check --json``).
    """
    af = as_approach_function(delta)
    domain = check_domain("domain", domain, limit=DOMAIN_LIMIT)
    params = params or WalkerParameters()
    kappa = check_curvature_on_domain(check_curvature(curvature), domain, params)
    return gain_certificate(af.expr, domain, kappa)
