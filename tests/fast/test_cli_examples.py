"""``blank-traffic examples``: each worked example of the paper checked against the spec and
the paper's printed rows; where they differ, the erratum is named and the difference is the
one docs/ERRATA.md records."""

from __future__ import annotations

import re
from fractions import Fraction
from pathlib import Path

import pytest
from blank_traffic.paper.figures import FIG2, FIG4_LEFT, FIG4_RIGHT, PERIOD6

from blank_traffic import spec
from blank_traffic.cli import main
from blank_traffic.examples import BY_NAME, EXAMPLES, compute, listing, show

ERRATA = (Path(__file__).resolve().parents[2] / "docs" / "ERRATA.md").read_text()

#: The errata found by the search (E13-E17) and the experiments (E30-E31): their examples.
NEW = {
    "E13": "e13-life-cond",
    "E14": "e14-ba-shift",
    "E15": "e15-one-change",
    "E16": "e16-full-ring",
    "E17": "e17-constants",
    "E30": "e30-free-density",
    "E31": "e31-block",
}


def entry(ident: str) -> str:
    """The text of docs/ERRATA.md's entry ``ident``: from its heading to the next heading."""
    found = re.search(rf"^### {ident}\.(.*?)(?=^##)", ERRATA + "\n##", re.M | re.S)
    assert found, f"{ident} is not in docs/ERRATA.md"
    return found.group(1)


def test_the_examples_the_issue_asks_for_are_there() -> None:
    names = set(BY_NAME)
    assert {"intro-period6", "fig2", "jam-example", "fig4-left", "fig4-right"} <= names
    assert "linear-growth" in names
    witnessed = {e.erratum.split("-")[0] for e in EXAMPLES if e.erratum}
    # every erratum of docs/ERRATA.md with a configuration as its witness
    for ident in ("E1", "E4", "E5", "E6", "E7", "E8", "E9", "E10", "E11", "E12", *NEW):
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


def test_the_spec_draws_the_printed_figures() -> None:
    """The rows as printed (paper.figures) against what the spec computes from each
    figure's first row: Fig. 2, Fig. 4 (left), the period-6 example; Fig. 4 (right) differs
    in one row (the next test)."""
    assert compute(BY_NAME["fig2"]).spec_rows == FIG2
    left = BY_NAME["fig4-left"]
    assert tuple(zip(left.offsets, compute(left).spec_rows, strict=True)) == FIG4_LEFT
    right = compute(BY_NAME["fig4-right"]).spec_rows
    assert [r for r, (_, p) in zip(right, FIG4_RIGHT, strict=True) if r != p] == ["[.a...0a]"]
    assert compute(BY_NAME["intro-period6"]).spec_rows == PERIOD6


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


#: The numbers docs/ERRATA.md records: (example, fact, the paper's reading, the spec).
RECORDED = [
    ("e6-a1", "life-time", "2", "1"),
    ("e7-strict", "life-time", "4", "2"),
    ("e7-jump", "life-time", "6", "3"),
    ("e7-fig4", "life-time", "5", "3"),
    ("e7-fast", "life-time", "4", "1"),
    ("e8-single-site", "life-time with BA = x[m, m]", "1", "7"),
    ("e10-gap", "gap after 3 steps", "<= 7", "8"),
    ("e11-count", "N = m - k + 1", "3", "2"),
    ("e12-num-part", "N_p(x[0, 0])", "0", "1"),
    ("e9-fd", "FD(rho = 1/10)", "['0', '1']", "['1']"),
    ("e5-footnote", "(e:life-def) as printed", "2", "3"),
    # E13: k = 1, N_h + 1 = 2 = W, x_0 = 0 < 1 - a; after one step a . a, x_0 = a not < 0
    ("e13-life-cond", "BA(J) by Theorem 2.1 as printed", "", "x[1, 2]"),
    ("e13-life-cond", "(eq:life-time-h) at k = 1", "", "1 + 1 = 2"),
    (
        "e13-life-cond",
        "(eq:life-cond) at t = 0, k = 1",
        "",
        "x_0 = 0, 1 - a = 1/2; x_-1 = -1, 1 - 2a = 0",
    ),
    ("e13-life-cond", "x(1) = T x", "", "a.a, x[2, 2]"),
    (
        "e13-life-cond",
        "(eq:life-cond) at t = 1, k + 1 = 2",
        "",
        "x_1 = -1, 1 - a = 1/2; x_0 = 1/2, 1 - 2a = 0",
    ),
    ("e13-life-cond", "(eq:life-cond) holds at every t", "yes", "no"),
    (
        "e13-life-cond",
        "the exhaustive engine's minimal counterexample",
        "",
        "0 . 0   (a = 1/2, v = 1, line, jam x[2, 2]); 116 instances searched",
    ),
    # E14: BA(J(0)) = x[1, 2], W = 2 = the life-time; at t = 1 k = -1, W = 3; corrected: -1
    ("e14-ba-shift", "BA(J(0)) by Theorem 2.1 as printed", "", "x[1, 2], W = 2"),
    ("e14-ba-shift", "tau(J) = W(BA(J))", "2", "2"),
    ("e14-ba-shift", "BA(J(1))", "x[2, 2]", "x[-1, 2]"),
    ("e14-ba-shift", "W(BA(J(1)))", "1", "3"),
    ("e14-ba-shift", "claims ba-shift:printed, ba-weight:printed", "yes, yes", "no, no"),
    ("e14-ba-shift", "the corrected basin (E7): W at t = 0, 1", "2, 1", "2, 1"),
    (
        "e14-ba-shift",
        "the exhaustive engine's minimal counterexample to ba-shift:printed",
        "",
        "0 . 0   (a = 1/3, v = 1, line, jam x[2, 2]); 116 instances searched",
    ),
    (
        "e14-ba-shift",
        "the exhaustive engine's minimal counterexample to ba-weight:printed",
        "",
        "0 . 0   (a = 1/3, v = 1, line, jam x[2, 2]); 116 instances searched",
    ),
    # E15: a . 0, 2/3 . a, 1 . 2/3, . 0 1; from t = 2 to 3 the leader leaves, site 0 joins
    (
        "e15-one-change",
        "x(t) with J(t) in parentheses",
        "",
        "a.(0), 2/3 . (a), 1 . (2/3), .(0)1, .(a).1, . (2/3) . . 1",
    ),
    (
        "e15-one-change",
        "steps in which the leader leaves and a particle joins",
        "none",
        "t = 2 -> 3: the particle from site 2 leaves, the one from site 0 joins (J(3) = x[1, 1])",
    ),
    ("e15-one-change", "claim jam-one-change:strict", "yes", "no"),
    ("e15-one-change", "claim jam-one-change (", "yes", "yes"),
    (
        "e15-one-change",
        "the exhaustive engine's minimal counterexample",
        "",
        "a . 0   (a = 1/3, v = 1, line, jam x[2, 2]); 116 instances searched",
    ),
    # E16: density 1 > gamma_2 but no jam; V = 0, the lower branch
    ("e16-full-ring", "rho(x) > gamma_2", "", "1 > 1/2: yes"),
    ("e16-full-ring", "jams (e:jam-def1)-(e:jam-def2) on the ring", "", "[]"),
    ("e16-full-ring", "ultimately jammed", "yes", "no"),
    ("e16-full-ring", "V(x) on the lower branch", "0", "0"),
    # E17: a = 1/3, N = 3, M = 2, B = 10, A = 3; y = . . . 0 0 . . . . . has two sites changed,
    # density 1/5 < 1/4 and V = 1; the engine's . . . . . . . . . 0 three; . . . 0 0 at 1/2: V = 1
    ("e17-constants", "N, M, rho", "", "N = 3, M = 2, rho = 2/5, 1/4 < 2/5 < 1/2"),
    ("e17-constants", "B = 2k(N + M)", "", "B = 10, A = 3 (w = 3)"),
    ("e17-constants", "x ultimately jammed, V(x)", "yes, 1/2", "yes, 1/2"),
    (
        "e17-constants",
        "the entry's y = . . . 0 0 . . . . .: sites changed",
        "",
        "2 <= 3: yes; rho(y) = 1/5, gamma_1 = 1/4",
    ),
    ("e17-constants", "the entry's y ultimately jammed", "yes", "no, V = 1"),
    (
        "e17-constants",
        "the engine's minimal y = . . . . . . . . . 0: sites changed",
        "",
        "3 <= 3: yes; rho(y) = 1/10, gamma_1 = 1/4",
    ),
    ("e17-constants", "the engine's minimal y ultimately jammed", "yes", "no, V = 1"),
    ("e17-constants", "finding 1: the block . . . 0 0 at a = 1/2", "yes, 3/4", "no, 1"),
    # E30: l = 4, gamma = 3/8: [2 l gamma] = 3, sites 0 and 2, 1.1....., density 1/4 not 3/8
    ("e30-free-density", "l = 4, gamma = 3/8: [2 l gamma]", "", "3; 2 sites 0, 2 (1.1.....)"),
    ("e30-free-density", "l = 4, gamma = 3/8: rho(x)", "3/8", "1/4"),
    ("e30-free-density", "l = 100, gamma = 2/5: rho(x)", "2/5", "41/200"),
    ("e30-free-density", "the fix (spec.constructions.free)", "", "1.1.1..., 3/8, 1"),
    # E31: 00..., a = 1/2: rho = 2/5 in (1/3, 1/2) but V = 1; N = w M - 1 for every M
    ("e31-block", "rho = M/(N + M) in (gamma_1, gamma_2)", "", "2/5 in (1/3, 1/2): yes"),
    ("e31-block", "ultimately jammed", "yes", "no"),
    ("e31-block", "V(x): the lower branch", "3/4", "1"),
    # E31's law: the lower branch exactly when N <= w (M - 1); M = 4, w = 2: N <= 6
    (
        "e31-block",
        "V of the block with M = 4",
        "N = 5: 5/8, N = 6: 3/4, N = 7: 7/8",
        "N = 5: 5/8, N = 6: 3/4, N = 7: 1",
    ),
]


@pytest.mark.parametrize(
    ("name", "fact", "paper", "computed"),
    RECORDED,
    ids=[f"{name}:{fact}" for name, fact, _, _ in RECORDED],
)
def test_the_differences_are_those_errata_records(
    name: str, fact: str, paper: str, computed: str
) -> None:
    found = [(p, s) for what, p, s in compute(BY_NAME[name]).facts if what.startswith(fact)]
    assert found == [(paper, computed)]


#: Where the paper's reading and the spec's differ in the new examples (fact prefixes);
#: every other fact with a paper's side agrees.
DIFFERS = {
    "e13-life-cond": {"the printed algorithm at t = 1", "(eq:life-cond) holds at every t"},
    "e14-ba-shift": {"BA(J(1))", "W(BA(J(1)))", "claims ba-shift", "at a = 1/3"},
    "e15-one-change": {"steps in which", "claim jam-one-change:strict"},
    "e16-full-ring": {"ultimately jammed"},
    "e17-constants": {"the entry's y ultimately", "the engine's minimal y ultimately", "finding 1"},
    "e30-free-density": {"l = 4, gamma = 3/8: rho", "l = 100, gamma = 2/5: rho"},
    "e31-block": {"ultimately jammed", "V(x)", "V of the block with"},
}


@pytest.mark.parametrize("ident", sorted(NEW))
def test_new_errata_examples_differ_exactly_where_the_entry_says(ident: str) -> None:
    e = BY_NAME[NEW[ident]]
    assert e.erratum == ident and e.label == ident
    assert e.text in entry(ident), "the example's input is the entry's witness"
    result = compute(e)
    differing = {what for what, p, s in result.facts if p and p != s}
    prefixes = DIFFERS[e.name]
    assert all(any(what.startswith(p) for p in prefixes) for what in differing), differing
    assert all(any(what.startswith(p) for what in differing) for p in prefixes), prefixes
    assert not result.agrees


@pytest.mark.parametrize("ident", sorted(NEW))
def test_each_new_entry_names_the_command_that_reproduces_it(ident: str) -> None:
    assert f"Reproduce: `blank-traffic examples {NEW[ident]}`" in entry(ident)


def test_e14_rows_show_the_boundary_moving_left() -> None:
    result = compute(BY_NAME["e14-ba-shift"])
    assert result.paper_rows == (".0[.0]", ".a.[a]")  # "shifted by 1 position to the right"
    assert result.spec_rows == (".0[.0]", "[.a.a]")  # the printed algorithm's k = -1


def test_e31_every_m_has_the_witness_n_equals_w_m_minus_1() -> None:
    facts = {what: (p, s) for what, p, s in compute(BY_NAME["e31-block"]).facts}
    paper, computed = facts["V of the block with N = w M - 1"]
    assert computed == "M = 2: 1, M = 3: 1, M = 4: 1, M = 5: 1, M = 6: 1"
    # the paper's reading: the lower branch (1/rho - 1)/w = ((w M - 1)/M)/w at w = 2
    assert paper == ", ".join(f"M = {m}: {Fraction(2 * m - 1, 2 * m)}" for m in range(2, 7))


@pytest.mark.parametrize("ident", sorted(NEW))
def test_new_examples_run_from_the_command_line(
    ident: str, capsys: pytest.CaptureFixture[str]
) -> None:
    name = NEW[ident]
    assert main(["examples", name]) == 0
    out = capsys.readouterr().out
    assert out.splitlines() == show(BY_NAME[name])
    assert out.startswith(f"{name}  ({ident})  ")
    assert out.rstrip().endswith(f"the paper and the spec differ: see docs/ERRATA.md {ident}.")
    assert "<- differs" in out
    assert max(len(line) for line in out.splitlines()) <= 100


def test_an_erratum_example_from_the_shell() -> None:
    """The installed command, as a user types it (one example; the rest run in-process)."""
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "blank_traffic", "examples", "e16-full-ring"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == show(BY_NAME["e16-full-ring"])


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
    assert max(len(line) for line in out.splitlines()) <= 100  # the listing itself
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


def test_the_readme_session_lists_the_examples_as_they_print() -> None:
    """The README's first session: each example line it shows is a line of the listing, in
    the listing's order, the last erratum example included."""
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    session = readme.split("$ blank-traffic examples  ", 1)[1].split("\n$ ", 1)[0]
    names = tuple(BY_NAME)
    shown = [line for line in session.splitlines() if line.startswith(names)]
    lines = listing()
    assert shown and all(line in lines for line in shown), shown
    assert [lines.index(line) for line in shown] == sorted(lines.index(line) for line in shown)
    assert shown[-1].startswith(EXAMPLES[-1].name)
    assert lines[-1] in session


def test_e17_engine_witness_is_what_the_engine_finds() -> None:
    """e17-constants replays the exhaustive engine's minimal counterexample without running
    the search (about 2 s); here the search runs once and must return exactly that ring."""
    from blank_traffic.search import engines
    from blank_traffic.search.registry import BY_ID

    from blank_traffic.examples import E17_ENGINE

    result = engines.run(BY_ID["thm-4.2"], "exhaustive", max_sites=10, a_values=[Fraction(1, 3)])
    assert result.counterexample is not None
    assert result.counterexample.config == spec.parse(E17_ENGINE, "1/3")
    assert result.counterexample.boundary == "ring"
