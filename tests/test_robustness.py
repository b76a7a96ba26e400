"""The robustness study, its margins, report, figure and CLI (issue 15)."""

from __future__ import annotations

import json

import pytest

from friwalk_verify.certify.band.search import certify_band
from friwalk_verify.certify.band.step_map import BandSettings
from friwalk_verify.check.robustness import margin_search, robustness
from friwalk_verify.cli import main
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.outcomes import Status

PAPER = ApproachFunction.parse("pi/2*tanh(l)")
DOMAIN = (0.1, 0.1)
LIMIT = (0.02 / 0.3, 0.35)


@pytest.mark.slow
@pytest.mark.parametrize("name,end", [("noise_theta", 0.1), ("rate", 10.0)])
def test_margin_bracket_is_certified_at_a_and_not_at_b(name, end):
    m = margin_search(PAPER, BandSettings(), name, end=end, steps=2, domain=DOMAIN,
                      limit=LIMIT, cache={})
    assert m.certified is not None and m.fails is not None
    again = certify_band(PAPER, BandSettings(**{name: m.certified}), domain=DOMAIN, limit=LIMIT)
    assert again.status is Status.PROVED
    worse = certify_band(PAPER, BandSettings(**{name: m.fails}), domain=DOMAIN, limit=LIMIT)
    assert worse.status is not Status.PROVED
    # a bracket in the right order: more noise (or a lower rate) fails
    assert (m.fails > m.certified) if name != "rate" else (m.fails < m.certified)


@pytest.mark.slow
def test_report_json_and_markdown_agree(tmp_path):
    from friwalk_verify.check.robustness_plot import write_robustness_report

    rep = robustness(PAPER, domain=DOMAIN, margins=("noise_theta",), bisection_steps=1,
                     sample=30, curves=True)
    d = json.loads(rep.to_json())
    assert d["status"] == "proved"
    assert d["certificate"]["band"]["l"] >= d["evidence"]["band"]["l"]
    md = rep.to_markdown()
    assert f"{d['certificate']['band']['l']:.4g}" in md
    assert "noise_theta" in md and "sampled evidence" not in md.split("##")[0]
    paths = write_robustness_report(rep, tmp_path)
    assert paths["figure"].stat().st_size > 0
    assert json.loads(paths["json"].read_text())["delta"] == d["delta"]


@pytest.mark.parametrize("argv", [
    ["robustness", "pi/2*tanh(l)", "--rate", "-5"],
    ["robustness", "pi/2*tanh(l)", "--delay", "2"],
    ["robustness", "pi/2*tanh(l)", "--margins", "speed"],
    ["robustness", "pi/2*tanh(l)", "--speed-range", "0.5", "0.2"],
    ["robustness", "pi/2*tanh(l)", "--band-limit", "0"],
    ["robustness", "pi/2*tanh(l)", "--seed", "-1"],
    ["robustness", "__import__('os')"],
])
def test_cli_errors_are_one_line_exit_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("friwalk-verify robustness: error:")


def test_cli_runs_and_exits_0_when_proved(capsys):
    code = main(["robustness", "pi/2*tanh(l)", "--margins", "none", "--no-curves",
                 "--sample", "20", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["status"] == "proved"
    assert out["certificate"]["entry_steps"] > 0
