"""Canned models reused by tests, docs, notebooks and the CLI."""

from __future__ import annotations

from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["PAPER_DELTA_TEXT", "paper_delta", "PAPER_START_POSE"]

#: The paper's feasible example approach function (Sec. "Following the Path").
PAPER_DELTA_TEXT = "pi/2*tanh(l)"

#: The paper's simulation start pose ``(x, y, theta)`` (Sec. "Simulations Results"), m and rad.
PAPER_START_POSE = (1.0, 5.0, 0.0)


def paper_delta() -> ApproachFunction:
    """``delta(l_tilde) = pi/2 tanh(l_tilde)``, built from a trusted sympy tree."""
    import sympy

    from friwalk_verify.model.symbols import l_symbol

    return ApproachFunction.from_sympy(sympy.pi / 2 * sympy.tanh(l_symbol()))
