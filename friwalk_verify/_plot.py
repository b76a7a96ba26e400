"""Drawing figures with byte-identical output: a fixed style; the bytes are written by the one
figure writer, :func:`friwalk_verify._atomic.write_figure` (no timestamps, no tool versions)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["STYLE", "style", "new_axes", "figure_axes", "save", "png_bytes", "math_label"]

#: The rc parameters every figure is drawn with (independent of the user's matplotlibrc).
STYLE: dict[str, Any] = {
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.grid": False,
    "lines.linewidth": 1.2,
    "figure.constrained_layout.use": True,
    "pdf.fonttype": 42,
    "svg.hashsalt": "friwalk",
    "path.simplify": False,
}


@contextmanager
def style() -> Iterator[None]:
    """matplotlib's defaults plus :data:`STYLE`, on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with plt.style.context("default"), matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        yield


def math_label(expr: Any, *, limit: int = 200) -> str | None:
    """``expr`` (a sympy expression in ``l``) as matplotlib mathtext, ``l`` drawn as l̃.

    ``None`` when the LaTeX is longer than ``limit`` characters or mathtext cannot parse it
    (the caller then falls back to plain text).

    Examples
    --------
    >>> import sympy
    >>> l = sympy.Symbol("l", real=True)
    >>> print(math_label(sympy.pi / 2 * sympy.tanh(l)))
    $\\frac{\\pi \\tanh{\\left(\\tilde{l} \\right)}}{2}$
    """
    import sympy
    from matplotlib.mathtext import MathTextParser

    names = {s: r"\tilde{l}" for s in expr.free_symbols if getattr(s, "name", "") == "l"}
    tex = sympy.latex(expr, symbol_names=names)
    tex = tex.replace(r"\operatorname{sign}", r"\mathrm{sign}")
    if len(tex) > limit:
        return None
    try:
        MathTextParser("path").parse(f"${tex}$")
    except Exception:  # mathtext covers a subset of LaTeX: fall back to plain text
        return None
    return f"${tex}$"


def new_axes(ax: Any = None, *, ncols: int = 1, size: tuple[float, float] = (4.5, 3.4)) -> Any:
    """``ax`` if given, else fresh axes on a new figure (a tuple of them when ``ncols > 1``)."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, ncols, figsize=(size[0] * ncols, size[1]))
    return tuple(axes) if ncols > 1 else axes


def figure_axes(ax: Any = None, *, size: tuple[float, float] = (6.0, 3.6)) -> Any:
    """``ax`` if given, else axes on a new :class:`matplotlib.figure.Figure` (no pyplot state)."""
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=size).subplots()


def png_bytes(fig: Any, *, dpi: float | None = None) -> bytes:
    """The PNG of ``fig`` with no ``Software`` metadata (the same bytes on every run), for a
    report directory written as a unit (:func:`friwalk_verify._atomic.figure_bytes`)."""
    from friwalk_verify._atomic import figure_bytes

    return figure_bytes(fig, format="png", dpi=dpi)


def save(plot: Callable[[], Any], out_dir: Path, name: str) -> tuple[Path, Path]:
    """Draw with ``plot()`` (returning any artist or axes) and write ``name.png``/``name.pdf``.

    PNG metadata drops the ``Software`` key; PDF metadata drops the dates, producer and creator,
    so that regenerating a figure gives the same bytes; each file is written atomically
    (:func:`friwalk_verify._atomic.write_figure`).
    """
    import matplotlib.pyplot as plt

    from friwalk_verify._atomic import write_figure

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with style():
        handles = plot()
        first = handles[0] if isinstance(handles, tuple | list) else handles
        fig = first.figure if hasattr(first, "figure") else plt.gcf()
        png, pdf = out_dir / f"{name}.png", out_dir / f"{name}.pdf"
        write_figure(fig, png)
        write_figure(fig, pdf)
        plt.close(fig)
    return png, pdf
