"""The TOML key-line scanner: every key of a generated document is found on its line."""

from __future__ import annotations

import re
import tomllib
from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from friwalk_verify.toml_config import KeyLines, dotted_key


def test_dotted_key_quotes_what_is_not_a_bare_key() -> None:
    assert dotted_key(("candidate", 1, "require", "feasible")) == "candidate[1].require.feasible"
    assert dotted_key(("tool", "friwalk-verify", "x.y", 0)) == 'tool.friwalk-verify."x.y"[0]'
    assert dotted_key(()) == "<top level>"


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
