r"""The result of a sweep: one row of statistics per cell, as a frozen table.

Per cell, over its ``n`` runs (:class:`~friwalk_verify.sweep.chunk.ChunkResult` arrays joined in
block order), with the walker's ``R`` and the cell's speed ``v``:

* ``converged_fraction`` = converged / n;
* time to converge in s, ``t = tau R / |v|`` (``conventions.normalise_time`` inverted), and
  length in m, ``s = tau R`` (``conventions.normalise_distance`` inverted): quantiles 0.5,
  0.9, 0.99 and the maximum over the converged runs (``nan`` when none converged);
* switches: mean and maximum over all runs;
* sampled mode: ``band_l_max``, ``band_theta_max`` (the largest final-window band of a
  converged run) and the steady-state switch rate in Hz, ``rate_tau |v| / R`` (mean, max over
  converged runs); ``nan`` in exact mode;
* ``turn_demand_max``: ``max |u_eq|``, ``u_eq = delta' sin delta`` (``eq:ueq``, straight path),
  on 20,001 points of the states' ``l_range`` (sampled, not a certificate);
* with ``check = true``: ``check_verdict``, ``check_feasible`` and the certified
  ``turn_demand_bound`` of :func:`friwalk_verify.verify`.

``status`` says how the simulation numbers were obtained: always ``"sampled evidence"``.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from friwalk_verify.conventions import WalkerParameters, normalise_distance, normalise_time
from friwalk_verify.outcomes import Serialised, Status
from friwalk_verify.sweep.chunk import ChunkResult
from friwalk_verify.sweep.config import CHECK_COLUMNS, STAT_COLUMNS, SweepConfig
from friwalk_verify.sweep.plan import Cell

__all__ = ["SweepResult", "cell_row", "check_columns", "columns", "turn_demand_max",
           "QUANTILES"]

QUANTILES = (0.5, 0.9, 0.99)


def _quantiles(x: np.ndarray) -> list[float]:
    if x.size == 0:
        return [math.nan] * (len(QUANTILES) + 1)
    return [float(v) for v in np.quantile(x, QUANTILES)] + [float(np.max(x))]


def _max(x: np.ndarray) -> float:
    return float(np.max(x)) if x.size and not np.all(np.isnan(x)) else math.nan


def turn_demand_max(delta: str, l_range: tuple[float, float], n: int = 20_001) -> float:
    """``max |delta'(l) sin delta(l)|`` on ``n`` points of ``l_range`` (sampled evidence)."""
    from friwalk_verify.model.turn_demand import max_turn_demand
    from friwalk_verify.sweep.chunk import delta_of

    return max_turn_demand(delta_of(delta), l_range, n=n)[0]


def cell_row(cell: Cell, chunks: Sequence[ChunkResult], config: SweepConfig,
             demand: float) -> tuple[Any, ...]:
    """The parameters and statistics of one cell from its chunks (in block order; see the
    module docstring), without the check columns."""
    def join(name: str) -> np.ndarray:
        return np.concatenate([getattr(c, name) for c in chunks])

    conv = join("converged")
    tau = join("time")[conv]
    params = _walker(config, cell.speed)
    per_s = float(normalise_time(1.0, params))  # tau per second
    per_m = float(normalise_distance(1.0, params))  # tau per metre
    switches = join("switches")
    band_l, band_t = join("band_l")[conv], join("band_theta")[conv]
    rate_hz = join("switch_rate")[conv] * per_s
    n = int(conv.size)
    row: list[Any] = [cell.index, cell.rate, cell.speed, config.mode, n,
                      int(np.count_nonzero(conv)), float(np.count_nonzero(conv) / n)]
    row += _quantiles(tau / per_s) + _quantiles(tau / per_m)
    row += [float(np.mean(switches)), int(np.max(switches)), _max(band_l), _max(band_t),
            float(np.mean(rate_hz)) if rate_hz.size and not np.all(np.isnan(rate_hz))
            else math.nan, _max(rate_hz), demand]
    return tuple(v for _, v in cell.values) + tuple(row)


def check_columns(check: Mapping[str, Any]) -> tuple[Any, ...]:
    """The check columns of a row from :func:`~friwalk_verify.sweep.chunk.run_check`."""
    return (check["verdict"], check["feasible"], check["turn_demand_bound"])


def _walker(config: SweepConfig, speed: float) -> WalkerParameters:
    from dataclasses import replace

    return replace(config.walker, speed=speed)


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)  # shortest text that reads back to the same float
    return str(value)


@dataclass(frozen=True, kw_only=True)
class SweepResult(Serialised):
    """A finished (or timed-out) sweep.

    Attributes
    ----------
    config : SweepConfig
    columns : tuple of str
        The δ parameter names, then :data:`STAT_COLUMNS` (and the check columns).
    rows : tuple of tuple
        One row per complete cell, in cell order.
    complete : bool
        Every chunk finished (``False`` after ``timeout``: only whole cells are in ``rows``).
    chunks_total : int
    chunks_computed, chunks_reused : tuple of int
        Indices of the chunks run by this call and of those read back from ``out``.
    workers : int
        Workers of the cluster when the sweep started.
    elapsed : float
        Wall-clock seconds (not part of equality).
    out : Path or None
    status : Status
        :attr:`Status.SAMPLED`: the simulation statistics are sampled evidence.
    """

    config: SweepConfig = field(repr=False)
    columns: tuple[str, ...]
    rows: tuple[tuple[Any, ...], ...] = field(repr=False)
    complete: bool
    chunks_total: int
    chunks_computed: tuple[int, ...] = field(repr=False)
    chunks_reused: tuple[int, ...] = field(repr=False)
    workers: int = field(compare=False)
    elapsed: float = field(compare=False)
    out: Path | None = field(default=None, compare=False)
    status: Status = Status.SAMPLED

    def column(self, name: str) -> np.ndarray:
        """One column as an array (object dtype for text columns)."""
        i = self.columns.index(name)
        values = [r[i] for r in self.rows]
        if values and all(isinstance(v, int | float) and not isinstance(v, bool)
                          for v in values):
            return np.asarray(values, dtype=float)
        return np.asarray(values, dtype=object)

    def records(self) -> list[dict[str, Any]]:
        """The rows as dictionaries."""
        return [dict(zip(self.columns, r, strict=True)) for r in self.rows]

    def to_csv(self) -> str:
        """The table as CSV (floats written exactly; ``nan`` and ``inf`` as Python spells them)."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.columns)
        for r in self.rows:
            w.writerow([_text(v) for v in r])
        return buf.getvalue()

    def write_table(self, out_dir: str | Path) -> tuple[Path, ...]:
        """Write ``sweep.csv`` and, when :mod:`pyarrow` imports, ``sweep.parquet``."""
        from friwalk_verify.sweep.store import atomic_write

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = [atomic_write(out / "sweep.csv", self.to_csv().encode())]
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:  # pragma: no cover - pyarrow is a dependency
            return tuple(paths)
        table = pa.table({name: [r[i] for r in self.rows]
                          for i, name in enumerate(self.columns)})
        buf = pa.BufferOutputStream()
        pq.write_table(table, buf)
        paths.append(atomic_write(out / "sweep.parquet", buf.getvalue().to_pybytes()))
        return tuple(paths)

    def format_table(self, columns: Sequence[str] | None = None) -> str:
        """A fixed-width text table of ``columns`` (default: the main statistics)."""
        names = [n for n, _ in self.config.parameters]
        cols = list(columns) if columns is not None else names + [
            c for c in ("rate_hz", "speed_mps", "n", "converged_fraction", "time_s_q50",
                        "time_s_q90", "length_m_q90", "band_theta_max", "switch_rate_hz_max",
                        "turn_demand_max", "check_verdict", "check_feasible",
                        "turn_demand_bound")
            if c in self.columns]
        idx = [self.columns.index(c) for c in cols]

        def cell(v: Any) -> str:
            return f"{v:.4g}" if isinstance(v, float) else _text(v)

        table = [cols] + [[cell(r[i]) for i in idx] for r in self.rows]
        widths = [max(len(row[j]) for row in table) for j in range(len(cols))]
        lines = ["  ".join(x.rjust(w) for x, w in zip(row, widths, strict=True))
                 for row in table]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return "\n".join(lines)

    @property
    def digest(self) -> str:
        """The identity of the sweep's chunks (:meth:`SweepConfig.digest`)."""
        return self.config.digest()

    @property
    def _computed(self) -> int:
        return len(self.chunks_computed)

    @property
    def _reused(self) -> int:
        return len(self.chunks_reused)

    @property
    def _records(self) -> list[dict[str, Any]]:
        return self.records()

    #: The JSON summary: counts of the chunks, the rows as records (``nan`` becomes ``None``).
    JSON_FIELDS = ("config", "digest", "complete", "chunks_total", "_computed", "_reused",
                   "workers", "status", "_records")
    JSON_KEYS = {"_computed": "chunks_computed", "_reused": "chunks_reused", "_records": "rows"}


def columns(config: SweepConfig) -> tuple[str, ...]:
    """The table's columns for ``config``: parameters, statistics, then the check columns."""
    names = tuple(n for n, _ in config.parameters)
    return names + STAT_COLUMNS + (CHECK_COLUMNS if config.check else ())
