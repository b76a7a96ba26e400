"""Wave 25 review: hostile inputs that crashed (exit 70), traced nonsense or leaked a warning.

Each test names the input of the review that failed before its fix; every one is now a single
:class:`~friwalk_verify.errors.InvalidArgument` (exit 2 from the command line, one line on
stderr) or, for a closed stdout, a quiet exit 141.  All are cheap: the refusals happen at the
boundary, before any work.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from friwalk_verify import cli, outcomes, simulate, simulate_batch
from friwalk_verify.errors import MAX_APPROACH_LEG, InvalidArgument, check_initial_states
from friwalk_verify.toml_config import ConfigError, parse_toml

PAPER = "pi/2*tanh(l)"
ROOT = Path(__file__).resolve().parents[1]
DEEP_TOML = 'delta = "pi/2*tanh(k*l)"\n[parameters]\nk = [1.0]\nx = ' + "[" * 3000 + "]" * 3000


def _one_line_exit_2(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    try:
        status = cli.main(argv)
    except SystemExit as exc:  # argparse's own errors
        status = int(exc.code or 0)
    err = capsys.readouterr().err
    assert status == outcomes.EXIT_INPUT_ERROR, err
    assert len(err.strip().splitlines()) == 1, err
    return err


# -- simulate: the engine options were not validated ------------------------------------------

@pytest.mark.parametrize(("options", "name"), [
    ({"max_events": None}, "max_events"),  # TypeError in the exact engine
    ({"max_events": 0}, "max_events"),  # silently "not converged"
    ({"max_events": -1}, "max_events"),
    ({"max_events": 1.5}, "max_events"),
    ({"max_events": True}, "max_events"),
    ({"max_events": 10**9}, "max_events"),
    ({"window": math.nan, "mode": "sampled"}, "window"),  # ValueError (NaN to integer)
    ({"window": "x", "mode": "sampled"}, "window"),  # TypeError
    ({"window": 0.0, "mode": "sampled"}, "window"),  # silently one step
    ({"window": -1.0, "mode": "sampled"}, "window"),
    ({"band_limit": "x", "mode": "sampled"}, "band_limit"),  # ValueError from float()
    ({"band_limit": 0.0, "mode": "sampled"}, "band_limit"),  # silently never converged
    ({"band_limit": math.nan, "mode": "sampled"}, "band_limit"),
    ({"points_per_segment": -5}, "points_per_segment"),  # numpy's ValueError
    ({"points_per_segment": 0}, "points_per_segment"),  # a trace without its start point
    ({"points_per_segment": 1}, "points_per_segment"),
    ({"points_per_segment": 1.5}, "points_per_segment"),  # TypeError
    ({"points_per_segment": None}, "points_per_segment"),
    ({"points_per_segment": 10**9}, "points_per_segment"),  # MemoryError (7.45 GiB)
    ({"points_per_segment": 10_000, "max_events": 10_000}, "points_per_segment"),  # 1e8 points
])
def test_simulate_engine_options_are_validated(options: dict, name: str) -> None:
    with pytest.raises(InvalidArgument, match=f"^{name}="):
        simulate(delta=PAPER, l=1.0, theta=0.0, **options)


@pytest.mark.parametrize(("options", "name"), [
    ({"max_events": 0}, "max_events"),  # converged_fraction 0.25, silently
    ({"max_events": -3}, "max_events"),
    ({"window": 0.0, "mode": "sampled"}, "window"),
    ({"band_limit": -1.0, "mode": "sampled"}, "band_limit"),
])
def test_simulate_batch_engine_options_are_validated(options: dict, name: str) -> None:
    with pytest.raises(InvalidArgument, match=f"^{name}="):
        simulate_batch(delta=PAPER, sample=4, **options)


def test_a_sampled_run_needs_one_controller_step() -> None:
    """``--rate 1e-300``: h = 1.7e300 > max_time, and the run was 'converged' at tau = 0."""
    with pytest.raises(InvalidArgument, match="^h=.*at most max_time = 42"):
        simulate(delta=PAPER, l=1.0, theta=0.0, mode="sampled", sample_rate=1e-300)


def test_ci_does_not_pass_a_switching_rate_measured_without_a_controller_step(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``sample_rate = 1e-300`` measured a switching rate of 0 from no step at all: PASS."""
    project = tmp_path / "friwalk.toml"
    project.write_text('[[candidate]]\nname = "a"\ndelta = "pi/2*tanh(l)"\nrequire.switching_rate '
                       '= { max = 1, sample_rate = 1e-300, samples = 2 }\n')
    assert cli.main(["ci", "--config", str(project)]) == outcomes.EXIT_REFUTED
    out = capsys.readouterr().out
    assert "ERROR" in out and "PASS" not in out and "controller step" in out


@pytest.mark.parametrize(("options", "name"), [
    ({"max_time": 1e9}, "max_time"),  # MemoryError: a 1.09 TiB trace
    ({"sample_rate": 1e-300}, "max_time"),  # no controller step, 'converged'
])
def test_a_curved_run_has_a_bounded_number_of_steps(options: dict, name: str) -> None:
    from friwalk_verify.hybrid.simulation import simulate_path

    with pytest.raises(InvalidArgument, match=f"^{name}=.*controller steps"):
        simulate_path(delta=PAPER, **options)


def test_the_accepted_engine_options_still_run() -> None:
    """The limits do not refuse what the package itself uses (the figures' 400 points)."""
    run = simulate(delta=PAPER, l=3.0, theta=0.5, points_per_segment=400, max_events=200)
    assert run.converged and len(run.ts) >= 400
    assert tuple(run.ys[0]) == (3.0, 0.5)  # the trace starts at the start
    two = simulate(delta=PAPER, l=3.0, theta=0.5, points_per_segment=2)
    assert tuple(two.ys[0]) == (3.0, 0.5) and two.converged


@pytest.mark.parametrize("states", [
    "ab",  # ValueError from numpy, not InvalidArgument
    [["a", "b"]],
    np.zeros((2, 2)) + 1j,  # the imaginary part was dropped with a ComplexWarning
    [[True, False]],  # bools taken as 1.0 and 0.0
    [[1.0, None]],
    [[1.0, 2.0], [3.0]],  # ragged
])
def test_initial_states_must_be_real_numbers(states: object) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidArgument, match="^initial_states="):
            check_initial_states(states)
        with pytest.raises(InvalidArgument, match="^initial_states="):
            simulate_batch(delta=PAPER, initial_states=states)


def test_integer_initial_states_are_floats() -> None:
    out = check_initial_states([[1, 2]])
    assert out.dtype == float and out.tolist() == [[1.0, 2.0]]


# -- the approach automaton traced a wrong run as converged ------------------------------------

@pytest.mark.parametrize(("angle", "l", "theta"), [
    (1e-14, 3.0, 0.0),  # was: converged, final (3, 0): the first turn (1e-14 rad) was dropped
    (1e-300, -3.0, 0.5),  # was: converged, final l = -2.88, length 2.9e300
    (math.pi - 1e-15, 3.0, 0.0),
])
def test_an_approach_angle_beyond_double_precision_is_refused(
    angle: float, l: float, theta: float
) -> None:
    with pytest.raises(InvalidArgument, match=r"^approach_angle=.*sin\(approach_angle\) >="):
        simulate(approach_angle=angle, l=l, theta=theta)
    with pytest.raises(InvalidArgument, match="^approach_angle="):
        simulate_batch(approach_angle=angle, initial_states=[[l, theta]])


@pytest.mark.parametrize("angle", [1e-3, 1e-6])
def test_a_small_accepted_approach_angle_ends_at_the_origin(angle: float) -> None:
    """Second route: the straight leg of a start on sigma = 0 ... from (l, 0) the walker turns
    to -angle and walks straight, so the run is longer than l/sin(angle)."""
    run = simulate(approach_angle=angle, l=3.0, theta=0.0)
    assert run.converged
    assert abs(run.final[0]) < 1e-9 and abs(run.final[1]) < 1e-9
    assert run.length > 3.0 / math.sin(angle) - 4.0
    assert (3.0 + 4.0) / math.sin(angle) <= MAX_APPROACH_LEG


def test_compare_refuses_an_angle_whose_lengths_overflow_the_table() -> None:
    """``compare --delta-values 1e-300 --hybrid closed-form`` printed 300-digit ratios."""
    from friwalk_verify.optimal.approach_length import hybrid_approach_path
    from friwalk_verify.optimal.compare import compare_approach

    with pytest.raises(InvalidArgument, match="^delta=1e-300"):
        compare_approach(np.array([[3.0, 0.5]]), [1e-300], hybrid="closed-form")
    with pytest.raises(InvalidArgument, match="^delta=1e-300"):
        hybrid_approach_path(3.0, 0.5, 1e-300)


# -- TOML files: a binary sweep file, deep nesting, an unwritable --out ------------------------

def test_deeply_nested_toml_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="^f.toml: text=.*nested"):
        parse_toml(DEEP_TOML, source="f.toml")
    assert parse_toml("a = " + "[" * 100 + "]" * 100, source="f.toml")[0]["a"]


@pytest.mark.parametrize("command", ["sweep", "ci"])
def test_deep_or_binary_toml_files_are_input_errors(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    deep = tmp_path / "deep.toml"
    deep.write_text(DEEP_TOML)  # RecursionError, exit 70, in both commands
    err = _one_line_exit_2([command, "--config", str(deep)], capsys)
    assert "nested" in err
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\x00\x01\xff\xfe")  # UnicodeDecodeError, exit 70, in sweep
    err = _one_line_exit_2([command, "--config", str(binary)], capsys)
    assert "expected UTF-8 text" in err


def test_sweep_checks_its_out_directory_before_the_work(
    capsys: pytest.CaptureFixture[str]
) -> None:
    """``sweep --out /proc/x`` was a FileNotFoundError (exit 70) after the cluster started."""
    from friwalk_verify import sweep

    config = str(ROOT / "examples" / "sweep.toml")
    err = _one_line_exit_2(["sweep", "--config", config, "--out", "/proc/x", "--workers", "1"],
                           capsys)
    assert "--out='/proc/x'" in err
    with pytest.raises(InvalidArgument, match="^out='/proc/x'"):
        sweep(config, out="/proc/x", workers=1)
    with pytest.raises(InvalidArgument, match="^progress=1"):  # TypeError after a chunk
        sweep(config, progress=1, workers=1)  # type: ignore[arg-type]


def test_ci_junit_and_json_are_two_files(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    """``ci --junit X --json X`` wrote both into X, the JSON over the XML, exit 0."""
    same = str(tmp_path / "out")
    err = _one_line_exit_2(["ci", "--config", str(ROOT / "examples" / "friwalk.toml"),
                            "--junit", same, "--json", same], capsys)
    assert "--json=" in err and not (tmp_path / "out").exists()


# -- optimal and synthesize --------------------------------------------------------------------

def test_optimal_pose_excludes_l_theta_and_sample(capsys: pytest.CaptureFixture[str]) -> None:
    """``optimal --l 1 --theta 0 --pose 1 5 0`` silently ignored --l/--theta."""
    err = _one_line_exit_2(["optimal", "--l", "1", "--theta", "0", "--pose", "1", "5", "0"],
                           capsys)
    assert "--pose=" in err
    _one_line_exit_2(["optimal", "--sample", "2", "--pose", "1", "5", "0"], capsys)


@pytest.mark.parametrize("pose", [(1e300, 0.0, 0.0), (1.0, 5.0, 1e300), (0.0, -2e6, 0.0)])
def test_a_curved_start_pose_is_bounded(pose: tuple[float, float, float]) -> None:
    """(1e300, 0, 0) overflowed in the projection (a RuntimeWarning, three stderr lines);
    a heading of 1e300 rad was solved as if it meant something."""
    from friwalk_verify.hybrid.simulation import simulate_path
    from friwalk_verify.model.paths import generic_path
    from friwalk_verify.optimal.ocp_curved import solve_curved_approach_ocp

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidArgument, match=r"^pose=.*\|x\|, \|y\| <= 1e\+06 m"):
            solve_curved_approach_ocp(generic_path(), pose)
        with pytest.raises(InvalidArgument, match=r"^pose=.*\|x\|, \|y\| <= 1e\+06 m"):
            simulate_path(delta=PAPER, pose=pose)


def test_synthesize_bounds_the_domain() -> None:
    """``synthesize --domain -1e300 1e300``: cvxpy's ValueError, exit 70."""
    from friwalk_verify.optimal.synthesis import synthesize_delta

    with pytest.raises(InvalidArgument, match=r"^domain=.*\|lo\|, \|hi\| <= 1000$"):
        synthesize_delta(domain=(-1e300, 1e300), margin=0.1, verify=False)


def test_a_domain_beyond_what_can_be_simulated_is_refused_before_any_work() -> None:
    """``verify(domain=(-1e6, 1e6))`` ran over 600 s and 2.6 GB (the manifold partition grows
    with the domain's width) with no budget checked; the limit is now simulate's |l| <= 1000,
    so every start of a verified domain can also be simulated."""
    from friwalk_verify.check.gain import DOMAIN_LIMIT
    from friwalk_verify.check.verify import verify
    from friwalk_verify.hybrid.dispatch import MAX_ABS_L

    assert DOMAIN_LIMIT == MAX_ABS_L
    with pytest.raises(InvalidArgument, match=r"^domain=.*<= 1000$"):
        verify(PAPER, domain=(-1e6, 1e6), simulation=False, gain=False, effort=10)
    with pytest.raises(InvalidArgument, match=r"\|l\| <= 1000"):  # the limit is simulate's too
        simulate_batch(delta=PAPER, initial_states=[[1000.5, 0.0]])


@pytest.mark.parametrize("margins", ["", ",", "delay,", "delay,delay"])
def test_robustness_margins_are_distinct_names(
    margins: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--margins ''`` ran as 'none' and ``delay,delay`` certified the delay margin twice."""
    err = _one_line_exit_2(["robustness", PAPER, "--margins", margins, "--no-curves"], capsys)
    assert "--margins=" in err and "distinct margin names" in err


def test_a_vanishing_brake_friction_is_refused() -> None:
    """``brakes --b-max 1e-300``: b + b_w rounded to b_w, rho/R = 1/0 (ZeroDivisionError)."""
    from friwalk_verify.brakes.study import abstraction_study

    with pytest.raises(InvalidArgument, match=r"^brake_frictions=\(1e-300,\)"):
        abstraction_study(brake_frictions=(1e-300,))


def test_derive_check_needs_an_existing_directory(capsys: pytest.CaptureFixture[str]) -> None:
    """``derive --check --out /dev/null`` was exit 1 ('a difference') after 10 s of work."""
    err = _one_line_exit_2(["derive", "--check", "--out", "/dev/null"], capsys)
    assert "--out='/dev/null'" in err


# -- verify, design and friwalk_verify.testing: truthy strings and missing types ---------------

@pytest.mark.parametrize(("options", "name"), [
    ({"gain": "no"}, "gain"),  # ran the gain search: "no" is truthy
    ({"simulation": "yes"}, "simulation"),
    ({"simulation": None}, "simulation"),
    ({"progress": 1}, "progress"),  # called as progress(done, total) by the box cover
])
def test_verify_flags_are_booleans(options: dict, name: str) -> None:
    from friwalk_verify import verify

    with pytest.raises(InvalidArgument, match=f"^{name}="):
        verify(PAPER, **options)


@pytest.mark.parametrize(("options", "name"), [
    ({"parameters": "x"}, "parameters"),  # ValueError from dict()
    ({"family": "a*tanh(b*l)", "parameters": {"a": "12", "b": ("1", "2")}},
     "parameters['a']"),  # the string '12' was the range 1:2
    ({"family": "a*tanh(b*l)", "parameters": {"a": ("1",), "b": ("1", "2")}},
     "parameters['a']"),  # IndexError
    ({"in_process": "yes"}, "in_process"),
    ({"all_bands": "x", "in_process": True}, "all_bands"),
])
def test_design_options_are_checked(options: dict, name: str) -> None:
    from friwalk_verify import design

    with pytest.raises(InvalidArgument, match=f"^{re.escape(name)}="):
        design(**{"grid": (1, 1), "effort": 1, "reference": None, **options})


@pytest.mark.parametrize("margin", ["0.1", math.nan, -1.0, 2.0, True, None])
def test_assert_turn_demand_margin_checks_the_margin(margin: object) -> None:
    """'0.1' was a TypeError; -1 passed every delta; NaN failed every delta."""
    from friwalk_verify.testing import assert_turn_demand_margin

    with pytest.raises(InvalidArgument, match="^margin="):
        assert_turn_demand_margin(PAPER, margin)  # type: ignore[arg-type]


@pytest.mark.parametrize("fraction", ["1", None, math.nan, 2.0, -1.0, True])
def test_assert_batch_converges_checks_its_arguments(fraction: object) -> None:
    from friwalk_verify.testing import assert_batch_converges, assert_trajectory_converges

    batch = simulate_batch(delta=PAPER, sample=4)
    with pytest.raises(InvalidArgument, match="^min_fraction="):
        assert_batch_converges(batch, min_fraction=fraction)  # type: ignore[arg-type]
    with pytest.raises(InvalidArgument, match="^batch=None"):  # AttributeError before
        assert_batch_converges(None)
    with pytest.raises(InvalidArgument, match="^trajectory=None"):
        assert_trajectory_converges(None)


def test_assert_batch_converges_counts_runs_not_the_fraction() -> None:
    """It said '1 of 4 trajectories converged' when all 4 had (the fraction, 1.0)."""
    from friwalk_verify.testing import assert_batch_converges

    batch = simulate_batch(delta="-pi/2*tanh(l)", sample=4)  # diverges from l != 0
    done = int(np.sum(batch.converged))
    assert done < 4
    with pytest.raises(AssertionError, match=f"^{done} of 4 trajectories converged"):
        assert_batch_converges(batch)


# -- warnings and closed pipes -----------------------------------------------------------------

def test_a_vanishing_delta_raises_no_overflow_warning() -> None:
    """``simulate --delta '1e-300*l'`` printed two RuntimeWarning lines on stderr."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not simulate(delta="1e-300*l", l=1.0, theta=0.0).converged


def test_a_closed_stdout_is_exit_141_and_silent() -> None:
    """``friwalk-verify ... | head -1``: a BrokenPipeError was an 'internal error', exit 70."""
    read, write = os.pipe()
    os.close(read)  # no reader: the first write fails
    env = {k: v for k, v in os.environ.items() if k != "FRIWALK_VERIFY_TRACEBACK"}
    try:
        proc = subprocess.run([sys.executable, "-m", "friwalk_verify", "schema", "check"],
                              stdout=write, stderr=subprocess.PIPE, text=True, timeout=120,
                              env=env)
    finally:
        os.close(write)
    assert proc.returncode == outcomes.EXIT_BROKEN_PIPE == 141, proc.stderr
    assert proc.stderr == ""


def test_a_start_where_delta_is_not_real_is_refused_not_run_as_nan() -> None:
    """``sqrt(l)`` from ``l = -1``: the law ``-sign(theta + delta(l))`` is undefined there; the
    run traced NaN states for 200 time units and said "stopped at the time limit" (exit 1)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        assert np.isnan(np.sqrt(-1.0))  # second route: numpy's own square root
    with pytest.raises(InvalidArgument, match=r"l=-1\.0: .*delta\(-1\) is not$"):
        simulate(delta="sqrt(l)", l=-1.0, theta=0.0)
    with pytest.raises(InvalidArgument, match=r"delta\(-1\) is not, at 2 of 3 starts"):
        simulate_batch(delta="sqrt(l)", initial_states=[[1.0, 0.0], [-1.0, 0.0], [-2.0, 0.5]])
    with pytest.raises(InvalidArgument, match=r"delta\(0\) is not"):  # 1/l: infinite at 0
        simulate(delta="1/l", l=0.0, theta=0.3, mode="sampled")
    run = simulate(delta="sqrt(l)", l=2.0, theta=0.0)  # real at the start and along the run
    assert run.converged and abs(run.final[0]) < 1e-3


def test_a_run_that_reaches_where_delta_is_not_real_says_so(
    capsys: pytest.CaptureFixture[str]
) -> None:
    """From ``(0.5, -3)`` the walker turns into ``l < 0``, where ``sqrt(l)`` is not real: the
    summary said "stopped at the time limit ... a longer --max-time may converge"."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        status = cli.main(["simulate", "--delta", "sqrt(l)", "--l", "0.5", "--theta", "-3"])
    out = capsys.readouterr().out
    assert status == outcomes.EXIT_REFUTED
    assert "the state became NaN" in out and "time limit" not in out
    assert "final: l = None, theta = None" in out


def test_the_boundary_validators_take_numpy_integers_and_refuse_truth_values() -> None:
    """``verify(seed=np.int64(1))`` was refused while ``simulate_batch(sample=np.int64(4))`` was
    accepted; ``check_domain((True, 2))`` read True as 1; ``initial_states(l_range=(-1e300,
    1e300))`` drew states that ``simulate`` refuses."""
    from friwalk_verify.errors import check_domain, check_integer
    from friwalk_verify.testing.strategies import initial_states

    assert check_integer("seed", np.int64(7), 0) == 7 and type(check_integer(
        "seed", np.int64(7), 0)) is int
    for bad in (True, np.float64(1.0), 1.5):
        with pytest.raises(InvalidArgument, match="integer"):
            check_integer("seed", bad, 0)
    for bad_domain in ((True, 2), "ab", (1, 2, 3)):
        with pytest.raises(InvalidArgument, match="a pair of numbers"):
            check_domain("domain", bad_domain)
    with pytest.raises(InvalidArgument, match=r"<= 1000"):
        initial_states(l_range=(-1e300, 1e300))


def test_a_delta_infinite_at_the_origin_leaks_no_warning_from_the_manifold_table(
    capsys: pytest.CaptureFixture[str]
) -> None:
    """``Min(1, -pi/l, -1e-300*l)`` is -inf at l = 0: the manifold table's scan of
    ``sin(delta)`` printed "invalid value encountered in sin" on stderr (found by the property
    test's strategies with a fresh seed)."""
    from friwalk_verify.hybrid.path_following import ManifoldTable
    from friwalk_verify.model.approach_function import ApproachFunction

    fn = ApproachFunction.parse("Min(Min(1, -pi/l), -l*1e-300)")
    with np.errstate(all="ignore"):
        assert np.isneginf(fn.value(np.array([0.0]))[0])  # second route: the value itself
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        ManifoldTable.build(fn, ball=1e-3, extent=3.0)
