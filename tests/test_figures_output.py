"""``make_figures`` and ``friwalk-verify figures``: all figures, PNG + PDF, identical bytes.

Two runs on one machine give identical bytes.  Across CPUs (numpy's SIMD dispatch, libm) a
figure may move by a level in a few antialiased pixels, so the committed ``docs/figures/*.png``
(made by ``make docs-figures`` on some machine) are compared with a fresh run by a pixel
tolerance (issue 19): same size, and at most :data:`PIXEL_FRACTION` (0.1 %) of the pixels differ
by more than :data:`PIXEL_LEVELS` (2 of 255) in any channel.  Measured: regenerated here, with
numpy's dispatch native or limited to its baseline, eight of the nine PNGs are byte-identical to
the committed ones and ``BrakeAuthority.png`` differs in 41 of 688,500 pixels by one level.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from friwalk_verify.cli import main
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.figures import EXTRA_FIGURES, FIGURES, make_figures

ROOT = Path(__file__).resolve().parent.parent
PIXEL_FRACTION = 1e-3  # of the pixels may differ from the committed PNG by more than ...
PIXEL_LEVELS = 2  # ... this many levels (of 255) in some channel

PAPER_FIGURES = ["rf", "PhasePortBicchi", "PhasePortTurning", "Boundaries", "VarDelta",
                 "ExampleStab", "PathVehicle", "Errors"]


def test_every_paper_figure_is_registered() -> None:
    assert list(FIGURES) == PAPER_FIGURES
    assert list(EXTRA_FIGURES) == ["BrakeAuthority"]


@pytest.mark.slow
def test_figures_command_is_byte_identical_twice(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    first, second = tmp_path / "a", tmp_path / "b"
    status = main(["figures", "--out", str(first)])
    assert main(["figures", "--out", str(second)]) == status
    assert status == 0
    capsys.readouterr()
    for name in [*PAPER_FIGURES, *EXTRA_FIGURES]:
        for ext in ("png", "pdf"):
            a, b = first / f"{name}.{ext}", second / f"{name}.{ext}"
            assert a.stat().st_size > 1000
            assert a.read_bytes() == b.read_bytes(), f"{name}.{ext} differs between runs"
        assert (first / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (first / f"{name}.pdf").read_bytes()[:5] == b"%PDF-"
        assert b"CreationDate" not in (first / f"{name}.pdf").read_bytes()
        committed = ROOT / "docs" / "figures" / f"{name}.png"
        if committed.exists():
            assert_png_close(first / f"{name}.png", committed)


def _pixels(path: Path):
    import numpy as np
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA"), dtype=np.int16)


def assert_png_close(actual: Path, expected: Path) -> None:
    """The documented pixel tolerance (module docstring)."""
    a, b = _pixels(actual), _pixels(expected)
    assert a.shape == b.shape, f"{actual.name}: size {a.shape} vs committed {b.shape}"
    off = (abs(a - b).max(axis=2) > PIXEL_LEVELS).mean()
    assert off <= PIXEL_FRACTION, (
        f"{actual.name}: {off:.2%} of the pixels differ from docs/figures/ by more than "
        f"{PIXEL_LEVELS} levels (tolerance {PIXEL_FRACTION:.1%}): make docs-figures")


def test_the_pixel_tolerance_accepts_a_level_and_rejects_a_line(tmp_path: Path) -> None:
    import numpy as np
    from PIL import Image

    base = np.full((200, 300, 4), 255, dtype=np.uint8)
    base[100, 20:280, :3] = 0  # a black line
    Image.fromarray(base).save(tmp_path / "a.png")
    near = base.copy()
    near[::7, ::5, 0] = 254  # one level on 2.9 % of the pixels
    Image.fromarray(near).save(tmp_path / "b.png")
    assert_png_close(tmp_path / "b.png", tmp_path / "a.png")
    moved = base.copy()
    moved[100, 20:280, :3] = 255
    moved[101, 20:280, :3] = 0  # the line one pixel lower: 0.87 % of the pixels
    Image.fromarray(moved).save(tmp_path / "c.png")
    with pytest.raises(AssertionError, match="differ from docs/figures/"):
        assert_png_close(tmp_path / "c.png", tmp_path / "a.png")
    Image.fromarray(base[:100]).save(tmp_path / "d.png")
    with pytest.raises(AssertionError, match="size"):
        assert_png_close(tmp_path / "d.png", tmp_path / "a.png")


def test_make_figures_returns_paths_and_rejects_unknown_names(tmp_path: Path) -> None:
    out = make_figures(tmp_path, ["PhasePortTurning"])
    png, pdf = out["PhasePortTurning"]
    assert png == tmp_path / "PhasePortTurning.png" and pdf.exists()
    with pytest.raises(InvalidArgument) as info:
        make_figures(tmp_path, ["Nope"])
    assert info.value.name == "figure"


def test_plot_functions_accept_an_axes() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from friwalk_verify.figures.partition import boundary_partition, plot_boundary_partition

    fig, ax = plt.subplots()
    assert plot_boundary_partition(boundary_partition(grid=41), ax=ax) is ax
    plt.close(fig)


