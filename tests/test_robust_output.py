"""Issue 12, section 3: output that never lies (atomic files, report directories as a unit,
SIGINT, no default over another project's committed files, round-tripping δ text)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from friwalk_verify import cli
from friwalk_verify._atomic import (
    check_directory_target,
    check_file_target,
    write_directory,
    write_text,
)
from friwalk_verify.errors import InvalidArgument


def _fake_result(tag: str, n: int):  # a ProjectResult whose JUnit XML is long and distinct
    from friwalk_verify.ci.results import CandidateResult, ProjectResult, PropertyResult
    from friwalk_verify.outcomes import Status

    props = tuple(
        PropertyResult(candidate=tag, name=f"p{i}", measured=float(i), measured_text=str(i),
                       bound=">= 0", passed=True, error=False, status=Status.PROVED,
                       method="m" * 200, detail=tag * 50, outcome="passed")
        for i in range(n)
    )
    cand = CandidateResult(name=tag, expect="pass", delta="l", properties=props)
    return ProjectResult(source=f"{tag}.toml", candidates=(cand,))


def test_concurrent_write_junit_never_leaves_a_corrupt_file(tmp_path: Path) -> None:
    """Review: 162 corrupt files in 2,000 rounds with plain writes; atomic writes: 0."""
    from friwalk_verify.ci.junit import write_junit

    target = tmp_path / "junit.xml"
    results = [_fake_result("a", 40), _fake_result("bb", 3)]
    rounds, corrupt, seen = 2000, 0, set()
    barrier = threading.Barrier(2)

    def writer(k: int, count: int) -> None:
        for _ in range(count):
            barrier.wait()
            write_junit(results[k], target)

    threads = [threading.Thread(target=writer, args=(k, rounds // 2)) for k in (0, 1)]
    for t in threads:
        t.start()
    reads = 0
    while any(t.is_alive() for t in threads) or reads < rounds:
        reads += 1
        try:
            root = ET.fromstring(target.read_text(encoding="utf-8"))
            seen.add(root.find("testsuite").find("properties")[0].get("value"))
        except FileNotFoundError:
            continue
        except ET.ParseError:
            corrupt += 1
        if reads > 50 * rounds:  # pragma: no cover - never spin forever
            break
    for t in threads:
        t.join()
    assert corrupt == 0
    assert seen <= {"a.toml", "bb.toml"} and seen
    assert not [p for p in tmp_path.iterdir() if p.name != "junit.xml"]  # no temporary left


def test_a_failed_write_leaves_the_old_file_and_no_temporary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "out.json"
    write_text(target, "old\n")

    def broken_replace(src: str, dst: str) -> None:
        raise KeyboardInterrupt  # SIGINT at the worst moment

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(KeyboardInterrupt):
        write_text(target, "new\n")
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_report_directory_update_removes_the_manifest_first_and_writes_it_last(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "report"
    write_directory(out, {"fig.png": b"old fig", "check.json": b'{"run": 1}'},
                    manifest="check.json")
    real_replace = os.replace
    calls: list[str] = []

    def interrupted_after_the_figure(src: str, dst: str) -> None:
        calls.append(Path(dst).name)
        real_replace(src, dst)
        if Path(dst) == out / "fig.png":  # in the report itself, not while staging
            raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted_after_the_figure)
    with pytest.raises(KeyboardInterrupt):
        write_directory(out, {"fig.png": b"new fig", "check.json": b'{"run": 2}'},
                        manifest="check.json")
    # the new figure is there, but no manifest claims it belongs to a (either) run
    assert (out / "fig.png").read_bytes() == b"new fig"
    assert not (out / "check.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]  # staging removed


def test_report_directory_keeps_files_it_does_not_name(tmp_path: Path) -> None:
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("the user's own file")
    write_directory(out, {"check.json": b"{}"}, manifest="check.json", stale=("delta.txt",))
    assert (out / "notes.txt").read_text() == "the user's own file"


@pytest.mark.parametrize("bad", ["/dev/full", "/proc/self/no-such-dir/x"])
def test_targets_are_checked_before_any_work(bad: str) -> None:
    with pytest.raises(InvalidArgument):
        check_file_target("--junit", bad)
    with pytest.raises(InvalidArgument):
        check_directory_target("--report", bad)


def test_a_read_only_directory_is_refused(tmp_path: Path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK) and os.geteuid() == 0:
            # root writes anyway: use a read-only bind instead, /proc is never writable
            ro = Path("/proc/1")
        with pytest.raises(InvalidArgument, match="writable"):
            check_directory_target("--report", ro / "sub")
    finally:
        (tmp_path / "ro").chmod(0o700)


def test_check_report_to_dev_full_fails_in_the_first_second(capsys: pytest.CaptureFixture[str]
                                                            ) -> None:
    import time

    t0 = time.process_time()
    assert cli.main(["check", "pi/2*tanh(l)", "--report", "/dev/full"]) == 2
    assert time.process_time() - t0 < 5.0  # before verify and the simulation sample ran
    assert "--report" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["derive", "figures"])
def test_derive_and_figures_refuse_the_default_outside_the_checkout(
    command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "proofs").mkdir()
    (tmp_path / "proofs" / "README.md").write_text("another project's committed file")
    assert cli.main([command]) == 2
    err = capsys.readouterr().err
    assert "explicit --out" in err and len(err.strip().splitlines()) == 1
    assert (tmp_path / "proofs" / "README.md").read_text() == "another project's committed file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["proofs"]


@pytest.mark.slow
def test_sigint_exits_130_with_one_line_and_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "report"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "friwalk_verify", "check", "pi/2*tanh(l)", "--report", str(out),
         "--sample", "5000"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
    )
    import time

    time.sleep(6.0)  # inside verify (imports take ~2 s on this machine)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    if proc.returncode == 0:  # pragma: no cover - the machine was fast enough to finish
        assert (out / "check.json").exists()
        return
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == [
        "friwalk-verify check: interrupted; no partial output written"]
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_delta_text_round_trips_through_the_report(tmp_path: Path) -> None:
    """The report must not re-parse a number the user never typed (1e300 -> 301 digits)."""
    from friwalk_verify.check.verify import check_curves, verify
    from friwalk_verify.model.approach_function import ApproachFunction

    report = verify("1e-300*l + pi/2*tanh(l)", simulation=False, gain=False)
    again = ApproachFunction.parse(report.expression)
    assert again.expr == ApproachFunction.parse("1e-300*l + pi/2*tanh(l)").expr
    assert len(check_curves(report, n=11)["l"]) == 11
    data = json.loads(report.to_json())
    assert ApproachFunction.parse(data["expression"]).expr == again.expr
