r"""The brake dynamics behind the kinematic model, and when the abstraction holds (issue 6).

* :mod:`.rolling` -- pure rolling: wheel speeds <-> ``(v, omega)``, eq. ``f2t``, the inertia;
* :mod:`.push` -- the user's push (constant, seeded noisy, a walking user who pushes harder
  when slowed);
* :mod:`.dynamics` -- the dynamic model with rolling/held wheels (eqs. ``WheelDynFinal3``,
  ``Brakes``, ``Brakes2``) integrated exactly between events;
* :mod:`.manoeuvre` -- one Turn Right versus the ideal circle, with its closed-form steady state;
* :mod:`.study` -- the ``b_max`` study (``friwalk-verify brakes``);
* :mod:`.closed_loop` -- the bang-bang controller on the dynamic model versus the kinematic one.

Layer 5. May import: the ground floor, ``model``, ``derivations``, ``certify`` and ``hybrid``.
"""

from __future__ import annotations

from friwalk_verify.brakes.closed_loop import TrackingComparison, closed_loop_comparison
from friwalk_verify.brakes.dynamics import BrakeModel, advance
from friwalk_verify.brakes.manoeuvre import (
    TurnResponse,
    required_friction_closed_form,
    steady_radius_ratio,
    turn_response,
)
from friwalk_verify.brakes.push import ConstantPush, NoisyPush, WalkingPush, walking_force
from friwalk_verify.brakes.record import DynamicRecord, DynamicState
from friwalk_verify.brakes.study import AbstractionStudy, abstraction_study, default_pushes

__all__ = [
    "BrakeModel",
    "DynamicRecord",
    "DynamicState",
    "advance",
    "TurnResponse",
    "turn_response",
    "steady_radius_ratio",
    "required_friction_closed_form",
    "ConstantPush",
    "NoisyPush",
    "WalkingPush",
    "walking_force",
    "TrackingComparison",
    "closed_loop_comparison",
    "AbstractionStudy",
    "abstraction_study",
    "default_pushes",
]
