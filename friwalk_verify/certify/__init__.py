"""Interval certificates with python-flint ``arb``, in five sub-wings of one concept each.

* :mod:`.interval`: the arb core (enclosures, branch and bound, level sets, counterexamples,
  the origin argument); the public internal API of the other sub-wings;
* :mod:`.theorem`: hypotheses, Lyapunov decrease, feasibility and gain of ``th:StabProof``;
* :mod:`.closed_loop`: the closed-loop certificate, the manifold, the arcs;
* :mod:`.approach`: the approach automaton's plans;
* :mod:`.band`: the band of the sampled controller as built.

Sub-wings import ``interval`` and ``theorem`` below them, never each other sideways.

Layer 3. May import: the ground floor, ``model`` and ``derivations``; python-flint and sympy
inside the modules that use them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

# from the sub-wings' own tables: the certificates and their makers
_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".approach": ("ApproachPlanCertificate", "certify_approach_plans"),
    ".band": ("BandCertificate", "certify_band"),
    ".closed_loop": ("ClosedLoopCertificate", "certify_closed_loop"),
    ".interval": ("SignCertificate", "certify_sign"),
    ".theorem": ("FeasibilityCertificate", "certify_feasibility", "GainCertificate",
                 "largest_feasible_gain", "check_hypotheses", "certify_negative"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .approach import ApproachPlanCertificate as ApproachPlanCertificate
    from .approach import certify_approach_plans as certify_approach_plans
    from .band import BandCertificate as BandCertificate
    from .band import certify_band as certify_band
    from .closed_loop import ClosedLoopCertificate as ClosedLoopCertificate
    from .closed_loop import certify_closed_loop as certify_closed_loop
    from .interval import SignCertificate as SignCertificate
    from .interval import certify_sign as certify_sign
    from .theorem import FeasibilityCertificate as FeasibilityCertificate
    from .theorem import GainCertificate as GainCertificate
    from .theorem import certify_feasibility as certify_feasibility
    from .theorem import certify_negative as certify_negative
    from .theorem import check_hypotheses as check_hypotheses
    from .theorem import largest_feasible_gain as largest_feasible_gain
