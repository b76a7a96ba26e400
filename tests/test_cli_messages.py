"""Messages and help a user can act on (issue 13, section 2): each test could fail."""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

from friwalk_verify import cli
from friwalk_verify.check.domain import check_curvature_on_domain, check_real_on_domain
from friwalk_verify.check.report import counterexample_text, render_markdown, separated
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction

ROOT = Path(__file__).resolve().parent.parent


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    """The real console entry point in a subprocess: stderr is what a user sees."""
    return subprocess.run([sys.executable, "-m", "friwalk_verify", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=600)


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = cli.build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


# --------------------------------------------------------------------------- check warnings

def test_the_non_convergence_warning_counts_every_failed_start_not_the_listed_ones(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from friwalk_verify.check import verify as verify_module
    from friwalk_verify.check.evidence import simulation_evidence
    from friwalk_verify.check.text_report import render_text
    from friwalk_verify.hybrid import simulation

    class Batch:
        n = 200
        converged_fraction = 0.0
        counterexamples = np.column_stack([np.linspace(-5, 5, 200), np.zeros(200)])

    monkeypatch.setattr(simulation, "simulate_batch", lambda **kw: Batch())
    sim = simulation_evidence(ApproachFunction.parse("pi/2*tanh(l)"), (-10, 10),
                              WalkerParameters(), 0, 200)
    assert sim.counterexamples is not None
    assert len(sim.counterexamples) == 20 and sim.not_converged == 200
    report = verify_module.verify("pi/2*tanh(l)", simulation=False, gain=False)
    data = {**report.to_dict(), "simulation": sim.to_dict()}
    text = render_text(data)
    assert "warning: 200 of 200 simulated starts did not converge" in text


# --------------------------------------------------------------------------- a δ not real

def test_sqrt_on_negative_l_says_where_delta_is_not_real() -> None:
    proc = run_cli("check", "sqrt(l)", "--no-simulation")
    assert proc.returncode == 2 and proc.stdout == ""
    (line,) = proc.stderr.splitlines()
    assert "not real for l in [-10, 0)" in line and "ImaginaryUnit" not in line
    assert "inf" not in line and "restrict --domain" in line
    # second route: mpmath says sqrt is non-real just left of 0 and real just right of it
    assert mpmath.sqrt(mpmath.mpf("-1e-6")).imag != 0 and mpmath.sqrt(mpmath.mpf("1e-6")).imag == 0


def test_a_min_of_a_non_real_value_is_not_real_and_says_so_in_one_line() -> None:
    """``Min(l, asin(l))``: sympy refuses to build ``Min`` of a complex ``asin(x)`` for |x| > 1
    ("not comparable"), which ended ``check`` with exit 70 (an internal error) before."""
    with pytest.raises(InvalidArgument) as err:
        check_real_on_domain(ApproachFunction.parse("Min(l, asin(l))"), (-3.0, 3.0))
    msg = str(err.value)
    assert "[-3, -1), (1, 3]" in msg and "Min/Max of a non-real value" in msg and "\n" not in msg
    for x in ("-3", "-1.001", "1.001", "3"):  # second route: mpmath's asin is complex there
        assert mpmath.asin(mpmath.mpf(x)).imag != 0
    check_real_on_domain(ApproachFunction.parse("Min(l, asin(l))"), (-1.0, 1.0))  # real there


def test_the_non_real_set_is_bisected_and_checked_by_mpmath() -> None:
    with pytest.raises(InvalidArgument) as err:
        check_real_on_domain(ApproachFunction.parse("sqrt(1 - l**2)"), (-3.0, 3.0))
    msg = str(err.value)
    assert "[-3, -1), (1, 3]" in msg
    for x in ("-3", "-1.001", "1.001", "3"):  # inside the reported set: not real
        assert mpmath.sqrt(1 - mpmath.mpf(x) ** 2).imag != 0
    for x in ("-0.999", "0", "0.999"):  # outside: real
        assert mpmath.sqrt(1 - mpmath.mpf(x) ** 2).imag == 0


def test_a_removable_nan_is_not_called_non_real() -> None:
    check_real_on_domain(ApproachFunction.parse("sin(l)/l"), (-1.0, 1.0))  # 0/0 at l = 0
    check_real_on_domain(ApproachFunction.parse("pi/2*tanh(l)"), (-10.0, 10.0))


def test_the_domain_check_is_real_on_a_restricted_domain() -> None:
    check_real_on_domain(ApproachFunction.parse("sqrt(l)"), (0.0, 10.0))


@pytest.mark.slow
@pytest.mark.parametrize("expr", ["1/l", "log(Abs(l))"])
def test_no_numpy_runtime_warning_reaches_stderr(expr: str) -> None:
    proc = run_cli("check", expr, "--sample", "10", "--json")
    assert "RuntimeWarning" not in proc.stderr and proc.stderr == ""
    data = json.loads(proc.stdout, parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))
    assert "inf" not in json.dumps(data).replace("infeasible", "")  # no "inf" strings


def test_verify_itself_raises_no_runtime_warning() -> None:
    from friwalk_verify.check.verify import verify

    # pytest runs with warnings as errors: a RuntimeWarning here fails the test
    report = verify("1/l", simulation=False, gain=False, domain=(-2.0, 2.0))
    assert report.verdict in ("refuted", "inconclusive")


def test_json_has_null_not_the_string_inf() -> None:
    from friwalk_verify.outcomes import Outcome, Status, json_ready

    assert json_ready([math.inf, -math.inf, math.nan, 1.5]) == [None, None, None, 1.5]
    o = Outcome(status=Status.REFUTED, method="m", margin=-math.inf, counterexample={"l": 0.0})
    assert json.loads(json.dumps(o.to_dict()))["margin"] is None


# --------------------------------------------------------------------------- curvature

def test_the_curvature_error_speaks_in_the_users_units_and_suggests_the_largest() -> None:
    proc = run_cli("check", "pi/2*tanh(l)", "--curvature", "0.5", "--no-simulation")
    assert proc.returncode == 2
    (line,) = proc.stderr.splitlines()
    assert "curvature=0.5:" in line and "0.15" not in line
    assert "K <= 0.333 1/m" in line and "[-6.66, 6.66]" in line


def test_the_suggested_curvature_and_domain_are_accepted() -> None:
    p = WalkerParameters()
    with pytest.raises(InvalidArgument):
        check_curvature_on_domain(0.334, (-10.0, 10.0), p)  # 0.334 * 0.3 * 10 = 1.002 >= 1
    assert check_curvature_on_domain(0.333, (-10.0, 10.0), p) == pytest.approx(0.333 * 0.3)
    assert check_curvature_on_domain(0.5, (-6.66, 6.66), p) == pytest.approx(0.15)
    with pytest.raises(InvalidArgument):
        check_curvature_on_domain(0.5, (-6.67, 6.67), p)  # 0.15 * 6.67 = 1.0005


def test_synthesize_curvature_error_is_in_user_units() -> None:
    from friwalk_verify.optimal.synthesis import synthesize_delta

    with pytest.raises(InvalidArgument, match=r"curvature=3: .*K <= 1\.66 1/m"):
        synthesize_delta(domain=(-2.0, 2.0), margin=0.1, curvature=3, verify=False)


# --------------------------------------------------------------------------- check output

def test_the_markdown_verdict_line_does_not_contradict_itself() -> None:
    from friwalk_verify.check.verify import verify

    data = verify("-pi/2*tanh(l)", simulation=False, gain=False).to_dict()
    md = render_markdown(data)
    (line,) = [ln for ln in md.splitlines() if ln.startswith("**Verdict")]
    assert line.startswith("**Verdict: refuted** (certified counterexample to closed-loop "
                           "convergence: leaves region)")
    assert "= verified" not in md and "proved" not in line
    ok = render_markdown(verify("pi/2*tanh(l)", simulation=False, gain=False).to_dict())
    assert "**Verdict: verified** (closed-loop convergence proved on the domain)" in ok


def test_the_gain_bracket_prints_two_different_numbers() -> None:
    lo, hi = 1.1968222128131856, 1.196822452177652
    a, b = separated(lo, hi)
    assert a != b and float(a) <= hi and float(b) >= lo
    assert abs(float(a) - lo) < 1e-7 and abs(float(b) - hi) < 1e-7
    a, b = separated(1.0, 1.0 + 2e-16)  # one ulp apart: 17 digits tell them apart
    assert a != b and float(a) == 1.0 and float(b) == 1.0 + 2e-16


def test_terminal_counterexamples_are_points_and_values_not_proof_terms() -> None:
    from friwalk_verify.check.text_report import render_text
    from friwalk_verify.check.verify import verify

    data = verify("-pi/2*tanh(l)", simulation=False).to_dict()
    text = render_text(data)
    assert "g^(" not in text and "xi" not in text
    (sign,) = [ln for ln in text.splitlines() if "hypotheses.sign" in ln]
    assert "fails at l = -0.5, delta = 0.725892" in sign
    # second route: delta(-0.5) for -pi/2 tanh(l), and l*delta < 0 there
    assert -math.pi / 2 * math.tanh(-0.5) == pytest.approx(0.725892, abs=1e-6)
    (gain,) = [ln for ln in text.splitlines() if ln.startswith("largest feasible gain")]
    k_ok, k_bad = gain.split(": ")[1].split(" (k = ")
    assert k_ok != k_bad.split(" ")[0]
    assert counterexample_text({"value": 0.5, "point": -1.0}) == "l = -1, value = 0.5"


# --------------------------------------------------------------------------- synthesize

def test_an_lp_failure_is_not_reported_as_verification_not_requested() -> None:
    from friwalk_verify.optimal.synthesis import synthesize_delta

    result = synthesize_delta(domain=(-1.0, 1.0), margin=0.1, curvature=3.0)
    assert result.status == "infeasible_at_origin" and result.text is None
    detail = result.verification.detail
    assert "not requested" not in detail and "no delta to verify" in detail
    # the suggestion is a curvature that does reach the LP
    assert "below 2.99 1/m" in detail
    assert synthesize_delta(domain=(-1.0, 1.0), margin=0.1, curvature=2.99,
                            verify=False).status != "infeasible_at_origin"


# --------------------------------------------------------------------------- simulate

def test_max_time_must_be_positive() -> None:
    proc = run_cli("simulate", "--delta", "pi/2*tanh(l)", "--l", "1", "--theta", "0",
                   "--max-time", "-1")
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1
    assert "max_time=-1.0: expected a positive time limit" in proc.stderr


def test_a_batch_summary_without_converged_runs_has_no_mean(capsys: pytest.CaptureFixture[str]
                                                            ) -> None:
    status = cli.main(["simulate", "--delta", "pi/2*tanh(l)", "--sample", "6",
                       "--domain-l", "3", "5", "--max-time", "0.5"])
    out = capsys.readouterr().out
    assert status == 1
    assert "time = length: no run converged" in out and "time mean" not in out
    assert "did not converge from 6 initial state(s) (l, theta): (4, 0)" in out


def test_a_sampled_batch_summary_has_band_and_rate_in_both_units(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["simulate", "--delta", "pi/2*tanh(l)", "--sample", "4", "--mode",
                     "sampled", "--domain-l", "-2", "2"]) == 0
    text = capsys.readouterr().out
    (band,) = [ln for ln in text.splitlines() if ln.startswith("band:")]
    per_tau, per_s = band.split("mean ")[1].split(" per unit tau (")
    mean_tau = float(per_tau.split(",")[0])
    mean_s = float(per_s.split(",")[0])
    assert mean_s == pytest.approx(mean_tau * 0.5 / 0.3, rel=1e-3)  # v/R = 0.5/0.3 per s
    assert cli.main(["simulate", "--delta", "pi/2*tanh(l)", "--sample", "4", "--mode",
                     "sampled", "--domain-l", "-2", "2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["switch_rate_per_second"]["max"] == pytest.approx(
        data["switch_rate"]["max"] * 0.5 / 0.3)


# --------------------------------------------------------------------------- --help

def test_every_option_of_every_command_states_its_default() -> None:
    missing = []
    for name, parser in _subparsers().items():
        for action in parser._actions:
            if not action.option_strings or isinstance(action, argparse._HelpAction):
                continue
            text = action.help or ""
            if not any(w in text for w in ("default", "required", "no default")):
                missing.append(f"{name} {action.option_strings[0]}: {text!r}")
    assert missing == []


def test_check_help_lists_the_grammar_exit_codes_and_the_sampling_set() -> None:
    from friwalk_verify.model.expression import FUNCTIONS

    text = _subparsers()["check"].format_help()
    for fn in FUNCTIONS:
        assert fn in text
    assert "** (not ^)" in text and "+ - * / **" in text
    assert "exit status: 0 verified, 1 refuted" in text and "3 inconclusive" in text
    assert "[max(LO, -5), min(HI, 5)]" in text and "default_rng(--seed)" in text


def test_the_documented_sampling_set_is_the_one_used(monkeypatch: pytest.MonkeyPatch) -> None:
    from friwalk_verify.check.evidence import simulation_evidence
    from friwalk_verify.hybrid import simulation

    seen = {}

    def fake(**kw):
        seen["states"] = kw["initial_states"]
        raise RuntimeError("stop")

    monkeypatch.setattr(simulation, "simulate_batch", fake)
    simulation_evidence(ApproachFunction.parse("l"), (-10.0, 3.0), WalkerParameters(), 7, 50)
    rng = np.random.default_rng(7)  # the documented draw, written out independently
    expect = rng.uniform([-5.0, -math.pi], [3.0, math.pi], size=(50, 2))
    np.testing.assert_array_equal(seen["states"], expect)


def test_ci_help_lists_every_project_file_key() -> None:
    from dataclasses import fields

    from friwalk_verify.ci.config import PROPERTIES

    text = _subparsers()["ci"].format_help()
    keys = ["seed", "samples", "[walker]", "[[candidate]]", "name", "delta", "domain",
            "curvature", "expect", "min", "max", "l_range", "theta_range", "sample_rate",
            *(f"require.{p}" for p in PROPERTIES), *(f.name for f in fields(WalkerParameters))]
    assert [k for k in keys if k not in text] == []


def test_figures_help_lists_every_figure_name() -> None:
    from friwalk_verify.figures import EXTRA_FIGURES, FIGURES

    text = _subparsers()["figures"].format_help()
    assert [n for n in (*FIGURES, *EXTRA_FIGURES) if n not in " ".join(text.split())] == []


def test_one_notation_for_the_normalised_distance_in_help() -> None:
    for name, parser in _subparsers().items():
        text = " ".join(parser.format_help().split())
        assert "l = l/R" not in text and "distance l/R" not in text, name
        if "l/R" in text:
            assert "l~ = l/R" in text, name


def test_caret_gets_a_hint_to_write_double_star() -> None:
    from friwalk_verify.model.expression import parse_expression

    with pytest.raises(InvalidArgument, match=r"powers are written \*\* \(e\.g\. l\*\*2\), not \^"):
        parse_expression("l^2")
