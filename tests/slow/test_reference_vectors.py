"""The conformance vectors: valid by their hand-kept schema, up to date with the spec, ids
stable when cases are added, removed or reordered, every flag and every example of the
paper and witness of docs/ERRATA.md present."""

from __future__ import annotations

import copy
import json
import re
from collections import Counter
from fractions import Fraction
from importlib import resources
from pathlib import Path

import jsonschema
import pytest
from blank_traffic.reference import flags as F
from blank_traffic.reference import vectors as V
from blank_traffic.reference.codec import decode_config, encode_config

from blank_traffic import spec

ROOT = Path(__file__).resolve().parents[2]
VECTORS = ROOT / "vectors"


@pytest.fixture(scope="module")
def docs() -> dict[str, dict]:
    return V.load(VECTORS)


def all_tests(docs: dict[str, dict]):
    for name, doc in docs.items():
        for group in doc["testGroups"]:
            for test in group["tests"]:
                yield name, group, test


@pytest.fixture(scope="module")
def built() -> dict:
    """Every test as the generator builds it, before ids (the spec's work, done once)."""
    return V.build_tests()


def test_checked_in_vectors_up_to_date(
    built: dict, tmp_path: Path, tool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """As BLAKE3's test: regenerate from the spec and compare byte for byte.  The maintainer
    script writes into an empty folder, so the ids are the checked-in files', as when it
    rewrites vectors/; the spec's work is the fixture's (built once for the module)."""
    monkeypatch.setattr(V, "build_tests", lambda: copy.deepcopy(built))
    assert tool("vectors").main(["--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(V.FILES)  # not schema.json
    for name in V.FILES:
        assert (tmp_path / name).read_bytes() == (VECTORS / name).read_bytes(), (
            f"vectors/{name} differs from what the spec generates; regenerate with: "
            "python tools/vectors.py"
        )


def ids_by_key(texts: dict[str, str]) -> dict[tuple, int]:
    return {
        (name, *key): tc
        for name, text in texts.items()
        for key, tc in V.registry_of(json.loads(text)).ids.items()
    }


def test_tcids_are_stable_when_a_case_is_added_removed_or_reordered(
    built: dict, docs: dict[str, dict]
) -> None:
    """Issue 16's rule: a published tcId never changes.  Regenerate with one case added
    (the input ``0 . . 1/2``, in a group that exists, at its front), one removed and a
    group reordered: every other test keeps its id, the new one gets lastTcId + 1, and
    the removed id is not given again."""
    before = ids_by_key(V.render(copy.deepcopy(built), docs))
    changed = copy.deepcopy(built)
    half = Fraction(1, 2)
    new = V.dynamics_test(spec.parse("0 . . 1/2", half), half, Fraction(1), "line")
    assert ("line", "1/2", "1", new["input"]["x"]) not in V.registry_of(docs["line.json"]).ids
    new |= {"comment": "added", "flags": []}
    group = changed["line.json"][("line", "1/2", "1")]
    group.insert(0, new)
    removed = changed["ring.json"][("ring", "1", "1")].pop(3)
    changed["ring.json"][("ring", "1/2", "1")].reverse()
    after_docs = {n: json.loads(t) for n, t in V.render(changed, docs).items()}
    after = ids_by_key({n: json.dumps(d) for n, d in after_docs.items()})
    gone = ("ring.json", "ring", "1", "1", removed["input"]["x"])
    added = ("line.json", "line", "1/2", "1", new["input"]["x"])
    assert set(after) == set(before) - {gone} | {added}
    assert all(after[key] == before[key] for key in before if key != gone)
    assert after[added] == docs["line.json"]["lastTcId"] + 1
    assert after_docs["line.json"]["lastTcId"] == after[added]
    assert after_docs["ring.json"]["lastTcId"] == docs["ring.json"]["lastTcId"] >= before[gone]
    # a fresh registry would number from 1: the stability comes from the published ids
    fresh = ids_by_key(V.render(copy.deepcopy(changed), None))
    assert any(fresh[key] != after[key] for key in after)


def test_every_file_is_valid_by_the_schema(docs: dict[str, dict]) -> None:
    schema = json.loads((VECTORS / V.SCHEMA).read_text())
    assert schema == V.schema() and schema["version"] == V.SCHEMA_VERSION
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    for name, doc in docs.items():
        errors = sorted(validator.iter_errors(doc), key=lambda e: e.path)
        assert not errors, f"{name}: {errors[0].message} at {list(errors[0].path)}"
    broken = json.loads(json.dumps(docs["ring.json"]))
    broken["testGroups"][0]["tests"][0]["expected"]["T"] = "0 1.5"
    assert not validator.is_valid(broken)  # the schema does reject a float token
    spelled = json.loads(json.dumps(docs["ring.json"]))
    spelled["testGroups"][0]["tests"][0]["input"]["x"] = "-1 0/1 2/4 ."
    assert validator.is_valid(spelled)  # inputs may spell holes and fractions freely
    for token in ("-1", "0/1", "1.5", "01"):
        spelled["testGroups"][0]["tests"][0]["expected"]["T"] = f"0 {token}"
        assert not validator.is_valid(spelled), token  # expected: '.', 0, p, p/q only


def test_headers_count_and_describe(docs: dict[str, dict]) -> None:
    for name, doc in docs.items():
        tests = [t for g in doc["testGroups"] for t in g["tests"]]
        assert doc["numberOfTests"] == len(tests)
        ids = [t["tcId"] for t in tests]
        assert len(set(ids)) == len(ids) and 1 <= min(ids) and max(ids) <= doc["lastTcId"]
        for group in doc["testGroups"]:
            assert [t["tcId"] for t in group["tests"]] == sorted(t["tcId"] for t in group["tests"])
        used = {f for t in tests for f in t["flags"]}
        assert set(doc["flags"]) == used, name
        for flag, entry in doc["flags"].items():
            assert entry == {"kind": F.KINDS[flag], "description": F.DESCRIPTIONS[flag]}
        assert V.COMMAND in doc["generator"] and doc["schema"] == V.SCHEMA
        assert doc["schemaVersion"] == V.SCHEMA_VERSION
        keys = [(g["boundary"], g["a"], g["v"]) for g in doc["testGroups"]]
        assert len(keys) == len(set(keys)), f"{name}: a (boundary, a, v) group twice"


def test_enough_tests_and_every_flag_five_times(docs: dict[str, dict]) -> None:
    counts = Counter(f for _, _, t in all_tests(docs) for f in t["flags"])
    assert sum(doc["numberOfTests"] for doc in docs.values()) >= 2000
    assert set(counts) == set(F.DESCRIPTIONS)
    assert min(counts.values()) >= 5, {f: n for f, n in counts.items() if n < 5}


def test_shipped_vectors_are_the_repository_ones() -> None:
    shipped = Path(str(resources.files("blank_traffic.vectors")))
    for name in V.FILES:
        assert (shipped / name).read_bytes() == (VECTORS / name).read_bytes()


def find(docs: dict[str, dict], boundary: str, a: str, v: str, x: str) -> dict:
    name = f"{boundary}.json"
    for group in docs[name]["testGroups"]:
        if (group["boundary"], group["a"], group["v"]) == (boundary, a, v):
            for test in group["tests"]:
                if test["input"]["x"] == x:
                    return test
    raise AssertionError(f"no vector for {x!r} ({boundary}, a = {a}, v = {v})")


#: The erratum flag (or flags) each witness must carry, by its comment's prefix.
WITNESS_FLAGS = {
    "E1": {"E1"},
    "E2, E3": {"E2", "E3"},
    "E4": {"E4"},
    "E5": {"E5"},
    "E6": {"E6"},
    "E7": {"E7"},
    "E8": {"E8"},
    "E9": {"E9"},
    "E10": {"E10"},
    "E11": {"E11"},
    "E12": {"E12"},
}


def test_the_witnesses_are_those_of_errata_md() -> None:
    """paper.errata.WITNESSES names every erratum above with a witness, and each erratum it
    names is an entry of docs/ERRATA.md (the claims it names are in the registry)."""
    from blank_traffic.paper import errata
    from blank_traffic.paper.registry import BY_ID

    text = (ROOT / "docs" / "ERRATA.md").read_text()
    prefixes = {w.comment.split(":")[0] for w in errata.WITNESSES}
    assert set(WITNESS_FLAGS) <= prefixes
    for prefix in prefixes:
        idents = re.findall(r"E\d+", prefix)
        assert idents or prefix in BY_ID, prefix
        for ident in idents:
            assert re.search(rf"^### {ident}\.", text, re.M), f"{ident} is not in docs/ERRATA.md"


@pytest.mark.parametrize("example", V.paper_examples() + V.errata_witnesses(), ids=str)
def test_every_example_and_witness_is_a_vector(docs: dict[str, dict], example: V.Example) -> None:
    config = V.example_config(example)
    a, v = str(Fraction(example.a)), str(Fraction(example.v))
    if example.boundary == "signed":
        from blank_traffic.reference.codec import encode_particles

        text = encode_particles(config)  # type: ignore[arg-type]
    else:
        text = encode_config(config)  # type: ignore[arg-type]
    test = find(docs, example.boundary, a, v, text)
    assert example.comment in test["comment"]
    assert set(example.flags) <= set(test["flags"])
    prefix = example.comment.split(":")[0]
    if prefix in WITNESS_FLAGS:
        assert WITNESS_FLAGS[prefix] <= set(test["flags"]), (example.comment, test["flags"])


def test_vectors_reproduce_the_paper(docs: dict[str, dict]) -> None:
    """Spot checks against the paper itself, not the spec: Section 1's orbit, Fig. 2's
    rows on the line and under the figure reading, Fig. 4's life-times."""
    half = "1/2"
    ring = find(docs, "ring", half, "1", encode_config(spec.parse("01..1.", half)))
    assert [e["x"] for e in ring["expected"]["Tk"] if e["k"] in (2, 3)] == [
        encode_config(spec.parse(row, half)) for row in ("1..1.0", ".1..0a")
    ]
    for t in range(2, 5):
        row = find(docs, "line", half, "1", encode_config(spec.parse(V.FIG2[t], half)))
        nxt = spec.parse(V.FIG2[t + 1], half)
        assert decode_config(row["expected"]["T"])[: len(nxt)] == nxt
    for t in range(len(V.FIG2) - 1):
        from blank_traffic.reference.codec import encode_particles

        row = find(docs, "signed", half, "1", encode_particles(spec.parse_signed(V.FIG2[t], half)))
        want = encode_particles(spec.parse_signed(V.FIG2[t + 1], half))
        assert row["expected"]["figure"]["T"] == want
    for panel in V.FIG4.values():
        for t, cells in enumerate(panel):
            x = spec.parse(cells.replace("[", "").replace("]", ""), half)
            test = find(docs, "line", half, "1", encode_config(x))
            assert test["expected"]["jamDetails"][-1]["lifetime"] == 4 - t


def test_the_predicates_can_fail() -> None:
    """Each computed flag is absent on some test (no predicate is constantly true)."""
    docs = V.load(VECTORS)
    counts = Counter(f for _, _, t in all_tests(docs) for f in t["flags"])
    total = sum(doc["numberOfTests"] for doc in docs.values())
    assert all(counts[name] < total for name in F.PREDICATES)


def test_flag_kinds() -> None:
    assert {F.KINDS[f] for f in ("E1", "E12", "TheoremPrintedWrong")} == {F.ERRATUM}
    assert {F.KINDS[f] for f in ("Fig2", "Fig4", "PaperExample")} == {F.KNOWN_ANSWER}
    assert {F.KINDS[f] for f in ("RingWrap", "EmptyConfig", "WRoundsUp")} == {F.EDGE_CASE}


def test_the_gaps_of_issue_20_are_closed(docs: dict[str, dict]) -> None:
    """k = 0 is asked of every test (T^0 x = x, nobody travels), travel at k = 0, 1, 3, 10,
    inputs spelled with -1, 0/1 and unreduced fractions, and rational a whose w = ceil(1/a)
    is not floor(1/a) for w = 2 and 3 in many groups."""
    for name, _, test in all_tests(docs):
        exp = test["expected"]
        if name == "signed.json":
            assert exp["figure"]["Tk"][0]["k"] == 0
            continue
        k0 = [e["x"] for e in exp["Tk"] if e["k"] == 0]
        assert k0 == [encode_config(decode_config(test["input"]["x"]))]
        travel = {e["k"]: e["L"] for e in exp["travel"]}
        assert set(travel) == {0, 1, 3, 10} and not any(travel[0])
    inputs = " ".join(t["input"]["x"] for _, _, t in all_tests(docs)).split()
    assert {"-1", "0/1", "2/4"} <= set(inputs)
    widths = Counter(
        spec.w(0, Fraction(g["a"]))
        for name, g, t in all_tests(docs)
        if name == "line.json" and t["expected"]["weights"] and "WRoundsUp" in t["flags"]
    )
    assert widths[2] >= 100 and widths[3] >= 100, widths


def test_the_corrected_basin_is_the_first_site_the_dynamics_collects(
    docs: dict[str, dict],
) -> None:
    """docs/CONFORMANCE.md says the corrected basin (E7) is easiest computed from the
    dynamics: on every vector it is the smallest site of basinByDynamics."""
    pairs = [
        (d["basinCorrected"], min(d["basinByDynamics"]))
        for _, _, t in all_tests(docs)
        for d in t["expected"].get("jamDetails", [])
        if "basinCorrected" in d
    ]
    assert len(pairs) >= 400 and all(k == first for k, first in pairs)
