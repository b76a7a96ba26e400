"""The project file: schema, defaults, and errors that name file, line, key and value."""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.project_config import (
    ConfigError,
    KeyLines,
    find_project_file,
    load_project,
    loads_project,
)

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


# ---- KeyLines against tomllib: every key of a generated document is found on its line -------

_keys = st.sampled_from(["a", "b", "c-d", "e_1", "quoted key", "x.y"])
_scalars = st.one_of(
    st.integers(-5, 5), st.booleans(), st.sampled_from(["s", "a = 1", "[t]", "x\ny = 2", "q\"r"]))


def _key(k: str) -> str:
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else '"' + k.replace('"', '\\"') + '"'


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if "\n" in v:
        return '"""' + v + '"""'  # a multi-line string whose body looks like a key
    return '"' + v.replace('"', '\\"') + '"'


@st.composite
def documents(draw: Any) -> tuple[str, list[tuple[tuple[Any, ...], str]]]:
    """A TOML text mixing tables, dotted keys, inline tables, arrays and arrays of tables,
    and for each leaf key its path and a fragment that must be on the key's line."""
    lines: list[str] = []
    expect: list[tuple[tuple[Any, ...], str]] = []
    top = draw(st.lists(_keys, min_size=1, max_size=3, unique=True))
    for k in top:
        v = draw(_scalars)
        lines.append(f"{_key(k)} = {_value(v)}  # c")
        expect.append(((k,), _key(k) + " ="))
    for i in range(draw(st.integers(1, 3))):
        lines.append("")
        lines.append("[[cand]]  # array of tables")
        for j, k in enumerate(draw(st.lists(_keys, min_size=1, max_size=3, unique=True))):
            style = draw(st.sampled_from(["plain", "dotted", "inline", "array"]))
            if style == "plain":
                lines.append(f"{_key(k)} = {_value(draw(_scalars))}")
                expect.append((("cand", i, k), f"{_key(k)} ="))
            elif style == "dotted":
                lines.append(f"sub{j}.{_key(k)} = {_value(draw(_scalars))}")
                expect.append((("cand", i, f"sub{j}", k), f"sub{j}.{_key(k)}"))
            elif style == "inline":
                lines.append(f"in{j} = {{ {_key(k)} = {_value(draw(_scalars))} }}")
                expect.append((("cand", i, f"in{j}", k), f"{_key(k)} ="))
            else:
                lines.append(f"arr{j} = [")
                lines.append("  1, # ]")
                lines.append(f"  {{ {_key(k)} = 2 }},")
                lines.append("]")
                expect.append((("cand", i, f"arr{j}", 1, k), f"{_key(k)} ="))
        if draw(st.booleans()):
            lines.append(f"[cand.tab{i}]")
            lines.append(f"leaf = {i}")
            expect.append((("cand", i, f"tab{i}", "leaf"), "leaf ="))
    return "\n".join(lines) + "\n", expect


@given(documents())
def test_key_lines_agree_with_tomllib_and_the_text(doc: tuple[str, list]) -> None:
    text, expect = doc
    data = tomllib.loads(text)  # the generated text is valid TOML
    lines = KeyLines(text)
    rows = text.splitlines()
    for path, fragment in expect:
        node: Any = data
        for part in path:  # the path exists in the parsed document
            node = node[part]
        n = lines.line(path)
        assert n is not None, path
        assert fragment in rows[n - 1], (path, n, rows[n - 1])


def test_key_lines_with_spaced_quoted_headers_crlf_and_nested_arrays_of_tables() -> None:
    text = ('[ tool . "friwalk-verify" ]\r\nseed = 1\r\n'
            '[[ tool."friwalk-verify".candidate ]]\r\nname = "a"\r\n'
            '[[tool.friwalk-verify.candidate]]\r\nname = "b"\r\n'
            "[[tool.friwalk-verify.candidate.x]]\r\ny = 1\r\n"
            "[[tool.friwalk-verify.candidate.x]]\r\ny = 2\r\n")
    tomllib.loads(text)
    lines = KeyLines(text)
    root = ("tool", "friwalk-verify")
    assert lines.line(root + ("seed",)) == 2
    assert lines.line(root + ("candidate", 0, "name")) == 4
    assert lines.line(root + ("candidate", 1, "name")) == 6
    assert lines.line(root + ("candidate", 1, "x", 1, "y")) == 10
    assert lines.line(root + ("candidate", 1, "x", 0)) == 7
