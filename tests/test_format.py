"""Numbers printed for people reproduce across CPUs (issue 19, item 1): ``friwalk_verify._format``.

Text output rounds to 10 significant digits and prints ``0`` below the floor ``1e-12``; JSON
keeps every digit.  Each test could fail: the CLI ones parse every number a command prints.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from friwalk_verify import cli
from friwalk_verify._format import FLOOR, SIGNIFICANT, human, human_mapping

NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _significant(token: str) -> int:
    mantissa = token.lstrip("-").split("e")[0].replace(".", "").lstrip("0")
    return len(mantissa)


def test_two_cpus_last_digits_print_the_same() -> None:
    # the figures of issue 19: one machine's float and its neighbour in the last digit
    for x in (4.909237235811231, 16.931981784743176, 5.873503967043326, 6.566666666666666):
        assert human(x) == human(np.nextafter(x, np.inf)) == human(np.nextafter(x, -np.inf))
    assert human(4.909237235811231) == "4.909237236"
    assert human(-2.220446049250313e-16) == human(4.440892098500626e-16) == "0"


def test_the_floor_and_the_digits_are_the_documented_ones() -> None:
    assert SIGNIFICANT == 10 and FLOOR == 1e-12
    assert human(0.999e-12) == "0" and human(-0.999e-12) == "0"
    assert human(1.001e-12) == "1.001e-12"  # at the floor a number is still a number
    assert human(5e-300, floor=0) == "5e-300"
    assert human(123456789012.0) == "1.23456789e+11"
    assert _significant(human(1 / 3)) == SIGNIFICANT


def test_non_floats_are_not_rounded() -> None:
    assert human(12345678901234) == "12345678901234"  # an integer count keeps every digit
    assert human(True) == "True" and human(None) == "None" and human("pi/2") == "pi/2"
    assert human(float("inf")) == "inf" and human(float("nan")) == "nan"
    assert human(np.float64(0.1 + 0.2)) == "0.3" and human(np.int64(7)) == "7"
    assert human_mapping({"l": 1e-17, "n": 3}) == "l = 0, n = 3"


ARGS = ["simulate", "--approach-angle", "1.5707963267948966", "--l", "-0.839", "--theta",
        "-2.191", "--approach-rule", "shortest"]


def test_simulate_text_rounds_and_its_json_keeps_every_digit(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(ARGS) == 0
    text = capsys.readouterr().out
    assert cli.main([*ARGS, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    numbers = NUMBER.findall(text)
    assert numbers and max(_significant(t) for t in numbers) <= SIGNIFICANT, text
    assert f"time = length = {human(data['time'])} " in text
    assert repr(data["time"]) not in text  # the full float is the JSON's, not the text's
    assert "final: l = 0, theta = 0" in text
    # the JSON is the computation, untouched: a roundoff-sized offset, not a rounded zero
    assert abs(data["final"]["l"]) < FLOOR
    assert len(repr(data["time"])) > SIGNIFICANT + 2
