"""The band of the sampled controller as built: a certified invariant set and its attraction.

* :mod:`.step_map`: the one-sample map of the sampled law with its disturbances, tabled;
* :mod:`.certificate`: the invariant set B (closure) and the attraction into it;
* :mod:`.search`: :func:`certify_band` over a domain, and its defaults.

Sub-wing of ``certify`` (layer 3). May import: the ground floor, ``model``, ``derivations`` and
``certify.interval``.
"""

from __future__ import annotations

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".certificate": ("BandCertificate", "closure", "attraction", "RangeTable", "decide"),
    ".step_map": ("BandSettings", "StepTables", "build_tables", "down", "up", "CODE",
                  "MAX_QUEUE"),
    ".search": ("certify_band", "DEFAULT_DOMAIN", "DEFAULT_LIMIT"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
