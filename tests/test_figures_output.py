"""``make_figures`` and ``friwalk-verify figures``: all figures, PNG + PDF, identical bytes."""

from __future__ import annotations

from pathlib import Path

import pytest

from friwalk_verify.cli import main
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.figures import EXTRA_FIGURES, FIGURES, make_figures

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


