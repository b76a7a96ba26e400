"""The pytest plugin: fixtures and the friwalk-dev / friwalk-ci Hypothesis profiles."""

from __future__ import annotations

from importlib.metadata import entry_points

import numpy as np
import pytest
from hypothesis import settings

from friwalk_verify.testing import pytest_plugin

pytest_plugins = ["pytester"]

#: With a ``pytest11`` entry point installed the plugin loads itself; ``-p`` would register it
#: twice.
PLUGIN = "friwalk_verify.testing.pytest_plugin"
AUTOLOADED = any(ep.value == PLUGIN for ep in entry_points(group="pytest11"))
LOAD = () if AUTOLOADED else ("-p", PLUGIN)

USER_TEST = '''
import math
import numpy as np
from hypothesis import given, settings
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.testing.strategies import initial_states


def test_fixtures(friwalk_params, friwalk_paper_delta, friwalk_rng):
    assert friwalk_params == WalkerParameters()
    assert math.isclose(float(friwalk_paper_delta.value(1.0)), math.pi / 2 * math.tanh(1.0))
    assert isinstance(friwalk_rng, np.random.Generator)
    print("DRAW", friwalk_rng.integers(0, 10**9))


@given(initial_states())
def test_profile(state):
    print("PROFILE", settings.default.max_examples, settings.default.derandomize)
'''


def test_profiles_are_registered_with_their_settings() -> None:
    dev = settings.get_profile(pytest_plugin.DEV_PROFILE)
    ci = settings.get_profile(pytest_plugin.CI_PROFILE)
    assert dev.deadline is None and ci.deadline is None
    assert ci.derandomize and ci.max_examples > dev.max_examples
    assert not dev.derandomize  # inherits nothing from the profile loaded at import time


@pytest.fixture
def restore_profile() -> object:
    """The inner run loads a profile globally; put the outer session's one back."""
    before = settings.get_current_profile_name()
    yield
    settings.load_profile(before)


@pytest.mark.usefixtures("restore_profile")
@pytest.mark.parametrize(("profile", "expected"), [("friwalk-ci", "PROFILE 100 True"),
                                                   ("friwalk-dev", "PROFILE 20 False")])
def test_user_suite_gets_fixtures_and_the_chosen_profile(pytester: pytest.Pytester, profile: str,
                                                         expected: str) -> None:
    pytester.makepyfile(test_user=USER_TEST)
    result = pytester.runpytest_subprocess(
        *LOAD, f"--hypothesis-profile={profile}",
        "--friwalk-seed=3", "-s", "-q", "-p", "no:cacheprovider",
        "-W", "ignore::pytest.PytestAssertRewriteWarning")
    result.assert_outcomes(passed=2)
    out = result.stdout.str()
    assert expected in out
    assert f"DRAW {np.random.default_rng(3).integers(0, 10**9)}" in out


PARAMS_TEST = '''
def test_params(friwalk_params):
    print("PARAMS", friwalk_params.speed, friwalk_params.axle_length)
'''


@pytest.mark.parametrize("layout", ["friwalk.toml", "pyproject.toml", "none"])
def test_friwalk_params_are_the_projects_walker_parameters(pytester: pytest.Pytester,
                                                           layout: str) -> None:
    walker = ("[walker]\nspeed = 0.8\naxle_length = 0.5\n\n[[candidate]]\nname = \"p\"\n"
              "delta = \"pi/2*tanh(l)\"\nrequire.feasible = true\n")
    if layout == "friwalk.toml":
        pytester.makefile(".toml", friwalk=walker)
    elif layout == "pyproject.toml":
        pytester.makefile(".toml", pyproject='[project]\nname = "x"\nversion = "0"\n\n'
                          + walker.replace("[walker]", "[tool.friwalk-verify.walker]")
                          .replace("[[candidate]]", "[[tool.friwalk-verify.candidate]]"))
    pytester.makepyfile(test_user=PARAMS_TEST)
    result = pytester.runpytest_subprocess(*LOAD, "-s", "-q", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=1)
    expected = "PARAMS 0.5 0.6" if layout == "none" else "PARAMS 0.8 0.5"
    assert expected in result.stdout.str()


def test_the_entry_point_is_named_after_the_module() -> None:
    """pytest skips ``pytest_plugins = [module]`` when a plugin of that *name* is registered:
    naming the entry point after the module is what makes both ways of loading it coexist."""
    import tomllib
    from pathlib import Path

    meta = tomllib.loads((Path(__file__).resolve().parent.parent / "pyproject.toml").read_text())
    assert meta["project"]["entry-points"]["pytest11"] == {PLUGIN: PLUGIN}


def test_a_conftest_naming_the_plugin_is_tolerated_beside_the_entry_point(
        pytester: pytest.Pytester) -> None:
    names = [ep.name for ep in entry_points(group="pytest11") if ep.value == PLUGIN]
    if names and names != [PLUGIN]:
        pytest.skip(f"the installed metadata predates the entry point's name ({names}); "
                    "reinstall the package (make test does)")
    pytester.makeconftest(f"pytest_plugins = [{PLUGIN!r}]\n")
    pytester.makepyfile(test_user=PARAMS_TEST)
    result = pytester.runpytest_subprocess(*LOAD, "-s", "-q", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=1)
    assert "already registered" not in result.stdout.str() + result.stderr.str()
