"""The uncooperative user (``friwalk_verify.hybrid.uncooperative``), on the sampled semantics."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("friwalk_verify.hybrid.sampled", reason="needs friwalk_verify.hybrid.sampled")

from friwalk_verify.conventions import WalkerParameters  # noqa: E402
from friwalk_verify.errors import InvalidArgument  # noqa: E402
from friwalk_verify.hybrid.uncooperative import uncooperative_policy, uncooperative_study  # noqa: E402


@pytest.fixture(scope="module")
def study():
    return uncooperative_study(probabilities=(0.0, 1.0), speed_fractions=(1.0, 0.5), n=32)


def test_a_cooperative_user_reproduces_simulate_batch(study) -> None:
    # second route: the public sampled engine on the same starts (quantised realisation)
    from friwalk_verify.hybrid.sampled import following_policy, sampled_run
    from friwalk_verify.model.canned import paper_delta
    from friwalk_verify.model.sampling import sample_initial_states

    states = sample_initial_states(32, seed=0, domain_l=(-5.0, 5.0))
    h = 0.5 / 50.0 / 0.3
    ref = sampled_run(states, following_policy(paper_delta(), h, realisation="quantised"),
                      h=h, max_time=60.0)
    row = study.row("against", 0.0)
    assert row.converged_fraction == float(np.mean(ref.converged))
    assert row.mean_time == pytest.approx(float(np.mean(ref.time[ref.converged])))
    assert row.band == pytest.approx((float(np.max(ref.band[:, 0])),
                                      float(np.max(ref.band[:, 1]))))


def test_defying_every_go_straight_widens_the_band(study) -> None:
    for behaviour in ("against", "drift"):
        calm, defiant = study.row(behaviour, 0.0), study.row(behaviour, 1.0)
        assert defiant.band[0] > calm.band[0]
        assert defiant.switch_rate > calm.switch_rate


def test_slow_user_time_in_seconds(study) -> None:
    p = WalkerParameters()
    row = study.row("slow", 0.5)
    expected = row.mean_time * p.turning_radius / (0.5 * p.speed) / (1.0 - study.stop_fraction)
    assert row.mean_seconds == pytest.approx(expected)
    assert row.mean_seconds > study.row("slow", 1.0).mean_seconds


def test_the_user_only_overrides_go_straight() -> None:
    base = lambda l, th: np.array([-1.0, 0.0, 1.0, 0.0])  # noqa: E731
    wrapped = uncooperative_policy(base, behaviour="against", probability=1.0, seed=3)
    u = wrapped(np.array([2.0, 2.0, -1.0, -1.0]), np.zeros(4))
    np.testing.assert_array_equal(u, [-1.0, 1.0, 1.0, -1.0])  # braked samples untouched
    drift = uncooperative_policy(base, behaviour="drift", probability=1.0, seed=3)
    np.testing.assert_array_equal(drift(np.array([2.0, 2.0, -1.0, -1.0]), np.zeros(4)),
                                  [-1.0, 1.0, 1.0, 1.0])


def test_study_is_deterministic() -> None:
    a = uncooperative_study(probabilities=(0.5,), speed_fractions=(1.0,), n=8, seed=4)
    b = uncooperative_study(probabilities=(0.5,), speed_fractions=(1.0,), n=8, seed=4)
    assert a.to_dict() == b.to_dict()
    assert "against" in a.to_markdown()


@pytest.mark.parametrize(("kw", "name"), [({"probabilities": (1.5,)}, "probabilities"),
                                          ({"speed_fractions": (0.0,)}, "speed_fractions"),
                                          ({"stop_fraction": 1.0}, "stop_fraction")])
def test_bad_levels_are_rejected(kw: dict, name: str) -> None:
    with pytest.raises(InvalidArgument) as info:
        uncooperative_study(n=4, **kw)
    assert info.value.name == name
