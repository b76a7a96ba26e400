r"""The sympy symbols of the model, defined once: ``l`` (:math:`\tilde l`), ``theta``
(:math:`\tilde\theta`), the constant approach angle ``delta`` (:math:`\delta`) and the
normalised path curvature ``kappa`` (:math:`\kappa = cR`).

Every derivation, certificate and parsed approach function uses these; sympy identifies symbols
by name and assumptions, so a second ``Symbol("l", real=True)`` elsewhere would silently be the
same symbol, and one with other assumptions would silently be a different one.  sympy is imported
inside the functions (layer 1, model: imports the ground floor only).

Examples
--------
>>> l_symbol(), theta_symbol().is_real, delta_symbol().is_positive
(l, True, True)
"""

from __future__ import annotations

from typing import Any

__all__ = ["l_symbol", "theta_symbol", "delta_symbol", "kappa_symbol"]


def l_symbol() -> Any:
    r"""The one symbol of approach-function expressions: ``l`` (meaning :math:`\tilde l`), real."""
    import sympy

    return sympy.Symbol("l", real=True)


def theta_symbol() -> Any:
    r"""The heading-error symbol ``theta`` (meaning :math:`\tilde\theta`), real."""
    import sympy

    return sympy.Symbol("theta", real=True)


def delta_symbol() -> Any:
    r"""The constant approach angle :math:`\delta`, taken in :math:`(0, \pi)` (positive)."""
    import sympy

    return sympy.Symbol("delta", positive=True)


def kappa_symbol() -> Any:
    r"""The normalised path curvature :math:`\kappa = cR` (real, either sign)."""
    import sympy

    return sympy.Symbol("kappa", real=True)
