"""Planned paths: :class:`Path` from :func:`Line`, :func:`Arc` and :func:`Clothoid` segments,
its projection onto Frenet coordinates, and the canned :func:`generic_path` of the paper."""

from friwalk_verify.model.paths.generic import GENERIC_START_POSE, generic_path
from friwalk_verify.model.paths.path import Path
from friwalk_verify.model.paths.segments import Arc, Clothoid, Line, Segment

__all__ = ["Path", "Segment", "Line", "Arc", "Clothoid", "generic_path", "GENERIC_START_POSE"]
