r"""Symbolic derivations of the paper's model, each a named obligation (issue 2).

Every result the toolkit relies on is *derived* here with sympy from the Cartesian unicycle
(paper, eq. ``kin``) rather than restated, checked by ``simplify(lhs - rhs) == 0``, and given a
:class:`~friwalk_verify.outcomes.Status`.  The obligations are regenerated into ``proofs/`` by
``friwalk-verify derive`` (see :mod:`friwalk_verify.derivations.proofs_io`).

Importing this package is cheap: sympy is imported by the submodules only.

The fixed prose of each obligation (titles, statements, methods, reasons, the arguments of the
argued results) is its catalogue ``statements/<id>.toml``; the deriving module decides the
results and supplies what it computes, and :mod:`friwalk_verify.derivations.prose` joins the two
(one rule each for an identity, a witness and a status decided by the code).

Entry points
------------
* :func:`derive_all` -- every obligation, in id order;
* :func:`write_proofs` -- render them into a directory;
* :func:`check_proofs` -- the differences between a directory and a fresh regeneration.

Small reusable results (used by the certification code):

* :func:`friwalk_verify.derivations.feasibility.turn_demand_expression`
* :func:`friwalk_verify.derivations.lyapunov.manifold_lyapunov_derivative`
* :func:`friwalk_verify.derivations.lyapunov.controlled_branch_lyapunov_derivatives`

Layer 2. May import: the ground floor and ``model``; sympy (this is the symbolic wing).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from friwalk_verify.derivations.obligation import Obligation

__all__ = ["derive_all", "write_proofs", "check_proofs"]


def derive_all() -> tuple[Obligation, ...]:
    """Run every derivation; the obligations sorted by id."""
    from friwalk_verify.derivations.registry import derive_all as _derive_all

    return _derive_all()


def write_proofs(out_dir: str | Path) -> tuple[Obligation, ...]:
    """Regenerate ``out_dir`` (one Markdown file per obligation plus ``README.md``)."""
    from friwalk_verify.derivations.proofs_io import write_proofs as _write

    return _write(out_dir)


def check_proofs(directory: str | Path) -> list[str]:
    """Differences between ``directory`` and a fresh regeneration (empty list: none)."""
    from friwalk_verify.derivations.proofs_io import check_proofs as _check

    return _check(directory)
