"""The abstraction study and ``friwalk-verify brakes``."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from friwalk_verify.brakes import (
    BrakeModel,
    ConstantPush,
    abstraction_study,
    default_pushes,
    required_friction_closed_form,
    turn_response,
)
from friwalk_verify.cli import main
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.outcomes import Status

P = WalkerParameters()


@pytest.fixture(scope="module")
def study():
    return abstraction_study(brake_frictions=(1.0, 10.0), bisection_steps=5, tracking_length=8.0,
                             tracking_start=(1.5, 0.0))


def test_study_rows_and_closed_form(study) -> None:
    pushes = default_pushes(P)
    assert len(study.rows) == 2 * len(pushes)
    assert study.status is Status.SAMPLED
    expected = max(required_friction_closed_form(P, force=p.force, torque=p.torque,
                                                 tolerance=0.01)
                   for p in pushes if isinstance(p, ConstantPush))
    assert study.required_closed_form == pytest.approx(expected)
    # the worst constant push is the one steering against the turn: tau_r/tau_l = 5/3
    assert expected == pytest.approx(P.rolling_friction * (5 / 3 * 201 - 1))
    d = json.loads(json.dumps(study.to_dict()))
    assert d["required_brake_friction"]["closed_form_steady_radius"] == pytest.approx(expected)
    assert "b_max needed" in study.to_markdown()


def test_more_brake_means_a_tighter_turn(study) -> None:
    by_push: dict[str, list[float]] = {}
    for row in study.rows:
        by_push.setdefault(row.response.push, []).append(row.response.final_radius_ratio)
    for ratios in by_push.values():
        assert ratios[0] > ratios[1] > 1.0  # b_max = 1 then 10: never below R, closer to R


def test_simulated_requirement_is_a_threshold(study) -> None:
    b = study.required_simulated
    assert b is not None and study.search_range[0] < b < study.search_range[1]
    # 5 halvings of log(1e4) leave a bracket of a factor e^(9.21/32) = 1.33 below b

    def all_lock(x: float) -> bool:
        model = BrakeModel(params=dataclasses.replace(P, max_brake_friction=x))
        return all(turn_response(model, push).time_to_lock <= study.max_lock_time
                   for push in default_pushes(P))

    assert all_lock(b)
    assert not all_lock(b / 1.34)


def test_lock_time_shrinks_like_one_over_b() -> None:
    # the braked wheel's fast mode decays at ~ b / M_rr: time to lock ~ 1/b for large b
    push = ConstantPush(force=1.0)
    times = [turn_response(BrakeModel(params=dataclasses.replace(P, max_brake_friction=b)),
                           push, duration=1.0, step=0.005).time_to_lock for b in (20.0, 80.0)]
    assert np.isfinite(times).all()
    assert times[0] / times[1] == pytest.approx(4.0, rel=0.25)


def test_brakes_command_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["brakes", "--json", "--b-max", "10", "--bisection-steps", "2",
                 "--no-closed-loop"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "sampled evidence"
    assert d["rows"][0]["brake_friction"] == 10.0
    assert d["tracking"] == [] and d["required_brake_friction"]["closed_loop_tracking_grid"] is None


def test_closed_loop_requirement_is_the_smallest_good_grid_value(study) -> None:
    errors = {t.brake_friction: [] for t in study.tracking}
    for t in study.tracking:
        errors[t.brake_friction].append(t.max_l_error)
    assert set(errors) == {1.0, 10.0} and all(len(v) == 3 for v in errors.values())
    ok = {b: max(v) <= study.tracking_tolerance for b, v in errors.items()}
    expected = 1.0 if ok[1.0] and ok[10.0] else (10.0 if ok[10.0] else None)
    assert study.required_tracking == expected
    assert max(errors[10.0]) < max(errors[1.0])


def test_brakes_command_rejects_bad_tolerance(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["brakes", "--tolerance", "2"]) == 2
    assert "tolerance" in capsys.readouterr().err
