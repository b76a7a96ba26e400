"""Numbers printed for people: ten significant digits, and zero below a floor.

The last digits of a float depend on the CPU's vector instructions and on numpy's dispatch
(a sum reordered by SIMD, a libm of another build): ``4.909237235811231`` on one machine is
``4.90923723581123`` on another, and a final offset that is zero up to roundoff reads
``-2.22e-16`` here and ``4.44e-16`` there.  The text a command prints for a person is therefore
rounded *in the renderer*, never in the computation, and the JSON keeps every digit:

* :data:`SIGNIFICANT` (10) significant digits, ``g`` style (``4.909237236``);
* a value with ``|x| <`` :data:`FLOOR` (``1e-12``) prints as ``0`` — a final offset, a
  difference of two lengths, anything that is zero up to roundoff (values of order one carry
  about 16 digits, so what lies below ``1e-12`` is roundoff, not information).  Callers that
  print a quantity which is meaningfully tiny pass ``floor=0``.

Ground floor: imports nothing of the package.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

__all__ = ["FLOOR", "SIGNIFICANT", "human", "human_mapping"]

#: Significant digits of a number printed for people.
SIGNIFICANT = 10
#: Below this magnitude a printed number reads ``0`` (roundoff, not information).
FLOOR = 1e-12


def human(value: Any, *, digits: int = SIGNIFICANT, floor: float = FLOOR) -> str:
    """``value`` as text for people: ``digits`` significant digits, ``0`` below ``floor``.

    Booleans, integers, ``None`` and non-numbers print as ``str`` does; ``inf`` and ``nan`` as
    ``inf``, ``-inf``, ``nan``.

    Examples
    --------
    >>> human(4.909237235811231), human(4.90923723581123)
    ('4.909237236', '4.909237236')
    >>> human(-2.220446049250313e-16), human(4.440892098500626e-16), human(-0.0)
    ('0', '0', '0')
    >>> human(1.5e-10), human(1e-13, floor=0), human(3), human(True)
    ('1.5e-10', '1e-13', '3', 'True')
    >>> human(0.0333333333333, digits=3)
    '0.0333'
    """
    if isinstance(value, bool) or isinstance(value, numbers.Integral) \
            or not isinstance(value, numbers.Real):
        return str(value)
    x = float(value)
    if not math.isfinite(x):
        return str(x)
    if abs(x) < floor or x == 0.0:
        return "0"
    return f"{x:.{digits}g}"


def human_mapping(mapping: Mapping[str, Any], **options: Any) -> str:
    """A mapping as ``key = value, ...`` with every number through :func:`human`.

    Examples
    --------
    >>> human_mapping({"l": -0.8391395640654191, "theta": -2.191352014215127, "word": "RL"})
    'l = -0.8391395641, theta = -2.191352014, word = RL'
    """
    return ", ".join(f"{k} = {human(v, **options)}" for k, v in mapping.items())
