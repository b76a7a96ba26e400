"""The robustness study, its margins, report, figure and CLI (issue 15)."""

from __future__ import annotations

import json

import jsonschema
import pytest
from json_schemas import validate

from friwalk_verify.certify.band.search import certify_band
from friwalk_verify.certify.band.step_map import BandSettings
from friwalk_verify.check.robustness import margin_search, robustness
from friwalk_verify.cli import main
from friwalk_verify.errors import InvalidArgument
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
    assert m.certified is not None and m.not_certified is not None
    again = certify_band(PAPER, BandSettings(**{name: m.certified}), domain=DOMAIN, limit=LIMIT)
    assert again.status is Status.PROVED
    worse = certify_band(PAPER, BandSettings(**{name: m.not_certified}), domain=DOMAIN,
                         limit=LIMIT)
    assert worse.status is not Status.PROVED
    # a bracket in the right order: more noise (or a lower rate) fails
    assert ((m.not_certified > m.certified) if name != "rate"
            else (m.not_certified < m.certified))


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
    ["robustness", "pi/2*tanh(l)", "--margins", "spede"],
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
    validate("robustness", out)  # the CLI's own JSON, as printed
    band = out["certificate"]["band"]
    assert band["l"] < band["l_between_samples"]  # the between-samples extent is the larger
    promise = out["certificate"]["promise"]
    assert "B is invariant" in promise
    assert f"within {out['certificate']['entry_steps']} samples" in promise


def test_the_schema_rejects_a_robustness_object_without_its_version():
    rep = robustness(PAPER, domain=DOMAIN, margins=(), curves=False, sample=5)
    d = rep.to_dict()
    assert d["schema_version"] == "1"
    del d["schema_version"]
    with pytest.raises(jsonschema.ValidationError):
        validate("robustness", d)
    d["schema_version"] = "1"
    d["margins"] = {"delay": {"name": "delay"}}  # a margin without its fields
    with pytest.raises(jsonschema.ValidationError):
        validate("robustness", d)


def test_observed_failure_lies_beyond_the_certified_margin():
    """An adversary cannot break a certified band; beyond the margin it does (noise_l)."""
    import numpy as np

    from friwalk_verify.check.robustness_observed import observed_failure

    starts = np.array([[0.05, -0.05], [-0.1, 0.1]])
    ob = observed_failure(PAPER, BandSettings(), "noise_l", start=0.005, end=0.03,
                          limit=LIMIT, starts=starts, seed=0, grid=5, steps=2)
    assert ob["status"] == "sampled evidence"
    assert ob["failure"] is not None and ob["failure"] > ob["holds_at"] >= 0.005
    # the certificate at the value that held is not contradicted; the failure really leaves
    assert ob["band_at_failure"]["l"] > LIMIT[0] or ob["band_at_failure"]["theta"] > LIMIT[1]
    cert = certify_band(PAPER, BandSettings(noise_l=0.005), domain=DOMAIN, limit=LIMIT)
    assert cert.status is Status.PROVED


@pytest.mark.slow
def test_forked_workers_give_the_same_report():
    kw = dict(domain=DOMAIN, margins=("noise_theta", "rate"), bisection_steps=1, curves=False,
              sample=20)
    one = robustness(PAPER, workers=1, **kw).to_dict()
    two = robustness(PAPER, workers=2, **kw).to_dict()
    one.pop("elapsed_s"), two.pop("elapsed_s")
    assert one == two
    assert one["margins"]["rate"]["observed"]["status"] == "sampled evidence"
    with pytest.raises(InvalidArgument):
        robustness(PAPER, workers=0, **kw)
