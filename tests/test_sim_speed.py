"""The fast paths do not change results (issue 14): each against a straightforward route.

* exact batch vs the independent ``solve_ivp`` integration of the same law
  (:func:`benchmarks.baseline_solve_ivp.exact_run`): converged flags and switch counts equal,
  times within 1e-6 (the reference at ``rtol = 1e-11``);
* the fused zero-order-hold kernel vs the generic per-step loop of ``sampled_run``:
  converged flags, switch counts and times equal, band and final state within 1e-9;
* chunked exact batches equal unchunked ones; the compiled ``delta`` equals the tree walk.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from benchmarks.baseline_solve_ivp import ScalarDelta, exact_run
from friwalk_verify.hybrid import arc_event, exact
from friwalk_verify.hybrid.fast_delta import compiled
from friwalk_verify.hybrid.sampled import following_policy, sampled_run
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.numeric import value_and_slope

FIXED = ("pi/2*tanh(l)", "1.2*atan(2*l)", "pi/2*tanh(3*l)", "pi/2*tanh(l - 0.5) + 0.3")


def _states(n: int, seed: int, reach: float = 6.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-reach, reach, n), rng.uniform(-math.pi, math.pi, n)])


@pytest.mark.parametrize("text", FIXED)
def test_exact_batch_matches_the_solve_ivp_reference(text):
    fn = ApproachFunction.parse(text)
    s = _states(12, 1)
    res = exact.following_exact(s, fn, max_time=60.0)
    scalar = ScalarDelta(fn)  # lambdified math functions: no numerics shared with the engine
    ref = [exact_run(scalar, *x, max_time=60.0, rtol=1e-11, atol=1e-13, scan_ball=True)
           for x in s]
    ref_t = np.array([r[0] for r in ref])
    np.testing.assert_array_equal(res.converged, np.isfinite(ref_t))
    np.testing.assert_array_equal(res.switches[res.converged],
                                  np.array([r[1] for r in ref])[res.converged])
    np.testing.assert_allclose(res.time[res.converged], ref_t[res.converged], rtol=0,
                               atol=1e-6)


@pytest.mark.parametrize("text", FIXED)
def test_fused_zoh_kernel_equals_the_generic_loop(text):
    fn = ApproachFunction.parse(text)
    h = 1 / 30
    s = _states(400, 2, reach=10.0)
    policy = following_policy(fn, h)
    fast = sampled_run(s, policy, h=h, max_time=30.0)
    slow = sampled_run(s, lambda l, th: policy(l, th), h=h, max_time=30.0)  # generic loop
    np.testing.assert_array_equal(fast.converged, slow.converged)
    np.testing.assert_array_equal(fast.switches, slow.switches)
    np.testing.assert_array_equal(fast.time, slow.time)
    np.testing.assert_allclose(fast.band, slow.band, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.final, slow.final, rtol=0, atol=1e-9)


def test_chunked_exact_batches_equal_one_batch(monkeypatch):
    fn = ApproachFunction.parse("pi/2*tanh(3*l)")
    s = _states(300, 3)
    whole = exact.following_exact(s, fn)
    monkeypatch.setattr(exact, "ROWS", 64)
    parts = exact.following_exact(s, fn)
    for key in ("converged", "time", "switches", "final", "zeno"):
        np.testing.assert_array_equal(getattr(whole, key), getattr(parts, key))


@pytest.mark.parametrize("text", ["pi/2*tanh(l)", "pi/2*tanh(l)**3", "1.2*atan(2*l)",
                                  "pi/2*tanh(l - 0.5) + 0.3", "0.8*sin(l)/(1 + l**2)",
                                  "Min(l, 2*l)", "exp(-l**2)*atan(3*l)"])
def test_compiled_delta_equals_the_tree_walk(text):
    fn = ApproachFunction.parse(text)
    x = np.linspace(-8, 8, 1001)
    v, s = compiled(fn).value_and_slope(x)
    rv, rs = value_and_slope(fn.expr, x)
    np.testing.assert_allclose(v, rv, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(s, rs, rtol=1e-13, atol=1e-14)
    np.testing.assert_array_equal(compiled(fn).value(x), v)


@pytest.mark.slow
def test_a_million_exact_runs_stay_under_400_mb():
    # The child reads its own high-water mark VmHWM from /proc/self/status: that counter belongs
    # to the process image and starts afresh at exec.  getrusage's ru_maxrss does not: Linux
    # carries the forking parent's RSS over the exec, so under a long pytest run it reported
    # the suite's 850 MB rather than the child's 230 MB.
    code = ("from friwalk_verify.hybrid.simulation import simulate_batch; "
            "b = simulate_batch(delta='pi/2*tanh(l)', sample=1_000_000, seed=0); "
            "hwm = [x for x in open('/proc/self/status') if x.startswith('VmHWM:')][0]; "
            "print(b.converged_fraction, hwm.split()[1])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    fraction, peak_kib = out.stdout.split()
    peak_mib = int(peak_kib) / 1024
    assert float(fraction) == 1.0
    assert peak_mib < 400, peak_mib


# --- issue 14, second pass: Lipschitz bracket, secant-started Newton, adaptive quadrature ---

WIDER = FIXED + ("0.8*sin(l)/(1 + l**2)", "Min(l, 2*l)", "exp(-l**2)*atan(3*l)")


def _arc_inputs(fn, n: int, seed: int):
    from friwalk_verify.hybrid.exact import _start_rule

    s = _states(n, seed, reach=10.0)
    l0, th0 = s[:, 0].copy(), s[:, 1].copy()
    u, a0, _ = _start_rule(fn, l0, th0)
    c0, s0 = np.cos(th0), np.sin(th0)
    return l0, th0, u, a0, c0, s0, a0 - u * compiled(fn).value(l0)


@pytest.mark.parametrize("text", WIDER)
def test_lipschitz_scan_brackets_like_the_full_scan(text):
    # skipping only points that provably cannot fire gives the same first index, bit for bit
    fn = ApproachFunction.parse(text)
    l0, _, u, a0, c0, s0, base = _arc_inputs(fn, 3000, 4)
    # starts on M and on A too (a0 = 0, -pi): the guard starts on an exit
    a0[:50], a0[50:100] = 0.0, -math.pi
    base = a0 - u * compiled(fn).value(l0)
    full = arc_event.scan_blocks(fn, l0, c0, s0, u, base)
    skip = arc_event.scan_lipschitz(fn, l0, c0, s0, u, base, a0)
    for a, b in zip(full, skip, strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("text", WIDER)
def test_slope_bounds_are_upper_bounds(text):
    fn = ApproachFunction.parse(text)
    centres = np.linspace(-11.0, 11.0, 89)
    bound = arc_event.slope_bounds(fn, centres)
    for c, b in zip(centres, bound, strict=True):
        x = np.linspace(c - 1.0, c + 1.0, 2001)
        assert np.max(np.abs(compiled(fn).value_and_slope(x)[1])) <= b


@pytest.mark.parametrize("text", FIXED)
def test_exact_engine_equals_the_previous_algorithm(text, monkeypatch):
    # the previous engine recomputed here: every grid point scanned, Newton from the midpoint
    # (tests/exact_reference.py, verbatim), 12-node Gauss-Legendre on every partial cell
    from exact_reference import reference_first_exit

    from friwalk_verify.hybrid import path_following

    fn = ApproachFunction.parse(text)
    s = _states(20_000, 5, reach=10.0)  # above LIPSCHITZ_ROWS: the Lipschitz scan runs
    new = exact.following_exact(s, fn, max_time=60.0)
    with monkeypatch.context() as m:
        m.setattr(path_following, "_ORDERS", ())
        m.setattr(exact, "first_exit", reference_first_exit)
        extent = float(np.max(np.abs(s[:, 0]))) + 4.0  # as following_exact chooses it
        table = path_following.ManifoldTable.build(fn, ball=1e-3, extent=extent)
        assert np.all(table.orders == 12)
        old = exact.following_exact(s, fn, max_time=60.0, table=table)
    np.testing.assert_array_equal(new.converged, old.converged)
    np.testing.assert_array_equal(new.switches, old.switches)
    np.testing.assert_array_equal(new.zeno, old.zeno)
    np.testing.assert_allclose(new.time[new.converged], old.time[old.converged], rtol=0,
                               atol=1e-12)
    np.testing.assert_allclose(new.final, old.final, rtol=0, atol=1e-12)


# --- issue 19: the same bits, faster (blocks, integer indices, reused guard values) ---


@pytest.mark.parametrize("text", ["pi/2*tanh(l)", "exp(-l**2)*atan(3*l)", "2.5*tanh(5*l)"])
def test_blocks_of_the_event_loop_do_not_change_a_bit(text, monkeypatch):
    # the arc and slide steps run BLOCK rows at a time; each row's step is its own, so the
    # outputs (and the recorded segments) are bit-identical with one block; exp(-l**2)*atan(3*l)
    # has slides that pass the manifold table's edge (a larger table, shared by the batch)
    fn = ApproachFunction.parse(text)
    s = _states(3000, 6, reach=12.0)
    whole = exact.following_exact(s, fn, max_time=60.0, record=True)
    monkeypatch.setattr(exact, "BLOCK", 256)
    assert len(exact._blocks(np.arange(3000))) == 12
    parts = exact.following_exact(s, fn, max_time=60.0, record=True)
    for key in ("converged", "time", "switches", "final", "zeno"):
        np.testing.assert_array_equal(getattr(whole, key).view(np.uint8),
                                      getattr(parts, key).view(np.uint8))
    assert whole.segments == parts.segments


@pytest.mark.parametrize("text", WIDER)
def test_first_exit_reuses_the_scan_values_bit_for_bit(text, monkeypatch):
    # the Lipschitz scan hands over a at k - 1 where it visited it; the small-batch path
    # (block scan) recomputes it: the crossing times agree to the last bit
    fn = ApproachFunction.parse(text)
    l0, th0, u, a0, *_ = _arc_inputs(fn, 9000, 7)
    assert len(l0) >= arc_event.LIPSCHITZ_ROWS
    fast = arc_event.first_exit(fn, l0, th0, u, a0)
    monkeypatch.setattr(arc_event, "LIPSCHITZ_ROWS", 1 << 30)
    slow = arc_event.first_exit(fn, l0, th0, u, a0)
    for a, b in zip(fast, slow, strict=True):
        np.testing.assert_array_equal(a.view(np.uint8), b.view(np.uint8))


def test_wrap_angle_equals_the_modulo_formula_bit_for_bit():
    from friwalk_verify.conventions import wrap_angle

    rng = np.random.default_rng(8)
    x = np.concatenate([rng.uniform(-4, 4, 5000), rng.uniform(-1e3, 1e3, 500),
                        [math.pi, -math.pi, 0.0, -0.0, 2 * math.pi, -2 * math.pi,
                         np.nextafter(-math.pi, 0), np.nextafter(math.pi, 0), 1e300]])
    ref = np.mod(x + math.pi, 2.0 * math.pi) - math.pi
    np.testing.assert_array_equal(wrap_angle(x).view(np.uint8), ref.view(np.uint8))
    grid = x[:5500].reshape(-1, 11).T  # a 2-d, non-contiguous input
    np.testing.assert_array_equal(wrap_angle(grid), ref[:5500].reshape(-1, 11).T)
    assert float(wrap_angle(3 * math.pi / 2)) == -math.pi / 2


def test_straight_path_equivalent_control_equals_the_general_formula_bit_for_bit():
    from friwalk_verify.model.kinematics import turn_demand_on_manifold

    rng = np.random.default_rng(9)
    # signed zeros: s sin(d) = -0.0 where cos d > 0 sums to +0.0 (the last), else stays -0.0
    d = np.concatenate([rng.uniform(-4, 4, 5000), [0.0, -0.0, math.pi, -math.pi, 3.0, 3.0,
                                                   -0.0]])
    s = np.concatenate([rng.normal(size=5000), [1.0, -1.0, -0.0, 0.0, -0.0, 0.0, 1.0]])
    general = s * np.sin(d) + 0.0 * np.cos(d) / (1.0 - 0.0 * 0.0)
    fast = turn_demand_on_manifold(d, s)
    np.testing.assert_array_equal(fast.view(np.uint8), general.view(np.uint8))
    assert np.signbit(fast[-7:]).tolist() == [False, False, True, True, True, False, False]
    assert np.signbit(s[-1] * np.sin(d[-1]))  # the naive product alone would keep -0.0
