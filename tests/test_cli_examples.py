"""``blank-traffic examples``: each worked example of the paper checked against the spec and
the paper's printed rows; where they differ, the erratum is named and the difference is the
one docs/ERRATA.md records."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from test_paper_examples import FIG2, FIG4_LEFT, FIG4_RIGHT

from blank_traffic import spec
from blank_traffic.cli import main
from blank_traffic.examples import BY_NAME, EXAMPLES, compute, listing, show

ERRATA = (Path(__file__).parent.parent / "docs" / "ERRATA.md").read_text()


def test_the_examples_the_issue_asks_for_are_there() -> None:
    names = set(BY_NAME)
    assert {"intro-period6", "fig2", "jam-example", "fig4-left", "fig4-right"} <= names
    assert "linear-growth" in names
    witnessed = {e.erratum.split("-")[0] for e in EXAMPLES if e.erratum}
    # every erratum of docs/ERRATA.md with a configuration as its witness
    for ident in ("E1", "E4", "E5", "E6", "E7", "E8", "E9", "E10", "E11", "E12"):
        assert ident in witnessed, ident
    assert len(names) == len(EXAMPLES)


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.name for e in EXAMPLES])
def test_each_example_agrees_with_the_spec_unless_an_erratum_says_why(example) -> None:  # type: ignore[no-untyped-def]
    result = compute(example)
    assert result.facts or result.spec_rows, "an example shows something"
    if example.erratum:
        assert not result.agrees, f"{example.name}: no difference, but {example.erratum}"
        first = example.erratum.split("-")[0]
        assert re.search(rf"^### {first}\.", ERRATA, re.M), f"{first} is not in ERRATA.md"
    else:
        assert result.agrees, f"{example.name}: the paper and the spec differ"
    assert all(isinstance(p, str) and isinstance(s, str) for _, p, s in result.facts)


def test_printed_rows_are_the_figures() -> None:
    assert BY_NAME["fig2"].paper_rows == tuple(FIG2)
    assert compute(BY_NAME["fig2"]).spec_rows == tuple(FIG2)
    for name, panel in (("fig4-left", FIG4_LEFT), ("fig4-right", FIG4_RIGHT)):
        e = BY_NAME[name]
        assert tuple(zip(e.offsets, e.paper_rows, strict=True)) == tuple(panel)
    intro = compute(BY_NAME["intro-period6"])
    assert intro.spec_rows == intro.paper_rows == ("01..1.", "a.1..0", "1..1.0", ".1..0a")


def test_fig4_right_differs_only_in_the_row_of_e7_3() -> None:
    result = compute(BY_NAME["fig4-right"])
    differ = [
        t
        for t, (p, s) in enumerate(zip(result.paper_rows, result.spec_rows, strict=True))
        if p != s
    ]
    assert differ == [1]
    assert result.spec_rows[1] == "[.a...0a]"  # the algorithm's k = 0, not the figure's 3
    assert compute(BY_NAME["fig4-left"]).agrees


#: The numbers docs/ERRATA.md records: example -> (fact, the paper's reading, the spec).
RECORDED = {
    "e6-a1": ("life-time", "2", "1"),
    "e7-strict": ("life-time", "4", "2"),
    "e7-jump": ("life-time", "6", "3"),
    "e7-fig4": ("life-time", "5", "3"),
    "e7-fast": ("life-time", "4", "1"),
    "e8-single-site": ("life-time with BA = x[m, m]", "1", "7"),
    "e10-gap": ("gap after 3 steps", "<= 7", "8"),
    "e11-count": ("N = m - k + 1", "3", "2"),
    "e12-num-part": ("N_p(x[0, 0])", "0", "1"),
    "e9-fd": ("FD(rho = 1/10)", "['0', '1']", "['1']"),
    "e5-footnote": ("(e:life-def) as printed", "2", "3"),
}


@pytest.mark.parametrize("name", sorted(RECORDED))
def test_the_differences_are_those_errata_records(name: str) -> None:
    fact, paper, computed = RECORDED[name]
    found = [(p, s) for what, p, s in compute(BY_NAME[name]).facts if what.startswith(fact)]
    assert found == [(paper, computed)]


def test_theorem_examples_replay_with_the_spec() -> None:
    """The spec's side of a theorem example is the spec's own life-time and printed basin."""
    for e in EXAMPLES:
        if e.kind != "theorem":
            continue
        assert e.jam is not None
        x = spec.parse(e.text, e.a)
        life = spec.lifetime(x, *e.jam, e.a, e.v)
        facts = {what: (p, s) for what, p, s in compute(e).facts}
        paper, computed = facts["life-time tau(J): the paper W(BA(J)), the spec by the dynamics"]
        assert computed == str(life)
        assert paper == str(spec.lifetime_by_theorem(x, *e.jam, e.a))


def test_listing_and_show_fit_100_columns(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["examples"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines() == listing()
    for e in EXAMPLES:
        assert re.search(rf"^{re.escape(e.name)}\s+{re.escape(e.label)}\s", out, re.M)
        for line in show(e):
            assert len(line) <= 100, (e.name, line)


def test_show_fig4_right(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["examples", "fig4-right"]) == 0
    out = capsys.readouterr().out
    assert "  a.[..0a]    [.a...0a]   <- differs" in out
    assert "the paper and the spec differ: see docs/ERRATA.md E7." in out
    assert "(eq:life-cond)" in out  # the paper's own text is quoted


def test_show_an_agreeing_example(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["examples", "intro-period6"]) == 0
    out = capsys.readouterr().out
    assert out.rstrip().endswith("the paper and the spec agree.")
    assert "01..1. -> a.1..0 -> 1..1.0 -> .1..0a" in out
