"""A pytest plugin: fixtures and Hypothesis settings profiles for friwalk-verify users.

Installing friwalk-verify registers it through a ``pytest11`` entry point named after this
module, so it needs no ``conftest.py``.  With plugin autoloading off
(``PYTEST_DISABLE_PLUGIN_AUTOLOAD=1``) load it with ``-p friwalk_verify.testing.pytest_plugin`` or
``pytest_plugins = ["friwalk_verify.testing.pytest_plugin"]`` in a ``conftest.py``; both are
tolerated when it is autoloaded as well (pytest sees one plugin under one name).  Importing it
registers two Hypothesis profiles (it loads neither); choose one with Hypothesis' own option::

    pytest --hypothesis-profile=friwalk-dev     # quick local runs, random
    pytest --hypothesis-profile=friwalk-ci      # more examples, derandomised, reproducible

Fixtures: ``friwalk_params`` (the ``[walker]`` parameters of the project file in pytest's
rootdir -- ``friwalk.toml``, else ``[tool.friwalk-verify]`` of ``pyproject.toml`` -- or the
documented default :class:`WalkerParameters` without one),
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
def friwalk_params(request: Any) -> WalkerParameters:
    """The project's ``[walker]`` parameters, or the documented default (assumed) rollator.

    The project file is looked up in pytest's rootdir as ``friwalk-verify ci`` does
    (``friwalk.toml``, else a ``pyproject.toml`` with ``[tool.friwalk-verify]``); an invalid
    file fails the test with the ``ci`` command's one-line message.
    """
    from friwalk_verify.ci.config import find_project_file, load_project
    from friwalk_verify.errors import InvalidArgument

    try:
        path = find_project_file(request.config.rootpath)
    except InvalidArgument:  # no project file: the documented defaults
        return WalkerParameters()
    return load_project(path).params


@pytest.fixture
def friwalk_paper_delta() -> ApproachFunction:
    """The paper's approach function ``delta(l) = pi/2 tanh(l)``."""
    from friwalk_verify.model.canned import paper_delta

    return paper_delta()


@pytest.fixture
def friwalk_rng(request: Any) -> np.random.Generator:
    """A ``numpy.random.Generator`` seeded with ``--friwalk-seed`` (default 0)."""
    return np.random.default_rng(int(request.config.getoption("--friwalk-seed")))
