"""The ``optimal``, ``compare`` and ``synthesize`` subcommands."""

from __future__ import annotations

import json
import math

import pytest

from friwalk_verify.cli import main
from friwalk_verify.optimal.dubins_line import dubins_to_line


def _json(capsys):
    return json.loads(capsys.readouterr().out)


def test_optimal_json_single_state(capsys):
    assert main(["optimal", "--l", "1.5", "--theta", "0.4", "--json"]) == 0
    out = _json(capsys)
    assert out["status"] == "optimal"
    assert out["solver"]["return_status"] == "Solve_Succeeded"
    assert isinstance(out["solver"]["iterations"], int)
    assert out["length"] == pytest.approx(dubins_to_line(1.5, 0.4).length, rel=1e-6)


def test_optimal_batch(capsys):
    assert main(["optimal", "--sample", "12", "--seed", "3", "--json"]) == 0
    out = _json(capsys)
    assert out["n_states"] == 12 and out["converged"] == 12
    assert out["max_relative_error"] < 1e-3
    assert out["outcome"]["status"] == "sampled evidence"


def test_optimal_curved_pose(capsys):
    assert main(["optimal", "--pose", "1", "5", "0", "--json"]) == 0
    out = _json(capsys)
    assert out["status"] == "optimal"
    # the start projects 5 m left of the first (straight) segment: the closed form applies
    assert out["length"] == pytest.approx(5.0 / 0.3 - 2.0 + math.pi, rel=1e-6)


def test_optimal_input_errors(capsys):
    assert main(["optimal", "--l", "1.0"]) == 2
    assert "--l/--theta" in capsys.readouterr().err
    assert main(["optimal", "--l", "1", "--theta", "0", "--sample", "3"]) == 2


def test_compare_json_and_plot(tmp_path, capsys):
    code = main(["compare", "--sample", "30", "--seed", "2", "--delta-values", "pi/3", "pi/2",
                 "--hybrid", "closed-form", "--json", "--plot", str(tmp_path)])
    assert code == 0
    out = _json(capsys)
    rows = {round(math.degrees(r["delta"])): r for r in out["rows"]}
    assert rows[90]["mean"] == pytest.approx(1.0, abs=1e-9)
    assert rows[60]["mean"] > 1.0
    assert out["balluchi"]["status"] == "sampled evidence"
    assert (tmp_path / "optimal-ratio.png").stat().st_size > 1000


def test_compare_rejects_symbolic_delta(capsys):
    assert main(["compare", "--delta-values", "l/2"]) == 2


def test_synthesize_writes_the_delta(tmp_path, capsys):
    code = main(["synthesize", "--domain", "-3", "3", "--margin", "0.1", "--no-verify",
                 "--out", str(tmp_path)])
    assert code == 3  # not verified, so not trusted: inconclusive
    text = (tmp_path / "delta.txt").read_text().strip()
    summary = json.loads((tmp_path / "synthesis.json").read_text())
    assert summary["delta"] == text and summary["status"] == "optimal"
    assert summary["verification"]["status"] == "not run"
    from friwalk_verify.model.approach_function import ApproachFunction

    ApproachFunction.parse(text)  # accepted by the check command's parser


def test_synthesize_failure_leaves_no_stale_delta(tmp_path, capsys):
    (tmp_path / "delta.txt").write_text("l\n")  # from an earlier run
    # kappa = K R = 0.9 >= 1 - margin: infeasible on the path itself
    code = main(["synthesize", "--domain", "-1", "1", "--margin", "0.1", "--curvature", "3",
                 "--no-verify", "--out", str(tmp_path)])
    assert code == 1
    assert not (tmp_path / "delta.txt").exists()
    summary = json.loads((tmp_path / "synthesis.json").read_text())
    assert summary["status"] == "infeasible_at_origin" and summary["delta"] is None
