r"""Branch and bound over an interval of the real line, with certified (interval) bounds.

An *objective* maps a box ``[a, b]`` and a precision (bits) to floats ``(lower, upper)`` that
enclose the range of a real function ``g`` on the box, rounded outwards (so they are rigorous
bounds, not estimates).  On top of it:

* :func:`maximise` returns a certified upper bound of :math:`\max g` that is within a tolerance
  of a certified lower bound (attained at a reported point);
* :func:`certify_sign` proves ``g < 0`` (or ``g <= 0``) on an interval, or refutes it with a
  point where the interval value certifies the opposite, or says why it could not decide;
* :func:`~friwalk_verify.certify.interval.level_set.level_set` (its own module) covers an
  interval with boxes certified ``g <= c`` or ``g > c`` and reads off where ``g > c``.

Where 53 bits cannot decide (cancellation such as ``1 - tanh(30)**2``), a box is re-evaluated at
doubled precision, up to :data:`MAX_PRECISION` bits, before it is split.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from flint import arb

from friwalk_verify.certify.interval.enclosure import Interval, RealFunction, working_precision
from friwalk_verify.outcomes import Status

__all__ = [
    "Objective",
    "signed",
    "abs_max",
    "maximise",
    "Maximum",
    "certify_sign",
    "SignCertificate",
    "MAX_PRECISION",
    # the internal API of the interval core (the closed-loop sub-wing and level_set.py)
    "down",
    "up",
    "split_point",
]

MAX_PRECISION = 424
MAX_UNDECIDED = 10
_INF = math.inf

#: ``objective(lo, hi, prec) -> (lower, upper)`` of the function's range on ``[lo, hi]``.
Objective = Callable[[float, float, int], tuple[float, float]]


def _outward(end: arb, direction: float) -> float:
    """The exact endpoint ``end`` as a float, rounded outwards by at most one ulp."""
    value = float(end)
    if not end.is_finite():
        return value
    if value == 0.0 and not end.is_zero():  # underflow: 0 bounds it on one side, 1 ulp the other
        toward = (end > 0) == (direction > 0)
        return math.nextafter(0.0, direction) if toward else 0.0
    if arb(value) == end:  # exactly representable: no rounding happened
        return value
    return math.nextafter(value, direction)


def down(x: Interval) -> float:
    """A float ``<=`` every point of ``x`` (``-inf`` if ``x`` is undefined)."""
    if not x.defined:
        return -_INF
    return _outward(x.lo, -_INF)


def up(x: Interval) -> float:
    """A float ``>=`` every point of ``x`` (``+inf`` if ``x`` is undefined)."""
    if not x.defined:
        return _INF
    return _outward(x.hi, _INF)


def _eval(fn: RealFunction, lo: float, hi: float, prec: int) -> Interval:
    with working_precision(prec):
        return fn.point(lo) if lo == hi else fn.enclose(lo, hi)


def signed(fn: RealFunction, scale: int = 1) -> Objective:
    """The objective ``scale * f`` (``scale`` is ``+1`` or ``-1``)."""

    def objective(lo: float, hi: float, prec: int) -> tuple[float, float]:
        y = _eval(fn, lo, hi, prec)
        if not y.defined:
            return -_INF, _INF
        a, b = down(y), up(y)
        return (a, b) if scale > 0 else (-b, -a)

    return objective


def abs_max(fns: Sequence[RealFunction]) -> Objective:
    """The objective ``max_i |f_i|`` (the worst case over a few functions)."""

    def objective(lo: float, hi: float, prec: int) -> tuple[float, float]:
        low, high = 0.0, 0.0
        for fn in fns:
            y = _eval(fn, lo, hi, prec)
            if not y.defined:
                return 0.0, _INF
            a, b = down(y), up(y)
            high = max(high, abs(a), abs(b))
            low = max(low, 0.0 if a <= 0.0 <= b else min(abs(a), abs(b)))
        return low, high

    return objective


def split_point(lo: float, hi: float) -> float | None:
    """The midpoint of ``[lo, hi]``, or ``None`` where no float lies strictly between."""
    mid = 0.5 * (lo + hi)
    return mid if lo < mid < hi else None


@dataclass(frozen=True, kw_only=True)
class Maximum:
    """Result of :func:`maximise`.

    Attributes
    ----------
    upper : float
        Certified upper bound of ``max g`` on the interval (``inf`` if none was found).
    lower : float
        Certified lower bound of ``max g``: ``g(argmax) >= lower``.
    argmax : float
        The point whose certified value gives ``lower`` (the best estimate of the maximiser).
    converged : bool
        ``upper - lower <= tol`` was reached within the box budget.
    boxes : int
        Number of boxes evaluated.
    unevaluated : tuple of float
        Points where no finite enclosure of ``g`` was found (``g`` may be undefined there: a
        pole, ``0/0``); they give no lower bound.  ``upper`` still bounds ``g`` at every point
        of the interval where ``g`` is defined (box enclosures are sets of values).
    """

    upper: float
    lower: float
    argmax: float
    converged: bool
    boxes: int
    unevaluated: tuple[float, ...] = ()


def maximise(
    objective: Objective,
    lo: float,
    hi: float,
    *,
    tol: float = 1e-9,
    max_boxes: int = 20_000,
    initial: int = 64,
    open_lo: bool = False,
) -> Maximum:
    """Certified maximum of ``g`` on ``[lo, hi]`` by best-first branch and bound.

    The box with the largest upper bound is split until that bound is within ``tol`` of the
    best certified point value; boxes whose upper bound is below that value are discarded.
    With ``open_lo`` the set is ``(lo, hi]``: the value at ``lo`` (a one-sided limit, say)
    is never taken as an attained lower bound.
    """
    best_lower, best_x = -_INF, math.nan
    heap: list[tuple[float, float, float, int]] = []
    boxes = 0

    unevaluated: list[float] = []

    def visit_point(x: float, prec: int) -> None:
        nonlocal best_lower, best_x, boxes
        boxes += 1
        a, b = objective(x, x, prec)
        if not (math.isfinite(a) and math.isfinite(b)):  # no value here: never a lower bound
            if len(unevaluated) < MAX_UNDECIDED:
                unevaluated.append(x)
            return
        if a > best_lower and not (open_lo and x == lo):
            best_lower, best_x = a, x

    def push(a: float, b: float, prec: int) -> None:
        nonlocal boxes
        boxes += 1
        _, upper = objective(a, b, prec)
        heapq.heappush(heap, (-upper, a, b, prec))

    edges = [lo + (hi - lo) * i / initial for i in range(initial + 1)]
    edges[-1] = hi
    for x in edges:
        visit_point(x, 53)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if a < b:
            push(a, b, 53)
    converged = False
    while heap and boxes < max_boxes:
        neg_upper, a, b, prec = heap[0]
        if -neg_upper - best_lower <= tol:
            converged = True
            break
        heapq.heappop(heap)
        if -neg_upper <= best_lower:
            continue
        mid = split_point(a, b)
        if mid is None or (b - a) <= 1e-12 * max(1.0, abs(a)):
            if prec >= MAX_PRECISION or not math.isfinite(neg_upper):
                heapq.heappush(heap, (neg_upper, a, b, prec))
                break
            push(a, b, 2 * prec)
            visit_point(a, 2 * prec)
            continue
        visit_point(mid, prec)
        push(a, mid, prec)
        push(mid, b, prec)
    if not heap:
        converged = True
    upper = max([-h[0] for h in heap], default=best_lower)
    upper = max(upper, best_lower)
    return Maximum(
        upper=upper,
        lower=best_lower,
        argmax=best_x,
        converged=converged and math.isfinite(upper),
        boxes=boxes,
        unevaluated=tuple(unevaluated),
    )


@dataclass(frozen=True, kw_only=True)
class SignCertificate:
    """Result of :func:`certify_sign` for the claim ``g < 0`` (or ``g <= 0``) on ``[lo, hi]``.

    Attributes
    ----------
    status : Status
        ``PROVED``, ``REFUTED`` or ``INCONCLUSIVE``.
    bound : float
        The largest certified upper bound of ``g`` over the boxes that were decided.
    counterexample : float or None
        For ``REFUTED``: a point where ``g >= 0`` (strict claim) or ``g > 0`` is certified.
    value : tuple of float or None
        The certified enclosure ``(lower, upper)`` of ``g`` at the counterexample.
    undecided : tuple of (float, float)
        Boxes that could not be decided (for ``INCONCLUSIVE``).
    boxes : int
        Number of boxes evaluated.
    """

    status: Status
    bound: float
    counterexample: float | None = None
    value: tuple[float, float] | None = None
    undecided: tuple[tuple[float, float], ...] = ()
    boxes: int = 0


def certify_sign(
    objective: Objective,
    lo: float,
    hi: float,
    *,
    strict: bool = True,
    min_width: float = 1e-9,
    max_boxes: int = 10_000,
) -> SignCertificate:
    """Prove ``g < 0`` (``strict``) or ``g <= 0`` on ``[lo, hi]``, or refute it at a point."""
    stack: list[tuple[float, float, int]] = [(lo, hi, 53)]
    bound = -_INF
    boxes = 0
    undecided: list[tuple[float, float]] = []

    def holds(upper: float) -> bool:
        return upper < 0.0 if strict else upper <= 0.0

    def fails(lower: float) -> bool:
        return lower >= 0.0 if strict else lower > 0.0

    while stack:
        if boxes >= max_boxes:
            undecided.extend((a, b) for a, b, _ in stack)
            break
        a, b, prec = stack.pop()
        boxes += 1
        low, upper = objective(a, b, prec)
        if holds(upper):
            bound = max(bound, upper)
            continue
        mid = split_point(a, b)
        x = a if mid is None else mid
        p_low, p_up = objective(x, x, prec)
        boxes += 1
        if fails(p_low) and math.isfinite(p_up):  # a finite point value, never a pole
            return SignCertificate(
                status=Status.REFUTED, bound=bound, counterexample=x, value=(p_low, p_up),
                boxes=boxes,
            )
        if not holds(p_up) and math.isfinite(p_low):
            if prec < MAX_PRECISION:
                stack.append((a, b, 2 * prec))  # the point value itself is undecided: more bits
                continue
            if mid is not None and b - a > 1e-3 * (hi - lo):  # localise it a little
                stack.append((mid, b, prec))
                stack.append((a, mid, prec))
                continue
            undecided.append((a, b))  # undecided even at a point at full precision
        elif mid is None or b - a <= min_width:
            undecided.append((a, b))
        elif not math.isfinite(p_low) and b - a <= 1e-3 * (hi - lo):
            undecided.append((a, b))  # g undefined at a point: localised enough, give up here
        else:
            stack.append((mid, b, prec))
            stack.append((a, mid, prec))
            continue
        if len(undecided) >= MAX_UNDECIDED:  # the claim is inconclusive already: stop early
            break
        continue
    if undecided:
        return SignCertificate(
            status=Status.INCONCLUSIVE, bound=bound, undecided=tuple(undecided[:10]), boxes=boxes
        )
    return SignCertificate(status=Status.PROVED, bound=bound, boxes=boxes)
