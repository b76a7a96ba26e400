r"""The ``--out DIR`` of a sweep: a manifest and one file per finished chunk, written atomically.

Layout::

    DIR/manifest.json           {"format": 1, "digest": <SweepConfig.digest()>, "config": {...}}
    DIR/chunks/chunk-000007.npz one ChunkResult per finished chunk
    DIR/checks/check-0002.json  the certificates of one delta (when the sweep asks for them)

A file is written to a temporary name in the same directory and renamed into place
(``os.replace``), so a sweep interrupted at any instant leaves only whole chunk files (and
perhaps a temporary file, ignored and overwritten).  A directory whose manifest names another
digest is refused: stale chunks of a changed config are never reused.  A chunk file that does
not read back, or names another digest or index, counts as missing and is recomputed.
"""

from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path
from typing import Any

from friwalk_verify.errors import InvalidArgument
from friwalk_verify.sweep.chunk import ChunkResult
from friwalk_verify.sweep.config import SweepConfig

__all__ = ["ChunkStore", "atomic_write", "FORMAT"]

#: Version of the directory layout.
FORMAT = 1


def atomic_write(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename (never half a file)."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    return path


class ChunkStore:
    """The results directory of one sweep (see the module docstring).

    Parameters
    ----------
    out : path
        The directory (created if missing).
    config : SweepConfig
        The sweep; its :meth:`~SweepConfig.digest` must match an existing manifest.

    Raises
    ------
    InvalidArgument
        ``out`` is a file, or holds a sweep of another config.
    """

    def __init__(self, out: str | Path, config: SweepConfig) -> None:
        self.root = Path(out)
        self.digest = config.digest()
        if self.root.exists() and not self.root.is_dir():
            raise InvalidArgument("--out", str(self.root), "a directory")
        manifest = self.root / "manifest.json"
        if manifest.exists():
            try:
                found = json.loads(manifest.read_text(encoding="utf-8")).get("digest")
            except (OSError, ValueError, AttributeError):
                found = None
            if found != self.digest:
                raise InvalidArgument(
                    "--out", str(self.root),
                    f"a new directory, or one holding this sweep (its manifest names config "
                    f"{str(found)[:12]}, this config is {self.digest[:12]}; stale chunks are "
                    "never reused)")
        (self.root / "chunks").mkdir(parents=True, exist_ok=True)
        (self.root / "checks").mkdir(exist_ok=True)
        if not manifest.exists():
            text = json.dumps({"format": FORMAT, "digest": self.digest,
                               "config": config.to_dict()}, indent=2, sort_keys=True)
            atomic_write(manifest, (text + "\n").encode())

    def chunk_path(self, index: int) -> Path:
        """Where chunk ``index`` is stored."""
        return self.root / "chunks" / f"chunk-{index:06d}.npz"

    def check_path(self, index: int) -> Path:
        """Where the certificates of the ``index``-th distinct δ are stored."""
        return self.root / "checks" / f"check-{index:04d}.json"

    def load_chunk(self, index: int) -> ChunkResult | None:
        """The stored chunk, or ``None`` when missing or not a whole chunk of this sweep."""
        path = self.chunk_path(index)
        try:
            result = ChunkResult.from_bytes(path.read_bytes())
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
            return None
        if result.digest != self.digest or result.index != index:
            return None
        return result

    def save_chunk(self, result: ChunkResult) -> Path:
        """Store a finished chunk atomically."""
        return atomic_write(self.chunk_path(result.index), result.to_bytes())

    def load_check(self, index: int, delta: str) -> dict[str, Any] | None:
        """Stored certificates of δ number ``index`` (``None`` if missing or of another δ)."""
        try:
            data = json.loads(self.check_path(index).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if not isinstance(data, dict) or data.get("delta") != delta:
            return None
        return data

    def save_check(self, index: int, data: dict[str, Any]) -> Path:
        """Store the certificates of δ number ``index`` atomically."""
        text = json.dumps(data, indent=2, sort_keys=True) + "\n"
        return atomic_write(self.check_path(index), text.encode())
