"""Shared test settings: Hypothesis profiles (``dev`` default, ``ci`` under CI=true), and every
JSON output produced in-process validated against ``friwalk_verify/schemas/``."""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Iterator
from typing import Any

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

settings.register_profile("dev", max_examples=50, deadline=None, derandomize=True)
settings.register_profile(
    "ci",
    max_examples=50,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


@pytest.fixture(autouse=True, scope="session")
def _json_outputs_follow_their_schema() -> Iterator[None]:
    """Every check / simulate / ci / robustness JSON produced in-process is validated (package
    schemas)."""
    from json_schemas import validate

    from friwalk_verify.check.report import VerificationReport
    from friwalk_verify.check.robustness_report import RobustnessReport
    from friwalk_verify.ci.properties import ProjectResult
    from friwalk_verify.commands import simulate as simulate_command

    def checked(kind: str, produce: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(produce)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            return validate(kind, produce(*args, **kwargs))

        return wrapper

    emit = simulate_command.emit_json

    def emit_checked(out: dict[str, Any]) -> None:
        validate("simulate", {"schema_version": "1", **out})
        emit(out)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(VerificationReport, "to_dict", checked("check", VerificationReport.to_dict))
        mp.setattr(ProjectResult, "to_dict", checked("ci", ProjectResult.to_dict))
        mp.setattr(RobustnessReport, "to_dict",
                   checked("robustness", RobustnessReport.to_dict))
        mp.setattr(simulate_command, "emit_json", emit_checked)
        yield
