"""The prose catalogues of the obligations (``statements/<id>.toml``) and the rules that join them
with what the derivations compute (:mod:`friwalk_verify.derivations.prose`).

The rendering of every obligation is compared byte for byte with ``proofs/`` by
``tests/test_derivations_proofs.py``; here: the wiring errors, the three status rules, and that
every catalogue belongs to an obligation and holds text only.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from friwalk_verify.derivations.prose import RESULT_KEYS, catalogue_text, prose
from friwalk_verify.derivations.registry import EXPECTED_STATUS, OBLIGATION_IDS
from friwalk_verify.outcomes import Status

PACKAGE = Path(__file__).resolve().parents[1] / "friwalk_verify"
CATALOGUES = {
    **{oid: PACKAGE / "derivations" / "statements" / f"{oid}.toml" for oid in OBLIGATION_IDS},
    "h-closed-loop": PACKAGE / "certify" / "closed_loop" / "statements" / "h-closed-loop.toml",
}


def test_every_catalogue_belongs_to_an_obligation_and_names_its_recorded_results() -> None:
    found = sorted(PACKAGE.rglob("statements/*.toml"))
    assert found == sorted(CATALOGUES.values())
    for oid, path in CATALOGUES.items():
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        recorded = sorted(k.split("/")[1] for k in EXPECTED_STATUS if k.startswith(oid + "/"))
        assert sorted(data["results"]) == recorded, oid
        assert {"title", "label", "statement", "method"} <= set(data), oid
        for rid, text in data["results"].items():
            # a statement that quotes a computed value (f.5, h.5) is supplied by the code
            assert "title" in text and set(text) <= RESULT_KEYS, (oid, rid)
            for key, value in text.items():
                if key == "paper_statement":
                    assert value is True, (oid, rid)  # absent means False
                elif key == "steps":
                    assert value and all(isinstance(s, str) for s in value), (oid, rid)
                    assert all(catalogue_text(value)), (oid, rid)
                else:
                    assert isinstance(value, str) and catalogue_text(value), (oid, rid)
                    assert "  " not in catalogue_text(value).replace(".  ", ". "), (oid, rid)


def test_the_three_rules_take_the_catalogue_text_and_the_computed_parts() -> None:
    text = prose("e-lyapunov")
    witness = (("l", "2"),)
    refuted = text.witness("e.4", refuted=True, counterexample=witness, steps=("s",))
    assert (refuted.status, refuted.counterexample, refuted.why) == (Status.REFUTED, witness, "")
    assert refuted.paper_statement and refuted.title == text.results["e.4"]["title"]
    open_ = text.witness("e.4", refuted=False, counterexample=witness)
    assert (open_.status, open_.counterexample) == (Status.INCONCLUSIVE, ())
    assert open_.why == text.results["e.4"]["why"] == "the witness did not increase V"
    proved = text.identity("e.1", holds=True)
    assert (proved.status, proved.why, proved.paper_statement) == (Status.PROVED, "", False)
    undecided = text.identity("e.1", holds=False)
    assert (undecided.status, undecided.why) == (Status.INCONCLUSIVE,
                                                 "a witness did not have the expected sign")
    argued = prose("g-theorem-1").result("g.1", status=Status.ARGUED)
    assert argued.status is Status.ARGUED and len(argued.steps) == 3
    assert isinstance(argued.steps, tuple)


def test_wiring_errors_are_caught_when_the_obligation_is_built() -> None:
    text = prose("c-manoeuvres")
    with pytest.raises(ValueError, match=r"\['title'\] given twice"):
        text.identity("c.1", holds=True, title="another title")
    with pytest.raises(ValueError, match="no text for result 'c.9'"):
        text.identity("c.9", holds=True)
    results = (text.identity("c.1", holds=True), text.identity("c.2", holds=True))
    with pytest.raises(ValueError, match="do not match the catalogue"):
        text.obligation(results=results)
    with pytest.raises(ValueError, match=r"\['label'\] given twice"):
        text.obligation(results=(*results, text.identity("c.3", holds=True)), label="x")
    ob = text.obligation(results=(*results, text.identity("c.3", holds=True)))
    assert (ob.id, ob.label, ob.status) == ("c-manoeuvres", "fig:PhasePortTurning", Status.PROVED)


def test_an_unknown_key_in_a_catalogue_is_refused(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    pkg = tmp_path / "w24_prose_probe"
    (pkg / "statements").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "statements" / "z-probe.toml").write_text(
        'title = "t"\n[results."z.1"]\ntitle = "t"\nstatement = "s"\nhow = "typo of method"\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(ValueError, match=r"unknown keys \['z.1.how'\]"):
        prose("z-probe", "w24_prose_probe")
