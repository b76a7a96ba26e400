"""A pytest plugin: fixtures and Hypothesis settings profiles for friwalk-verify users.

Enable it in a ``conftest.py`` with ``pytest_plugins = ["friwalk_verify.testing.pytest_plugin"]``
or on the command line with ``-p friwalk_verify.testing.pytest_plugin``.  Importing it registers
two Hypothesis profiles (it loads neither); choose one with Hypothesis' own option::

    pytest --hypothesis-profile=friwalk-dev     # quick local runs, random
    pytest --hypothesis-profile=friwalk-ci      # more examples, derandomised, reproducible

Fixtures: ``friwalk_params`` (the documented default :class:`WalkerParameters`),
``friwalk_paper_delta`` (the paper's ``pi/2 tanh(l)``), ``friwalk_rng`` (a seeded
``numpy.random.Generator``; seed from ``--friwalk-seed``, default 0).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.model.approach_function import ApproachFunction

__all__ = ["DEV_PROFILE", "CI_PROFILE"]

DEV_PROFILE = "friwalk-dev"
CI_PROFILE = "friwalk-ci"

# Parent: Hypothesis' own defaults, not whatever profile happens to be loaded at import time.
settings.register_profile(DEV_PROFILE, settings.get_profile("default"), max_examples=20,
                          deadline=None, derandomize=False)
settings.register_profile(
    CI_PROFILE,
    settings.get_profile("default"),
    max_examples=100,
    deadline=None,
    derandomize=True,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)


def pytest_addoption(parser: Any) -> None:
    group = parser.getgroup("friwalk-verify")
    group.addoption("--friwalk-seed", type=int, default=0,
                    help="seed of the friwalk_rng fixture (default 0)")


@pytest.fixture
def friwalk_params() -> WalkerParameters:
    """The documented default (assumed) rollator parameters."""
    return WalkerParameters()


@pytest.fixture
def friwalk_paper_delta() -> ApproachFunction:
    """The paper's approach function ``delta(l) = pi/2 tanh(l)``."""
    from friwalk_verify.model.canned import paper_delta

    return paper_delta()


@pytest.fixture
def friwalk_rng(request: Any) -> np.random.Generator:
    """A ``numpy.random.Generator`` seeded with ``--friwalk-seed`` (default 0)."""
    return np.random.default_rng(int(request.config.getoption("--friwalk-seed")))
