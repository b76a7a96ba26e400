"""A sampled run settled at an off-path equilibrium is not converged (issue 18 item 7).

At 50 Hz (``h = 1/30``) the sampled band ``8 h = 0.267`` contained the equilibrium
``l* = -0.193`` of ``pi/2*tanh(l)+0.3``, and runs settled there were reported converged.  The
band is now cut to half the distance of the nearest off-path equilibrium
(:func:`~friwalk_verify.hybrid.sampled.path_band_limit`).  The independent route: ``l*`` by
``brentq`` on ``sin delta`` (and in closed form, ``atanh(-0.6/pi)``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from friwalk_verify.hybrid.sampled import BAND_LIMIT_FACTOR, path_band_limit
from friwalk_verify.hybrid.simulation import simulate, simulate_batch
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.canned import PAPER_DELTA_TEXT

H = 1.0 / 30.0  # 50 Hz, 0.5 m/s, R = 0.3 m
OFFSET = "pi/2*tanh(l)+0.3"


def _equilibrium() -> float:
    root = brentq(lambda x: math.sin(math.pi / 2 * math.tanh(x) + 0.3), -1.0, 0.0, xtol=1e-15)
    assert root == pytest.approx(math.atanh(-0.6 / math.pi), abs=1e-12)  # two routes agree
    return root


def test_the_band_is_cut_to_half_the_equilibrium_distance():
    star = _equilibrium()
    assert abs(star) < BAND_LIMIT_FACTOR * H  # the defect: l* lay inside the 8 h band
    got = path_band_limit(ApproachFunction.parse(OFFSET), BAND_LIMIT_FACTOR * H, ball=1e-3)
    assert got == pytest.approx(abs(star) / 2, abs=1e-12)
    # the paper's delta has no equilibrium but the path: the band is unchanged, bit for bit
    assert path_band_limit(ApproachFunction.parse(PAPER_DELTA_TEXT), 8 * H, ball=1e-3) == 8 * H
    # an equilibrium within the exact ball is the path, as in exact mode
    tiny = ApproachFunction.parse("pi/2*tanh(l)+0.0001")
    assert path_band_limit(tiny, 8 * H, ball=1e-3) == 8 * H


@pytest.mark.parametrize("start", [(1.0, 0.0), (-2.0, 1.0), (0.05, 0.0)])
def test_a_run_settled_off_the_path_is_not_converged(start):
    star = _equilibrium()
    tr = simulate(delta=OFFSET, l=start[0], theta=start[1], mode="sampled")
    assert not tr.converged and tr.time == math.inf
    assert abs(tr.final[0] - star) <= H  # it settled at l*, chattering by O(h)
    assert tr.band is not None and tr.band[0] == pytest.approx(abs(star), abs=H)
    # exact mode agrees: not converged, at rest on the equilibrium
    ex = simulate(delta=OFFSET, l=start[0], theta=start[1])
    assert not ex.converged and ex.final[0] == pytest.approx(star, abs=1e-9)


def test_the_batch_engine_reports_the_same():
    states = np.array([[1.0, 0.0], [-2.0, 1.0], [5.0, -2.0]])
    b = simulate_batch(delta=OFFSET, initial_states=states, mode="sampled")
    assert not b.converged.any()
    np.testing.assert_allclose(b.final[:, 0], _equilibrium(), atol=H)
    # a tiny offset settles within the exact ball of the path: converged in both semantics
    for mode in ("sampled", "exact"):
        small = simulate_batch(delta="pi/2*tanh(l)+0.0001", initial_states=states, mode=mode)
        assert small.converged.all(), mode
