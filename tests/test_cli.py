"""The dispatcher: help, version, unknown commands, and a fast package import."""

from __future__ import annotations

import subprocess
import sys

import pytest

from friwalk_verify import cli, outcomes


def test_help_lists_every_available_subcommand(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for name in cli.COMMANDS:
        assert name in out


def test_unknown_subcommand_is_an_input_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["no-such-command"])
    assert exc.value.code == outcomes.EXIT_INPUT_ERROR
    assert "invalid choice" in capsys.readouterr().err


def test_package_import_stays_light() -> None:
    code = (
        "import sys, friwalk_verify, friwalk_verify.conventions;"
        "heavy = [m for m in ('sympy', 'casadi', 'cvxpy', 'matplotlib', 'flint', 'scipy')"
        " if m in sys.modules]; print(heavy)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
