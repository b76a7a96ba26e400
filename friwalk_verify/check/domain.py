"""A δ and a curvature bound checked against the domain of the claims, in the user's units.

Both raise :class:`~friwalk_verify.errors.InvalidArgument` before anything is certified: a δ
that is not real somewhere on the domain (``sqrt(l)`` for l̃ < 0) and a curvature bound for
which the path frame is singular inside the domain (1 − κ l̃ = 0).  Imports the ground floor and
``model/`` only.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from friwalk_verify.conventions import WalkerParameters, normalise_curvature
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction, l_symbol

__all__ = ["check_curvature_on_domain", "check_real_on_domain", "floor3"]


def floor3(x: float) -> float:
    """``x > 0`` rounded *down* to three significant digits (a strict bound stays strict)."""
    e = math.floor(math.log10(x)) - 2
    return math.floor(x / 10.0**e * (1 - 1e-12)) * 10.0**e


def check_curvature_on_domain(
    curvature: float | None, domain: tuple[float, float], params: WalkerParameters
) -> float:
    """Return κ = K·R, or raise ``InvalidArgument`` in the user's units (K in 1/m).

    The path frame is singular where 1 − κ l̃ = 0, so every claim needs κ·max|l̃| < 1 on the
    domain; the message gives the largest K for this domain and the largest symmetric domain
    for this K.

    Examples
    --------
    >>> from friwalk_verify.conventions import WalkerParameters
    >>> check_curvature_on_domain(0.5, (-10.0, 10.0), WalkerParameters())
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: curvature=0.5: expected a bound K (1/m) with
    K*R*max|l| < 1 on the domain [-10, 10] (R = 0.3 m): K <= 0.333 1/m for this domain, or ...
    """
    kappa = float(normalise_curvature(curvature or 0.0, params))
    lo, hi = domain
    big = max(abs(lo), abs(hi))
    if kappa * big >= 1.0:
        radius = float(params.turning_radius)
        raise InvalidArgument(
            "curvature",
            curvature,
            f"a bound K (1/m) with K*R*max|l| < 1 on the domain [{lo:g}, {hi:g}] "
            f"(R = {radius:g} m): K <= {floor3(1.0 / (radius * big)):g} 1/m for this domain, "
            f"or a domain within [-{floor3(1.0 / kappa):g}, {floor3(1.0 / kappa):g}] "
            f"for K = {curvature:g} 1/m",
        )
    return kappa


def check_real_on_domain(delta: ApproachFunction, domain: tuple[float, float],
                         *, n: int = 2001) -> None:
    """Raise ``InvalidArgument`` if δ is not real somewhere on the domain.

    δ is evaluated on ``n`` evenly spaced points; a point where numpy gives NaN counts only if
    an independent evaluation (sympy, 30 digits) returns a finite non-real number there, so a
    removable 0/0 is not rejected.  The boundaries of each non-real stretch are bisected to
    1e-9 and reported.

    Examples
    --------
    >>> from friwalk_verify.model.approach_function import ApproachFunction
    >>> check_real_on_domain(ApproachFunction.parse("sqrt(l)"), (-10.0, 10.0))
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: expression='sqrt(l)': expected a delta that is real on
    the domain [-10, 10]; it is not real for l in [-10, 0) (e.g. delta(-10) = 3.16228*I); ...
    """
    import sympy

    lo, hi = domain
    grid = np.linspace(lo, hi, n)
    with np.errstate(all="ignore"):
        values = np.broadcast_to(np.asarray(delta.value(grid), dtype=float), grid.shape)

    def value_at(x: float, digits: int) -> Any:
        """``delta(x)`` by sympy, or ``None`` where sympy refuses to build it: a ``Min``/``Max``
        of a non-real argument ("not comparable") has no real value."""
        try:
            return sympy.N(delta.expr.subs(l_symbol(), sympy.Float(x, 30)), digits)
        except (TypeError, ValueError):
            return None

    def not_real(x: float) -> bool:
        value = value_at(x, 30)
        if value is None:
            return True
        v = complex(value)
        return math.isfinite(v.real) and math.isfinite(v.imag) and abs(v.imag) > 1e-12 * (
            1.0 + abs(v.real))

    def is_nan(x: float) -> bool:
        with np.errstate(all="ignore"):
            return bool(np.isnan(float(np.asarray(delta.value(np.array([x])), dtype=float)[0])))

    bad = np.isnan(values)
    if not bad.any():
        return
    runs: list[tuple[int, int]] = []
    i = 0
    while i < n:
        if bad[i]:
            j = i
            while j + 1 < n and bad[j + 1]:
                j += 1
            runs.append((i, j))
            i = j + 1
        else:
            i += 1
    stretches: list[str] = []
    witness: tuple[float, str] | None = None
    for i, j in runs:
        probe = float(grid[(i + j) // 2])
        if not not_real(probe) and not not_real(float(grid[i])):
            continue  # NaN of another kind (0/0 at a point): not decided here
        if witness is None:
            x = float(grid[i])
            value = value_at(x, 6)
            witness = (x, "a Min/Max of a non-real value" if value is None else sympy.sstr(value))

        def edge(inside: float, outside: float) -> float:
            for _ in range(80):
                mid = 0.5 * (inside + outside)
                if is_nan(mid):
                    inside = mid
                else:
                    outside = mid
                if abs(outside - inside) < 1e-9:
                    break
            return 0.5 * (inside + outside)

        a = float(grid[i]) if i == 0 else edge(float(grid[i]), float(grid[i - 1]))
        b = float(grid[j]) if j == n - 1 else edge(float(grid[j]), float(grid[j + 1]))
        left = "[" if i == 0 else "("
        right = "]" if j == n - 1 else ")"
        a_txt = f"{a:.6g}" if abs(a) > 1e-8 else "0"
        b_txt = f"{b:.6g}" if abs(b) > 1e-8 else "0"
        stretches.append(f"{left}{a_txt}, {b_txt}{right}")
    if witness is None:
        return
    raise InvalidArgument(
        "expression",
        delta.text,
        f"a delta that is real on the domain [{lo:g}, {hi:g}]; it is not real for l in "
        f"{', '.join(stretches)} (e.g. delta({witness[0]:g}) = {witness[1]}); restrict --domain",
    )
