"""The sweep wing without a cluster: the file, the plan and its seeds, chunks, statistics, store.

Everything here runs in this process (``execute(client=None)``); the Dask tests are in
``test_sweep_dask.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from friwalk_verify import simulate_batch
from friwalk_verify.ci.config import ConfigError
from friwalk_verify.cli import main
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.sweep.chunk import ChunkResult, run_chunk
from friwalk_verify.sweep.config import loads_sweep, substitute
from friwalk_verify.sweep.engine import execute
from friwalk_verify.sweep.plan import block_states, cells, tasks
from friwalk_verify.sweep.store import ChunkStore

TINY = """\
delta = "pi/2*tanh(k*l)"
[parameters]
k = [0.5, 1.5]
[controller]
rate = 20.0
speed = [0.5, 0.8]
[states]
count = 30
block = 12
l_range = [-2.0, 2.0]
seed = 3
"""


def _error(text: str) -> str:
    with pytest.raises(ConfigError) as info:
        loads_sweep(text, source="s.toml")
    return str(info.value)


# ------------------------------------------------------------------------------ the file

def test_substitution_replaces_whole_name_tokens_only() -> None:
    assert substitute("k*l + kk + 1e5*e5 + k2", {"k": 2.0, "e5": 3.0}) == \
        "(2.0)*l + kk + 1e5*(3.0) + k2"


def test_every_combination_goes_through_the_allow_list_parser() -> None:
    cfg = loads_sweep(TINY)
    assert [c.delta for c in cells(cfg)][::2] == ["pi/2*tanh((0.5)*l)", "pi/2*tanh((1.5)*l)"]
    # an expression the parser refuses is refused for the file, with its line
    assert _error('# a comment\ndelta = "__import__(k)"\n[parameters]\nk = 1\n').startswith(
        "s.toml:2: delta='__import__(k)': expected an expression in l")


@pytest.mark.parametrize(("text", "start"), [
    ('delta = "tanh(k*l)"\n[parameters]\nk = [1, 2]\n[controller]\ndelay = [0.02]\n',
     "s.toml:5: controller.delay=[0.02]: expected no delay key"),
    ('delta = "tanh(k*l)"\n[parameters]\nk = 1\nj = 2\n', "s.toml:4: parameters.j=2"),
    ('delta = "tanh(l)"\n[controller]\nmode = "exact"\nrate = 50\n', "s.toml:4: controller.rate"),
    ('delta = "tanh(l)"\n[states]\ncount = 0\n', "s.toml:3: states.count=0"),
    ('delta = "tanh(l)"\n[states]\nl_range = [1, -1]\n', "s.toml:3: states.l_range"),
    ('delta = "tanh(l)"\ncolour = 1\n', "s.toml:2: colour=1: expected a known key"),
    ('delta = "tanh(pi*l)"\n[parameters]\npi = 1\n', "s.toml:3: parameters.pi=1"),
    ('delta = "tanh(n*l)"\n[parameters]\nn = 1\n', "s.toml:3: parameters.n=1"),
    ('delta = "tanh(k*l)"\n[parameters]\nk = [1, "a"]\n', "s.toml:3: parameters.k[1]='a'"),
    ('delta = "tanh(k*l)"\n[parameters]\nk = [1, 1]\n', "s.toml:3: parameters.k=[1, 1]"),
    ('delta = "k"\n[parameters]\nk = 1\n', "s.toml:1: delta='k': expected an expression that"),
    ('delta = "tanh(l)"\n[controller]\nspeed = 0\n', "s.toml:3: controller.speed=0"),
    ('delta = "tanh(l)"\n[plot]\nx = "k"\n', "s.toml:3: plot.x='k'"),
    ('delta = "tanh(l)"\n[states\n', "s.toml:2: text='[states': expected valid TOML"),
])
def test_bad_files_name_file_line_key_and_value(text: str, start: str) -> None:
    assert _error(text).startswith(start)


def test_cli_config_error_is_one_line_exit_2(tmp_path, capsys) -> None:
    path = tmp_path / "sweep.toml"
    path.write_text('delta = "tanh(k*l)"\n[parameters]\nk = 1\n[controller]\ndelay = 0.1\n')
    assert main(["sweep", "--config", str(path), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"friwalk-verify sweep: error: {path}:5: controller.delay=0.1")
    with pytest.raises(SystemExit) as info:  # argparse: at most one of the two
        main(["sweep", "--config", str(path), "--workers", "1", "--scheduler", "tcp://x:1"])
    assert info.value.code == 2


def test_digest_changes_with_anything_that_changes_results() -> None:
    a = loads_sweep(TINY)
    assert loads_sweep(TINY, source="elsewhere.toml").digest() == a.digest()
    assert loads_sweep(TINY.replace("seed = 3", "seed = 4")).digest() != a.digest()
    assert loads_sweep(TINY + "[walker]\naxle_length = 0.5\n").digest() != a.digest()


# ------------------------------------------------------------------------------ the plan

def test_block_states_depend_on_seed_and_block_only() -> None:
    cfg = loads_sweep(TINY)
    plan = tasks(cfg)
    assert [t.index for t in plan] == list(range(len(plan))) and len(plan) == 4 * 3
    assert [t.stop - t.start for t in plan[:3]] == [12, 12, 6]
    same = [block_states(t) for t in plan if t.block == 1]
    assert all(np.array_equal(same[0], s) for s in same)  # every cell sees the same states
    assert not np.array_equal(block_states(plan[0])[:6], block_states(plan[2]))
    # a larger sweep with the same seed and block size starts with the same blocks
    bigger = tasks(loads_sweep(TINY.replace("count = 30", "count = 300")))
    assert np.array_equal(block_states(bigger[0]), block_states(plan[0]))
    s = np.vstack([block_states(t) for t in plan[:3]])
    assert s.shape == (30, 2) and np.all(np.abs(s[:, 0]) <= 2)
    assert np.all(np.abs(s[:, 1]) <= math.pi)


# ------------------------------------------------------------------------------ statistics

def test_cell_statistics_match_one_direct_batch_over_the_cell() -> None:
    cfg = loads_sweep(TINY)
    result = execute(cfg, client=None)
    assert result.complete and len(result.rows) == 4
    plan = tasks(cfg)
    for cell, rec in zip(cells(cfg), result.records(), strict=True):
        states = np.vstack([block_states(t) for t in plan if t.cell == cell.index])
        params = WalkerParameters(speed=cell.speed)
        batch = simulate_batch(delta=cell.delta, initial_states=states, mode="sampled",
                               params=params, sample_rate=20.0, max_time=44.0)
        conv = batch.converged
        tau = batch.time[conv]
        r = 0.3  # R = d/2 with the default axle 0.6 m
        assert rec["n"] == 30 and rec["converged"] == int(conv.sum())
        assert rec["converged_fraction"] == conv.mean()
        assert rec["time_s_q90"] == pytest.approx(np.quantile(tau * r / cell.speed, 0.9),
                                                  rel=1e-12)
        assert rec["length_m_max"] == pytest.approx(tau.max() * r, rel=1e-12)
        assert rec["switches_max"] == batch.switches.max()
        assert rec["band_theta_max"] == batch.band[conv, 1].max()
        hz = batch.switch_rate[conv] * cell.speed / r
        assert rec["switch_rate_hz_max"] == pytest.approx(hz.max(), rel=1e-12)
        assert rec["switch_rate_hz_max"] <= 20.0 * (1 + 1e-9)  # one switch per sample at most
    # max |u_eq| of pi/2 tanh(k l) is k times that of the paper's delta, 0.8355 (architecture.md)
    demand = result.column("turn_demand_max")
    assert demand[0] == pytest.approx(0.5 * 0.8355, abs=2e-4)
    assert demand[2] == pytest.approx(1.5 * 0.8355, abs=2e-4)


@pytest.mark.slow
def test_exact_mode_sweep_and_check_certificates() -> None:
    text = ('delta = "pi/2*tanh(k*l)"\ncheck = true\n[parameters]\nk = [1.0, 1.5]\n'
            '[controller]\nmode = "exact"\n[states]\ncount = 8\nl_range = [-3, 3]\n')
    result = execute(loads_sweep(text), client=None)
    rec = result.records()
    # k = 1.5 is infeasible: the closed-loop verdict rests on the box cover (never refuted)
    assert rec[0]["check_verdict"] == "verified"
    assert rec[1]["check_verdict"] in ("verified", "inconclusive")
    assert [r["check_feasible"] for r in rec] == [True, False]  # largest feasible k ~ 1.1968
    for r in rec:  # the certified bound is above the sampled maximum (a second route)
        assert r["turn_demand_bound"] >= r["turn_demand_max"]
        assert math.isnan(r["band_theta_max"]) and math.isnan(r["rate_hz"])


def test_timeout_keeps_only_whole_cells() -> None:
    result = execute(loads_sweep(TINY), client=None, timeout=1e-9)
    assert not result.complete and result.rows == () and result.chunks_computed == ()


# ------------------------------------------------------------------------------ the store

def test_store_refuses_another_config_and_skips_damaged_chunks(tmp_path) -> None:
    cfg = loads_sweep(TINY)
    store = ChunkStore(tmp_path, cfg)
    chunk = run_chunk(tasks(cfg)[5])
    store.save_chunk(chunk)
    assert store.load_chunk(5).same_runs(chunk)
    assert not list((tmp_path / "chunks").glob(".*"))  # no temporary file left
    store.chunk_path(6).write_bytes(chunk.to_bytes()[:100])  # half a file
    store.chunk_path(7).write_bytes(chunk.to_bytes())  # a whole file, of another chunk
    assert store.load_chunk(6) is None and store.load_chunk(7) is None
    other = loads_sweep(TINY.replace("seed = 3", "seed = 9"))
    with pytest.raises(InvalidArgument, match="manifest names config"):
        ChunkStore(tmp_path, other)


def test_table_reads_back_from_csv_and_parquet(tmp_path) -> None:
    import csv

    import pyarrow.parquet as pq

    result = execute(loads_sweep(TINY), client=None, out=tmp_path)
    csv_path, parquet_path = result.write_table(tmp_path)
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == result.columns and len(rows) == 5
    i = result.columns.index("time_s_q50")
    assert [float(r[i]) for r in rows[1:]] == list(result.column("time_s_q50"))
    table = pq.read_table(parquet_path).to_pydict()
    for name in result.columns:
        assert table[name] == [r[name] for r in result.records()] or all(
            (a == b) or (a != a and b != b)
            for a, b in zip(table[name], [r[name] for r in result.records()], strict=True))
    again = execute(loads_sweep(TINY), client=None, out=tmp_path)
    assert again.chunks_computed == () and len(again.chunks_reused) == 12
    assert again.rows == result.rows


def test_chunk_bytes_round_trip() -> None:
    chunk = run_chunk(tasks(loads_sweep(TINY))[0])
    back = ChunkResult.from_bytes(chunk.to_bytes())
    assert back.same_runs(chunk) and back.n == 12


def test_the_wing_is_callable_as_the_verb(tmp_path) -> None:
    import friwalk_verify
    import friwalk_verify.sweep.config  # noqa: F401  (binds the package as the attribute)

    path = tmp_path / "s.toml"
    path.write_text("delta = tanh(l)\n")
    with pytest.raises(ConfigError, match="valid TOML"):
        friwalk_verify.sweep(path)
    with pytest.raises(InvalidArgument, match="retries"):
        friwalk_verify.sweep(loads_sweep(TINY), retries=-1)


def test_progress_is_off_under_ci_and_off_a_terminal(monkeypatch) -> None:
    """sweep's (and ci's) progress bar: shown on a terminal, never under CI or --no-progress."""
    import argparse
    import io

    from friwalk_verify.commands._arguments import show_progress

    args = argparse.Namespace(no_progress=False)

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    monkeypatch.setenv("CI", "true")
    assert not show_progress(args, Tty())
    for off in ("0", "false", "No", ""):  # CI set to a false value counts as not set
        monkeypatch.setenv("CI", off)
        assert show_progress(args, Tty()), off
    monkeypatch.delenv("CI")
    assert show_progress(args, Tty())
    assert not show_progress(argparse.Namespace(no_progress=True), Tty())
    assert not show_progress(args, io.StringIO())


def test_the_example_sweep_file_is_valid_and_is_the_one_in_the_docs() -> None:
    from pathlib import Path

    from friwalk_verify.sweep.config import load_sweep

    root = Path(__file__).resolve().parents[1]
    cfg = load_sweep(root / "examples" / "sweep.toml")
    assert len(cells(cfg)) == 15 and cfg.check and cfg.x == "k"
    text = (root / "examples" / "sweep.toml").read_text()
    body = text[text.index("delta = "):]  # the file without its header comment
    assert body in (root / "docs" / "guide" / "sweep.md").read_text()  # the sweep page


def test_a_failing_chunk_is_reported_as_a_failure() -> None:
    from friwalk_verify.sweep.engine import SweepFailed

    def broken(task):
        raise FloatingPointError("boom")

    with pytest.raises(SweepFailed, match=r"chunk 0 \(cell 0, block 0\) failed .*boom"):
        execute(loads_sweep(TINY), client=None, chunk_function=broken)


def test_bad_engine_arguments_are_input_errors() -> None:
    from friwalk_verify.sweep.engine import open_client

    with pytest.raises(InvalidArgument, match="workers=0"):
        with open_client(workers=0):
            pass
    with pytest.raises(InvalidArgument, match="scheduler='8786'"):
        with open_client(scheduler="8786"):
            pass
    with pytest.raises(InvalidArgument, match="a running Dask scheduler"):
        with open_client(scheduler="tcp://127.0.0.1:9", connect_timeout=1.0):
            pass
    with pytest.raises(InvalidArgument, match="timeout"):
        execute(loads_sweep(TINY), client=None, timeout=-1)


def test_progress_counts_every_chunk_once_up_to_the_total(tmp_path) -> None:
    seen: list[tuple[int, int]] = []
    execute(loads_sweep(TINY), client=None, progress=lambda d, t: seen.append((d, t)))
    assert seen == [(i, 12) for i in range(13)]
    execute(loads_sweep(TINY), client=None, out=tmp_path)
    seen.clear()
    execute(loads_sweep(TINY), client=None, out=tmp_path, progress=lambda d, t: seen.append((d, t)))
    assert seen == [(12, 12)]  # all read back


def test_figures_are_written_byte_for_byte_the_same(tmp_path) -> None:
    from friwalk_verify.sweep.plot import write_figures

    result = execute(loads_sweep(TINY), client=None)
    png, pdf = write_figures(result, tmp_path / "a")
    again = write_figures(result, tmp_path / "b")
    assert png.read_bytes() == again[0].read_bytes() and pdf.read_bytes() == again[1].read_bytes()
