r"""Hypothesis strategies for users' property tests of their controllers and δ designs.

All values are in the normalised units of :mod:`friwalk_verify.conventions`
(``l_tilde = l/R``, ``theta_tilde`` in rad, ``kappa = c R``), except :func:`poses` and
:func:`paths` (metres, curvature in 1/m).

* :func:`initial_states` -- ``(l_tilde, theta_tilde)`` pairs; :func:`initial_state_arrays` --
  ``(N, 2)`` arrays for ``simulate_batch``;
* :func:`poses` -- Cartesian ``(x, y, theta)``;
* :func:`approach_angles` -- constant approach angles ``delta in (0, pi)``;
* :func:`approach_functions` -- state-dependent ``delta(l_tilde)`` from smooth odd families that
  satisfy the hypotheses of ``th:StabProof`` (continuous, ``|delta| < pi``, ``l delta(l) > 0``);
  ``feasible=True`` restricts to members that are feasible by a sufficient condition;
* :func:`paths` -- reference paths of lines, arcs and clothoids (``friwalk_verify.model.paths``).

Feasibility by a sufficient condition: on a straight path the turn demand on the manifold is
``u_eq = delta' sin(delta)`` (``turn_demand_on_manifold``), so ``|u_eq| <= max |delta'|``; every
family member is drawn with ``max |delta'| <= 1``.  Not every feasible member is produced
(the paper's ``pi/2 tanh(l)`` has ``max |delta'| = pi/2`` and is feasible), but none produced is
infeasible.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from hypothesis import strategies as st

from friwalk_verify.errors import InvalidArgument, check_domain, check_integer
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.symbols import l_symbol

__all__ = [
    "FAMILIES",
    "initial_states",
    "initial_state_arrays",
    "poses",
    "approach_angles",
    "approach_functions",
    "paths",
]

#: The δ families and the factor ``c`` with ``max |delta'| = c * a * k`` for
#: ``delta = a * f(k l)``: tanh (``f' (0) = 1``), atan scaled by ``2/pi`` (so ``|delta| < a``),
#: and the algebraic sigmoid ``x / sqrt(1 + x^2)``.
FAMILIES: dict[str, float] = {"tanh": 1.0, "atan": 2.0 / math.pi, "algebraic": 1.0}

# Amplitudes a = pi * n / 32 (so a < pi), gains k = m / 16, both exact rationals.
_A_STEPS = 32
_K_STEPS = 16
_K_MAX_STEPS = 64  # k <= 4


def initial_states(
    *, l_range: tuple[float, float] = (-5.0, 5.0),
    theta_range: tuple[float, float] = (-math.pi, math.pi),
) -> st.SearchStrategy[tuple[float, float]]:
    """Path-frame states ``(l_tilde, theta_tilde)``; ``theta`` in ``[low, high)``.

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(initial_states(l_range=(0.5, 2.0)))
    ... def test(state):
    ...     assert 0.5 <= state[0] <= 2.0 and -math.pi <= state[1] < math.pi
    >>> test()
    """
    from friwalk_verify.hybrid.dispatch import MAX_ABS_L

    l_lo, l_hi = check_domain("l_range", l_range, limit=MAX_ABS_L)  # what simulate accepts
    t_lo, t_hi = check_domain("theta_range", theta_range)
    return st.tuples(
        st.floats(l_lo, l_hi, allow_nan=False),
        st.floats(t_lo, t_hi, allow_nan=False, exclude_max=True),
    )


def initial_state_arrays(
    *, min_size: int = 1, max_size: int = 16, l_range: tuple[float, float] = (-5.0, 5.0),
    theta_range: tuple[float, float] = (-math.pi, math.pi),
) -> st.SearchStrategy[np.ndarray]:
    """Batches of initial states, float arrays of shape ``(N, 2)`` (``simulate_batch`` layout)."""
    return st.lists(initial_states(l_range=l_range, theta_range=theta_range),
                    min_size=min_size, max_size=max_size).map(
        lambda rows: np.array(rows, dtype=float).reshape(-1, 2))


def poses(
    *, x_range: tuple[float, float] = (-10.0, 10.0), y_range: tuple[float, float] = (-10.0, 10.0)
) -> st.SearchStrategy[tuple[float, float, float]]:
    """Cartesian poses ``(x, y, theta)``: metres, and rad in ``[-pi, pi)``."""
    x_lo, x_hi = check_domain("x_range", x_range)
    y_lo, y_hi = check_domain("y_range", y_range)
    return st.tuples(st.floats(x_lo, x_hi), st.floats(y_lo, y_hi),
                     st.floats(-math.pi, math.pi, exclude_max=True))


def approach_angles(*, low: float = 0.05, high: float = math.pi - 0.05) -> st.SearchStrategy[float]:
    """Constant approach angles ``delta`` in ``[low, high]``, inside ``(0, pi)`` (``Boundary``)."""
    lo, hi = check_domain("(low, high)", (low, high))
    if lo <= 0.0 or hi >= math.pi:
        raise InvalidArgument("(low, high)", (low, high), "a range inside (0, pi)")
    return st.floats(lo, hi)


def _member(family: str, n: int, m: int) -> ApproachFunction:
    import sympy

    l = l_symbol()
    a = sympy.pi * sympy.Rational(n, _A_STEPS)
    x = sympy.Rational(m, _K_STEPS) * l
    f = {"tanh": sympy.tanh(x), "atan": 2 / sympy.pi * sympy.atan(x),
         "algebraic": x / sympy.sqrt(1 + x**2)}[family]
    return ApproachFunction.from_sympy(a * f)


def approach_functions(
    *, families: tuple[str, ...] = tuple(FAMILIES), feasible: bool = False
) -> st.SearchStrategy[ApproachFunction]:
    """``delta(l_tilde) = a f(k l_tilde)`` from smooth odd increasing families.

    Every member is continuous, odd, non-decreasing, bounded by ``a < pi`` and has
    ``l delta(l) > 0`` for ``l != 0`` (the hypotheses of ``th:StabProof`` read with the
    conventions' sign).  Parameters are exact rationals: ``a = pi n/32``, ``k = m/16 <= 4``.

    Parameters
    ----------
    families : tuple of str
        Names from :data:`FAMILIES`.
    feasible : bool
        Only members with ``max |delta'| <= 1``, hence ``max |u_eq| <= 1`` on a straight path.
    """
    if not families or any(f not in FAMILIES for f in families):
        raise InvalidArgument("families", families, f"a non-empty tuple of {sorted(FAMILIES)}")

    def gains(family: str, n: int) -> st.SearchStrategy[int]:
        if not feasible:
            return st.integers(1, _K_MAX_STEPS)
        # c * a * k <= 1  <=>  m <= K / (c pi n / N)
        top = math.floor(_K_STEPS * _A_STEPS / (FAMILIES[family] * math.pi * n) + 1e-12)
        return st.integers(1, min(top, _K_MAX_STEPS))

    amplitudes = st.integers(1, _A_STEPS - 1)
    return st.sampled_from(families).flatmap(
        lambda family: amplitudes.flatmap(
            lambda n: gains(family, n).map(lambda m: _member(family, n, m))))


def paths(
    *, max_pieces: int = 4, max_curvature: float = 1.0, continuous: bool = True
) -> st.SearchStrategy[Any]:
    """Reference paths (:class:`~friwalk_verify.model.paths.Path`): lines, arcs, clothoids (m).

    The paper's planned paths (Sec. "Problem Formulation") are straight segments and circular
    arcs connected by clothoids: with ``continuous=True`` a clothoid is inserted wherever the
    curvature would jump, so the curvature is continuous; tangents are continuous always.
    Curvatures satisfy ``|c| <= max_curvature`` (1/m); lines and clothoids are 0.5-5 m long,
    arcs turn by 0.1-pi/2 rad.  The path starts at the origin heading along ``X_w``.

    Parameters
    ----------
    max_pieces : int
        Number of lines and arcs, at least 1 (clothoids come on top).
    max_curvature : float
        Largest ``|c|`` in 1/m (``kappa = c R``; ``R = 0.3 m`` by default).
    continuous : bool
        Insert clothoids between pieces of different curvature.
    """
    check_integer("max_pieces", max_pieces, 1)
    if not (isinstance(max_curvature, int | float) and 0.0 < max_curvature < math.inf):
        raise InvalidArgument("max_curvature", max_curvature, "a positive number (1/m)")
    from friwalk_verify.model.paths import Arc, Clothoid, Line, Path

    lengths = st.floats(0.5, 5.0)
    line = lengths.map(lambda length: ("line", length, 0.0))
    arc = st.tuples(st.floats(1.0 / max_curvature, 10.0 / max_curvature),
                    st.floats(0.1, math.pi / 2), st.booleans()).map(
        lambda t: ("arc", t[0], t[1] if t[2] else -t[1]))

    @st.composite
    def build(draw: Any) -> Any:
        pieces = draw(st.lists(st.one_of(line, arc), min_size=1, max_size=max_pieces))
        segments = []
        c = 0.0
        for kind, a, b in pieces:
            target = 0.0 if kind == "line" else math.copysign(1.0 / a, b)
            if continuous and target != c:
                segments.append(Clothoid(draw(lengths), c, target))
            segments.append(Line(a) if kind == "line" else Arc(a, b))
            c = target
        return Path(tuple(segments))

    return build()
