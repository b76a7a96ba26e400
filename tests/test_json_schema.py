"""The JSON outputs of check, simulate and ci validate against the shipped schemas."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
from json_schemas import KINDS, validate, validator

from friwalk_verify.outcomes import JSON_SCHEMA_VERSION

ROOT = Path(__file__).resolve().parent.parent


def cli_json(*args: str) -> dict:
    proc = subprocess.run([sys.executable, "-m", "friwalk_verify", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=600)
    assert proc.returncode in (0, 1, 3), proc.stderr
    return json.loads(proc.stdout, parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))


@pytest.mark.parametrize("kind", KINDS)
def test_each_schema_is_a_valid_schema_with_the_current_version(kind: str) -> None:
    schema = validator(kind).schema
    version = schema["properties"]["schema_version"] if "properties" in schema else \
        schema["oneOf"][0]["properties"]["schema_version"]
    assert version == {"const": JSON_SCHEMA_VERSION}


def test_check_json_of_the_cli_validates() -> None:
    data = cli_json("check", "pi/2*tanh(1.25*l)", "--curvature", "0.1", "--json", "--sample", "8")
    assert data["schema_version"] == JSON_SCHEMA_VERSION
    validate("check", data)


def test_the_schema_rejects_the_old_inf_strings_and_a_missing_version() -> None:
    from friwalk_verify.check.verify import verify

    data = verify("pi/2*tanh(l)", simulation=False, gain=False).to_dict()
    with pytest.raises(jsonschema.ValidationError):
        validate("check", {**data, "turn_demand_bound": "inf"})
    with pytest.raises(jsonschema.ValidationError):
        validate("check", {k: v for k, v in data.items() if k != "schema_version"})
    with pytest.raises(jsonschema.ValidationError):
        validate("check", {**data, "verdict": "verified (sampled)"})
    with pytest.raises(ValueError):  # NaN / infinity are not JSON at all
        validate("check", {**data, "turn_demand_bound": math.inf})


def test_the_closed_loop_certificate_is_required_and_validated() -> None:
    from friwalk_verify.check.verify import verify

    data = verify("pi/2*tanh(l)", simulation=False, gain=False).to_dict()
    validate("check", data)
    assert data["closed_loop"]["status"] == "proved"
    with pytest.raises(jsonschema.ValidationError):
        validate("check", {**data, "closed_loop": {**data["closed_loop"], "status": "maybe"}})
    with pytest.raises(jsonschema.ValidationError):  # the verdict rests on it: not optional
        validate("check", {k: v for k, v in data.items() if k != "closed_loop"})


@pytest.mark.parametrize("args", [
    ("--approach-angle", "1.0471975511965976", "--l", "4", "--theta", "2"),
    ("--delta", "pi/2*tanh(l)", "--l", "5", "--theta", "0.5", "--mode", "sampled"),
    ("--delta", "pi/2*tanh(l)", "--sample", "16", "--mode", "sampled"),
    ("--delta", "pi/2*tanh(3*l)", "--sample", "8", "--max-time", "0.5"),
])
def test_simulate_json_of_the_cli_validates(args: tuple[str, ...]) -> None:
    data = cli_json("simulate", *args, "--json")
    validate("simulate", data)
    if "--max-time" in args:  # nothing converged: null statistics, every state listed
        assert data["time"] == {"mean": None, "max": None} or data["converged"] > 0
        assert len(data["counterexamples"]) == data["n"] - data["converged"]


def test_ci_json_of_the_cli_validates(tmp_path: Path) -> None:
    out = tmp_path / "ci.json"
    proc = subprocess.run([sys.executable, "-m", "friwalk_verify", "ci", "--config",
                           "examples/friwalk.toml", "--json", str(out)], cwd=ROOT,
                          capture_output=True, text=True, timeout=900, env={
                              **__import__("os").environ, "CI": "true"})
    assert proc.returncode == 0, proc.stdout + proc.stderr
    data = json.loads(out.read_text())
    validate("ci", data)
    rate = [p for c in data["candidates"] for p in c["properties"]
            if p["property"] == "switching_rate"]
    assert rate and all(isinstance(p["measured"], float) for p in rate)
