"""An independent Filippov integrator of the path-following law, robust at kinks of δ.

The second route of the closed-loop certificate's tests and of
``benchmarks/closed_loop_designs.py``.  It shares no code with :mod:`friwalk_verify` beyond the
expression parser: δ and δ' are ``sympy.lambdify(..., "math")`` functions, the arcs
``l' = sin θ, θ' = u`` and the sliding motion ``l' = -sin δ(l)`` are integrated by
``scipy.integrate.solve_ivp`` (RK45, ``rtol = 1e-10``), and every switching instant is a
terminal event (the manifold ``M``: ``θ + δ(l) = 2πk``; the anti-manifold ``A``:
``θ + δ(l) = 2πk - uπ``; the end of sliding: ``|u_eq| = 1``; the ball; the edge of a region).

It differs from :func:`benchmarks.baseline_solve_ivp.exact_run` where δ' jumps (a Min/Max
saturation): there the located end of sliding can fall on the feasible side of the kink, so the
turn after it is chosen from ``u_eq`` a little further along the sliding motion, and a
transversal crossing of ``M`` or ``A`` simply flips the turn (the law's ``u = sign(u_eq)`` at a
transversal crossing is always the other turn).  Law and selection as in docs/conventions.md:
``u = -1`` for ``0 < e < π``, ``u = +1`` for ``-π <= e < 0`` (``e = ±π`` turns left).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from scipy.integrate import solve_ivp

__all__ = ["Run", "ScalarLaw", "replay", "run", "slide"]

RTOL, ATOL = 1e-10, 1e-12
_NUDGE = 1e-7  # how far past the end of a sliding stretch u_eq is read (kinks)


class ScalarLaw:
    """δ, δ' and ``u_eq = δ' sin δ`` as scalar ``math`` functions of one design."""

    def __init__(self, text: str) -> None:
        import sympy

        from friwalk_verify.model.approach_function import l_symbol
        from friwalk_verify.model.expression import parse_expression

        l = l_symbol()
        expr = parse_expression(text)
        self.text = text
        self.value = sympy.lambdify(l, expr, "math")
        self.slope = sympy.lambdify(l, sympy.diff(expr, l), "math")

    def ueq(self, l: float) -> float:
        return float(self.slope(l)) * math.sin(float(self.value(l)))


@dataclass(frozen=True)
class Run:
    """One run: ``converged`` (entered ``max(|l|, |θ|) <= ball`` sliding on the manifold),
    ``why`` it stopped (``"ball"``, ``"left"`` past ``|l| = edge``, ``"time"``, ``"events"``),
    the time, the number of segments and the last ``l``; ``max_abs_l`` over the switching
    instants."""

    converged: bool
    why: str
    time: float
    segments: int
    l: float
    max_abs_l: float


def slide(law: ScalarLaw, l0: float, t_end: float) -> Any:
    """The sliding motion ``l' = -sin δ(l)`` from ``l0`` over ``[0, t_end]`` (dense output)."""
    return solve_ivp(lambda _t, y: [-math.sin(float(law.value(y[0])))], (0.0, t_end), [l0],
                     rtol=RTOL, atol=ATOL, dense_output=True)


def run(law: ScalarLaw, l0: float, th0: float, *, ball: float = 1e-4, max_time: float = 200.0,
        max_events: int = 300, edge: float = 50.0) -> Run:
    """Follow the law from ``(l0, θ0)`` until the ball, the edge, the time or the event limit."""
    value = law.value
    t, l, th = 0.0, float(l0), float(th0)
    peak = abs(l)
    e = math.remainder(th + float(value(l)), 2 * math.pi)
    if e == math.pi:
        e = -math.pi  # wrap(π) = -π
    ueq = law.ueq(l)
    sliding = e == 0.0 and abs(ueq) < 1.0
    if e == 0.0:
        u = 1.0 if ueq > 0 else -1.0
    elif e == -math.pi:
        u = -1.0 if ueq < -1.0 else 1.0  # the selection: turn left, unless A is crossed
    else:
        u = -1.0 if e > 0 else 1.0
    for segment in range(max_events):
        if t >= max_time:
            return Run(False, "time", t, segment, l, peak)
        if sliding:
            if max(abs(l), abs(float(value(l)))) <= ball:  # landed inside the ball
                return Run(True, "ball", t, segment, l, peak)

            def ball_event(_t, y):  # on M θ = -δ(l): the ball max(|l|, |θ|) <= ball
                return max(abs(y[0]), abs(float(value(y[0])))) - ball

            def leave(_t, y):
                return abs(law.ueq(y[0])) - 1.0

            def out(_t, y):
                return abs(y[0]) - edge

            for ev in (ball_event, leave, out):
                ev.terminal = True
            sol = solve_ivp(lambda _t, y: [-math.sin(float(value(y[0])))], (t, max_time), [l],
                            events=[ball_event, leave, out], rtol=RTOL, atol=ATOL)
            hits = [(float(sol.t_events[j][0]), j) for j in range(3) if sol.t_events[j].size]
            if not hits:
                return Run(False, "time", max_time, segment, float(sol.y[0, -1]), peak)
            t, j = min(hits)
            l = float(sol.y_events[j][0][0])
            peak = max(peak, abs(l))
            if j == 0:
                return Run(True, "ball", t, segment, l, peak)
            if j == 2:
                return Run(False, "left", t, segment, l, peak)
            step = -_NUDGE if math.sin(float(value(l))) > 0 else _NUDGE
            beyond = law.ueq(l + step)
            if abs(beyond) < 1.0:  # located on the feasible side of a kink: slide on past it
                l += step
                continue
            th, u, sliding = -float(value(l)), (1.0 if beyond > 0 else -1.0), False
            continue

        def arc(_t, y, u=u):
            return [math.sin(y[1]), u]

        k = round((th + float(value(l)) + u * math.pi / 2) / (2 * math.pi))

        def hit(_t, y, k=k):
            return y[1] + float(value(y[0])) - 2 * math.pi * k

        def anti(_t, y, k=k, u=u):
            return y[1] + float(value(y[0])) - 2 * math.pi * k + u * math.pi

        hit.terminal = anti.terminal = True
        hit.direction, anti.direction = u, -u
        sol = solve_ivp(arc, (t, t + 2 * math.pi + 0.2), [l, th], events=[hit, anti],
                        rtol=RTOL, atol=ATOL, max_step=0.05)
        hits = [(float(sol.t_events[j][0]), j) for j in range(2) if sol.t_events[j].size]
        if not hits:  # cannot happen on an arc (e changes by 2π per revolution): a defect
            raise RuntimeError(f"arc without a switching surface from ({l!r}, {th!r})")
        t, j = min(hits)
        l, th = float(sol.y_events[j][0][0]), float(sol.y_events[j][0][1])
        peak = max(peak, abs(l))
        if abs(l) > edge:
            return Run(False, "left", t, segment, l, peak)
        ueq = law.ueq(l)
        if j == 0 and abs(ueq) < 1.0:
            th, sliding = -float(value(l)), True
        else:  # a transversal crossing of M or A: the law takes the other turn
            u = -u
    return Run(False, "events", t, max_events, l, peak)


def replay(law: ScalarLaw, counter: Any, region: tuple[float, float]) -> str | None:
    """Replay a certificate's counterexample; ``None`` if it replays, else what failed.

    * ``equilibrium``: ``sin δ`` changes sign over the bracket, ``|u_eq(l*)| < 1``, the sliding
      motion from ``l*`` stays within 1e-6 for τ = 20 and the start does not converge;
    * ``periodic orbit``: the start does not converge (within τ = 100 or 150 segments) and
      does not leave ``|l| <= 50``;
    * ``leaves region``: the run from the start passes ``|l| =`` the region's edge + 0.5.
    """
    import numpy as np

    kind = counter["kind"]
    if kind == "equilibrium":
        a, b = counter["l"]
        l_star = 0.5 * (a + b)
        if math.sin(law.value(a)) * math.sin(law.value(b)) > 0.0:
            return f"no sign change of sin δ on [{a!r}, {b!r}]"
        if not abs(law.ueq(l_star)) < 1.0:
            return f"|u_eq(l*)| = {abs(law.ueq(l_star))!r} >= 1"
        sol = slide(law, l_star, 20.0)
        drift = float(np.max(np.abs(sol.sol(np.linspace(0.0, 20.0, 401))[0] - l_star)))
        if not drift < 1e-6:
            return f"the sliding motion drifts {drift:.3g} from l*"
        result = run(law, l_star, counter["theta"], max_time=30.0)
        return f"the start converges: {result}" if result.converged else None
    if kind == "periodic orbit":
        result = run(law, counter["l"], counter["theta"], max_time=100.0, max_events=150)
        return None if not result.converged and result.why != "left" else f"{result}"
    if kind == "leaves region":
        edge = max(-region[0], region[1])
        result = run(law, counter["l"], counter["theta"], max_time=200.0, edge=edge + 0.5)
        return None if result.why == "left" and result.max_abs_l > edge else f"{result}"
    return f"unknown counterexample kind {kind!r}"
