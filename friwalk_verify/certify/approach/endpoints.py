r"""The approach automaton's closed-form plans end at the origin (paper, eq. ``Boundary``).

The paper's partition (rule "paper" of the approach automaton) assigns one of six plans, each
a subsequence of Turning -> Straight -> Controlled.  With ``l' = sin(theta)``,
``theta' = u``, the flows are exact: Turn Right by ``a`` maps ``(l, theta)`` to
``(l + cos(theta - a) - cos(theta), theta - a)``, Turn Left by ``a`` to
``(l - cos(theta + a) + cos(theta), theta + a)``, Straight by ``s`` to
``(l + s sin(theta), theta)``.  The plans (``k`` the integer of the ``mod 2 pi``, ``s_X`` the
boundary functions of eq. ``Boundary``, ``d`` the approach angle):

* ``light`` (``sigma_R > 0 > sigma_P``): R by ``theta + t* - 2 pi k``, L by
  ``t* = arccos(1 - sigma_R/2)``;
* ``dark`` (``sigma_L < 0 < sigma_N``): L by ``t* - theta - 2 pi k``, R by
  ``t* = arccos(1 + sigma_L/2)``;
* ``E+R`` (``l >= 0``, ``sigma_P >= 0``): R by ``theta + d - 2 pi k``, S by
  ``sigma_P/sin d``, L by ``d``;
* ``E+L`` (``l >= 0``, ``sigma_L >= 0``): L by ``-d - theta - 2 pi k``, S by
  ``sigma_L/sin d``, L by ``d``;
* ``E-R`` (``l <= 0``, ``sigma_R <= 0``): R by ``theta - d - 2 pi k``, S by
  ``-sigma_R/sin d``, R by ``d``;
* ``E-L`` (``l <= 0``, ``sigma_N <= 0``): L by ``d - theta - 2 pi k``, S by
  ``-sigma_N/sin d``, R by ``d``;
* rule "shortest" also flies ``C_L-`` (R by ``theta - t* - 2 pi k``, L by ``2 pi - t*``,
  ``t* = arccos(1 - sigma_R/2)``) and ``C_R-`` (L by ``-t* - theta - 2 pi k``, R by
  ``2 pi - t*``, ``t* = arccos(1 + sigma_L/2)``).

:func:`endpoint_identities` proves with sympy that each plan's end state is
``(0, +-2 pi k + 2 pi j)`` (``simplify(end) == 0``), and checks it by a second route at
seeded random states: the Straight and turning displacements integrated by composite Simpson
quadrature of ``sin(theta(t))`` (not the antiderivative used symbolically).  It also proves
the two gap identities ``sigma_R - sigma_P = sigma_N - sigma_L = 2 (1 - cos d)`` used by
:mod:`.approach_cells`.  sympy is imported inside the functions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from friwalk_verify.outcomes import Serialised

__all__ = ["PLANS", "EXTRA_PLANS", "EndpointIdentity", "endpoint_identities", "plan_segments_of"]

#: The six plans of the paper's partition, in the order of :mod:`.approach_plans`.
PLANS = ("light", "dark", "E+R", "E+L", "E-R", "E-L")
#: The far-crossing circle plans of rule "shortest" (its other plans are ``light``, ``dark``
#: and the E plans' segments without their guards).
EXTRA_PLANS = ("C_L-", "C_R-")


@dataclass(frozen=True, kw_only=True)
class EndpointIdentity(Serialised):
    """One plan's end state, proved symbolically and checked numerically.

    Attributes
    ----------
    plan : str
        One of :data:`PLANS` (or ``"gap"`` for the two gap identities).
    segments : int
        Number of segments of the plan (at most three).
    symbolic : bool
        ``simplify(l_end) == 0`` and ``simplify(theta_end -+ 2 pi k - 2 pi j) == 0``, ``j`` in
        ``{0, +-1}`` (sympy).
    residual : float
        Largest distance to the origin (``|l_end| + |theta_end mod 2 pi|``) of the quadrature
        route over the sampled states (sampled evidence, not a proof).
    """

    plan: str
    segments: int
    symbolic: bool
    residual: float


def _sigmas(l: Any, c: Any, cd: Any) -> dict[str, Any]:
    """``sigma_R, sigma_L, sigma_N, sigma_P`` from ``l``, ``c = cos theta``, ``cd = cos d``."""
    return {"R": l + 1 - c, "L": l - 1 + c, "N": l + 1 - 2 * cd + c, "P": l - 1 + 2 * cd - c}


def plan_segments_of(plan: str, l: Any, th: Any, d: Any, k: Any, lib: Any
                     ) -> list[tuple[str, Any]]:
    """The segments ``(kind, amount)`` of ``plan`` from ``(l, th)``, ``kind in "RSL"``.

    ``lib`` supplies ``cos, sin, acos, pi`` (``sympy`` or ``math``/``numpy``); ``k`` is the
    integer of the ``mod 2 pi`` of the first turn.
    """
    s = _sigmas(l, lib.cos(th), lib.cos(d))
    two_pi_k = 2 * lib.pi * k
    if plan == "light":
        t = lib.acos(1 - s["R"] / 2)
        return [("R", th + t - two_pi_k), ("L", t)]
    if plan == "dark":
        t = lib.acos(1 + s["L"] / 2)
        return [("L", t - th - two_pi_k), ("R", t)]
    if plan in ("C_L-", "C_R-"):
        # rule "shortest": onto the circle at the far crossing, then a turn of 2 pi - t
        if plan == "C_L-":
            t = lib.acos(1 - s["R"] / 2)
            return [("R", th - t - two_pi_k), ("L", 2 * lib.pi - t)]
        t = lib.acos(1 + s["L"] / 2)
        return [("L", -t - th - two_pi_k), ("R", 2 * lib.pi - t)]
    sd = lib.sin(d)
    return {
        "E+R": [("R", th + d - two_pi_k), ("S", s["P"] / sd), ("L", d)],
        "E+L": [("L", -d - th - two_pi_k), ("S", s["L"] / sd), ("L", d)],
        "E-R": [("R", th - d - two_pi_k), ("S", -s["R"] / sd), ("R", d)],
        "E-L": [("L", d - th - two_pi_k), ("S", -s["N"] / sd), ("R", d)],
    }[plan]


def _fly_exact(segments: list[tuple[str, Any]], l: Any, th: Any, lib: Any) -> tuple[Any, Any]:
    """End state by the exact flows (antiderivative ``-cos``)."""
    for kind, a in segments:
        if kind == "S":
            l = l + a * lib.sin(th)
        elif kind == "R":
            l, th = l + lib.cos(th - a) - lib.cos(th), th - a
        else:
            l, th = l - lib.cos(th + a) + lib.cos(th), th + a
    return l, th


def _fly_quadrature(segments: list[tuple[str, float]], l: float, th: float,
                    nodes: int = 2001) -> tuple[float, float]:
    """End state by composite Simpson quadrature of ``l' = sin(theta)`` (second route)."""
    w = np.ones(nodes)
    w[1:-1:2], w[2:-1:2] = 4.0, 2.0
    t = np.linspace(0.0, 1.0, nodes)
    for kind, a in segments:
        u = {"R": -1.0, "L": 1.0, "S": 0.0}[kind]
        heading = th + u * a * t
        l += float(a * np.dot(w, np.sin(heading)) / (3.0 * (nodes - 1)))
        th += u * a
    return l, th


def _applies(plan: str, l: float, s: dict[str, float]) -> bool:
    return {"light": s["R"] > 0 > s["P"], "dark": s["L"] < 0 < s["N"],
            "E+R": l >= 0 and s["P"] >= 0, "E+L": l >= 0 and s["L"] >= 0,
            "E-R": l <= 0 and s["R"] <= 0, "E-L": l <= 0 and s["N"] <= 0,
            "C_L-": 0 <= s["R"] <= 4, "C_R-": -4 <= s["L"] <= 0}[plan]


@lru_cache(maxsize=1)
def endpoint_identities(samples: int = 40, seed: int = 7) -> tuple[EndpointIdentity, ...]:
    """Prove that every plan of :data:`PLANS` ends at the origin; check by quadrature.

    Returns one :class:`EndpointIdentity` per plan, then ``"gap"`` for
    ``sigma_R - sigma_P = sigma_N - sigma_L = 2 (1 - cos d)``.

    Examples
    --------
    >>> all(e.symbolic and e.residual < 1e-9 for e in endpoint_identities())
    True
    """
    import sympy

    l, th, d = sympy.symbols("l theta delta", real=True)
    k = sympy.Symbol("k", integer=True)
    rng = np.random.default_rng(seed)
    out = []
    for plan in (*PLANS, *EXTRA_PLANS):
        segs = plan_segments_of(plan, l, th, d, k, sympy)
        l_end, th_end = _fly_exact(segs, l, th, sympy)
        # the end heading is +-2 pi k (Turn Right / Left first), plus 2 pi j, j in {0, +-1}
        symbolic = sympy.simplify(l_end) == 0 and any(
            sympy.simplify(th_end - sign * 2 * sympy.pi * k - 2 * sympy.pi * j) == 0
            for sign in (1, -1) for j in (0, 1, -1))
        residual, found = 0.0, 0
        while found < samples:
            dd = float(rng.uniform(0.05, math.pi - 0.05))
            ll, tt = float(rng.uniform(-6.0, 6.0)), float(rng.uniform(-math.pi, math.pi))
            s = _sigmas(ll, math.cos(tt), math.cos(dd))
            if not _applies(plan, ll, s):
                continue
            found += 1
            first = plan_segments_of(plan, ll, tt, dd, 0, math)
            kk = math.floor(first[0][1] / (2 * math.pi))   # the first turn in [0, 2 pi)
            num = plan_segments_of(plan, ll, tt, dd, kk, math)
            le, te = _fly_quadrature(num, ll, tt)
            wrapped = abs(math.remainder(te, 2 * math.pi))
            residual = max(residual, abs(le) + wrapped)
        out.append(EndpointIdentity(plan=plan, segments=len(segs), symbolic=bool(symbolic),
                                    residual=residual))
    s = _sigmas(l, sympy.cos(th), sympy.cos(d))
    gap = 2 * (1 - sympy.cos(d))
    ok = sympy.simplify(s["R"] - s["P"] - gap) == 0 and sympy.simplify(s["N"] - s["L"] - gap) == 0
    out.append(EndpointIdentity(plan="gap", segments=0, symbolic=bool(ok), residual=0.0))
    return tuple(out)
