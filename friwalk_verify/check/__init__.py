"""The check wing: ``verify`` a δ, its report, the report's rendering and its plots.

* :mod:`.verify` -- :func:`verify`: certificates in, one :class:`VerificationReport` out;
* :mod:`.report` -- the report object, JSON (the machine truth) and Markdown rendered from it;
* :mod:`.domain` -- a δ and a curvature bound checked against the domain, in the user's units;
* :mod:`.plot` -- the figures of ``check --report`` (they take a report, compute nothing).

Layer 6. May import: the ground floor, ``model``, ``derivations``, ``certify``, ``hybrid`` and
``brakes``.
"""

from __future__ import annotations

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".plot": ("plot_delta", "plot_turn_demand", "plot_phase_portrait", "write_report"),
    ".report": ("VerificationReport", "render_outcome_table"),
    ".verify": (
        "verify", "largest_feasible_gain", "check_curves", "check_phase_trajectories",
        "STABILITY_OBLIGATIONS",
    ),
    ".domain": ("check_curvature_on_domain", "check_real_on_domain"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
