"""The mutation study of docs/CONFORMANCE.md (issue 20): at least 25 wrong adapters, each
conformance/python_impl.py's plain engine with one edit (conformance/mutants.py), every
one caught by the vectors the detection table names, which the unmutated engine passes.

The table's counts come from the whole study (``python conformance/mutants.py --study``,
minutes); here every mutant is run on the tests the table names for it (seconds), and the
unmutated plain engine on every test."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import pytest
from blank_traffic.reference import conformance as C
from blank_traffic.reference import vectors as V

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "CONFORMANCE.md"


def load_mutants():
    spec = importlib.util.spec_from_file_location("mutants", ROOT / "conformance" / "mutants.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["mutants"] = module
    spec.loader.exec_module(module)
    return module


M = load_mutants()


@pytest.fixture(scope="module")
def cases() -> dict[str, C.Case]:
    return {f"{c.file}#{c.tc_id}": c for c in C.all_cases(V.load(ROOT / "vectors"))}


def detection_table() -> dict[str, tuple[int, list[str]]]:
    """mutant -> (count, named ids) from the table of docs/CONFORMANCE.md."""
    rows = {}
    section = DOC.read_text(encoding="utf-8").split("## The mutation study", 1)[1]
    for line in section.split("\n## ", 1)[0].splitlines():
        match = re.match(r"^\| `(\w+)` \| .* \| (\d+) \| (.*) \|$", line)
        if match:
            ids = re.findall(r"`(\w+\.json#\d+)`", match.group(3))
            rows[match.group(1)] = (int(match.group(2)), ids)
    return rows


def test_at_least_25_mutants_each_one_edit_that_applies_once() -> None:
    names = [m.name for m in M.MUTANTS]
    assert len(names) >= 25 and len(set(names)) == len(names)
    original = M.source(None)
    for mutant in M.MUTANTS:
        text = M.source(mutant)  # raises unless the old text occurs exactly once
        assert text != original and mutant.old in original and mutant.old != mutant.new
        compile(text, mutant.name, "exec")


def test_a_stale_edit_is_refused() -> None:
    for old in ("no such line", "    return "):  # absent; present many times
        with pytest.raises(ValueError, match="not once"):
            M.source(M.Mutant("stale", "", old, "x"))


def test_every_mutant_is_caught_by_the_vectors_the_table_names(cases: dict) -> None:
    """Each named test fails under its mutant and passes under the unmutated engine: the
    vectors detect every mutant, and the table says which catch it."""
    table = detection_table()
    assert set(table) == {m.name for m in M.MUTANTS}, "rerun: python conformance/mutants.py --study"
    original = M.load(None)
    for mutant in M.MUTANTS:
        count, ids = table[mutant.name]
        assert count >= 1 and 1 <= len(ids) <= min(count, 3), mutant.name
        named = [cases[i] for i in ids]
        assert list(M.failing(original, named)) == []
        caught = list(M.failing(M.load(mutant), named))
        assert caught == ids, f"{mutant.name}: the table names {ids}, caught {caught}"


def test_the_unmutated_plain_engine_passes_every_vector(cases: dict) -> None:
    assert list(M.failing(M.load(None), cases.values())) == []


def test_a_mutant_runs_as_an_adapter_and_the_checker_catches_it(capsys) -> None:
    from blank_traffic.cli import main

    command = [sys.executable, str(ROOT / "conformance" / "mutants.py"), "gap_minus_1"]
    code = main(["conformance", "--only", "Fig4", "--", *command])
    out = capsys.readouterr().out
    assert code == 1
    assert "FAIL line.json#" in out and "replay: echo " in out and "mutants.py gap_minus_1" in out
