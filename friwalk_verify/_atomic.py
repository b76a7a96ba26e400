"""Output that never lies: checked targets, atomic files and report directories written as a unit.

Every file the toolkit writes goes through :func:`write_text` or :func:`write_bytes`: the data go to
a temporary file *in the target's directory*, and the temporary file is renamed over the target
with :func:`os.replace` (atomic on POSIX).  A reader therefore sees the old file or the new one,
never a mixture, and an interrupted run leaves the old file untouched and no temporary behind.
The promise is atomicity for readers, not durability across a power cut (no ``fsync``).

A report made of several files is staged in memory and committed by :func:`write_directory`:

* a directory that does not exist yet is built as a temporary sibling and renamed into place;
* an existing directory is updated file by file, **the manifest last**: the manifest (e.g.
  ``check.json``) is removed first and rewritten last, so an interrupted update never leaves new
  figures beside an old manifest that looks current.  Files of the directory that the report does
  not name are left alone (the directory may be the user's).

Targets are checked *before* the work starts (:func:`check_file_target`,
:func:`check_directory_target`) so that a read-only directory or ``/dev/full`` is an
:class:`~friwalk_verify.errors.InvalidArgument` in the first second, not after minutes of work.

Examples
--------
>>> import tempfile, pathlib
>>> with tempfile.TemporaryDirectory() as tmp:
...     target = check_file_target("--out", pathlib.Path(tmp) / "a.txt")
...     _ = write_text(target, "one\\n")
...     target.read_text()
'one\\n'
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

from friwalk_verify.errors import InvalidArgument

__all__ = [
    "check_file_target",
    "check_directory_target",
    "write_text",
    "write_bytes",
    "write_directory",
    "write_figure",
    "deferred_interrupts",
]


def _probe(name: str, given: object, directory: Path) -> None:
    """Create and remove a temporary file in ``directory``: the one honest writability test."""
    try:
        fd, probe = tempfile.mkstemp(prefix=".friwalk-probe-", dir=directory)
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise InvalidArgument(name, str(given), f"a writable location ({reason})") from None
    os.close(fd)
    os.unlink(probe)


def _existing_ancestor(path: Path) -> Path:
    for candidate in (path, *path.parents):
        if candidate.exists():
            return candidate
    return Path(".")  # pragma: no cover - "." always exists


def _check_target(name: str, path: str | os.PathLike[str], *, directory: bool) -> Path:
    """The checks of :func:`check_file_target` (``directory=False``) and
    :func:`check_directory_target` (``directory=True``): one shape, two kinds of target."""
    if not isinstance(path, str | os.PathLike) or not str(path).strip():
        raise InvalidArgument(name, path, "a directory path" if directory else "a file path")
    p = Path(path)
    if p.exists() and not (p.is_dir() if directory else p.is_file()):
        raise InvalidArgument(name, str(path), "a directory (this exists and is not one)"
                              if directory else "a regular file path (this is not a regular file)")
    home = _existing_ancestor(p) if directory else p.parent
    if not home.is_dir():
        raise InvalidArgument(name, str(path), f"a directory ({home} is not one)"
                              if directory else "a file in an existing directory")
    _probe(name, path, home)
    return p


def check_file_target(name: str, path: str | os.PathLike[str]) -> Path:
    """Return ``path`` as a :class:`~pathlib.Path` if a regular file can be written there.

    The parent directory must exist and accept a new file; an existing target must be a regular
    file (``/dev/full``, a directory or a FIFO are refused).  Raises
    :class:`~friwalk_verify.errors.InvalidArgument` naming ``name`` otherwise.
    """
    return _check_target(name, path, directory=False)


def check_directory_target(name: str, path: str | os.PathLike[str]) -> Path:
    """Return ``path`` as a :class:`~pathlib.Path` if a report directory can be written there.

    ``path`` must be an existing writable directory, or not exist with a writable existing
    directory as its nearest ancestor (it is created).  Raises
    :class:`~friwalk_verify.errors.InvalidArgument` naming ``name`` otherwise.
    """
    return _check_target(name, path, directory=True)


@contextlib.contextmanager
def deferred_interrupts() -> Iterator[None]:
    """Hold SIGINT back while the block runs (a commit is not cut in half); re-raise after.

    Outside the main thread (where signal handlers cannot be installed) this is a no-op.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: pending.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if pending:
        raise KeyboardInterrupt


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file in the same directory, then
    :func:`os.replace`); returns the path.  On any failure the target is untouched and the
    temporary file removed."""
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:  # no fsync: atomic for readers, not a durability
            handle.write(data)                  # promise (8 ms per file on this machine)
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return target


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """:func:`write_bytes` of ``text`` encoded as UTF-8."""
    return write_bytes(path, text.encode("utf-8"))


#: Metadata matplotlib would fill with the run's date and versions: left out, so that drawing
#: a figure again gives the same bytes.
FIGURE_METADATA: dict[str, dict[str, None]] = {
    "png": {"Software": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
    "svg": {"Date": None, "Creator": None},
}
#: Fixed salt of the ids in an SVG (matplotlib draws them at random otherwise).
SVG_HASH_SALT = "friwalk"


def figure_bytes(fig: Any, *, format: str = "png", dpi: float | None = None) -> bytes:
    """A matplotlib figure rendered in memory without run-dependent metadata
    (:data:`FIGURE_METADATA`): the same bytes on every run."""
    import io

    import matplotlib

    buffer = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": SVG_HASH_SALT}):
        fig.savefig(buffer, format=format, dpi=dpi, metadata=FIGURE_METADATA.get(format))
    return buffer.getvalue()


def write_figure(fig: Any, path: str | os.PathLike[str], *, dpi: float | None = None) -> Path:
    """The one figure writer: :func:`figure_bytes` (format from the suffix, default PNG),
    written atomically by :func:`write_bytes`; returns the path."""
    target = Path(path)
    return write_bytes(target, figure_bytes(fig, format=target.suffix.lstrip(".") or "png",
                                            dpi=dpi))


def write_directory(
    path: str | os.PathLike[str],
    files: Mapping[str, bytes],
    *,
    manifest: str,
    stale: Iterable[str] = (),
) -> Path:
    """Commit a report directory as a unit (see the module docstring); returns the directory.

    Parameters
    ----------
    path : path-like
        The report directory (created if missing, with missing parents).
    files : mapping of str to bytes
        File name (no directory part) -> content; must include ``manifest``.
    manifest : str
        The file written last (and removed first when updating an existing directory).
    stale : iterable of str
        Names of files of an earlier run that this run does not produce: removed with the
        manifest, so that they cannot be mistaken for this run's output.
    """
    if manifest not in files:
        raise ValueError(f"manifest {manifest!r} is not among the files")
    for name in files:
        if Path(name).name != name or name in ("", ".", ".."):
            raise ValueError(f"report file name {name!r} must be a plain file name")
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        for name, data in files.items():
            write_bytes(staging / name, data)
        os.chmod(staging, 0o755)
        with deferred_interrupts():
            if not target.exists():
                os.rename(staging, target)
                return target
            (target / manifest).unlink(missing_ok=True)
            for name in stale:
                if name not in files and Path(name).name == name:
                    (target / name).unlink(missing_ok=True)
            for name in files:
                if name != manifest:
                    os.replace(staging / name, target / name)
            os.replace(staging / manifest, target / manifest)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
    return target
