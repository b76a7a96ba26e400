r"""What to try after an inconclusive closed loop: the largest gain of δ(k·l̃) that is proved.

Used by :func:`~friwalk_verify.check.verify.verify` as a stage after the certificate and the
largest feasible gain (``closed_loop.largest_proved_gain`` of the report).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from friwalk_verify.outcomes import Status

__all__ = ["largest_proved_gain"]


def largest_proved_gain(expr: Any, domain: tuple[float, float], done: Mapping[str, Any],
                        effort: int, timeout: float) -> dict[str, Any] | None:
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

    closed, gain_cert = done.get("closed_loop"), done.get("gain") or {}
    if closed is None or closed.status is not Status.INCONCLUSIVE:
        return None
    k_feasible = gain_cert.get("k_feasible")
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
    return {"k": best, "tried": tried,
            "detail": f"the closed loop of delta({best:g}*l) is proved on the domain (each k "
            "tried certified on its own, a quarter of the effort each)"}
