"""The public API (contract in docs/architecture.md), JSON keys, input errors and the CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import friwalk_verify
import friwalk_verify.conventions
from friwalk_verify.cli import main
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.simulation import BatchResult, Trajectory, simulate, simulate_batch


def test_lazy_exports():
    assert friwalk_verify.simulate is simulate
    assert friwalk_verify.simulate_batch is simulate_batch
    code = ("import sys, friwalk_verify; "
            "print(any(m in sys.modules for m in ('scipy', 'sympy', 'matplotlib')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_trajectory_contract():
    tr = simulate(approach_angle=1.0, l=3.0, theta=0.2)
    assert isinstance(tr, Trajectory)
    assert tr.ts.shape == (len(tr.ys),) and tr.ys.shape[1] == 2
    d = tr.to_dict()
    for key in ("converged", "time", "length", "switches", "segments", "final"):
        assert key in d
    assert set(d["final"]) == {"l", "theta"} and d["time"] == d["length"]
    # the length itself by a second route: the scalar closed form of the paper's partition
    from friwalk_verify.optimal.approach_length import hybrid_approach_path

    assert d["length"] == pytest.approx(hybrid_approach_path(3.0, 0.2, 1.0).length, abs=1e-12)
    s = simulate(delta="pi/2*tanh(l)", l=3.0, theta=0.2, mode="sampled").to_dict()
    assert set(s["band"]) == {"l", "theta"} and isinstance(s["switch_rate"], float)


def test_batch_contract_and_determinism():
    a = simulate_batch(delta="pi/2*tanh(l)", sample=100, seed=3)
    b = simulate_batch(delta="pi/2*tanh(l)", sample=100, seed=3)
    assert isinstance(a, BatchResult) and a.n == 100
    np.testing.assert_array_equal(a.initial_states, b.initial_states)
    np.testing.assert_array_equal(a.time, b.time)
    d = a.to_dict()
    for key in ("n", "converged", "converged_fraction", "time", "length", "counterexamples"):
        assert key in d
    assert set(d["time"]) == {"mean", "max"} and json.dumps(d)


@pytest.mark.parametrize("kwargs, name", [
    (dict(l=0.0, theta=0.0), "approach_angle/delta"),
    (dict(approach_angle=1.0, delta="l", l=0.0, theta=0.0), "approach_angle/delta"),
    (dict(approach_angle=3.5, l=0.0, theta=0.0), "approach_angle"),
    (dict(approach_angle=1.0, l=float("nan"), theta=0.0), "l"),
    (dict(approach_angle=1.0, l=0.0, theta=0.0, mode="fast"), "mode"),
    (dict(approach_angle=1.0, l=0.0, theta=0.0, sample_rate=0.0), "sample_rate"),
    (dict(delta="import os", l=0.0, theta=0.0), "expression"),
])
def test_bad_input_names_the_argument(kwargs, name):
    with pytest.raises(InvalidArgument) as err:
        simulate(**kwargs)
    assert err.value.name == name


def test_batch_input_errors():
    with pytest.raises(InvalidArgument, match="initial_states"):
        simulate_batch(approach_angle=1.0, initial_states=np.zeros((3, 3)))
    with pytest.raises(InvalidArgument, match="domain_l"):
        simulate_batch(approach_angle=1.0, sample=4, domain_l=(1, -1))


def test_handover_combines_both_controllers():
    # from (8, 0) with delta0 = pi/3: Turn Right pi/3 to l = 8 - 1 + cos(pi/3) = 7.5 (sigma_R
    # invariant), then Go Straight until l = 2 after (7.5 - 2)/sin(pi/3): hand over at (2, -pi/3).
    t_h = math.pi / 3 + 5.5 / math.sin(math.pi / 3)
    follow = simulate(delta="pi/2*tanh(l)", l=2.0, theta=-math.pi / 3)
    tr = simulate(approach_angle=math.pi / 3, delta="pi/2*tanh(l)", handover=2.0, l=8.0,
                  theta=0.0)
    assert tr.converged and tr.time == pytest.approx(t_h + follow.time, abs=1e-9)
    assert tr.segments[:2] == (friwalk_verify.conventions.Action.TURN_RIGHT,
                               friwalk_verify.conventions.Action.GO_STRAIGHT)
    with pytest.raises(InvalidArgument):
        simulate(approach_angle=1.0, handover=2.0, l=1.0, theta=0.0)


def test_cli_single_and_batch_json(capsys):
    assert main(["simulate", "--approach-angle", str(math.pi / 2), "--l", "5", "--theta", "0",
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["segments"] == ["TURN_RIGHT", "GO_STRAIGHT", "TURN_LEFT"]
    assert d["length"] == pytest.approx(3 + math.pi)
    assert main(["simulate", "--delta", "pi/2*tanh(l)", "--l", "2", "--theta", "1",
                 "--mode", "sampled", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {"band", "switch_rate", "final", "segments"} <= set(d)
    assert main(["simulate", "--delta", "pi/2*tanh(l)", "--sample", "50", "--seed", "2",
                 "--domain-l", "-5", "5", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["n"] == 50 and d["converged_fraction"] == 1.0 and d["counterexamples"] == []
    assert set(d["length"]) == {"mean", "max"}


def test_cli_counterexamples_and_errors(capsys):
    assert main(["simulate", "--delta=-pi/2*tanh(l)", "--sample", "8", "--json",
                 "--max-time", "30"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["counterexamples"] and d["counterexample_trajectories"]
    assert main(["simulate", "--approach-angle", "4", "--l", "1", "--theta", "0"]) == 2
    assert "approach_angle" in capsys.readouterr().err


def test_cli_plot_is_deterministic(tmp_path, capsys):
    args = ["simulate", "--approach-angle", "1.0", "--l", "4", "--theta", "2", "--plot"]
    assert main([*args, str(tmp_path / "a")]) == 0
    assert main([*args, str(tmp_path / "b")]) == 0
    capsys.readouterr()
    for name in ("simulate-plane.png", "simulate-phase.png", "simulate-errors.png"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_max_time_cuts_the_approach_automaton_and_the_handover():
    # exact approach from (100, 0) at pi/3: Turn Right pi/3 to l = 99.5, then straight along
    # theta = -pi/3.  With max_time = 10 it is cut on the straight (by hand, not converged).
    d = math.pi / 3
    cut = simulate(approach_angle=d, l=100.0, theta=0.0, max_time=10.0)
    assert not cut.converged and cut.time == math.inf
    l_hand = 100.0 + math.cos(d) - 1.0 - (10.0 - d) * math.sin(d)
    assert cut.final == pytest.approx((l_hand, -d), abs=1e-9)
    assert cut.ts[-1] == pytest.approx(10.0, abs=1e-9)
    full = simulate(approach_angle=d, l=100.0, theta=0.0)
    assert full.converged and full.time > 10.0
    # the default limit never cuts a manoeuvre, even a long shallow one (length > 200)
    from friwalk_verify.optimal.approach_length import hybrid_approach_path

    shallow = simulate(approach_angle=0.05, l=10.0, theta=0.0)
    assert shallow.converged and shallow.time > 200.0
    assert shallow.length == pytest.approx(hybrid_approach_path(10.0, 0.0, 0.05).length,
                                           abs=1e-9)
    # the limit is one budget for the whole run: a handover run converges iff its total time
    # (approach + law, from the unlimited run) fits
    kw = dict(approach_angle=d, delta="pi/2*tanh(l)", handover=2.0, l=100.0, theta=0.0)
    total = simulate(**kw).time
    assert simulate(**kw, max_time=total + 1e-6).converged
    assert not simulate(**kw, max_time=total - 0.5).converged
    late = simulate(**kw, max_time=10.0)
    assert not late.converged and late.final == pytest.approx((l_hand, -d), abs=1e-9)
    b = simulate_batch(approach_angle=d, initial_states=np.array([[100.0, 0.0], [3.0, 0.2]]),
                       max_time=10.0)
    np.testing.assert_array_equal(b.converged, [False, True])
    np.testing.assert_allclose(b.counterexamples, [[100.0, 0.0]])
