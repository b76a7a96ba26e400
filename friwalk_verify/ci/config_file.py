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
from typing import Final

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.toml_config import ConfigError

__all__ = ["ConfigError", "MAX_CONFIG_BYTES", "find_project_file", "read_project_text"]


#: Largest project file read (bytes): ``--config /dev/zero`` must not read without bound.
MAX_CONFIG_BYTES: Final = 1 << 20


def read_project_text(path: str | Path) -> str:
    """The UTF-8 text of a project file, read with a bound of :data:`MAX_CONFIG_BYTES`.

    Raises :class:`ConfigError` (with the line) for invalid UTF-8, and
    :class:`~friwalk_verify.errors.InvalidArgument` for an unreadable or too large file.
    """
    p = Path(path)
    try:
        with open(p, "rb") as handle:
            raw = handle.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise InvalidArgument("--config", str(p), f"a readable file ({exc.strerror})") from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise InvalidArgument("--config", str(p),
                              f"a project file of at most {MAX_CONFIG_BYTES} bytes")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise ConfigError("text", raw[exc.start:exc.start + 4], f"UTF-8 text (byte "
                          f"{exc.start}: {exc.reason})", file=str(p), line=line) from None


def find_project_file(directory: str | Path = ".") -> Path:
    """``friwalk.toml`` if present, else a ``pyproject.toml`` with ``[tool.friwalk-verify]``."""
    d = Path(directory)
    if (d / "friwalk.toml").is_file():
        return d / "friwalk.toml"
    pyproject = d / "pyproject.toml"
    if pyproject.is_file():
        try:
            data = tomllib.loads(read_project_text(pyproject))
        except (InvalidArgument, tomllib.TOMLDecodeError):
            return pyproject  # load_project reports what is wrong with it
        tool = data.get("tool", {})
        if isinstance(tool, Mapping) and "friwalk-verify" in tool:
            return pyproject
    raise InvalidArgument(
        "--config", None,
        f"a friwalk.toml or a pyproject.toml with [tool.friwalk-verify] in {d.resolve()}",
    )
