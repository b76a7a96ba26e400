"""``friwalk-verify derive``: the committed proofs/ match a fresh regeneration, the statuses are
as recorded, and the check catches tampering and status changes."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from friwalk_verify.cli import main
from friwalk_verify.derivations import registry
from friwalk_verify.derivations.proofs_io import check_proofs, compare, write_proofs
from friwalk_verify.outcomes import Status

ROOT = Path(__file__).resolve().parents[1]
PROOFS = ROOT / "proofs"

#: The status of each obligation, asserted here independently of registry.py.
OBLIGATION_STATUS = {
    "a-frenet-model": Status.REFUTED,  # a.4: the paper's omega_tilde line
    "b-wheels-brakes": Status.REFUTED,  # b.3: "omega = v/R" for either brake
    "c-manoeuvres": Status.PROVED,
    "d-boundaries": Status.REFUTED,  # d.5: trajectory E's approach line
    "e-lyapunov": Status.REFUTED,  # e.4, e.6: the Lyapunov argument as printed
    "f-feasibility": Status.REFUTED,  # f.3: the condition on a curved path
    "g-theorem-1": Status.REFUTED,  # g.1, g.2: the printed hypotheses
    "h-closed-loop": Status.REFUTED,  # h.1: H1-H4 do not give stability (a periodic orbit)
}


@pytest.fixture(scope="module")
def obligations():
    from friwalk_verify.certify.closed_loop.obligation import all_obligations

    return all_obligations()


@pytest.fixture
def derived_once(monkeypatch, obligations):
    """The CLI's ``derive`` on this module's one derivation (the CLI's own path, from the
    obligations on): a fresh derivation in a fresh process is
    ``test_check_from_project_directory_uses_default_out``."""
    import friwalk_verify.certify.closed_loop.obligation as module

    monkeypatch.setattr(module, "all_obligations", lambda: obligations)
    return obligations


def test_each_obligation_present_with_its_status(obligations) -> None:
    assert {ob.id: ob.status for ob in obligations} == OBLIGATION_STATUS
    assert tuple(ob.id for ob in obligations) == tuple(OBLIGATION_STATUS)
    for ob in obligations:
        for r in ob.results:
            if r.status is Status.REFUTED:  # every refutation is a finding about the paper
                assert r.paper_statement and r.counterexample


def test_committed_proofs_pass_check_via_cli(capsys, derived_once) -> None:
    assert main(["derive", "--check", "--out", str(PROOFS)]) == 0
    out = capsys.readouterr().out
    for oid, status in OBLIGATION_STATUS.items():
        line = next(x for x in out.splitlines() if x.startswith(oid))
        assert status.value in line
    assert "matches a fresh regeneration" in out


def test_check_from_project_directory_uses_default_out() -> None:
    """A fresh process derives everything and matches the committed proofs/ byte for byte: the
    regeneration is deterministic across processes (proofs/ was written by another one)."""
    proc = subprocess.run([sys.executable, "-m", "friwalk_verify", "derive", "--check"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "matches a fresh regeneration" in proc.stdout


def test_regeneration_is_byte_for_byte_deterministic(tmp_path: Path, obligations) -> None:
    """Writing is deterministic, and this process's derivation is byte for byte the committed
    one (another process, on another day, wrote proofs/)."""
    write_proofs(tmp_path / "one", obligations)
    write_proofs(tmp_path / "two", obligations)
    names = sorted(p.name for p in (tmp_path / "one").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "two").iterdir())
    assert names == sorted([f"{i}.md" for i in OBLIGATION_STATUS] + ["README.md"])
    for name in names:
        one = (tmp_path / "one" / name).read_bytes()
        assert one == (tmp_path / "two" / name).read_bytes()
        assert one == (PROOFS / name).read_bytes(), name


def test_check_catches_edits_missing_and_extra_files(tmp_path: Path, derived_once) -> None:
    obligations = derived_once
    d = tmp_path / "proofs"
    shutil.copytree(PROOFS, d)
    assert compare(d, obligations) == []
    page = d / "e-lyapunov.md"
    page.write_text(page.read_text().replace("refuted", "proved", 1))
    (d / "c-manoeuvres.md").unlink()
    (d / "stray.md").write_text("hand-written\n")
    diffs = compare(d, obligations)
    assert any(x.startswith("e-lyapunov.md: differs") for x in diffs)
    assert "c-manoeuvres.md: missing" in diffs
    assert "stray.md: not produced by the derivations" in diffs
    assert main(["derive", "--check", "--out", str(d)]) == 1


def test_check_catches_a_status_change(monkeypatch, obligations) -> None:
    monkeypatch.setitem(registry.EXPECTED_STATUS, "a-frenet-model/a.4", Status.PROVED)
    diffs = check_proofs(PROOFS, obligations)
    assert diffs == ["a-frenet-model/a.4: status refuted, recorded proved"]


def test_missing_directory_is_a_difference(tmp_path: Path, obligations) -> None:
    diffs = compare(tmp_path / "nowhere", obligations)
    assert len(diffs) == 1 and "no such directory" in diffs[0]


def test_write_then_check_round_trip(tmp_path: Path, capsys, derived_once) -> None:
    obligations = derived_once
    assert main(["derive", "--out", str(tmp_path / "p")]) == 0
    assert "wrote 9 files" in capsys.readouterr().out
    assert check_proofs(tmp_path / "p", obligations) == []


def test_argued_results_are_counted_apart_and_never_as_proved(obligations) -> None:
    """Issue 11 §3: a human argument is *argued*, distinct from proved, in every count."""
    from friwalk_verify.derivations.obligation import Result, summarise

    argued = {f"{ob.id}/{r.id}" for ob in obligations for r in ob.argued}
    assert argued == {"g-theorem-1/g.1", "g-theorem-1/g.6", "h-closed-loop/h.3",
                      "h-closed-loop/h.4"}
    for ob in obligations:
        for r in ob.argued:
            assert r.steps and r.why and "machine" in r.why + r.method
    assert summarise([Status.PROVED, Status.ARGUED]) is Status.ARGUED
    index = (PROOFS / "README.md").read_text()
    assert "## Argued, not machine-checked" in index
    assert "g.1: The printed hypotheses admit some delta (refuted)" not in index
    assert "| 3 proved, 2 argued, 1 refuted, 1 inconclusive |" in index
    with pytest.raises(ValueError, match="ARGUED"):
        Result(id="x", title="t", statement="s", status=Status.ARGUED, method="m")


def test_d5_is_decided_from_the_model_not_hand_set(monkeypatch) -> None:
    """d.5 follows the model's eq. kin: with a model where theta drifts on Go Straight the
    argument no longer applies, and d.5 is no longer refuted."""
    import sympy

    from friwalk_verify.derivations import boundaries

    assert boundaries.derive().result("d.5").status is Status.REFUTED
    monkeypatch.setattr(
        boundaries, "normalised_rhs", lambda l, th, u, kappa=0: (-sympy.sin(th), u + 1)
    )
    assert boundaries.derive().result("d.5").status is Status.INCONCLUSIVE
