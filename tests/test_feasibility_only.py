"""Feasibility questions do not run the closed-loop cover (issue 19, item 5).

``assert_feasible``, ``assert_turn_demand_margin`` and the ``feasible`` / ``turn_demand_margin``
properties of ``ci`` need the feasibility certificate only; ``verify(..., closed_loop=False)``
skips the box cover.  Measured (2 cores): ``assert_feasible`` on ``pi/2*tanh(2*l)`` and
``pi/2*tanh(l)`` 50.1 s -> 5.4 s; ``ci`` with ``feasible`` and ``turn_demand_margin`` on
``pi/2*tanh(2*l)`` 35.4 s -> 3.2 s.  Each test fails if the cover runs (it is replaced by one
that raises).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from friwalk_verify import cli
from friwalk_verify.errors import InvalidArgument


class CoverRan(Exception):
    """Raised by the stand-in for the closed-loop certificate."""


@pytest.fixture
def no_cover(monkeypatch: pytest.MonkeyPatch) -> None:
    import friwalk_verify.certify.closed_loop.certificate as closed_loop

    def refuse(*args: object, **kwargs: object) -> None:
        raise CoverRan("the closed-loop certificate ran")

    monkeypatch.setattr(closed_loop, "certify_closed_loop", refuse)


def test_verify_without_the_closed_loop_answers_feasibility(no_cover: None) -> None:
    from friwalk_verify.check.verify import NOT_RUN_DETAIL, verify

    report = verify("pi/2*tanh(2*l)", simulation=False, gain=False, closed_loop=False)
    assert report.feasible is False and report.feasibility.status.value == "refuted"
    assert 1.67 < report.turn_demand_bound < 1.68  # the certified bound, as with the cover
    assert str(report.verdict) == "inconclusive"
    assert report.closed_loop.status.value == "inconclusive"
    assert report.closed_loop.detail == NOT_RUN_DETAIL
    with pytest.raises(CoverRan):  # the default still runs it (so the stand-in is the one used)
        verify("pi/2*tanh(2*l)", simulation=False, gain=False)
    with pytest.raises(InvalidArgument, match="closed_loop"):
        verify("pi/2*tanh(l)", closed_loop="no")  # type: ignore[arg-type]


def test_assert_feasible_and_margin_run_no_cover(no_cover: None) -> None:
    from friwalk_verify.testing import assert_feasible, assert_turn_demand_margin

    assert assert_feasible("pi/2*tanh(l)").feasible is True
    assert_turn_demand_margin("pi/2*tanh(l)", 0.16)
    with pytest.raises(AssertionError, match="not proved feasible"):
        assert_feasible("pi/2*tanh(2*l)")


def test_ci_feasibility_properties_run_no_cover(no_cover: None, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "friwalk.toml"
    cfg.write_text('[[candidate]]\nname = "steep"\ndelta = "pi/2*tanh(2*l)"\n'
                   'domain = [-10.0, 10.0]\n\n[candidate.require]\nfeasible = true\n'
                   "turn_demand_margin = 0.05\n")
    assert cli.main(["ci", "--config", str(cfg), "--no-progress"]) == 1
    out = capsys.readouterr().out
    assert "CoverRan" not in out and "closed-loop certificate ran" not in out
    assert "2 failed" in out and "certified bound 1.67109" in out


def test_ci_verified_with_feasible_runs_the_cover_once(monkeypatch: pytest.MonkeyPatch,
                                                      tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    import friwalk_verify.check.verify as verify_module

    calls: list[bool] = []
    real = verify_module.verify

    def counting(*args: object, **kwargs: object) -> object:
        calls.append(bool(kwargs.get("closed_loop", True)))
        return real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(verify_module, "verify", counting)
    cfg = tmp_path / "friwalk.toml"
    cfg.write_text('[[candidate]]\nname = "paper"\ndelta = "pi/2*tanh(l)"\n'
                   'domain = [-10.0, 10.0]\n\n[candidate.require]\nfeasible = true\n'
                   "verified = true\n")
    assert cli.main(["ci", "--config", str(cfg), "--no-progress"]) == 0, capsys.readouterr()
    assert calls == [True]  # one full report serves both properties
