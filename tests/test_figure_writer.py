"""One figure writer (``_atomic.write_figure``): atomic, with no run-dependent metadata, and the
only place in the package where matplotlib saves a figure."""

from __future__ import annotations

from pathlib import Path

import friwalk_verify
from friwalk_verify._atomic import figure_bytes, write_figure

PACKAGE = Path(friwalk_verify.__file__).resolve().parent


def _figure():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(2, 1.5))
    fig.subplots().plot([0, 1, 2], [0, 1, 0])
    return fig


def test_every_figure_is_saved_by_the_one_writer() -> None:
    users = sorted(str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
                   if ".savefig(" in p.read_text())
    assert users == ["_atomic.py"]


def test_write_figure_gives_the_same_bytes_and_leaves_no_temporary_file(tmp_path: Path) -> None:
    for suffix in ("png", "pdf"):
        a = write_figure(_figure(), tmp_path / f"a.{suffix}")
        b = write_figure(_figure(), tmp_path / f"b.{suffix}", dpi=None)
        assert a.read_bytes() == b.read_bytes() == figure_bytes(_figure(), format=suffix)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.pdf", "a.png", "b.pdf", "b.png"]
    pdf = (tmp_path / "a.pdf").read_bytes()
    assert b"CreationDate" not in pdf and b"Producer" not in pdf
    assert b"Software" not in (tmp_path / "a.png").read_bytes()[:200]


def test_write_figure_replaces_an_existing_file_whole(tmp_path: Path) -> None:
    target = tmp_path / "f.png"
    target.write_bytes(b"old")
    write_figure(_figure(), target, dpi=50)
    data = target.read_bytes()
    assert data.startswith(b"\x89PNG") and data == figure_bytes(_figure(), dpi=50)
