"""Locating and reading the project file: bounded, strict UTF-8, errors with file and line.

:func:`find_project_file` picks ``friwalk.toml`` or a ``pyproject.toml`` with a
``[tool.friwalk-verify]`` table; :func:`read_project_text` reads at most
:data:`MAX_CONFIG_BYTES` (``--config /dev/zero`` ends at once) and reports invalid UTF-8 with its
line.  Validation of the content is :mod:`friwalk_verify.ci.config`.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.toml_config import MAX_CONFIG_BYTES, ConfigError, read_toml_text

__all__ = ["ConfigError", "MAX_CONFIG_BYTES", "find_project_file", "read_project_text"]


def read_project_text(path: str | Path) -> str:
    """The UTF-8 text of a project file, read with a bound of :data:`MAX_CONFIG_BYTES`
    (:func:`friwalk_verify.toml_config.read_toml_text`).

    Raises :class:`ConfigError` (with the line) for invalid UTF-8, and
    :class:`~friwalk_verify.errors.InvalidArgument` for an unreadable or too large file.
    """
    return read_toml_text(path, name="--config")


def find_project_file(directory: str | Path = ".") -> Path:
    """``friwalk.toml`` if present, else a ``pyproject.toml`` with ``[tool.friwalk-verify]``."""
    d = Path(directory)
    if (d / "friwalk.toml").is_file():
        return d / "friwalk.toml"
    pyproject = d / "pyproject.toml"
    if pyproject.is_file():
        try:
            data = tomllib.loads(read_project_text(pyproject))
        except (InvalidArgument, tomllib.TOMLDecodeError, RecursionError):
            return pyproject  # load_project reports what is wrong with it
        tool = data.get("tool", {})
        if isinstance(tool, Mapping) and "friwalk-verify" in tool:
            return pyproject
    raise InvalidArgument(
        "--config", None,
        f"a friwalk.toml or a pyproject.toml with [tool.friwalk-verify] in {d.resolve()}",
    )
