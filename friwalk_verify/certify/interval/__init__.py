"""The interval core of the certificates: python-flint ``arb`` enclosures and what is built on them.

* :mod:`.arithmetic`: intervals with exact arb endpoints and their operations;
* :mod:`.functions`: the elementary functions of intervals (the table ``UNARY``);
* :mod:`.enclosure`: enclosures of sympy trees (natural extension ∩ mean-value form), including
  ``Abs``, ``sign``, ``Min``, ``Max`` and their piecewise derivatives;
* :mod:`.branch_and_bound`: certified maxima, sign certificates;
* :mod:`.level_set`: where a certified objective exceeds a level (infeasible intervals);
* :mod:`.counterexample`: independent (sympy ``evalf``) confirmation of every counterexample;
* :mod:`.sides`: the two sides of the origin, l = ±t with t > 0;
* :mod:`.origin`: the sign next to the origin from the leading Taylor term.

Sub-wing of ``certify`` (layer 3), the lowest. May import: the ground floor, ``model`` and
``derivations``; python-flint and sympy inside the modules that use them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".branch_and_bound": (
        "Objective", "signed", "abs_max", "maximise", "Maximum", "certify_sign", "SignCertificate",
        "MAX_PRECISION",
    ),
    ".counterexample": (
        "PointValue", "evaluate_at", "undefined_at", "exact_number", "DIGITS", "CONFIRMATION",
    ),
    ".enclosure": (
        "Interval", "UNDEFINED", "compile_enclosure", "RealFunction", "box", "Unsupported",
        "working_precision",
    ),
    ".level_set": ("LevelSet", "level_set"),
    ".origin": ("OriginSign", "sign_near_origin", "PIECEWISE"),
    ".sides": ("Side", "sides_of"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .branch_and_bound import MAX_PRECISION as MAX_PRECISION
    from .branch_and_bound import Maximum as Maximum
    from .branch_and_bound import Objective as Objective
    from .branch_and_bound import SignCertificate as SignCertificate
    from .branch_and_bound import abs_max as abs_max
    from .branch_and_bound import certify_sign as certify_sign
    from .branch_and_bound import maximise as maximise
    from .branch_and_bound import signed as signed
    from .counterexample import CONFIRMATION as CONFIRMATION
    from .counterexample import DIGITS as DIGITS
    from .counterexample import PointValue as PointValue
    from .counterexample import evaluate_at as evaluate_at
    from .counterexample import exact_number as exact_number
    from .counterexample import undefined_at as undefined_at
    from .enclosure import UNDEFINED as UNDEFINED
    from .enclosure import Interval as Interval
    from .enclosure import RealFunction as RealFunction
    from .enclosure import Unsupported as Unsupported
    from .enclosure import box as box
    from .enclosure import compile_enclosure as compile_enclosure
    from .enclosure import working_precision as working_precision
    from .level_set import LevelSet as LevelSet
    from .level_set import level_set as level_set
    from .origin import PIECEWISE as PIECEWISE
    from .origin import OriginSign as OriginSign
    from .origin import sign_near_origin as sign_near_origin
    from .sides import Side as Side
    from .sides import sides_of as sides_of
