"""Test helpers for users' own test suites: Hypothesis strategies and ``assert_*`` helpers.

* :mod:`friwalk_verify.testing.strategies` -- initial states, poses, paths, δ families;
* :mod:`friwalk_verify.testing.assertions` -- ``assert_delta_verified``, ``assert_feasible``,
  ``assert_turn_demand_margin``, ``assert_trajectory_converges``, ``assert_batch_converges``;
* :mod:`friwalk_verify.testing.pytest_plugin` -- fixtures and the Hypothesis profiles
  ``friwalk-dev`` and ``friwalk-ci``.

Hypothesis is needed only for :mod:`~friwalk_verify.testing.strategies` (and the plugin).

Layer 9. May import: everything below it (ground floor up to ``ci``); not ``commands``.
"""

from friwalk_verify.testing.assertions import (
    assert_batch_converges,
    assert_delta_verified,
    assert_feasible,
    assert_trajectory_converges,
    assert_turn_demand_margin,
)

__all__ = [
    "assert_batch_converges",
    "assert_delta_verified",
    "assert_feasible",
    "assert_trajectory_converges",
    "assert_turn_demand_margin",
]
