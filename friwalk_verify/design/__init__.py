"""The design wing: from the walker's requirements to a certified member of a δ family.

* :mod:`.requirements` -- the walker and its requirements (:class:`DesignRequirements`);
* :mod:`.families` -- the families (built-in and a user's expression with named parameters);
* :mod:`.evaluate` -- what a worker runs: one certificate of one member;
* :mod:`.result` -- :class:`DesignResult` (JSON, Markdown, the ``friwalk.toml`` fragment);
* :mod:`.plot` -- the trade-off figure (takes a result, computes nothing);
* :mod:`.run` -- :func:`design`, the verb, on the Dask engine of ``sweep``.

The package object is itself callable, ``friwalk_verify.design(...)`` being :func:`.run.design`,
so that the verb and the wing may share the name ``design``.

Layer 9, beside ``testing``.  May import: ground floor, ``model``, ``certify``, ``check``,
``ci`` and ``sweep`` (its Dask client); dask/distributed and matplotlib only inside functions.
Not ``testing`` or ``commands``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import callable_wing, lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".requirements": ("DesignRequirements",),
    ".families": ("Family", "Parameter", "FAMILIES", "family"),
    ".evaluate": ("gain_task", "closed_loop_task", "band_task"),
    ".result": ("DesignResult", "Member", "OBJECTIVES"),
    ".plot": ("plot_design", "write_design_figure"),
    ".run": ("design", "make_family"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from .evaluate import band_task as band_task
    from .evaluate import closed_loop_task as closed_loop_task
    from .evaluate import gain_task as gain_task
    from .families import FAMILIES as FAMILIES
    from .families import Family as Family
    from .families import Parameter as Parameter
    from .families import family as family
    from .plot import plot_design as plot_design
    from .plot import write_design_figure as write_design_figure
    from .requirements import DesignRequirements as DesignRequirements
    from .result import OBJECTIVES as OBJECTIVES
    from .result import DesignResult as DesignResult
    from .result import Member as Member
    from .run import design as design
    from .run import make_family as make_family


callable_wing(__name__, "design")
