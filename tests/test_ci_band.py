"""Project-file properties of the certified band: band_within, tolerates_delay, min_rate."""

from __future__ import annotations

import pytest

from friwalk_verify.ci.config import ConfigError, loads_project
from friwalk_verify.ci.properties import evaluate_candidate
from friwalk_verify.outcomes import Status

PROJECT = """
[[candidate]]
name = "paper"
delta = "pi/2*tanh(l)"
require.band_within = {{ max = {band}, rate = 50.0 }}
require.tolerates_delay = {{ min = {delay}, rate = 50.0, band_limit = {limit} }}
require.min_rate = {{ max = {rate}, band_limit = 0.02 }}
"""


def _run(**kw):
    config = loads_project(PROJECT.format(**kw))
    result = evaluate_candidate(config.candidates[0], params=config.params)
    return {p.name: p for p in result.properties}


@pytest.mark.slow
def test_band_properties_pass_and_fail_on_certificates():
    good = _run(band=0.006, delay=0.03, rate=20.0, limit=0.02)
    assert all(p.passed and p.status is Status.PROVED for p in good.values())
    # 0.3 m * b_l_between, ~ 0.0175 (the between-samples extent, issue 20)
    assert 0.004 < good["band_within"].measured <= 0.006
    # 0.09 s is certified within 2 cm since issue 20 (12 mm), not within 5 mm
    bad = _run(band=0.002, delay=0.09, rate=8.0, limit=0.005)
    assert not any(p.passed for p in bad.values())
    assert not any(p.error for p in bad.values())
    assert bad["band_within"].status is Status.PROVED  # certified, but wider than 2 mm
    assert bad["tolerates_delay"].status is Status.INCONCLUSIVE


@pytest.mark.parametrize("line,expected", [
    ("require.band_within = { max = 0.005, samples = 3 }", "a known key"),
    ("require.tolerates_delay = { min = 0.5, rate = 50.0 }", "a delay below 7 samples"),
    ("require.min_rate = { max = 20.0, band_limit = -1 }", "a number > 0"),
    ("require.band_within = 1.0", "a lateral band"),
])
def test_band_property_config_errors_name_file_and_line(line, expected):
    text = f'[[candidate]]\nname = "p"\ndelta = "pi/2*tanh(l)"\n{line}\n'
    with pytest.raises(ConfigError) as err:
        loads_project(text, source="friwalk.toml")
    assert str(err.value).startswith("friwalk.toml:4:") and expected in str(err.value)


SPEED_CURVATURE = """
[[candidate]]
name = "paper"
delta = "pi/2*tanh(l)"
require.band_within = {{ max = {band}, rate = 50.0 }}
require.tolerates_speed = {{ min = {speed}, rate = 50.0, band_limit = 0.02 }}
require.tolerates_curvature = {{ min = {curvature}, rate = 50.0, band_limit = 0.02 }}
"""


@pytest.mark.slow
def test_speed_and_curvature_properties_and_band_within_between_samples():
    from friwalk_verify.certify.band.search import certify_band
    from friwalk_verify.certify.band.step_map import BandSettings

    def run(**kw):
        config = loads_project(SPEED_CURVATURE.format(**kw))
        result = evaluate_candidate(config.candidates[0], params=config.params)
        return {p.name: p for p in result.properties}

    good = run(band=0.006, speed=1.0, curvature=0.5)
    assert all(p.passed and p.status is Status.PROVED for p in good.values())
    nominal = certify_band(config_delta(), BandSettings())
    # band_within measures the between-samples extent, not the at-sample one
    assert good["band_within"].measured == pytest.approx(nominal.b_l_between * 0.3, rel=1e-12)
    assert good["band_within"].measured > nominal.b_l * 0.3
    # 4.5 m/s: a step h = 0.3 leaves the 2 cm limit; a tight band_within between the two extents
    bad = run(band=round(nominal.b_l * 0.3 + 0.0002, 6), speed=4.5, curvature=0.5)
    assert not bad["band_within"].passed and not bad["tolerates_speed"].passed
    assert bad["tolerates_speed"].status is Status.INCONCLUSIVE


def config_delta():
    from friwalk_verify.model.approach_function import ApproachFunction

    return ApproachFunction.parse("pi/2*tanh(l)")
