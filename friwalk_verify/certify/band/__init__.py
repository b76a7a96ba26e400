"""The band of the sampled controller as built: a certified invariant set and its attraction.

* :mod:`.step_map`: the one-sample map of the sampled law with its disturbances, tabled, and
  :class:`~.step_map.BandSettings` (the six
  :class:`~friwalk_verify.model.controller_settings.ControllerSettings` checked against the
  certificate's limits);
* :mod:`.visited`: the cells a forward closure has reached;
* :mod:`.certificate`: the invariant set B (closure) and the attraction into it;
* :mod:`.search`: :func:`certify_band` over a domain, and its defaults.

Sub-wing of ``certify`` (layer 3). May import: the ground floor, ``model``, ``derivations`` and
``certify.interval``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".certificate": ("BandCertificate", "closure", "attraction", "RangeTable", "decide"),
    ".step_map": ("BandSettings", "StepTables", "build_tables", "down", "up", "CODE",
                  "MAX_QUEUE"),
    ".search": ("certify_band", "DEFAULT_DOMAIN", "DEFAULT_LIMIT"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .certificate import BandCertificate as BandCertificate
    from .certificate import RangeTable as RangeTable
    from .certificate import attraction as attraction
    from .certificate import closure as closure
    from .certificate import decide as decide
    from .search import DEFAULT_DOMAIN as DEFAULT_DOMAIN
    from .search import DEFAULT_LIMIT as DEFAULT_LIMIT
    from .search import certify_band as certify_band
    from .step_map import CODE as CODE
    from .step_map import MAX_QUEUE as MAX_QUEUE
    from .step_map import BandSettings as BandSettings
    from .step_map import StepTables as StepTables
    from .step_map import build_tables as build_tables
    from .step_map import down as down
    from .step_map import up as up
