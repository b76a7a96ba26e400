"""MkDocs hook: publish the JSON Schemas shipped in the package as ``schema/NAME.json``.

The schemas live in ``friwalk_verify/schemas/`` (package data, so that an installed wheel has
them); the site serves byte-identical copies next to ``schema.md`` instead of a second set of
files under ``docs/``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["on_files"]


def on_files(files: Any, config: Any) -> Any:
    """MkDocs event: add ``schema/NAME.json`` for every ``friwalk_verify/schemas/NAME.json``."""
    from mkdocs.structure.files import File

    root = Path(config["config_file_path"]).resolve().parent
    for schema in sorted((root / "friwalk_verify" / "schemas").glob("*.json")):
        files.append(File.generated(config, f"schema/{schema.name}", content=schema.read_bytes()))
    return files
