"""The interval core of the certificates: python-flint ``arb`` enclosures and what is built on them.

* :mod:`.arithmetic`: intervals with exact arb endpoints and their operations;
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

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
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

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
