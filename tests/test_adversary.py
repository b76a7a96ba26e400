"""The adversary of the observed failure (issue 20): inside every certificate, stronger than the
simulator's own worst-sign noise.

* soundness cross-check: the adversary plays the disturbances within the certificate's bounds,
  so its tails (after the certified entry time) must lie in the certified extent of B;
* strength: under heading noise the toolkit's "worst" noise model keeps |theta| near 0.05
  rad, the pumping adversary reaches more than twice that.
"""

from __future__ import annotations

import numpy as np
import pytest

from friwalk_verify.certify.band.search import certify_band
from friwalk_verify.certify.band.step_map import BandSettings
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.hybrid.adversary import adversarial_band
from friwalk_verify.hybrid.disturbed import Disturbances, simulate_disturbed
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.outcomes import Status

PAPER = ApproachFunction.parse("pi/2*tanh(l)")
STARTS = np.column_stack([np.random.default_rng(0).uniform(-0.25, 0.25, 4),
                          np.random.default_rng(1).uniform(-0.25, 0.25, 4)])


@pytest.mark.parametrize("kw", [{"noise_l": 0.01}, {"speed": (0.25, 0.5), "curvature": 0.5}])
def test_adversarial_tails_lie_in_the_certified_band(kw):
    cert = certify_band(PAPER, BandSettings(**kw))
    assert cert.status is Status.PROVED
    duration = float(np.ceil(cert.entry_time)) + 3.0
    run = adversarial_band(PAPER, Disturbances(**kw), STARTS, duration=duration, tail=3.0)
    assert duration - 3.0 >= cert.entry_time  # the tail starts after every start is in B
    # no delay: the recorded points are the samples, inside B's at-sample extent
    assert run.band_l <= cert.b_l and run.band_theta <= cert.b_theta
    assert run.runs == 2 * len(STARTS) * 4  # two queues, four policies


def test_the_adversary_pumps_beyond_the_worst_sign_noise():
    dist = Disturbances(noise_theta=0.05)
    worst = simulate_disturbed(PAPER, STARTS, dist, duration=8.0, tail=3.0).band.max(axis=0)
    run = adversarial_band(PAPER, dist, STARTS, duration=8.0, tail=3.0)
    assert run.band_theta > 1.8 * worst[1]
    assert run.worst_policy in ("late", "away", "edge_pump", "random")
    assert not run.leaves((1.0, 1.0)) and run.leaves((0.001, 1.0))


def test_adversary_input_errors_are_one_error_type():
    with pytest.raises(InvalidArgument):
        adversarial_band(PAPER, Disturbances(), np.zeros(3))
    with pytest.raises(InvalidArgument):
        adversarial_band(PAPER, Disturbances(), STARTS, policies=("sneaky",))
