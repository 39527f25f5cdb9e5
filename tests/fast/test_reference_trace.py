"""docs/TRACEABILITY.md and paper/labels.json agree with the paper and the code."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import pytest
from blank_traffic.reference import flags as F
from blank_traffic.reference import trace
from blank_traffic.reference.vectors import schema

from blank_traffic import spec

ROOT = Path(__file__).resolve().parents[2]
PAPER = "blank-2005-hysteresis.tex"


@pytest.fixture(scope="module")
def table() -> list[trace.Row]:
    return trace.rows()[0]


def test_traceability_is_up_to_date(tmp_path: Path, tool) -> None:
    """The maintainer script writes, byte for byte, the checked-in file."""
    out = tmp_path / "TRACEABILITY.md"
    assert tool("traceability").main(["--out", str(out)]) == 0
    assert out.read_bytes() == (ROOT / "docs" / "TRACEABILITY.md").read_bytes(), (
        "docs/TRACEABILITY.md is stale; regenerate with: python tools/traceability.py"
    )


def paper_source() -> Path | None:
    for base in (ROOT.parent / "shared", ROOT.parent.parent / "shared"):
        if (base / "paper" / PAPER).is_file():
            return base / "paper" / PAPER
    return None


def test_labels_are_every_label_of_the_paper() -> None:
    data = json.loads((ROOT / "paper" / "labels.json").read_text())
    assert data["paper"] == "arXiv:math/0408240"
    names = [entry["label"] for entry in data["labels"]]
    assert len(names) == len(set(names))
    kinds = {entry["kind"] for entry in data["labels"]}
    assert kinds == {"section", "equation", "lemma", "theorem", "figure"}
    source = paper_source()
    if source is None:
        pytest.skip("the paper's LaTeX source is not beside the repository")
    assert data == trace.labels_document(source.read_text(encoding="utf-8"))


def test_printed_names_match_the_citations_of_the_project() -> None:
    """Spot checks of the numbering: the names the errata and docstrings use."""
    _, labels = trace.load_labels()
    names = {lab.name: lab.label for lab in labels}
    assert names["Theorem 2.1"] == "t:life-time" and names["Lemma 2.2"] == "l:vel-lim"
    assert names["Lemma 3.1"] == "l:ub-free" and names["Theorem 3.1"] == "t:FD"
    assert names["Theorem 4.1"] == "t:instability" and names["Lemma 3.7"] == "l:reg-prop"
    assert names["Fig. 2"] == "ex:model-dyn" and names["Fig. 4"] == "ex:BA-dyn"


def test_no_docstring_cites_a_label_the_paper_does_not_have() -> None:
    _, labels = trace.load_labels()
    assert trace.unknown_docstring_citations(labels) == {}
    found, unknown = trace.citations("(e:maps), Theorem 9.9 and (e:no-such) Fig. 4", labels)
    assert found == {"e:maps", "ex:BA-dyn"} and unknown == {"Theorem 9.9", "e:no-such"}
    found, unknown = trace.citations(
        "Lemma 3.5 (l:nec-in-many-jams), Lemma 2.2 (l:vel-lim)", labels
    )
    assert found == {"l:nec-in-many-jams", "l:vel-lim"}  # the label decides
    assert unknown == {"Lemma 3.5 (l:nec-in-many-jams): the paper numbers it Lemma 3.6"}


def test_claims_cite_labels_the_paper_has() -> None:
    """The claims of blank_traffic.search.registry, when it is in the build (the corollary
    after Lemma 3.4 is Corollary 3.5: it shares the lemmas' counter)."""
    _, labels = trace.load_labels()
    assert trace.registry_problems(labels) == {}


def test_every_uncovered_label_says_why(table: list[trace.Row]) -> None:
    labels = {row.label.label for row in table}
    assert set(trace.NOT_COVERED) <= labels
    for row in table:
        if not row.covered:
            assert row.label.label in trace.NOT_COVERED, f"{row.label.label}: no reason"


def test_every_name_in_the_table_exists(table: list[trace.Row]) -> None:
    manifest = {
        c["check"]
        for c in json.loads((ROOT / "proofs" / "manifest.json").read_text())["entries"]
        if c["engine"] == "symbolic"
    }
    errata = (ROOT / "docs" / "ERRATA.md").read_text()
    fields = set(
        schema()["$defs"]["dynamics"]["properties"]["testGroups"]["items"]["properties"]["tests"][
            "items"
        ]["properties"]["expected"]["properties"]
    )
    fields |= {"literal", "figure"}
    tests: dict[str, set[str]] = {}
    for row in table:
        for name in row.columns["spec"]:
            obj: object = spec
            parts = name.split(".")[1:]
            if len(parts) > 1:
                obj = __import__(f"blank_traffic.spec.{parts[0]}", fromlist=["_"])
                parts = parts[1:]
            for part in parts:
                obj = getattr(obj, part)
            assert obj.__doc__ and (row.label.label in obj.__doc__ or row.label.name in obj.__doc__)
        for name in row.columns["tests"]:
            path, func = name.split("::")
            if path not in tests:
                tree = ast.parse((ROOT / path).read_text())
                tests[path] = {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}
            assert func in tests[path], name
        for name in row.columns["checks"]:
            assert name.split(" ")[0] in manifest, name
        for name in row.columns["errata"]:
            assert f"### {name}." in errata or f"| {name} |" in errata, name
    for (file, field), _ in trace.VECTOR_FIELDS.items():
        if field.startswith("flag "):
            assert field[5:] in F.DESCRIPTIONS
        else:
            assert field.split(".")[0] in fields, (file, field)
