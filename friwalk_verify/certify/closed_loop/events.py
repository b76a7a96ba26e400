r"""What the walker does where an arc lands on the approach manifold (closed-loop certificate).

A landing set of :mod:`.arcs` is split by the certified manifold cells of :mod:`.manifold` into
the continuations of the exact semantics: the basin (sliding to the origin), a crossing (the
law turns the other way), the basin's edge, or a run of sliding cells that ends at an *exit set*
(where :math:`|u_{eq}|` reaches 1 and the walker leaves :math:`M` tangentially).  Near the
basin's edge a departure may be certified to come straight back (:func:`excursion_returns`).
Used by :mod:`.closed_loop_cover`; every function states the certificate it relies on.
"""

from __future__ import annotations

import math
from typing import Any

from friwalk_verify.certify.closed_loop.manifold import ManifoldPartition, sliding_time_over
from friwalk_verify.certify.interval.branch_and_bound import down, up

__all__ = [
    "landing_groups", "excursion_returns", "near_basin", "split_excursions", "possible_arrivals",
    "slide_time", "CROSS_PIECE",
]

#: Largest piece of a crossing set followed as one start set.
CROSS_PIECE = 0.05


def _exit_set(cells, i: int, step: int):
    """From the ``"in"`` cell ``i``, walk towards the origin (``step``) over ``"in"`` cells, then
    over the undecided cells of the exit set, which must end at a ``"cross"`` cell.  Returns the
    exit set and the index range slid over, or ``None``."""
    while 0 <= i + step < len(cells) and cells[i + step].kind == "in":
        i += step
    j, exits = i + step, []
    while 0 <= j < len(cells) and cells[j].kind == "undecided":
        exits.append(cells[j])
        j += step
    if not exits or not 0 <= j < len(cells) or cells[j].kind != "cross":
        return None
    return (min(c.lo for c in exits), max(c.hi for c in exits)), i


def _basin_edge(part: ManifoldPartition, i: int, step: int) -> bool:
    """Undecided cell ``i`` lies between the basin (towards the origin, ``step``) and a
    ``"cross"`` cell: there the walker either slides into the basin or crosses ``M``."""
    cells = part.cells
    j = i
    while 0 <= j + step < len(cells) and cells[j + step].kind == "undecided":
        j += step
    k = i
    while 0 <= k - step < len(cells) and cells[k - step].kind == "undecided":
        k -= step
    inner, outer = j + step, k - step
    return (0 <= inner < len(cells) and part.in_basin(cells[inner].lo, cells[inner].hi)
            and 0 <= outer < len(cells) and cells[outer].kind == "cross")


def landing_groups(part: ManifoldPartition, lo: float, hi: float):
    """Split a landing range by what the walker does there: ``("basin", lo, hi)``,
    ``("cross", lo, hi)``, ``("edge", lo, hi)`` (undecided cells at the basin's edge),
    ``("exit", lo, hi, exit_set, slid_cells)`` or ``None`` (undecidable)."""
    cells = part.cells
    out: list[tuple] = []
    for i, c in enumerate(cells):
        if c.hi < lo or c.lo > hi:
            continue
        a, b = max(lo, c.lo), min(hi, c.hi)
        if part.in_basin(c.lo, c.hi):
            tag: tuple = ("basin",)
        elif c.kind == "cross":
            tag = ("cross",)
        elif c.kind in ("in", "undecided") and not c.lo <= 0.0 <= c.hi:
            step = -1 if c.lo > 0 else +1
            k = i
            if c.kind == "undecided":  # inside an exit set, or at the basin's edge
                while 0 <= k - step < len(cells) and cells[k - step].kind == "undecided":
                    k -= step
                k -= step
                if not (0 <= k < len(cells)) or cells[k].kind != "in":
                    if _basin_edge(part, i, step):
                        tag = ("edge",)
                        if out and out[-1][0] == "edge":
                            out[-1] = ("edge", out[-1][1], b)
                        else:
                            out.append(("edge", a, b))
                        continue
                    return None
            found = _exit_set(cells, k, step)
            if found is None:
                return None
            exit_set, inner = found
            slid = cells[min(inner, i): max(inner, i) + 1] if c.kind == "in" else []
            if out and out[-1][0] == "exit" and out[-1][3] == exit_set:
                prev = out[-1]
                out[-1] = ("exit", min(prev[1], a), max(prev[2], b), exit_set,
                           prev[4] if len(prev[4]) >= len(slid) else slid)
                continue
            out.append(("exit", a, b, exit_set, slid))
            continue
        else:
            return None
        if out and out[-1][0] == tag[0] and out[-1][0] != "exit":
            out[-1] = (tag[0], out[-1][1], b)
        else:
            out.append((tag[0], a, b))
    return out


def slide_time(cover: Any, cells) -> float:
    """Certified bound of the sliding time across ``cells`` (see ``sliding_time_over``)."""
    memo = cover.memo.setdefault("slide", {})
    key = tuple((c.lo, c.hi) for c in cells)
    if key not in memo:
        memo[key] = sliding_time_over(cover.sin_delta, cells)
    return memo[key]


def excursion_returns(cover: Any, a: float, b: float) -> bool:
    """:func:`_excursion_returns`, memoised by ``[a, b]`` on the cover (many landings share
    their crossing sets)."""
    memo = cover.memo.setdefault("returns", {})
    if (a, b) not in memo:
        memo[(a, b)] = _excursion_returns(cover, a, b)
    return memo[(a, b)]


def _excursion_returns(cover: Any, a: float, b: float) -> bool:
    """Near the basin's edge (``[a, b]`` in the edge cells or the crossing cells next to them,
    on one side): every departure from ``M`` returns at once and slides into the basin.

    With ``s = sign(u_eq)`` the only departure is the arc ``u = s`` into ``s c < 0`` with
    :math:`c'(0) = s - u_{eq}`, :math:`|c'(0)| \\le m = \\max(|u_{eq}| - 1, 0)`.  If
    :math:`s c'' \\ge g > 0` on the window ``[0, T]``, ``T >= 2 m / g``, the arc is back on ``M``
    within ``2 m / g``, arriving from the side ``s c < 0``, which needs :math:`|u_{eq}| \\le 1`:
    not on a crossing cell, so in the basin or its edge, where sliding (towards the origin,
    certified by the sign of :math:`\\sin\\delta`) enters the basin."""
    from friwalk_verify.certify.closed_loop.arcs import second_derivative, step_state
    from friwalk_verify.certify.interval.enclosure import Interval, box

    part, basin = cover.part, cover.part.basin
    if basin is None or a <= 0.0 <= b:
        return False
    demand = cover.turn_demand.enclose(a, b)
    if down(demand) > 0.0:
        s = +1
    elif up(demand) < 0.0:
        s = -1
    else:
        return False
    # the stretch beside the basin: edge (undecided) cells, then crossing cells of sign s
    cells = part.cells
    side = 1 if a > 0.0 else -1
    order = [c for c in cells if (c.lo >= basin[1] if side > 0 else c.hi <= basin[0])]
    if side < 0:
        order.reverse()
    reach = basin[1] if side > 0 else basin[0]
    for c in order:
        if c.kind == "undecided" or (c.kind == "cross" and c.sign == s):
            reach = c.hi if side > 0 else c.lo
        else:
            break
    lo, hi = (basin[0], reach) if side > 0 else (reach, basin[1])
    if not (lo <= a and b <= hi):
        return False
    m = max(0.0, up(demand) - 1.0) if s > 0 else max(0.0, -1.0 - down(demand))
    d = cover.fns.delta.enclose(a, b)
    l0, th0 = box(a, b), Interval(-d.hi, -d.lo)
    for window in (0.05, 0.1, 0.2, 0.4):
        l, theta = step_state(l0, th0, s, 0.0, window)
        l_lo, l_hi = down(l), up(l)
        slope = cover.fns.slope.enclose(l_lo, l_hi)
        g_lo, g_hi = second_derivative(cover.fns, l_lo, l_hi, theta, slope, s)
        g = g_lo if s > 0 else -g_hi
        if not g > 0.0:
            return False
        if 2.0 * m / g <= window:
            break
    else:
        return False
    if m > 0.0:
        l, _ = step_state(l0, th0, s, 0.0, 2.0 * m / g)
        l_lo, l_hi = down(l), up(l)
    else:
        l_lo, l_hi = a, b
    back_lo, back_hi = min(a, l_lo), max(b, l_hi)
    if not (lo <= back_lo and back_hi <= hi):
        return False
    # sliding from any return point outside the basin moves towards it
    if side > 0:
        out_lo, out_hi = max(back_lo, basin[1]), back_hi
    else:
        out_lo, out_hi = back_lo, min(back_hi, basin[0])
    if out_lo < out_hi:
        sd = cover.sin_delta.enclose(out_lo, out_hi)
        if not (down(sd) > 0.0 if side > 0 else up(sd) < 0.0):
            return False
    return True


def near_basin(part: ManifoldPartition, a: float, b: float) -> bool:
    """``[a, b]`` starts within 0.1 of the basin's edge on its side."""
    assert part.basin is not None
    lo, hi = part.basin
    return (a > 0.0 and a - hi < 0.1) or (b < 0.0 and lo - b < 0.1)


def split_excursions(cover: Any, a: float, b: float) -> list[tuple[float, float]] | None:
    """The parts of ``[a, b]`` (in pieces of ``CROSS_PIECE / 8``) whose departures are not
    certified to come straight back into the basin (:func:`excursion_returns`)."""
    width = CROSS_PIECE / 8
    memo = cover.memo.setdefault("excursion", {})
    rest: list[tuple[float, float]] = []
    for i in range(math.floor(a / width), math.floor(b / width) + 1):
        lo, hi = max(a, i * width), min(b, (i + 1) * width)
        if lo >= hi and (lo, hi) != (a, b):
            continue
        if i not in memo:  # the whole grid cell (a superset), cached: many landings meet it
            memo[i] = excursion_returns(cover, i * width, (i + 1) * width)
        if memo[i]:
            continue
        if rest and rest[-1][1] == lo:
            rest[-1] = (rest[-1][0], hi)
        else:
            rest.append((lo, hi))
    return rest


def possible_arrivals(part: ManifoldPartition, a: float, b: float, u: int):
    """Sub-ranges of the ``"cross"`` range ``[a, b]`` where an arc ``u`` can arrive on ``M``.

    Arriving needs :math:`c' = u - u_{eq}` pointing at ``M`` (``>= 0`` for ``u = +1``), which is
    impossible on a cell certified :math:`u\\,u_{eq} > 1`; the cells' own certificates decide."""
    out: list[tuple[float, float]] = []
    for c in part.cells:
        if c.kind != "cross" or c.hi < a or c.lo > b:
            continue
        if part.same_sign_cross(c, u):
            continue
        lo, hi = max(a, c.lo), min(b, c.hi)
        if out and out[-1][1] >= lo:
            out[-1] = (out[-1][0], hi)
        else:
            out.append((lo, hi))
    return out

