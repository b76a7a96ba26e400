"""``verify`` and ``friwalk-verify check``: verdicts, JSON keys, exit codes, report files."""

from __future__ import annotations

import json
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from friwalk_verify.check.verify import verify
from friwalk_verify.cli import main
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import Status

PY = sys.executable
KEYS = {
    "verdict",
    "feasible",
    "turn_demand_bound",
    "turn_demand_max",
    "turn_demand_argmax",
    "infeasible_intervals",
    "domain",
    "hypotheses",
    "printed_theorem",
    "lyapunov",
    "simulation",
    "parameters",
}


def paper_maximum_by_scipy() -> tuple[float, float]:
    """Second route: max of the closed form u_eq = pi/2 (1 - t^2) sin(pi/2 t), t = tanh(l)."""
    def u(x: float) -> float:
        t = np.tanh(x)
        return float(np.pi / 2 * (1 - t**2) * np.sin(np.pi / 2 * t))

    res = minimize_scalar(lambda x: -u(x), bounds=(0.0, 3.0), method="bounded",
                          options={"xatol": 1e-12})
    return float(-res.fun), float(res.x)


@pytest.fixture(scope="module")
def paper_report():
    return verify("pi/2*tanh(l)", simulation=False)


def test_paper_delta_verified_and_feasible(paper_report) -> None:
    data = paper_report.to_dict()
    assert KEYS <= set(data)
    assert data["verdict"] == "verified" and data["feasible"] is True
    assert data["turn_demand_bound"] == pytest.approx(0.8355, abs=1e-4)
    assert abs(data["turn_demand_argmax"]) == pytest.approx(0.5836, abs=1e-3)
    assert data["domain"] == [-10.0, 10.0]
    assert set(data["hypotheses"]) == {"continuous", "bounded", "monotone", "sign"}
    assert set(data["printed_theorem"]) == {"continuous", "bounded", "printed_monotone", "sign"}
    assert data["printed_theorem"]["printed_monotone"]["status"] == "refuted"
    assert {row["status"] for row in data["lyapunov"].values()} == {"proved"}
    assert data["largest_feasible_gain"]["k_feasible"] == pytest.approx(1.1968, abs=1e-4)
    # the figures above (docs/architecture.md) against an independent scipy route
    true_max, argmax = paper_maximum_by_scipy()
    assert data["turn_demand_bound"] >= true_max > data["turn_demand_bound"] - 1e-6
    assert abs(abs(data["turn_demand_argmax"]) - argmax) < 1e-3
    gain = data["largest_feasible_gain"]
    assert gain["k_feasible"] <= 1 / true_max <= gain["k_infeasible"]  # u_k(l) = k u_1(k l)
    json.loads(paper_report.to_json())  # serialisable
    md = paper_report.to_markdown()
    assert "verified" in md and "printed_monotone" in md
    assert "(certified feasible; " in md


def test_an_uncertified_gain_is_not_rendered_as_certified(paper_report) -> None:
    from friwalk_verify.check.report import render_markdown

    data = paper_report.to_dict()
    data["largest_feasible_gain"] = {"status": "inconclusive", "detail": "could not bracket",
                                     "k_feasible": float("nan"), "k_infeasible": float("nan")}
    md = render_markdown(data)
    assert "not certified (inconclusive: could not bracket)" in md
    assert "certified feasible" not in md


def test_negation_refuted_and_gain_125_infeasible_and_not_refuted() -> None:
    neg = verify("-pi/2*tanh(l)", simulation=False, gain=False)
    assert neg.verdict == "refuted"
    assert neg.closed_loop.counterexample["kind"] == "leaves region"
    # infeasible stretches: the lemma does not apply; the box cover decides what it can and
    # never refutes a design whose trajectories converge
    fast = verify("pi/2*tanh(1.25*l)", simulation=False, gain=False, closed_loop_timeout=10)
    assert fast.verdict != "refuted" and fast.feasible is False
    assert fast.closed_loop.status in (Status.PROVED, Status.INCONCLUSIVE)
    ivs = fast.to_dict()["infeasible_intervals"]
    assert len(ivs) == 2 and ivs[0][1] < -0.36 and ivs[1][0] > 0.36
    assert ivs[0][0] < -0.5 < ivs[0][1] and ivs[1][0] < 0.5 < ivs[1][1]
    metres = fast.to_dict()["infeasible_intervals_m"]
    assert metres[1][0] == pytest.approx(ivs[1][0] * 0.3)


def test_synthesised_piecewise_delta_is_verified_and_feasible() -> None:
    # delta = sign(l) acos(max(1 - 0.9|l|, 0.2)): cos(delta) = 1 - 0.9|l| for |l| < 8/9, so by
    # the closed form u_eq = -d cos(delta)/dl = 0.9 sign(l) there and 0 beyond.
    report = verify("sign(l)*acos(Max(1 - 0.9*Abs(l), 0.2))", simulation=False)
    assert report.verdict == "verified" and report.feasible
    assert 0.9 <= report.turn_demand_bound < 0.9 + 1e-9
    assert report.largest_feasible_gain.k_feasible == pytest.approx(1 / 0.9, rel=1e-6)
    wider = verify("sign(l)*acos(Max(1 - 1.2*Abs(l), 0.2))", simulation=False, gain=False)
    ((a, b),) = wider.infeasible_intervals  # |u_eq| = 1.2 on |l| < 2/3, one interval through 0
    assert a == pytest.approx(-2 / 3, abs=1e-6) and b == pytest.approx(2 / 3, abs=1e-6)


def test_input_errors_name_the_argument() -> None:
    with pytest.raises(InvalidArgument, match="domain"):
        verify("l", domain=(1.0, -1.0))
    with pytest.raises(InvalidArgument, match="curvature"):
        verify("l", curvature=-1.0)


def test_simulation_evidence_is_wired_to_simulate_batch(monkeypatch) -> None:
    calls = {}

    class Batch:
        def __init__(self, n: int) -> None:
            self.n = n
            self.converged_fraction = 1.0
            self.counterexamples = np.zeros((0, 2))

    def simulate_batch(*, delta, initial_states, mode, params):
        calls["shape"] = initial_states.shape
        calls["mode"] = mode
        calls["delta"] = delta.text
        return Batch(len(initial_states))

    fake = types.ModuleType("friwalk_verify.hybrid.simulation")
    fake.simulate_batch = simulate_batch
    monkeypatch.setitem(sys.modules, "friwalk_verify.hybrid.simulation", fake)
    report = verify("pi/2*tanh(l)", gain=False, sample=50, seed=3)
    assert calls == {"shape": (50, 2), "mode": "exact", "delta": "pi*tanh(l)/2"}
    assert report.simulation.status is Status.SAMPLED
    assert report.simulation.converged_fraction == 1.0


@pytest.mark.parametrize(
    ("args", "code"),
    [
        (["pi/2*tanh(l)"], 0),
        (["--", "-pi/2*tanh(l)"], 1),
        # infeasible stretches, and the closed loop undecided within a work budget of 200 arc
        # enclosures (it needs 782: with the default budget it is proved, whatever the clock)
        (["pi/2*tanh(1.25*l)", "--effort", "200"], 3),
        (["pi/2*tanh(1.25*l)", "--require-feasible", "--effort", "200"], 1),
        (["pi*tanh(l)", "--domain", "-400", "400"], 3),  # 1 - tanh(l) needs > 424 bits
        (["l.real"], 2),
        (["l", "--domain", "1", "-1"], 2),
    ],
)
def test_exit_codes(args: list[str], code: int, capsys) -> None:
    assert main(["check", "--no-simulation", "--closed-loop-timeout", "5", *args]) == code
    captured = capsys.readouterr()
    if code == 2:
        assert "Traceback" not in captured.err and len(captured.err.strip().splitlines()) == 1


def test_json_output_is_one_object(capsys) -> None:
    assert main(["check", "pi/2*tanh(l)", "--json", "--no-simulation", "--curvature", "0.1"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert KEYS <= set(data) and data["curvature"] == 0.1
    assert data["turn_demand_bound"] > 0.8355  # the path term adds to the demand


def test_report_dir_is_deterministic(tmp_path: Path, paper_report) -> None:
    from friwalk_verify.check.plot import write_report

    a = write_report(paper_report, tmp_path / "a")
    b = write_report(paper_report, tmp_path / "b")
    assert set(a) == {"delta", "turn_demand", "phase_portrait"}
    for name in a:
        assert a[name].read_bytes() == b[name].read_bytes()
    md = (tmp_path / "a" / "check.md").read_text()
    assert "turn_demand.png" in md
    assert json.loads((tmp_path / "a" / "check.json").read_text())["verdict"] == "verified"


def test_package_import_stays_light() -> None:
    code = (
        "import sys, friwalk_verify; "
        "print(any(m in sys.modules for m in ('sympy', 'flint', 'matplotlib'))); "
        "print(callable(friwalk_verify.verify))"
    )
    out = subprocess.run([PY, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "True"]


def test_a_certified_bound_below_the_samples_is_reported_as_a_disagreement(monkeypatch) -> None:
    from dataclasses import replace

    import friwalk_verify.certify.theorem.feasibility as feasibility

    real = feasibility.certify_feasibility

    def too_low(*args, **kwargs):
        return replace(real(*args, **kwargs), bound=0.5)  # a broken certificate

    monkeypatch.setattr(feasibility, "certify_feasibility", too_low)
    report = verify("pi/2*tanh(l)", simulation=False, gain=False)
    assert report.feasibility.status.value == "inconclusive"
    assert "disagreement" in report.feasibility.detail and report.feasible is False
    assert report.feasibility.extra["sampled_max"] == pytest.approx(0.8355, abs=1e-4)
    assert 0.0 <= paper_maximum_by_scipy()[0] - report.feasibility.extra["sampled_max"] < 1e-6


def _inconclusive(report, boxes):
    """``report`` with a closed-loop certificate that leaves ``boxes`` undecided (constructed)."""
    from dataclasses import replace

    from friwalk_verify.certify.closed_loop.certificate import not_decided

    cert = replace(not_decided(report.domain, detail="constructed for the test"),
                   boxes_decided=5, boxes_undecided=len(boxes) + 1, undecided_boxes=boxes)
    return replace(report, verdict="inconclusive", closed_loop=cert)


def test_phase_portrait_draws_the_undecided_boxes(paper_report, tmp_path: Path) -> None:
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    from friwalk_verify.check.plot import plot_report_phase_portrait, write_report
    from friwalk_verify.check.verify import check_curves

    boxes = ((-2.5, -1.25, 0.5, 1.0), (3.0, 3.75, -3.0, -2.25))
    report = _inconclusive(paper_report, boxes)
    ax = plot_report_phase_portrait(report, check_curves(report), None, Figure().subplots())
    drawn = [(p.get_x(), p.get_x() + p.get_width(), p.get_y(), p.get_y() + p.get_height())
             for p in ax.patches if isinstance(p, Rectangle)]
    assert sorted(drawn) == sorted(boxes)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    # one entry for the boxes, saying that the list is cut (3 undecided, 2 listed)
    assert [t for t in legend if "undecided" in t] == [
        "undecided start boxes\n(closed-loop certificate; 2 of 3 drawn)"]
    # without undecided boxes nothing is shaded
    plain = plot_report_phase_portrait(paper_report, check_curves(paper_report), None,
                                Figure().subplots())
    assert not [p for p in plain.patches if isinstance(p, Rectangle)]
    # check --report writes the figure of an inconclusive report
    figures = write_report(report, tmp_path / "r")
    assert figures["phase_portrait"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((tmp_path / "r" / "check.json").read_text())
    assert data["closed_loop"]["undecided_boxes"] == [list(b) for b in boxes]
