"""The project file: schema, defaults, and errors that name file, line, key and value."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest

from friwalk_verify.ci.config import (
    ConfigError,
    find_project_file,
    load_project,
    loads_project,
)
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument

GOOD = """\
seed = 7
samples = 5

[walker]
axle_length = 0.8
speed = -0.4

[[candidate]]
name = "paper"
delta = "pi/2*tanh(l)"
domain = [-4, 4]
require.verified = true
require.turn_demand_margin = 0.1
require.converged_fraction = { min = 0.9, samples = 10, seed = 3, l_range = [1, 2] }

[[candidate]]
name = "steep"
delta = "pi/2*tanh(2*l)"
curvature = 0.2
expect = "fail"

[candidate.require]
feasible = true
verified = false
switching_rate = { max = 3, sample_rate = 20 }
length_ratio = 2.5
"""


def line_of(text: str, needle: str, nth: int = 0) -> int:
    """Second route to a line number: the n-th line containing ``needle``."""
    hits = [i + 1 for i, line in enumerate(text.splitlines()) if needle in line]
    return hits[nth]


def error_of(text: str, **kw: Any) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        loads_project(text, source="friwalk.toml", **kw)
    assert isinstance(info.value, InvalidArgument)
    return info.value


def test_good_file_is_read_with_defaults_and_overrides() -> None:
    config = loads_project(GOOD)
    assert config.seed == 7 and config.samples == 5
    assert config.params == WalkerParameters(axle_length=0.8, speed=-0.4)
    paper, steep = config.candidates
    assert paper.name == "paper" and paper.domain == (-4.0, 4.0) and paper.expect == "pass"
    assert paper.curvature is None
    assert [r.name for r in paper.requirements] == [
        "verified", "turn_demand_margin", "converged_fraction"]
    fraction = paper.requirements[2]
    assert (fraction.bound, fraction.samples, fraction.seed) == (0.9, 10, 3)
    assert fraction.l_range == (1.0, 2.0) and fraction.theta_range == (-math.pi, math.pi)
    # verified = false means "not required"; the order is that of PROPERTIES, not the file's
    assert [r.name for r in steep.requirements] == ["feasible", "switching_rate", "length_ratio"]
    assert steep.expect == "fail" and steep.curvature == 0.2 and steep.domain == (-10.0, 10.0)
    rate, ratio = steep.requirements[1:]
    assert (rate.bound, rate.sample_rate, rate.samples, rate.seed) == (3.0, 20.0, 5, 7)
    assert ratio.bound == 2.5 and ratio.l_range == (-10.0, 10.0)
    # the delta was parsed by the allow-list parser
    assert math.isclose(float(paper.delta.value(1.0)), math.pi / 2 * math.tanh(1.0))


def test_requirement_lines_point_at_their_keys() -> None:
    config = loads_project(GOOD)
    paper, steep = config.candidates
    assert paper.line == line_of(GOOD, "[[candidate]]", 0)
    assert steep.line == line_of(GOOD, "[[candidate]]", 1)
    assert paper.requirements[2].line == line_of(GOOD, "require.converged_fraction")
    assert steep.requirements[1].line == line_of(GOOD, "switching_rate =")


@pytest.mark.parametrize(
    ("old", "new", "needle", "key"),
    [
        ("speed = -0.4", "speed = 0", "speed = 0", "walker.speed"),
        ("speed = -0.4", "speed = true", "speed = true", "walker.speed"),
        ("axle_length = 0.8", "axle = 0.8", "axle = 0.8", "walker.axle"),
        ("samples = 10", "samples = 0", "samples = 0",
         "candidate[0].require.converged_fraction.samples"),
        ("seed = 3", "seed = -3", "seed = -3", "candidate[0].require.converged_fraction.seed"),
        ("samples = 10", "samples = 1_000_000", "samples = 1_000_000",
         "candidate[0].require.converged_fraction.samples"),
        ("l_range = [1, 2]", "l_range = [2, 1]", "l_range = [2, 1]",
         "candidate[0].require.converged_fraction.l_range"),
        ("min = 0.9", "min = 1.5", "min = 1.5", "candidate[0].require.converged_fraction.min"),
        ("min = 0.9,", "", "converged_fraction", "candidate[0].require.converged_fraction"),
        ("domain = [-4, 4]", "domain = [-4]", "domain = [-4]", "candidate[0].domain"),
        ("domain = [-4, 4]", 'domain = [-4, "x"]', "domain = [-4,", "candidate[0].domain[1]"),
        ('expect = "fail"', 'expect = "xfail"', "expect =", "candidate[1].expect"),
        ("curvature = 0.2", "curvature = -0.2", "curvature =", "candidate[1].curvature"),
        ("sample_rate = 20", "sample_rate = 0", "sample_rate = 0",
         "candidate[1].require.switching_rate.sample_rate"),
        ("sample_rate = 20", "rate = 20", "rate = 20", "candidate[1].require.switching_rate.rate"),
        ("feasible = true", "feasable = true", "feasable", "candidate[1].require.feasable"),
        ("feasible = true", 'feasible = "yes"', "feasible =", "candidate[1].require.feasible"),
        ("length_ratio = 2.5", "length_ratio = -1", "length_ratio",
         "candidate[1].require.length_ratio"),
        ('name = "steep"', 'name = "paper"', 'name = "paper"', "candidate[1].name"),
        ('name = "steep"', 'name = "a b"', 'name = "a b"', "candidate[1].name"),
        ('delta = "pi/2*tanh(2*l)"', 'delta = "__import__(1)"', "__import__",
         "candidate[1].delta"),
        ('delta = "pi/2*tanh(2*l)"', "delta = 3", "delta = 3", "candidate[1].delta"),
        ("samples = 5", "sample = 5", "sample = 5", "sample"),
    ],
)
def test_bad_key_or_value_names_file_line_key_and_value(old: str, new: str, needle: str,
                                                        key: str) -> None:
    assert old in GOOD
    text = GOOD.replace(old, new, 1)
    err = error_of(text)
    assert err.file == "friwalk.toml"
    assert err.line == line_of(text, needle, -1), str(err)
    assert err.name == key
    message = str(err)
    assert message.startswith(f"friwalk.toml:{err.line}: {key}=")
    assert repr(err.value)[:20] in message


def test_missing_required_parts_are_reported() -> None:
    assert error_of('seed = 1\n').name == "candidate"
    err = error_of('[[candidate]]\nname = "a"\ndelta = "l"\n')
    assert err.line == 1 and "require" in err.expected
    err = error_of('[[candidate]]\nname = "a"\ndelta = "l"\nrequire = {}\n')
    assert err.line == 4 and err.name == "candidate[0].require"


def test_toml_syntax_error_carries_the_line_tomllib_reports() -> None:
    err = error_of('seed = 1\n[walker\nspeed = 1\n')
    assert err.line == 2 and "valid TOML" in str(err)


def test_pyproject_table_is_read_and_lines_are_those_of_the_pyproject(tmp_path: Path) -> None:
    body = GOOD.replace("[walker]", "[tool.friwalk-verify.walker]").replace(
        "[[candidate]]", "[[tool.friwalk-verify.candidate]]").replace(
        "[candidate.require]", "[tool.friwalk-verify.candidate.require]")
    text = '[project]\nname = "x"\n\n[tool.friwalk-verify]\n' + body
    (tmp_path / "pyproject.toml").write_text(text)
    config = load_project(tmp_path / "pyproject.toml")
    assert [c.name for c in config.candidates] == ["paper", "steep"]
    bad = text.replace("switching_rate = {", "switching_rat = {")
    (tmp_path / "pyproject.toml").write_text(bad)
    with pytest.raises(ConfigError) as info:
        load_project(tmp_path / "pyproject.toml")
    assert info.value.line == line_of(bad, "switching_rat =")
    assert info.value.name == "tool.friwalk-verify.candidate[1].require.switching_rat"
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\n')
    with pytest.raises(ConfigError, match=r"tool\.friwalk-verify"):
        load_project(tmp_path / "pyproject.toml")


def test_default_search_prefers_friwalk_toml_then_a_pyproject_with_the_table(
    tmp_path: Path,
) -> None:
    with pytest.raises(InvalidArgument, match="--config"):
        find_project_file(tmp_path)
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\n')
    with pytest.raises(InvalidArgument, match="--config"):  # no [tool.friwalk-verify] table
        find_project_file(tmp_path)
    (tmp_path / "pyproject.toml").write_text('[tool.friwalk-verify]\nseed = 1\n')
    assert find_project_file(tmp_path) == tmp_path / "pyproject.toml"
    (tmp_path / "friwalk.toml").write_text("seed = 1\n")
    assert find_project_file(tmp_path) == tmp_path / "friwalk.toml"
    with pytest.raises(InvalidArgument, match="--config"):
        load_project(tmp_path / "absent.toml")
