"""The one error type for bad input.

Every public function validates what a user hands it at the boundary and raises
:class:`InvalidArgument` (a :class:`ValueError`) whose message names the argument, the value
and what was expected.  Outcomes of checks (a refuted hypothesis, an infeasible δ, a solver that
did not converge) are *data*, never this exception.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["InvalidArgument", "check_finite"]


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
