"""The one error type for bad input.

Every public function validates what a user hands it at the boundary and raises
:class:`InvalidArgument` (a :class:`ValueError`) whose message names the argument, the value
and what was expected.  Outcomes of checks (a refuted hypothesis, an infeasible δ, a solver that
did not converge) are *data*, never this exception.
"""

from __future__ import annotations

from typing import Any

__all__ = ["InvalidArgument"]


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
