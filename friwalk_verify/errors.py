"""The one error type for bad input, and the validators shared by every wing.

Every public function validates what a user hands it at the boundary and raises
:class:`InvalidArgument` (a :class:`ValueError`) whose message names the argument, the value
and what was expected.  Outcomes of checks (a refuted hypothesis, an infeasible δ, a solver that
did not converge) are *data*, never this exception.

The validators (``check_*``: return the cleaned value or raise) live here once: a finite number
(:func:`check_finite`), a bounded integer (:func:`check_integer`), a bounded real number
(:func:`check_real`), an interval (:func:`check_domain`), a constant approach angle
(:func:`check_approach_angle`, with :data:`MAX_APPROACH_LEG`), a curvature bound
(:func:`check_curvature`), a batch of initial states (:func:`check_initial_states`), a
switch (:func:`check_flag`) and a progress callback (:func:`check_progress`).  An
approach function is checked by
:func:`friwalk_verify.model.approach_function.check_approach_function` (it parses, a layer up).
Ground floor: imports nothing of ours.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

__all__ = [
    "InvalidArgument",
    "check_finite",
    "check_integer",
    "check_real",
    "check_domain",
    "check_approach_angle",
    "MAX_APPROACH_LEG",
    "check_curvature",
    "check_initial_states",
    "check_flag",
    "check_progress",
]


#: Longest straight leg ``(max |l| + 4)/sin(delta)`` of an approach manoeuvre (normalised) that
#: :func:`check_approach_angle` accepts when given the starts' reach.
MAX_APPROACH_LEG = 1e9


def _short(value: Any, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class InvalidArgument(ValueError):
    """A user-supplied argument is not acceptable.

    Parameters
    ----------
    name : str
        The argument's name (or the config key, or "expression").
    value : object
        The offending value; shown abbreviated.
    expected : str
        What would have been accepted.

    Examples
    --------
    >>> str(InvalidArgument("speed", 0.0, "a non-zero speed in m/s"))
    'speed=0.0: expected a non-zero speed in m/s'
    """

    def __init__(self, name: str, value: Any, expected: str) -> None:
        self.name = name
        self.value = value
        self.expected = expected
        super().__init__(f"{name}={_short(value)}: expected {expected}")


def check_finite(name: str, value: Any) -> float:
    """Return ``value`` as a float if it is a finite real number, else raise.

    Accepts Python ints and floats and numpy real scalars; rejects ``bool``, strings, complex
    numbers, NaN and infinities with an :class:`InvalidArgument` naming ``name``.

    Examples
    --------
    >>> check_finite("l", 2)
    2.0
    >>> check_finite("l", float("nan"))
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: l=nan: expected a finite number
    """
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgument(name, value, "a real number")
    as_float = float(value)
    if not math.isfinite(as_float):
        raise InvalidArgument(name, value, "a finite number")
    return as_float


def check_integer(name: str, value: Any, low: int, high: int | None = None, *,
                  expected: str | None = None) -> int:
    """An ``int`` (not a ``bool``) in ``[low, high]`` (``high=None``: no upper bound), else raise.

    Examples
    --------
    >>> check_integer("sample", 10, 1, 100_000)
    10
    >>> check_integer("retries", True, 0, 10)
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: retries=True: expected an integer in [0, 10]
    >>> check_integer("max_pieces", 0, 1)
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: max_pieces=0: expected an integer >= 1
    """
    if isinstance(value, numbers.Integral) and not isinstance(value, bool):
        value = int(value)  # numpy's integers too
    if (isinstance(value, bool) or not isinstance(value, int) or value < low
            or (high is not None and value > high)):
        raise InvalidArgument(name, value, expected or (
            f"an integer in [{low}, {high}]" if high is not None else f"an integer >= {low}"))
    return value


def check_real(name: str, value: Any, *, low: float | None = None, high: float | None = None,
               open_low: bool = False, expected: str) -> float:
    """A finite real number (not a ``bool``) in ``[low, high]`` (``(low, high]`` with
    ``open_low``) as a float, else raise with ``expected``.

    Examples
    --------
    >>> check_real("tol", 1e-3, low=0.0, open_low=True, expected="a positive finite number")
    0.001
    >>> check_real("tol", 0, low=0.0, open_low=True, expected="a positive finite number")
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: tol=0: expected a positive finite number
    """
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InvalidArgument(name, value, expected)
    if low is not None and (value < low or (open_low and value == low)):
        raise InvalidArgument(name, value, expected)
    if high is not None and value > high:
        raise InvalidArgument(name, value, expected)
    return float(value)


def check_domain(name: str, domain: Any, *, limit: float | None = None) -> tuple[float, float]:
    """A finite interval ``(lo, hi)`` with ``lo < hi`` (and ``|lo|, |hi| <= limit``) as floats.

    Examples
    --------
    >>> check_domain("domain", [-2, 3])
    (-2.0, 3.0)
    >>> check_domain("domain", (1, 1))
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: domain=(1, 1): expected finite numbers with lo < hi
    """
    try:
        if isinstance(domain, str | bytes) or any(isinstance(x, bool) for x in domain):
            raise TypeError  # a text or a truth value is not a bound
        lo, hi = (float(x) for x in domain)
    except (TypeError, ValueError):
        raise InvalidArgument(name, domain, "a pair of numbers (lo, hi)") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InvalidArgument(name, domain, "finite numbers with lo < hi")
    if limit is not None and max(abs(lo), abs(hi)) > limit:
        raise InvalidArgument(name, domain, f"|lo|, |hi| <= {limit:g}")
    return lo, hi


def check_approach_angle(angle: Any, *, name: str = "approach_angle",
                         reach: float | None = None) -> float:
    """A constant approach angle in ``(0, pi)`` (rad) as a float.

    With ``reach`` (the largest ``|l_tilde|`` of the starts) the straight leg of the approach
    manoeuvre, ``(reach + 4)/sin(angle)``, must be at most :data:`MAX_APPROACH_LEG`: an angle
    nearer 0 or pi is below the approach automaton's tolerances (``1e-12`` on angles) and its
    lengths are not resolved in double precision.

    Examples
    --------
    >>> check_approach_angle(1)
    1.0
    >>> check_approach_angle(4.0, name="delta")
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: delta=4.0: expected an approach angle in (0, pi) rad
    >>> check_approach_angle(1e-14, reach=3.0)
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: approach_angle=1e-14: expected sin(approach_angle) >= ...
    """
    if isinstance(angle, bool) or not isinstance(angle, int | float):
        raise InvalidArgument(name, angle, "a real approach angle in (0, pi) rad")
    value = float(angle)
    if not 0.0 < value < math.pi:
        raise InvalidArgument(name, angle, "an approach angle in (0, pi) rad")
    if reach is not None and (reach + 4.0) / math.sin(value) > MAX_APPROACH_LEG:
        raise InvalidArgument(name, angle, f"sin({name}) >= {(reach + 4.0) / MAX_APPROACH_LEG:.4g} "
                              f"(the straight leg (max|l| + 4)/sin of the approach at most "
                              f"{MAX_APPROACH_LEG:g}, normalised)")
    return value


def check_curvature(curvature: Any) -> float | None:
    """A curvature bound ``K >= 0`` in 1/m (``|c| <= K`` on the path) as a float, or ``None``."""
    if curvature is None:
        return None
    if isinstance(curvature, bool) or not isinstance(curvature, int | float):
        raise InvalidArgument("curvature", curvature, "a number (1/m)")
    if not math.isfinite(curvature) or curvature < 0:
        raise InvalidArgument("curvature", curvature, "a finite bound |c| <= K >= 0 in 1/m")
    return float(curvature)


def check_initial_states(initial_states: Any) -> Any:
    """Initial states as a finite float array of shape ``(N, 2)``, ``N >= 1`` (ints or floats:
    not strings, bools or complex numbers)."""
    import numpy as np

    try:
        raw = np.asarray(initial_states)
    except (TypeError, ValueError):  # ragged rows
        raise InvalidArgument("initial_states", initial_states,
                              "an array of shape (N, 2) of real numbers") from None
    if raw.dtype.kind not in "iuf":  # strings, bools, complex numbers, None
        raise InvalidArgument("initial_states", f"an array of dtype {raw.dtype}",
                              "real numbers (an int or float array)")
    arr = raw.astype(float)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1:
        raise InvalidArgument("initial_states", getattr(arr, "shape", initial_states),
                              "an array of shape (N, 2) with N >= 1")
    if not np.all(np.isfinite(arr)):
        raise InvalidArgument("initial_states", "non-finite values", "finite numbers")
    return arr


def check_flag(name: str, value: Any) -> bool:
    """``True`` or ``False`` itself, else raise (``gain="no"`` is not false).

    Examples
    --------
    >>> check_flag("gain", "no")
    Traceback (most recent call last):
    ...
    friwalk_verify.errors.InvalidArgument: gain='no': expected True or False
    """
    if not isinstance(value, bool):
        raise InvalidArgument(name, value, "True or False")
    return value


def check_progress(progress: Any) -> Any:
    """``None`` or a callable ``progress(done, total)``, else raise (before the work, not at
    its first report)."""
    if progress is not None and not callable(progress):
        raise InvalidArgument("progress", progress, "None or a callable progress(done, total)")
    return progress
