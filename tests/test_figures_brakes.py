"""Figure BrakeAuthority (not in the paper): radius error and time to lock against b_max."""

from __future__ import annotations

import numpy as np
import pytest

from friwalk_verify.figures.brake_authority import brake_authority


@pytest.fixture(scope="module")
def fig():
    return brake_authority(brake_frictions=(0.5, 2.0, 8.0, 32.0))


def test_simulated_radius_approaches_the_closed_form_from_below(fig) -> None:
    # over a 2 s turn the slow wheel mode (~5 s) has not settled: simulated <= steady
    assert np.all(fig.radius_error > 0.0)
    assert np.all(fig.radius_error <= fig.closed_form + 1e-12)
    np.testing.assert_allclose(fig.radius_error, fig.closed_form, rtol=0.1)
    # closed form: straight push rho/R - 1 = 2 b_w / b_max exactly
    np.testing.assert_allclose(fig.closed_form[0], 2 * 0.01 / fig.brake_frictions, rtol=1e-12)


def test_more_brake_is_a_tighter_turn_and_a_faster_lock(fig) -> None:
    assert np.all(np.diff(fig.radius_error, axis=1) < 0.0)
    # it locks (within the tolerance, for good) exactly where the steady radius is within it
    # with some room, and never where the steady radius is outside it
    lock = fig.time_to_lock
    assert np.all(np.isfinite(lock[fig.closed_form < 0.9 * fig.tolerance]))
    assert np.all(np.isinf(lock[fig.closed_form > 1.1 * fig.tolerance]))
    for row in lock:
        finite = row[np.isfinite(row)]
        assert finite.size >= 2 and np.all(np.diff(finite) < 0.0)
    # the fine closed-form curve passes through the grid values
    for i in range(len(fig.pushes)):
        np.testing.assert_allclose(np.interp(np.log(fig.brake_frictions),
                                             np.log(fig.fine_frictions),
                                             np.log(fig.fine_closed_form[i])),
                                   np.log(fig.closed_form[i]), atol=1e-3)
