"""The check wing: ``verify`` a δ, its report, the report's rendering and its plots.

* :mod:`.verify` -- :func:`verify`: certificates in, one :class:`VerificationReport` out;
* :mod:`.report` -- the report object, JSON (the machine truth) and Markdown rendered from it;
* :mod:`.domain` -- a δ and a curvature bound checked against the domain, in the user's units;
* :mod:`.plot` -- the figures of ``check --report`` (they take a report, compute nothing).

Layer 6. May import: the ground floor, ``model``, ``derivations``, ``certify``, ``hybrid`` and
``brakes``.
"""

from __future__ import annotations

from friwalk_verify._lazy import lazy_exports

_EXPORTS = {
    "plot_delta": ".plot",
    "plot_turn_demand": ".plot",
    "plot_phase_portrait": ".plot",
    "write_report": ".plot",
    "VerificationReport": ".report",
    "render_outcome_table": ".report",
    "verify": ".verify",
    "largest_feasible_gain": ".verify",
    "check_curves": ".verify",
    "check_phase_trajectories": ".verify",
    "check_curvature_on_domain": ".domain",
    "check_real_on_domain": ".domain",
    "STABILITY_OBLIGATIONS": ".verify",
}

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
