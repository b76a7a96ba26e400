"""The Sobol' points of ``sample_initial_states`` equal scipy's, without importing scipy.stats."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from friwalk_verify.model.sobol import scrambled_sobol


@pytest.mark.parametrize("seed", [0, 1, 7, 12345])
@pytest.mark.parametrize("m", [0, 1, 3, 10])
def test_scrambled_sobol_is_bit_identical_to_scipy(seed, m):
    from scipy.stats import qmc

    ref = qmc.Sobol(d=2, scramble=True, seed=seed).random_base2(m)
    np.testing.assert_array_equal(scrambled_sobol(m, seed), ref)


def test_simulate_batch_does_not_import_scipy_stats():
    code = ("import sys; from friwalk_verify.hybrid.simulation import simulate_batch; "
            "simulate_batch(delta='pi/2*tanh(l)', sample=100, seed=3); "
            "print('scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
