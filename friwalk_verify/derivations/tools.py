"""Small helpers shared by the derivation modules: identity checks and stable printing.

Printing is deterministic: :func:`tex` is ``sympy.latex`` with fixed settings, :func:`num`
formats floats with a fixed number of significant digits.
"""

from __future__ import annotations

from typing import Any

import sympy

__all__ = ["is_identity", "tex", "num", "eq_tex"]


def is_identity(lhs: Any, rhs: Any = 0) -> bool:
    """``simplify(lhs - rhs) == 0`` (after ``doit``), with a trigonometric second attempt."""
    diff = sympy.sympify(lhs - rhs).doit()
    if sympy.simplify(diff) == 0:
        return True
    return bool(sympy.simplify(sympy.expand_trig(sympy.trigsimp(diff))) == 0)


#: LaTeX names of the symbols used by the derivations (by symbol *name*; the normalised
#: symbols ``l`` and ``theta`` are :math:`\tilde l` and :math:`\tilde\theta`).
LATEX_NAMES: dict[str, str] = {
    "l": r"\tilde l",
    "theta": r"\tilde\theta",
    "l_SI": "l",
    "tilde_theta": r"\tilde\theta",
    "tilde_l": r"\tilde l",
    "N_over_J": r"\tfrac{N}{J}",
    "s_ddot": r"\ddot s",
    "c_prime": "c'",
    "sdot": r"\dot s",
    "ldot": r"\dot l",
    "alpha_r_dot": r"\dot\alpha_r",
    "alpha_l_dot": r"\dot\alpha_l",
    "tau_r": r"\tau_r",
    "tau_l": r"\tau_l",
    "s_s": r"\sin\delta",
    "d_s": r"\delta",
    "dp_s": r"\delta'",
    "l_s": r"\tilde l",
}


def tex(expr: Any) -> str:
    """LaTeX for ``expr`` with fixed settings and :data:`LATEX_NAMES` (stable across runs)."""
    expr = sympy.sympify(expr)
    names = {s: LATEX_NAMES[s.name] for s in expr.free_symbols if s.name in LATEX_NAMES}
    return sympy.latex(expr, symbol_names=names)


def eq_tex(lhs: Any, rhs: Any) -> str:
    """``lhs = rhs`` in LaTeX (each side through :func:`tex`, strings passed through)."""
    left = lhs if isinstance(lhs, str) else tex(lhs)
    right = rhs if isinstance(rhs, str) else tex(rhs)
    return f"{left} = {right}"


def num(value: Any, digits: int = 6) -> str:
    """A float with ``digits`` significant digits, ``-0`` shown as ``0``."""
    x = float(value)
    text = f"{x:.{digits}g}"
    return "0" if text in ("-0", "0") else text
