r"""Sliding on the approach manifold, certified cell by cell.

On the manifold :math:`M = \{\tilde\theta = -\delta(\tilde l)\}` of a straight path the
Filippov motion of the path-following law is the sliding motion (theorem ``th:StabProof``)

.. math:: \tilde l' = -\sin\delta(\tilde l),\qquad u_{eq} = \delta'(\tilde l)\sin\delta(\tilde l),

which exists exactly where :math:`|u_{eq}| < 1` (there :math:`M` attracts from both sides);
where :math:`|u_{eq}| > 1` trajectories cross :math:`M` transversally.  :func:`partition_manifold`
covers a range of :math:`\tilde l` by cells certified (python-flint ``arb``) to be

* ``"in"``: :math:`|u_{eq}| < 1` and :math:`\tilde l\sin\delta > 0` (sliding towards the path);
* ``"out"``: :math:`|u_{eq}| < 1` and :math:`\tilde l\sin\delta < 0` (sliding away);
* ``"cross"``: :math:`|u_{eq}| > 1` (transversal crossing);

or left ``"undecided"``.  The cell at the origin is decided by the sign hypothesis of
:mod:`.hypotheses` (its Taylor argument at :math:`\tilde l = 0`) and an enclosure of
:math:`u_{eq}`.  The *basin* is the run of ``"in"`` cells through the origin: from any point of
it the sliding motion decreases :math:`|\tilde l|` (and :math:`V = (\tilde l^2+\tilde\theta^2)/2`)
to the origin without leaving :math:`M`.  :func:`sliding_time_bound` bounds the time to reach
the ball :math:`|\tilde l| \le \varepsilon` by :math:`\int d\tilde l/|\sin\delta|` with certified
lower bounds of :math:`|\sin\delta|` on geometric cells.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import sympy

from friwalk_verify.certify.interval.branch_and_bound import down, up
from friwalk_verify.certify.interval.enclosure import Interval, RealFunction, Unsupported

__all__ = [
    "ManifoldCell", "ManifoldPartition", "SidedFunction", "partition_manifold",
    "sliding_time_bound", "sliding_time_over",
]

#: Cells narrower than this are left undecided rather than split again.
MIN_CELL = 1e-6
#: Cell evaluations of one partition (the rest is reported undecided).
MAX_EVALUATIONS = 30_000


@dataclass(frozen=True, kw_only=True)
class ManifoldCell:
    """One certified cell ``[lo, hi]`` of the manifold with its ``kind``."""

    lo: float
    hi: float
    kind: str
    #: For ``"cross"`` cells: the sign of :math:`u_{eq}` (``+1``: :math:`u_{eq} > 1`).
    sign: int = 0


@dataclass(frozen=True, kw_only=True)
class ManifoldPartition:
    """The certified cover of ``region`` by :class:`ManifoldCell` and the basin of the origin.

    Attributes
    ----------
    region : (float, float)
        The range of :math:`\\tilde l` covered.
    cells : tuple of ManifoldCell
        Sorted, contiguous cells.
    basin : (float, float) or None
        Closed range of :math:`\\tilde l` from which sliding reaches the origin (certified), or
        ``None`` when the origin is not certified attractive on :math:`M`.
    origin : (float, float)
        The cell around the origin decided by the sign hypothesis.
    """

    region: tuple[float, float]
    cells: tuple[ManifoldCell, ...]
    basin: tuple[float, float] | None
    origin: tuple[float, float]

    def kind_on(self, lo: float, hi: float) -> set[str]:
        """The kinds of every cell meeting ``[lo, hi]``."""
        return {c.kind for c in self.cells if c.hi >= lo and c.lo <= hi}

    def same_sign_cross(self, cell: ManifoldCell, u: int) -> bool:
        """``cell`` is a crossing cell with :math:`u\\,u_{eq} > 1` (no arc ``u`` arrives there)."""
        return cell.kind == "cross" and cell.sign == u

    def in_basin(self, lo: float, hi: float) -> bool:
        """``[lo, hi]`` lies in the basin."""
        return self.basin is not None and self.basin[0] <= lo and hi <= self.basin[1]

    @property
    def undecided(self) -> tuple[tuple[float, float], ...]:
        """The undecided cells."""
        return tuple((c.lo, c.hi) for c in self.cells if c.kind == "undecided")


class SidedFunction:
    """A function of :math:`\\tilde l` enclosed side by side of the origin (:mod:`.sides`):
    on :math:`\\tilde l = \\pm t`, ``t > 0``, sympy resolves ``sign``/``Abs`` and the
    :math:`0\\cdot\\infty` forms of :math:`u_{eq}` next to the origin, so cells touching it
    enclose finitely (the value at ``l = 0`` itself is the one-sided limit)."""

    def __init__(self, expr: Any, var: Any) -> None:
        from friwalk_verify.certify.interval.sides import sides_of

        self._side = {}
        for side in sides_of(-1.0, 1.0):
            self._side[side.sign] = (side, RealFunction.build(
                side.regular_expression(expr, var), side.t))

    def enclose(self, a: float, b: float) -> Interval:
        """Enclosure over ``[a, b]`` (a hull of both sides when it contains 0)."""
        from friwalk_verify.certify.interval.arithmetic import make_interval, max_of, min_of

        parts = []
        if b > 0.0:
            parts.append(self._side[1][1].enclose(max(a, 0.0), b))
        if a < 0.0:
            parts.append(self._side[-1][1].enclose(max(-b, 0.0), -a))
        if len(parts) == 1:
            return parts[0]
        if not all(p.is_finite() for p in parts):
            return parts[0] if not parts[0].is_finite() else parts[1]
        return make_interval(min_of([p.lo for p in parts]), max_of([p.hi for p in parts]))

    def point(self, x: float) -> Interval:
        """Enclosure at the point ``x`` (``x = 0``: the right-hand limit)."""
        return self.enclose(x, x) if x != 0.0 else self._side[1][1].enclose(0.0, 0.0)


class _Functions:
    def __init__(self, expr: Any, var: Any, kappa: float = 0.0) -> None:
        from friwalk_verify.certify.theorem.feasibility import turn_demand_functions

        # the turn demand at the extreme curvatures +-kappa (u_eq is monotone in kappa)
        self.turn_demands = [SidedFunction(u, var) for u in turn_demand_functions(expr, kappa)]
        self.sin_delta = SidedFunction(sympy.sin(expr), var)
        self.evaluations = 0
        self.deadline = math.inf


def _feasibility(fns: _Functions, a: float, b: float) -> str | None:
    """``"feasible"`` (|u_eq| < 1), ``"cross+"`` (u_eq > 1), ``"cross-"`` or ``None``
    (with a curvature bound: for every curvature in it)."""
    bounds = [fn.enclose(a, b) for fn in fns.turn_demands]
    u_lo, u_hi = min(down(u) for u in bounds), max(up(u) for u in bounds)
    if not (math.isfinite(u_lo) and math.isfinite(u_hi)):
        return None
    if u_lo > 1.0:
        return "cross+"
    if u_hi < -1.0:
        return "cross-"
    if -1.0 < u_lo and u_hi < 1.0:
        return "feasible"
    if len(bounds) > 1:  # with a curvature bound: decided per curvature, but not alike
        kinds = {"feasible" if -1.0 < down(u) and up(u) < 1.0 else
                 "cross" if down(u) > 1.0 or up(u) < -1.0 else None for u in bounds}
        if None not in kinds and len(kinds) > 1:
            return "mixed"  # feasible for some curvatures of the bound, not for others
    return None


def _direction(fns: _Functions, a: float, b: float) -> str | None:
    """``"in"`` (l sin δ > 0), ``"out"`` (l sin δ < 0) or ``None`` on ``[a, b]`` (0 not inside)."""
    s = fns.sin_delta.enclose(a, b)
    s_lo, s_hi = down(s), up(s)
    side = 1.0 if a + b > 0.0 else -1.0
    if (side > 0 and s_lo > 0.0) or (side < 0 and s_hi < 0.0):
        return "in"
    if (side > 0 and s_hi < 0.0) or (side < 0 and s_lo > 0.0):
        return "out"
    return None


def _classify(fns: _Functions, a: float, b: float, *, sign_known: bool) -> str | None:
    feasible = _feasibility(fns, a, b)
    if feasible == "mixed":
        return "undecided"  # final: splitting the cell cannot decide it
    if feasible != "feasible":
        return feasible
    return "in" if sign_known else _direction(fns, a, b)


def _cover(
    fns: _Functions, a: float, b: float, width: float, out: list[ManifoldCell],
    *, sign_known: bool = False,
) -> None:
    n = max(1, int(math.ceil((b - a) / width)))
    edges = [a + (b - a) * i / n for i in range(n)] + [b]
    stack = [(edges[i], edges[i + 1]) for i in range(n - 1, -1, -1)]
    while stack:
        lo, hi = stack.pop()
        fns.evaluations += 1
        if fns.evaluations > MAX_EVALUATIONS or time.monotonic() > fns.deadline:
            out.append(ManifoldCell(lo=lo, hi=hi, kind="undecided"))  # the budget is spent
            continue
        kind = _classify(fns, lo, hi, sign_known=sign_known)
        if kind is None and hi - lo > MIN_CELL * max(1.0, abs(lo)):  # split it
            mid = 0.5 * (lo + hi)
            stack.append((mid, hi))
            stack.append((lo, mid))
            continue
        if kind in ("cross+", "cross-"):
            out.append(ManifoldCell(lo=lo, hi=hi, kind="cross", sign=1 if kind == "cross+" else -1))
        else:
            out.append(ManifoldCell(lo=lo, hi=hi, kind=kind or "undecided"))


def _origin_cell(expr: Any, fns: _Functions, radius: float) -> str:
    """``"in"`` when the sign hypothesis and |u_eq| < 1 are certified on ``[-radius, radius]``.

    The sign hypothesis :math:`\\tilde l\\delta > 0` with :math:`|\\delta| < \\pi` gives
    :math:`\\tilde l\\sin\\delta > 0` for :math:`\\tilde l \\ne 0` (its proof handles the origin by
    the leading Taylor term, :mod:`.origin`); feasibility is enclosed cell by cell.
    """
    from friwalk_verify.certify.theorem.hypotheses import check_hypotheses
    from friwalk_verify.outcomes import Status

    found = check_hypotheses(expr, (-radius, radius))
    if not all(found[name].status is Status.PROVED for name in ("continuous", "bounded", "sign")):
        return "undecided"
    cells: list[ManifoldCell] = []
    _cover(fns, -radius, radius, radius / 4, cells, sign_known=True)
    return "in" if all(c.kind == "in" for c in cells) else "undecided"


def partition_manifold(
    expr: Any, var: Any, region: tuple[float, float], *, width: float = 0.25,
    kappa: float = 0.0, deadline: float = math.inf,
) -> ManifoldPartition:
    """Certified cover of the manifold over ``region`` (must contain 0 in its interior).

    With ``kappa > 0`` the turn demand is taken for every normalised path curvature in
    ``[-kappa, kappa]`` (the extremes: :math:`u_{eq}` is monotone in :math:`\\kappa`); the
    sliding motion :math:`\\tilde l' = -\\sin\\delta` does not depend on it.

    Raises
    ------
    Unsupported
        If δ or its turn demand cannot be enclosed.
    """
    lo, hi = region
    fns = _Functions(expr, var, kappa)
    fns.deadline = deadline
    radius = min(0.125, -lo / 2, hi / 2)
    for _ in range(24):  # shrink the origin cell until u_eq is certified feasible on it
        probe: list[ManifoldCell] = []
        _cover(fns, -radius, radius, radius / 4, probe, sign_known=True)
        if all(c.kind == "in" for c in probe):
            break
        radius /= 2
    kind0 = _origin_cell(expr, fns, radius)
    cells: list[ManifoldCell] = []
    _cover(fns, lo, -radius, width, cells)
    cells.append(ManifoldCell(lo=-radius, hi=radius, kind=kind0))
    _cover(fns, radius, hi, width, cells)
    basin = None
    if kind0 == "in":
        i = next(k for k, c in enumerate(cells) if c.lo == -radius and c.hi == radius)
        a = i
        while a > 0 and cells[a - 1].kind == "in":
            a -= 1
        b = i
        while b + 1 < len(cells) and cells[b + 1].kind == "in":
            b += 1
        basin = (cells[a].lo, cells[b].hi)
    return ManifoldPartition(
        region=(lo, hi), cells=tuple(cells), basin=basin, origin=(-radius, radius)
    )


def sliding_time_over(sin_delta: SidedFunction, cells) -> float:
    """Certified upper bound of the sliding time across ``cells``: the sum of
    ``width / min |sin δ|`` over them (``inf`` where ``sin δ`` is not certified away from 0)."""
    total = 0.0
    for c in cells:
        s = sin_delta.enclose(c.lo, c.hi)
        low = min(abs(down(s)), abs(up(s))) if down(s) * up(s) > 0 else 0.0
        total += (c.hi - c.lo) / low if low > 0 else math.inf
    return total


def sliding_time_bound(expr: Any, var: Any, ball: float, edge: float) -> float:
    """Certified upper bound of the sliding time from ``|l| = edge`` to ``|l| = ball`` on one side.

    .. math:: T \\le \\sum_i \\frac{t_{i+1}-t_i}{\\min_{[t_i, t_{i+1}]} |\\sin\\delta|}

    on geometric cells ``t_{i+1} = 1.02 t_i`` from ``ball`` to ``edge`` (``edge`` signed: the
    side is ``sign(edge)``).  Returns ``inf`` where a lower bound of ``|sin δ|`` is not positive.
    """
    fn = SidedFunction(sympy.sin(expr), var)
    side = 1.0 if edge > 0 else -1.0
    t, end, total = ball, abs(edge), 0.0
    while t < end:
        nxt = min(end, t * 1.02)
        a, b = sorted((side * t, side * nxt))
        try:
            s = fn.enclose(a, b)
        except Unsupported:  # pragma: no cover - compiled already
            return math.inf
        low = min(abs(down(s)), abs(up(s))) if down(s) * up(s) > 0 else 0.0
        if not low > 0.0:
            return math.inf
        total += (nxt - t) / low
        t = nxt
    return math.nextafter(total, math.inf)
