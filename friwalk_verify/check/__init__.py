"""The check wing: ``verify`` a δ, its report, the report's rendering and its plots.

* :mod:`.verify` -- :func:`verify`: certificates in, one :class:`VerificationReport` out;
* :mod:`.report` -- the report object, JSON (the machine truth) and Markdown rendered from it;
* :mod:`.evidence` -- the simulation evidence on the report (sampled, never a proof);
* :mod:`.gain` -- the feasible and the proved gain of δ(k·l̃), typed certificates;
* :mod:`.text_report` -- the text report of ``check``, rendered from the same JSON;
* :mod:`.domain` -- a δ and a curvature bound checked against the domain, in the user's units;
* :mod:`.plot` -- the figures of ``check --report`` (they take a report, compute nothing).

Layer 6. May import: the ground floor, ``model``, ``derivations``, ``certify``, ``hybrid`` and
``brakes``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".plot": ("plot_delta", "plot_turn_demand", "plot_report_phase_portrait", "write_report"),
    ".report": ("VerificationReport", "render_outcome_table"),
    ".text_report": ("render_text",),
    ".verify": (
        "verify", "largest_feasible_gain", "check_curves", "check_phase_trajectories",
        "STABILITY_OBLIGATIONS",
    ),
    ".domain": ("check_curvature_on_domain", "check_real_on_domain"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .domain import check_curvature_on_domain as check_curvature_on_domain
    from .domain import check_real_on_domain as check_real_on_domain
    from .plot import plot_delta as plot_delta
    from .plot import plot_report_phase_portrait as plot_report_phase_portrait
    from .plot import plot_turn_demand as plot_turn_demand
    from .plot import write_report as write_report
    from .report import VerificationReport as VerificationReport
    from .report import render_outcome_table as render_outcome_table
    from .text_report import render_text as render_text
    from .verify import STABILITY_OBLIGATIONS as STABILITY_OBLIGATIONS
    from .verify import check_curves as check_curves
    from .verify import check_phase_trajectories as check_phase_trajectories
    from .verify import largest_feasible_gain as largest_feasible_gain
    from .verify import verify as verify
