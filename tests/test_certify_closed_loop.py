"""The closed-loop certificate (issue 11 §2): proofs, refutations, and their second routes.

Every certified claim here is checked by an independent route: closed forms (the equilibrium of
an offset δ), floating-point integration of the sliding motion, dense sampling of the arcs, and
the hybrid simulator (sampled evidence only).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy

from friwalk_verify.certify.closed_loop.arcs import ArcFunctions, first_landing
from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
from friwalk_verify.certify.closed_loop.manifold import partition_manifold, sliding_time_bound
from friwalk_verify.certify.closed_loop.refute import retrace_periodic
from friwalk_verify.model.approach_function import l_symbol
from friwalk_verify.model.expression import parse_expression
from friwalk_verify.outcomes import Status

L = l_symbol()


def _numeric(text: str):
    expr = parse_expression(text)
    delta = sympy.lambdify(L, expr, "numpy")
    slope = sympy.lambdify(L, sympy.diff(expr, L), "numpy")
    return expr, delta, slope


@pytest.mark.slow
def _assert_runs_reach_the_ball_within(text: str, states: np.ndarray, bound: float) -> None:
    """Exact-mode runs of ``text`` from ``states`` all converge, none later than ``bound``."""
    from friwalk_verify import simulate_batch

    batch = simulate_batch(delta=text, initial_states=states, mode="exact", max_time=bound + 5.0)
    assert bool(np.all(batch.converged))
    assert float(np.max(batch.time)) <= bound


def test_paper_delta_is_proved_by_the_lemma_and_its_bounds_hold_in_simulation() -> None:
    expr, delta, slope = _numeric("pi/2*tanh(l)")
    cert = certify_closed_loop(expr, (-10.0, 10.0))
    assert cert.status is Status.PROVED
    assert cert.basin == cert.region == (-12.0, 12.0)
    assert cert.reaching_time_bound == pytest.approx(2 * math.pi)
    assert cert.switch_bound == 1
    assert math.isfinite(cert.ball_time_bound) and cert.ball_time_bound > cert.reaching_time_bound
    # second route (sampled evidence): exact-mode runs reach the ball within the bound
    rng = np.random.default_rng(7)
    states = np.column_stack([rng.uniform(-10, 10, 40), rng.uniform(-math.pi, math.pi, 40)])
    _assert_runs_reach_the_ball_within("pi/2*tanh(l)", states, cert.ball_time_bound)


def test_sliding_time_bound_is_an_upper_bound_of_the_quadrature() -> None:
    from scipy.integrate import quad

    expr, delta, _ = _numeric("pi/2*tanh(l)")
    bound = sliding_time_bound(expr, L, 1e-3, 5.0)
    exact, _ = quad(lambda x: 1.0 / math.sin(delta(x)), 1e-3, 5.0, limit=200)
    assert exact <= bound <= 1.05 * exact


def test_offset_delta_is_refuted_at_the_closed_form_equilibrium() -> None:
    expr, _, _ = _numeric("pi/2*tanh(l - 0.5) + 0.3")
    cert = certify_closed_loop(expr, (-10.0, 10.0))
    assert cert.status is Status.REFUTED
    counter = cert.counterexample
    assert counter["kind"] == "equilibrium"
    a, b = counter["l"]
    root = 0.5 + math.atanh(-0.6 / math.pi)  # delta(l*) = 0 in closed form
    assert a <= root <= b and b - a < 1e-12
    assert abs(counter["theta"]) < 1e-12


def test_destabilising_delta_is_refuted_by_a_start_that_slides_out() -> None:
    from scipy.integrate import solve_ivp

    expr, delta, _ = _numeric("-pi/2*tanh(l)")
    cert = certify_closed_loop(expr, (-10.0, 10.0))
    assert cert.status is Status.REFUTED
    counter = cert.counterexample
    assert counter["kind"] == "leaves region"
    edge = counter["edge"]
    # second route: integrate the sliding motion l' = -sin(delta(l)) in floating point
    hit = lambda t, y: y[0] - edge  # noqa: E731
    hit.terminal = True
    sol = solve_ivp(lambda t, y: [-math.sin(delta(y[0]))], (0.0, 2 * counter["time_bound"]),
                    [counter["l"]], events=hit, rtol=1e-10, atol=1e-12)
    assert sol.t_events[0].size == 1 and sol.t_events[0][0] <= counter["time_bound"]


@pytest.mark.slow
def test_periodic_orbit_is_refuted_and_replayed() -> None:
    expr, delta, slope = _numeric("2.5*tanh(5*l)")
    cert = certify_closed_loop(expr, (-10.0, 10.0), timeout=60)
    assert cert.status is Status.REFUTED
    counter = cert.counterexample
    assert counter["kind"] == "periodic orbit"
    x = counter["l"]
    # the exit point: |u_eq| = delta' sin(delta) = 1 there (closed form in floating point)
    assert abs(abs(slope(x) * math.sin(delta(x))) - 1.0) < 1e-4
    assert retrace_periodic(expr, L, tuple(counter["exit_set"]))


@pytest.mark.slow
def test_a_branching_over_approximation_is_never_reported_as_a_periodic_orbit() -> None:
    # regression: a loop through one of several possible landings is not a periodic orbit;
    # the floating-point replay of pi/2*tanh(5*l) from its exit point converges
    expr, _, _ = _numeric("pi/2*tanh(5*l)")
    cert = certify_closed_loop(expr, (-10.0, 10.0), timeout=20)
    assert cert.status is not Status.REFUTED


def test_designs_that_do_not_converge_are_never_proved() -> None:
    for text in ("2.5*tanh(50*l)", "0.999*pi*tanh(50*l)"):
        expr, _, _ = _numeric(text)
        cert = certify_closed_loop(expr, (-10.0, 10.0), timeout=3)
        assert cert.status is not Status.PROVED, text


@pytest.mark.parametrize("text", ["pi/2*tanh(l)", "1.2*atan(2*l)", "pi/2*tanh(2*l)"])
def test_manifold_cells_hold_at_sampled_points(text: str) -> None:
    expr, delta, slope = _numeric(text)
    part = partition_manifold(expr, L, (-6.0, 6.0))
    for cell in part.cells:
        x = np.linspace(cell.lo, cell.hi, 9)
        u_eq = slope(x) * np.sin(delta(x))
        if cell.kind == "in":
            assert np.all(np.abs(u_eq) < 1) and np.all(x * np.sin(delta(x)) >= 0)
        elif cell.kind == "cross":
            assert np.all(np.abs(u_eq) > 1) and np.all(np.sign(u_eq) == cell.sign)
    if part.basin is not None:
        assert part.basin[0] < 0 < part.basin[1]


def _true_first_hit(delta, l0: float, th0: float, u: int) -> tuple[float, float]:
    """First zero of c(tau) = theta + delta(l) along the arc, on a dense grid then bisection."""
    tau = np.linspace(0.0, 2 * math.pi + 0.5, 200_001)
    th = th0 + u * tau
    l = l0 + 2 * u * np.sin(th0 + u * tau / 2) * np.sin(u * tau / 2)
    c = th + delta(l)
    k = int(np.flatnonzero(np.sign(c[1:]) != np.sign(c[:-1]))[0])
    a, b = tau[k], tau[k + 1]
    for _ in range(60):
        m = 0.5 * (a + b)
        cm = th0 + u * m + delta(l0 + 2 * u * math.sin(th0 + u * m / 2) * math.sin(u * m / 2))
        a, b = (m, b) if np.sign(cm) == np.sign(c[k]) else (a, m)
    return l0 + 2 * u * math.sin(th0 + u * b / 2) * math.sin(u * b / 2), b


@pytest.mark.parametrize("text", ["pi/2*tanh(l)", "1.2*atan(2*l)"])
def test_arc_enclosures_contain_the_true_first_hit(text: str) -> None:
    expr, delta, _ = _numeric(text)
    fns = ArcFunctions.build(expr, L)
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(12):
        l_a = float(rng.uniform(-4, 4))
        th_a = float(rng.uniform(0.2, 2.5))
        l_box, th_box = (l_a, l_a + 0.2), (th_a, th_a + 0.15)
        # shift to c in (0, pi]: a u = -1 box, as the certifier hands it over
        c_lo = th_box[0] + min(delta(l_box[0]), delta(l_box[1]))
        c_hi = th_box[1] + max(delta(l_box[0]), delta(l_box[1]))
        if not (0 < c_lo and c_hi < math.pi):
            continue
        hit = first_landing(fns, l_box, th_box, -1, region=(-20, 20))
        assert hit is not None
        for l0, th0 in zip(rng.uniform(*l_box, 20), rng.uniform(*th_box, 20), strict=True):
            l_hit, t_hit = _true_first_hit(delta, float(l0), float(th0), -1)
            assert hit.l_lo <= l_hit <= hit.l_hi
            assert t_hit <= hit.time
        checked += 1
    assert checked >= 4


@pytest.mark.slow
def test_the_box_cover_stops_on_its_work_budget_and_is_reproducible() -> None:
    """The cover's budget is counted in arc enclosures, not seconds: two runs give the same
    undecided boxes whatever the machine's load (the wall clock is only a backstop)."""
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.model.approach_function import ApproachFunction

    expr = ApproachFunction.parse("pi/2*tanh(2*l)").expr
    runs = [certify_closed_loop(expr, (-3.0, 3.0), timeout=600.0, effort=60)
            for _ in range(2)]
    assert runs[0].status.value == "inconclusive"
    assert "work budget of 60 arc enclosures was spent" in runs[0].detail
    assert runs[0].undecided_boxes == runs[1].undecided_boxes
    assert runs[0].boxes_decided == runs[1].boxes_decided
    more = certify_closed_loop(expr, (-3.0, 3.0), timeout=600.0, effort=120)
    assert more.boxes_decided >= runs[0].boxes_decided  # more work decides no fewer boxes


# --- issue 18: designs with infeasible stretches, refutations that do not miss the obvious ---


@pytest.mark.slow
def test_a_design_with_infeasible_stretches_is_proved_and_its_bounds_hold_in_simulation() -> None:
    expr, delta, slope = _numeric("pi/2*tanh(2*l)")
    xs = np.linspace(-1.0, 1.0, 2001)
    assert np.max(np.abs(slope(xs) * np.sin(delta(xs)))) > 1.5  # infeasible near the path
    cert = certify_closed_loop(expr, (-10.0, 10.0))
    assert cert.status is Status.PROVED, cert.detail
    assert "transition graph" in cert.detail and cert.evaluations <= cert.effort
    assert math.isfinite(cert.ball_time_bound) and cert.switch_bound >= 2
    # second route (sampled evidence): exact runs from a grid reach the ball within the bound
    grid = np.array([(x, t) for x in np.linspace(-10, 10, 11)
                     for t in np.linspace(-math.pi, math.pi, 8, endpoint=False)])
    _assert_runs_reach_the_ball_within("pi/2*tanh(2*l)", grid, cert.ball_time_bound)


def test_an_equilibrium_inside_the_origin_cell_is_found_and_marked_stable() -> None:
    from friwalk_verify import simulate

    expr, _, _ = _numeric("pi/2*tanh(l) + 0.1")
    cert = certify_closed_loop(expr, (-10.0, 10.0))
    assert cert.status is Status.REFUTED
    counter = cert.counterexample
    assert counter["kind"] == "equilibrium" and counter["stability"] == "stable"
    a, b = counter["l"]
    root = math.atanh(-0.2 / math.pi)  # delta(l*) = 0 in closed form, |l*| < 0.07
    assert a <= root <= b and b - a < 1e-12
    # the printed start replays in floating point: it stays at the equilibrium
    run = simulate(delta="pi/2*tanh(l) + 0.1", l=0.5 * (a + b), theta=counter["theta"],
                   mode="exact", max_time=50.0)
    assert not run.converged
    assert abs(run.ys[-1, 0] - root) < 1e-6


@pytest.mark.slow
def test_a_periodic_orbit_through_the_domain_refutes_though_its_exit_points_lie_outside() -> None:
    from friwalk_verify import simulate

    expr, _, _ = _numeric("2.5*tanh(5*l)")
    cert = certify_closed_loop(expr, (0.09, 0.2), timeout=120)
    assert cert.status is Status.REFUTED, cert.detail
    counter = cert.counterexample
    lo, hi = counter["exit_set"]
    assert not (0.09 <= lo and hi <= 0.2)  # the exit point is not a start of the domain
    assert 0.09 <= counter["l"] <= 0.2
    run = simulate(delta="2.5*tanh(5*l)", l=counter["l"], theta=counter["theta"], mode="exact",
                   max_time=200.0)
    assert not run.converged and run.switches > 20  # it keeps cycling


def test_undecided_boxes_are_grouped_into_a_few_covering_regions() -> None:
    from friwalk_verify.certify.closed_loop.inconclusive import (
        proved_subdomain,
        undecided_regions,
    )

    boxes = [(0.0, 0.5, -1.0, 0.0), (0.5, 1.0, 0.0, 1.0), (3.0, 3.5, -3.0, -2.0)]
    boxes += [(5.0 + 0.1 * k, 5.1 + 0.1 * k, 0.0, 0.1) for k in range(0, 20, 2)]
    regions = undecided_regions(boxes, most=3)
    assert len(regions) <= 3
    for a, b, c, d in boxes:  # every box is covered by a region
        assert any(ra <= a and b <= rb and rc <= c and d <= rd for ra, rb, rc, rd in regions)
    # the gaps between the boxes: [-2, 0], [1, 3], [3.5, 5], 0.1 wide ones, then [6.9, 10]
    assert proved_subdomain((-2.0, 10.0), boxes) == pytest.approx((6.9, 10.0))
    assert proved_subdomain((-2.0, 6.0), boxes) == (-2.0, 0.0)  # the first of the widest
    assert proved_subdomain((0.0, 1.0), [(0.0, 1.0, 0.0, 1.0)]) is None


@pytest.mark.slow
def test_an_inconclusive_answer_names_a_proved_subdomain_that_a_second_run_proves() -> None:
    expr, _, _ = _numeric("pi/2*tanh(2*l)")
    small = certify_closed_loop(expr, (-6.0, 6.0), effort=150, timeout=600)
    assert small.status is Status.INCONCLUSIVE
    assert "effort=600" in small.suggestion
    assert small.undecided_regions and len(small.undecided_regions) <= 6
    for a, b, c, d in small.undecided_boxes:
        assert any(ra <= a and b <= rb and rc <= c and d <= rd
                   for ra, rb, rc, rd in small.undecided_regions)
    sub = small.proved_subdomain
    assert sub is not None and sub[1] > sub[0]
    assert certify_closed_loop(expr, sub).status is Status.PROVED  # a second, independent run


def test_effort_is_validated_at_the_boundary() -> None:
    from friwalk_verify import verify
    from friwalk_verify.errors import InvalidArgument

    for bad in (0, -1, 10**9, 2.5, True):
        with pytest.raises(InvalidArgument, match="effort"):
            verify("pi/2*tanh(l)", effort=bad, simulation=False)


def test_the_backstop_is_checked_between_columns_of_the_start_cover(monkeypatch) -> None:
    """A column decided by the one-revolution lemma counts no effort, so the column loop must
    look at the deadline itself: ``pi/2*tanh(2*l)`` on [-1000, 1000] (4000 columns, about
    0.2 s each) ran past a 30 s timeout for minutes.  No clock here: the deadline is moved
    into the past after the third column, and the loop must stop deciding at once."""
    from friwalk_verify.certify.closed_loop import certificate

    real = certificate.decide_column
    calls: list[tuple[float, float]] = []

    def counted(cover, l_box, theta_boxes):
        calls.append(l_box)
        if len(calls) == 3:
            cover.deadline = -math.inf  # as if the wall clock had run out
        return real(cover, l_box, theta_boxes)

    monkeypatch.setattr(certificate, "decide_column", counted)
    expr = parse_expression("pi/2*tanh(2*l)")
    cert = certify_closed_loop(expr, (-3.0, 3.0), timeout=3600.0, effort=2500, l_boxes=12)
    assert len(calls) == 3  # not 12
    assert cert.status is Status.INCONCLUSIVE and cert.backstop
    assert "backstop" in cert.detail
    monkeypatch.setattr(certificate, "decide_column", real)
    assert certify_closed_loop(expr, (-3.0, 3.0), timeout=3600.0, effort=2500,
                               l_boxes=12).status is Status.PROVED  # untouched: proved
