r"""Sign cells of the approach automaton's partition and certified plan lengths on them.

The paper's partition (eq. ``Boundary``; see :mod:`.approach_plans`) depends on four
predicates ``R = [sigma_R > 0]``, ``P = [sigma_P < 0]``, ``L = [sigma_L < 0]``,
``N = [sigma_N > 0]``.  On a box of states arb enclosures of the sigmas make each predicate
certain or unknown; :func:`sign_cells` yields every cell (one truth value per unknown
predicate) the enclosures and the gap identities ``sigma_R - sigma_P = sigma_N - sigma_L =
2 (1 - cos d)`` (proved in :mod:`.approach_endpoints`) do not exclude, with the plans that
apply there and enclosures of their lengths.  On a cell the sigmas are clipped to its signs,
so the grey plans' ``arccos`` arguments lie in ``[-1, 1]`` and Straight lengths are
``>= 0``; a turn ``x mod 2 pi`` is enclosed from the end points of ``x`` (``[0, 2 pi]`` where
it meets a multiple of ``2 pi``).  :func:`point_plans` is the same at one state.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from typing import Any

from flint import arb

from friwalk_verify.certify.approach.endpoints import PLANS
from friwalk_verify.errors import InvalidArgument, check_approach_angle

__all__ = ["Angle", "Box", "SHORTEST_PLANS", "sign_cells", "point_plans"]

#: ``(l_lo, l_hi, theta_lo, theta_hi)``.
Box = tuple[float, float, float, float]


class Angle:
    """arb constants of one approach angle."""

    def __init__(self, delta: float) -> None:
        self.d = arb(delta)
        self.cd = self.d.cos()
        self.sd = self.d.sin()
        self.gap = 2 * (1 - self.cd)
        self.two_pi = 2 * arb.pi()


def _ball(lo: Any, hi: Any) -> arb:
    return arb(lo).union(arb(hi))


def _clip(x: arb, lo: Any = None, hi: Any = None) -> arb | None:
    """``x`` intersected with ``[lo, hi]`` (``None`` if empty)."""
    a, b = x.lower(), x.upper()
    if lo is not None and a < lo:
        a = arb(lo).lower()
    if hi is not None and b > hi:
        b = arb(hi).upper()
    if a > b:
        return None
    return _ball(a, b)


def _acos(x: arb) -> arb:
    """``arccos`` of ``x`` clipped to ``[-1, 1]``, by monotonicity on the exact endpoints."""
    one = arb(1)
    a = max(min(x.lower(), one), -one)
    b = max(min(x.upper(), one), -one)
    return _ball(arb(b).acos().lower(), arb(a).acos().upper())


def _turn_bounds(lo: arb, hi: arb, c: Angle) -> tuple[arb, arb]:
    """Bounds of ``x mod 2 pi`` for ``x in [lo, hi]`` (``[0, 2 pi]`` where it meets a multiple
    of ``2 pi``); ``lo``, ``hi`` are balls enclosing the end points."""
    k = math.floor(float(lo.mid()) / (2 * math.pi))
    for kk in (k, k - 1, k + 1):
        a, b = lo - kk * c.two_pi, hi - kk * c.two_pi
        if a >= 0 and b < c.two_pi:
            return a.lower(), b.upper()
    return arb(0), c.two_pi.upper()


def _tri(certain_true: bool, certain_false: bool) -> tuple[bool, ...]:
    return (True,) if certain_true else (False,) if certain_false else (True, False)


def _lengths(plan: str, s: dict[str, arb], th: tuple[arb, arb], c: Angle
             ) -> tuple[arb, arb] | None:
    """``(lower, upper)`` of the plan's length on a cell (``None`` if the cell is empty);
    ``th`` is the box's ``theta`` range as exact end points."""
    star: arb | None
    if plan == "light":
        r = _clip(s["R"], 0, None)
        p = _clip(s["P"], None, 0)
        if r is None or p is None or (r := _clip(r, None, (p + c.gap).upper())) is None:
            return None
        star = _acos(1 - r / 2)
        turn = (th[0] + star.lower(), th[1] + star.upper())
    elif plan == "dark":
        lv = _clip(s["L"], None, 0)
        n = _clip(s["N"], 0, None)
        if lv is None or n is None or (lv := _clip(lv, (n - c.gap).lower(), None)) is None:
            return None
        star = _acos(1 + lv / 2)
        turn = (star.lower() - th[1], star.upper() - th[0])
    elif plan in ("C_L+", "C_L-", "C_R+", "C_R-"):
        # rule "shortest": onto the whole Controlled circle, either crossing (+ / -)
        t_lo, t_hi = th
        if plan[2] == "L":
            x = _clip(s["R"], 0, 4)
            star = _acos(1 - x / 2) if x is not None else None
        else:
            x = _clip(s["L"], -4, 0)
            star = _acos(1 + x / 2) if x is not None else None
        if star is None:
            return None
        a, b = star.lower(), star.upper()
        turn = {"C_L+": (t_lo + a, t_hi + b), "C_L-": (t_lo - b, t_hi - a),
                "C_R+": (a - t_hi, b - t_lo), "C_R-": (-b - t_hi, -a - t_lo)}[plan]
        ctrl = (a, b) if plan[3] == "+" else _turn_bounds(-b, -a, c)
        low, high = _turn_bounds(*turn, c)
        return low + ctrl[0], high + ctrl[1]
    else:
        t_lo, t_hi = th
        key, sign, turn = {"E+R": ("P", 1, (t_lo + c.d, t_hi + c.d)),
                           "E+L": ("L", 1, (-c.d - t_hi, -c.d - t_lo)),
                           "E-R": ("R", -1, (t_lo - c.d, t_hi - c.d)),
                           "E-L": ("N", -1, (c.d - t_hi, c.d - t_lo))}[plan]
        straight = _clip(sign * s[key], 0, None)
        if straight is None:
            return None
        star = c.d + straight / c.sd
    low, high = _turn_bounds(*turn, c)
    return low + star.lower(), high + star.upper()


def _linked(cs: dict[str, arb], c: Angle) -> bool:
    """Impose ``sigma_R = sigma_P + gap`` and ``sigma_N = sigma_L + gap`` on a cell (in place);
    ``False`` if the cell is empty."""
    for a, b, sign in (("R", "P", 1), ("N", "L", 1)):
        x = _clip(cs[a], (cs[b] + sign * c.gap).lower(), (cs[b] + sign * c.gap).upper())
        if x is None:
            return False
        y = _clip(cs[b], (x - c.gap).lower(), (x - c.gap).upper())
        if y is None:
            return False
        cs[a], cs[b] = x, y
    return True


def _cell(s: dict[str, arb], clips: Sequence[tuple[str, float | None, float | None]], c: Angle,
          ends: tuple[arb, arb], applicable: list[str]
          ) -> tuple[list[str], dict[str, tuple[arb, arb]]] | None:
    """One sign cell: the sigmas clipped to the cell's signs ``(key, lo, hi)``, then to the gap
    identities, and the length bounds of its ``applicable`` plans; ``None`` if the clipped cell
    is empty (no state has these signs)."""
    cs = dict(s)
    for key, lo, hi in clips:
        clipped = _clip(cs[key], lo, hi)
        if clipped is None:
            return None
        cs[key] = clipped
    if not _linked(cs, c):
        return None
    bounds = {name: b for name in applicable if (b := _lengths(name, cs, ends, c))}
    return None if applicable and not bounds else (applicable, bounds)


#: Rule "shortest": its predicates ``(sigma, ">=" or "<=", threshold)`` and each plan's guard
#: (indices of the predicates that must hold); no side restriction.
_SHORTEST_PREDICATES = (("P", ">=", 0), ("R", "<=", 0), ("R", ">=", 0), ("R", "<=", 4),
                        ("L", ">=", 0), ("N", "<=", 0), ("L", "<=", 0), ("L", ">=", -4))
_SHORTEST_GUARDS = {"E+R": (0,), "E-R": (1,), "C_L+": (2, 3), "C_L-": (2, 3),
                    "E+L": (4,), "E-L": (5,), "C_R+": (6, 7), "C_R-": (6, 7)}
#: The plans of rule "shortest" (Turn Right first, then Turn Left first).
SHORTEST_PLANS = tuple(_SHORTEST_GUARDS)


def _shortest_cells(s: dict[str, arb], ends: tuple[arb, arb], c: Angle
                    ) -> Iterator[tuple[list[str], dict[str, tuple[arb, arb]]]]:
    choices = []
    for key, op, thr in _SHORTEST_PREDICATES:
        x = s[key] - thr
        choices.append(_tri(x >= 0, x < 0) if op == ">=" else _tri(x <= 0, x > 0))
    for flags in itertools.product(*choices):
        if not (flags[1] or flags[2]) or not (flags[4] or flags[6]):
            continue            # sigma_R (sigma_L) is <= 0 or >= 0
        clips = [(key, thr, None) if (op == ">=") == flag else (key, None, thr)
                 for (key, op, thr), flag in zip(_SHORTEST_PREDICATES, flags, strict=True)]
        applicable = [n for n, g in _SHORTEST_GUARDS.items() if all(flags[i] for i in g)]
        if (cell := _cell(s, clips, c, ends, applicable)) is not None:
            yield cell


def sign_cells(box: Box, c: Angle, rule: str = "paper"
               ) -> Iterator[tuple[list[str], dict[str, tuple[arb, arb]]]]:
    """Each possible sign cell of the box: its applicable plans and their length bounds.

    ``rule="shortest"``: the cells of the eight predicates of the "shortest" extension
    (targets ``S+``, ``S-`` and the whole circles ``C_L``, ``C_R`` along either turn).
    """
    l_lo, l_hi, t_lo, t_hi = box
    lv, th = _ball(l_lo, l_hi), _ball(t_lo, t_hi)
    ct = th.cos()
    s = {"R": lv + 1 - ct, "L": lv - 1 + ct, "N": lv + 1 - 2 * c.cd + ct,
         "P": lv - 1 + 2 * c.cd - ct}
    choices = (_tri(s["R"] > 0, s["R"] <= 0), _tri(s["P"] < 0, s["P"] >= 0),
               _tri(s["L"] < 0, s["L"] >= 0), _tri(s["N"] > 0, s["N"] <= 0))
    plus, minus = l_lo >= 0, l_hi <= 0
    ends = (arb(t_lo), arb(t_hi))
    if rule == "shortest":
        yield from _shortest_cells(s, ends, c)
        return
    for r, p, lt, n in itertools.product(*choices):
        clips = [(key, lo, hi) if flag else (key, hi, lo) for key, flag, (lo, hi) in (
            ("R", r, (0, None)), ("P", p, (None, 0)), ("L", lt, (None, 0)), ("N", n, (0, None)))]
        rest = not (r and p) and not (lt and n)
        applicable = [name for name, ok in zip(PLANS, (
            r and p, lt and n, rest and plus and not p, rest and plus and not lt,
            rest and minus and not r, rest and minus and not n), strict=True) if ok]
        if (cell := _cell(s, clips, c, ends, applicable)) is not None:
            yield cell


def point_plans(l: float, theta: float, approach_angle: float, *, rule: str = "paper"
                ) -> tuple[dict[str, tuple[float, float]], ...]:
    """The plans the partition offers at one state, with certified length enclosures.

    One dictionary per sign cell arb cannot tell apart at the state (one, unless a boundary
    function is within rounding of zero); the flown length is the smallest of a cell's plans.

    Examples
    --------
    >>> cells = point_plans(-0.916, -2.0, math.pi / 3)   # light grey, a near-full loop
    >>> [(k, round(v[1], 2)) for k, v in cells[0].items()]
    [('light', 5.73)]
    """
    delta = check_approach_angle(approach_angle)
    if rule not in ("paper", "shortest"):
        raise InvalidArgument("rule", rule, "'paper' or 'shortest'")
    for name, value in (("l", l), ("theta", theta)):
        if not (isinstance(value, int | float) and math.isfinite(value)):
            raise InvalidArgument(name, value, "a finite number")
    th = math.remainder(float(theta), 2 * math.pi)
    box = (float(l), float(l), th, th)
    cells = sign_cells(box, Angle(delta), rule)
    return tuple({k: (math.nextafter(float(a), -math.inf), math.nextafter(float(b), math.inf))
                  for k, (a, b) in bounds.items()} for _, bounds in cells)
