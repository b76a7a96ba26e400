"""Planned paths: :class:`Path` from :func:`Line`, :func:`Arc` and :func:`Clothoid` segments,
its projection onto Frenet coordinates (a start pose checked by :func:`check_pose`), and the
canned :func:`generic_path` of the paper."""

from friwalk_verify.model.paths.generic import GENERIC_START_POSE, generic_path
from friwalk_verify.model.paths.path import MAX_POSE_THETA, MAX_POSE_XY, Path, check_pose
from friwalk_verify.model.paths.segments import Arc, Clothoid, Line, Segment

__all__ = ["Path", "Segment", "Line", "Arc", "Clothoid", "generic_path", "GENERIC_START_POSE",
           "check_pose", "MAX_POSE_XY", "MAX_POSE_THETA"]
