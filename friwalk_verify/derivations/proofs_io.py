"""Write ``proofs/`` and compare a directory with a fresh regeneration (issue 2, item 4)."""

from __future__ import annotations

from pathlib import Path

from friwalk_verify.derivations.obligation import Obligation
from friwalk_verify.derivations.registry import derive_all, status_differences
from friwalk_verify.derivations.render import render_index, render_obligation

__all__ = ["render_all", "write_proofs", "check_proofs", "compare"]

INDEX = "README.md"


def render_all(obligations: tuple[Obligation, ...]) -> dict[str, str]:
    """File name -> content, sorted by file name."""
    files = {f"{ob.id}.md": render_obligation(ob) for ob in obligations}
    files[INDEX] = render_index(obligations)
    return dict(sorted(files.items()))


def write_proofs(
    out_dir: str | Path, obligations: tuple[Obligation, ...] | None = None
) -> tuple[Obligation, ...]:
    """Regenerate ``out_dir``: one ``<id>.md`` per obligation and ``README.md`` (UTF-8, LF)."""
    obligations = derive_all() if obligations is None else obligations
    from friwalk_verify._atomic import write_directory

    files = {name: text.encode("utf-8") for name, text in render_all(obligations).items()}
    # README.md (the index of the run) is the manifest: removed first, written last
    write_directory(Path(out_dir), files, manifest="README.md")
    return obligations


def _first_difference(old: str, new: str) -> str:
    a, b = old.splitlines(), new.splitlines()
    for i, (x, y) in enumerate(zip(a, b, strict=False), 1):
        if x != y:
            return f"line {i}: committed {x[:70]!r} vs fresh {y[:70]!r}"
    return f"length: committed {len(a)} lines vs fresh {len(b)} lines"


def compare(directory: str | Path, obligations: tuple[Obligation, ...]) -> list[str]:
    """Differences between ``directory`` and the rendering of ``obligations`` (files only)."""
    d = Path(directory)
    if not d.is_dir():
        return [f"{d}: no such directory (run `friwalk-verify derive --out {d}`)"]
    fresh = render_all(obligations)
    diffs = []
    for name, text in fresh.items():
        path = d / name
        if not path.is_file():
            diffs.append(f"{name}: missing")
            continue
        committed = path.read_bytes()
        if committed != text.encode("utf-8"):
            where = _first_difference(committed.decode("utf-8", "replace"), text)
            diffs.append(f"{name}: differs ({where})")
    for path in sorted(d.glob("*.md")):
        if path.name not in fresh:
            diffs.append(f"{path.name}: not produced by the derivations")
    return diffs


def check_proofs(
    directory: str | Path, obligations: tuple[Obligation, ...] | None = None
) -> list[str]:
    """All differences: statuses against the recorded ones, then files against ``directory``."""
    obligations = derive_all() if obligations is None else obligations
    return status_differences(obligations) + compare(directory, obligations)
