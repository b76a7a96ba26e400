"""Output directories of the subcommands: checked before the work, defaults only at home.

``derive`` and ``figures`` regenerate files that are committed in the friwalk-verify checkout
(``proofs/``, ``figures/``).  Run from anywhere else, their default directory would overwrite
another project's files of the same name, so there the directory must be given explicitly.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from friwalk_verify._atomic import check_directory_target
from friwalk_verify.errors import InvalidArgument

__all__ = ["checkout_root", "output_directory", "progress_bar"]


def checkout_root() -> Path | None:
    """The friwalk-verify source checkout this package runs from, or ``None`` if installed."""
    root = Path(__file__).resolve().parents[2]  # <root>/friwalk_verify/commands/_output.py
    return root if (root / "pyproject.toml").is_file() and (root / ".git").exists() else None


def output_directory(flag: str, given: str | None, default: str) -> Path:
    """``given`` checked for writability; else ``default``, only inside the checkout itself.

    Raises :class:`~friwalk_verify.errors.InvalidArgument` naming ``flag`` when ``given`` is
    not writable, or when no directory is given outside the checkout.
    """
    if given is not None:
        return check_directory_target(flag, given)
    root = checkout_root()
    if root is None or Path.cwd().resolve() != root:
        where = f"the checkout {root}" if root else "a friwalk-verify source checkout"
        raise InvalidArgument(
            flag, None, f"an explicit {flag} DIR (the default {default}/ is written only from "
            f"{where}, so that it never overwrites another project's {default}/)"
        )
    return check_directory_target(flag, default)


class _Bar:
    """A tqdm bar on stderr driven by ``update(done, total)`` calls (display only)."""

    def __init__(self, desc: str | None, *, unit: str = "column") -> None:
        self._desc = desc
        self._unit = unit
        self._bar: Any = None

    def update(self, done: int, total: int) -> None:
        """Show ``done`` of ``total``."""
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=self._desc, unit=self._unit, file=sys.stderr,
                             leave=False)
        self._bar.total = total
        self._bar.n = done
        self._bar.refresh()

    def close(self) -> None:
        """Remove the bar from the terminal."""
        if self._bar is not None:
            self._bar.close()


def progress_bar(desc: str | None, *, unit: str = "column", show: bool | None = None
                 ) -> _Bar | None:
    """A progress bar on stderr (``None``, nothing printed, unless ``show``; by default when
    stderr is a terminal)."""
    if show is None:
        show = sys.stderr.isatty()
    return _Bar(desc, unit=unit) if show else None
