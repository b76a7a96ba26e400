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

from collections.abc import Callable
from typing import Any

__all__ = ["l_symbol", "theta_symbol", "delta_symbol", "kappa_symbol"]


def _symbol_function(name: str, doc: str, **assumptions: bool) -> Callable[[], Any]:
    """The public function ``<name>_symbol`` returning ``Symbol(name, **assumptions)``."""

    def symbol() -> Any:
        import sympy

        return sympy.Symbol(name, **assumptions)

    symbol.__name__ = symbol.__qualname__ = f"{name}_symbol"
    symbol.__doc__ = doc
    return symbol


l_symbol = _symbol_function("l", r"The one symbol of approach-function expressions: ``l`` "
                            r"(meaning :math:`\tilde l`), real.", real=True)
theta_symbol = _symbol_function("theta", r"The heading-error symbol ``theta`` (meaning "
                                r":math:`\tilde\theta`), real.", real=True)
delta_symbol = _symbol_function("delta", r"The constant approach angle :math:`\delta`, taken in "
                                r":math:`(0, \pi)` (positive).", positive=True)
kappa_symbol = _symbol_function("kappa", r"The normalised path curvature :math:`\kappa = cR` "
                                "(real, either sign).", real=True)
