"""The one manifest: valid under its JSON Schema, one entry per proofs check and per claim
and search engine, and docs/CLAIMS.md generated from it is up to date."""

from __future__ import annotations

import copy

import jsonschema
import pytest
from blank_traffic.proofs.checks import CHECKS
from blank_traffic.search import docs, manifest
from blank_traffic.search.registry import CLAIMS


def test_manifest_follows_its_schema() -> None:
    manifest.validate(manifest.load())


@pytest.mark.parametrize(
    "mutate",
    [
        lambda d: d["entries"][0].update(verdict="unknown"),  # a timeout is never recorded
        lambda d: d["entries"][0].update(engine="guess"),
        lambda d: d["entries"][0]["bounds"].update(max_sites=-1),
        lambda d: d["entries"][0].pop("bounds"),
        lambda d: d["entries"][0].update(extra=1),
    ],
)
def test_schema_rejects_a_broken_manifest(mutate) -> None:
    data = copy.deepcopy(manifest.load())
    mutate(data)
    with pytest.raises(jsonschema.ValidationError):
        manifest.validate(data)


def test_every_check_and_every_claim_engine_is_recorded() -> None:
    entries = manifest.load()["entries"]
    symbolic = [e["check"] for e in entries if e["engine"] == "symbolic"]
    assert symbolic == [c.id for c in CHECKS]
    searched = {(e["claim"], e["engine"]) for e in entries if e["engine"] != "symbolic"}
    expected = {(c.id, g) for c in CLAIMS for g in c.engines if g != "symbolic"}
    assert searched == expected
    for e in entries:
        if e["engine"] == "symbolic":
            check = next(c for c in CHECKS if c.id == e["check"])
            assert e["bound"] == check.bound
            assert {k: v for k, v in e["bounds"].items() if k != "solver_queries"} == check.bounds


def test_a_changed_result_is_a_mismatch() -> None:
    data = manifest.load()
    entry = next(e for e in data["entries"] if e["engine"] == "exhaustive")
    assert manifest.mismatches([entry], data, complete=False) == []
    changed = copy.deepcopy(entry)
    changed["bounds"]["instances"] += 1
    assert any("bounds" in p for p in manifest.mismatches([changed], data, complete=False))
    flipped = dict(
        entry,
        verdict="counterexample" if entry["verdict"] != "counterexample" else "no-counterexample",
    )
    assert any("verdict" in p for p in manifest.mismatches([flipped], data, complete=False))


def test_recorded_counterexamples_replay_through_the_spec() -> None:
    from blank_traffic.search.engines import as_instance
    from blank_traffic.search.registry import BY_ID

    for e in manifest.load()["entries"]:
        if e["engine"] != "symbolic" and e["counterexample"] is not None:
            cx = e["counterexample"]
            inst = as_instance(dict(cx, config=cx.get("particles", cx["config"])))
            assert not BY_ID[e["claim"]].holds(inst), e["claim"]


def test_claims_md_is_up_to_date(tmp_path, tool) -> None:
    """The maintainer script writes, byte for byte, the checked-in file (the registry and
    the manifest rendered)."""
    out = tmp_path / "CLAIMS.md"
    assert tool("claims_doc").main(["--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == docs.render_claims(manifest.load())
    assert out.read_bytes() == docs.CLAIMS_MD.read_bytes(), (
        "docs/CLAIMS.md is stale: run python tools/claims_doc.py"
    )
