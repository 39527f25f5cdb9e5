"""proofs/manifest.json matches the registry, and `blank-traffic prove` reports and compares."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from blank_traffic.proofs.checks import CHECKS
from blank_traffic.proofs.verdicts import VERDICTS

from blank_traffic.cli import main
from blank_traffic.cli.prove import load_manifest, manifest_mismatches

FIELDS = {"id", "label", "verdict", "bound", "seconds", "queries", "counterexample"}


def test_manifest_lists_every_check_with_its_bound() -> None:
    manifest = load_manifest()
    assert list(manifest) == [c.id for c in CHECKS]
    for check in CHECKS:
        entry = manifest[check.id]
        assert entry["verdict"] in VERDICTS
        assert entry["bound"] == check.bound
        assert entry["label"] == check.label
        assert entry["domain"] == check.domain
        assert (entry["counterexample"] is not None) == (entry["verdict"] == "refuted")


def test_no_recorded_success_is_a_timeout() -> None:
    assert all(e["verdict"] != "unknown" for e in load_manifest().values())


def record(check_id: str, verdict: str, bound: str) -> dict:
    return {"id": check_id, "verdict": verdict, "bound": bound}


def test_a_changed_verdict_or_bound_is_a_mismatch() -> None:
    manifest = load_manifest()
    entry = manifest["thm-2.1"]
    same = [record("thm-2.1", entry["verdict"], entry["bound"])]
    assert manifest_mismatches(same, manifest, complete=False) == []
    flipped = [record("thm-2.1", "proved", entry["bound"])]
    assert any("verdict" in p for p in manifest_mismatches(flipped, manifest, complete=False))
    loosened = [record("thm-2.1", entry["verdict"], "windows <= 2 sites")]
    assert any("bound" in p for p in manifest_mismatches(loosened, manifest, complete=False))
    assert any("no such check" in p for p in manifest_mismatches(same, manifest, complete=True))


def test_prove_writes_the_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "report.json"
    code = main(["prove", "fd-branches", "thm-4.1-count", "--check-manifest", "--json", str(out)])
    assert code == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0].split()[:5] == ["id", "verdict", "label", "bound", "seconds"]
    report = json.loads(out.read_text())["checks"]
    assert [r["id"] for r in report] == ["fd-branches", "thm-4.1-count"]
    assert all(set(r) == FIELDS for r in report)
    cx = report[1]["counterexample"]
    assert cx == {"config": ". 0", "a": "1/2", "v": "1", "boundary": "line", "jam": [1, 1]}


def test_unknown_check_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["prove", "no-such-check"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no-such-check" in err[0] and "thm-2.1" in err[0]
    assert main(["prove", "fd-branches", "--timeout", "0"]) == 2


def test_theorem_bounds_are_written_from_the_windows_queried() -> None:
    """A smaller search changes the bound string, so --check-manifest sees it."""
    from blank_traffic.proofs.checks import CORRECTED, window_bound

    assert (
        window_bound(CORRECTED)
        == "windows <= 8 sites for a >= 1/3, <= 6 for a >= 1/4, <= 5 for a >= 1/5"
    )
    assert window_bound({w: 2 for w in CORRECTED}) == "windows <= 2 sites, ceil(1/a) in 1..5"
    assert window_bound({1: 8, 2: 7}) == "windows <= 8 sites for a >= 1/1, <= 7 for a >= 1/2"
