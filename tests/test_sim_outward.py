"""A slide that moves outward is followed to ``max_time``, past the manifold table's first edge.

Regression test of issue 18 item 7: the exact engine tabled the manifold on
``|l| <= |l0| + 4`` and reported the table's edge as the final state of a run that slides
outward (``-pi/2*tanh(l)`` from ``(1, 0)``: exact ``l = 5``, sampled ``l = 100.4`` at
``tau = 100``).  The independent route: the first arc in closed form (``l = 2 - cos tau``,
``theta = tau`` for a left turn from ``(1, 0)``), its meeting with ``M`` by ``brentq``, then the
sliding motion ``l' = -sin delta(l)`` (normalised time) by ``solve_ivp`` at tight tolerances.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from friwalk_verify.hybrid.simulation import simulate, simulate_batch

#: Sampled mode at 50 Hz, 0.5 m/s, R = 0.3 m: h = 1/30.
H = 1.0 / 30.0


def _reference(delta, horizon: float) -> float:
    """``l`` at ``tau = horizon`` from ``(1, 0)``: a left arc to ``M``, then slide (by ODE)."""
    meet = brentq(lambda t: t + delta(2.0 - math.cos(t)), 1e-12, math.pi / 2)
    sol = solve_ivp(lambda _t, y: [-math.sin(delta(y[0]))], (meet, horizon),
                    [2.0 - math.cos(meet)], method="DOP853", rtol=1e-12, atol=1e-12)
    assert sol.success
    return float(sol.y[0, -1])


def test_outward_slide_reaches_max_time_as_the_ode_does():
    # the issue's case: l' = sin(pi/2 tanh l) -> 1, so l(100) is about 100, far past |l0| + 4
    delta = lambda x: -math.pi / 2 * math.tanh(x)  # noqa: E731
    want = _reference(delta, 100.0)
    assert want > 90.0  # the reference itself left the first table (|l| <= 5) far behind
    ex = simulate(delta="-pi/2*tanh(l)", l=1.0, theta=0.0, max_time=100.0)
    assert not ex.converged
    assert [a.value for a in ex.segments] == ["TURN_LEFT", "GO_STRAIGHT"]  # one slide
    assert ex.switches == 1
    assert ex.final[0] == pytest.approx(want, abs=1e-9)
    assert ex.final[1] == pytest.approx(-delta(want), abs=1e-9)
    # the trace ends where the engine does, and its times are increasing to max_time
    assert ex.ys[-1, 0] == pytest.approx(want, abs=1e-9)
    assert np.all(np.diff(ex.ts) >= 0) and ex.ts[-1] == pytest.approx(100.0, abs=1e-9)
    # sampled evidence: the ZOH run at h = 1/30 ends within 2 h of the same point
    sa = simulate(delta="-pi/2*tanh(l)", l=1.0, theta=0.0, max_time=100.0, mode="sampled")
    assert abs(sa.final[0] - want) <= 2 * H


@pytest.mark.parametrize("horizon", [60.0, 200.0])
def test_outward_slide_to_a_far_equilibrium(horizon):
    # delta = -0.5 sin(l/8): outward from l = 1 to the stable equilibrium 8 pi (|u_eq| <= 1/16,
    # so the slide never leaves M); mirrored start by the odd symmetry, batch engine
    delta = lambda x: -0.5 * math.sin(x / 8.0)  # noqa: E731
    want = _reference(delta, horizon)
    assert 4.0 + 1.0 < want < 8.0 * math.pi
    b = simulate_batch(delta="-0.5*sin(l/8)", initial_states=np.array([[1.0, 0.0], [-1.0, 0.0]]),
                       max_time=horizon)
    assert not b.converged.any()
    assert list(b.switches) == [1, 1]
    assert b.final[0, 0] == pytest.approx(want, abs=1e-9)
    assert b.final[1, 0] == pytest.approx(-want, abs=1e-9)


def test_a_long_budget_settles_on_the_far_equilibrium():
    # the sliding motion stops at 8 pi (an equilibrium located by bisection: time inf)
    b = simulate_batch(delta="-0.5*sin(l/8)", initial_states=np.array([[1.0, 0.0]]),
                       max_time=5000.0)
    assert not b.converged[0]
    assert b.final[0, 0] == pytest.approx(8.0 * math.pi, abs=1e-9)
