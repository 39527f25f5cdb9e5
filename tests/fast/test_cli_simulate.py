"""``blank-traffic simulate``: jams, basins and life-times on screen, the signed dynamics of
Fig. 2, JSON of every state, configurations from files, streamed rows; checked against the
spec, in-process through ``main(argv)``."""

from __future__ import annotations

import io
import json
import os
from fractions import Fraction
from pathlib import Path

import pytest
from blank_traffic.paper.figures import FIG2

from blank_traffic import __version__, diagram, spec
from blank_traffic.cli import main

HALF = Fraction(1, 2)


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    status = main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_jams_mark_fig4_left_and_print_life_time_and_basins(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["simulate", "...1..0", "--a", "1/2", "--steps", "4", "--boundary", "line", "--jams"]
    status, out, err = run([*argv, "--basin", "printed"], capsys)
    assert status == 0 and err == ""
    rows = out.splitlines()
    # Fig. 4 (left) with the jam in parentheses: the brackets are the figure's.
    assert rows[:5] == [
        "..[.1..(0)]..",
        "...[.1.(a)]..",
        "....[.(0)]1..",
        ".....[(a)].1.",
        ".....1..1",
    ]
    x = spec.parse("...1..0", HALF)
    assert spec.lifetime(x, 6, 6, HALF) == 4
    assert "  J = x[6, 6]  life-time 4" in rows
    assert "    Theorem 2.1 printed:   BA = x[2, 6], W = 4" in rows
    assert (
        f"    Theorem 2.1 corrected: BA = x[{diagram.basin(x, 6, 6, HALF, 'corrected')}, 6], W = 4"
        in rows
    )
    assert "    particles that join J(t): initial sites [3, 6]" in rows
    assert spec.basin_by_dynamics(x, 6, 6, HALF) == (3, 6)


def test_jams_flag_a_wrong_theorem_under_the_diagram(capsys: pytest.CaptureFixture[str]) -> None:
    """E7.1: 0..0, a = 1/2: Theorem 2.1 as printed gives W = 4, the life-time is 2."""
    argv = ["simulate", "0..0", "--a", "1/2", "--steps", "2", "--boundary", "line", "--jams"]
    status, out, _ = run(argv, capsys)
    assert status == 0
    assert "  J = x[3, 3]  life-time 2" in out
    assert "Theorem 2.1 printed:   BA = x[-1, 3], W = 4  != life-time (docs/ERRATA.md E6-E7)" in out
    assert "Theorem 2.1 corrected: BA = x[3, 3], W = 2\n" in out


def test_jams_on_a_ring_are_marked_and_wrap(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run(["simulate", "0.0.00", "--a", "1/2", "--steps", "0", "--jams"], capsys)
    assert status == 0
    x = spec.parse("0.0.00", HALF)
    assert spec.jams(x, "ring") == ((2, 2), (4, 6))  # the second wraps past site 5
    assert out.splitlines()[0] == "0).(0).(00"
    assert "defined on the line" in out


def test_the_paper_jam_example_is_marked_as_in_section_2(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["simulate", ".a...0...1...001...000a.1", "--a", "1/2", "--steps", "0"]
    status, out, _ = run([*argv, "--boundary", "line", "--jams"], capsys)
    assert status == 0
    assert out.splitlines()[0].replace("[", "").replace("]", "") == (
        ".(a)...(0)...1...(00)1...(000a).1"
    )


@pytest.mark.parametrize("boundary", ["ring", "line"])
def test_json_holds_every_state_exactly_with_provenance(
    boundary: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "run.json"
    argv = ["simulate", ".0...00", "--a", "1/2", "--steps", "5", "--boundary", boundary]
    status, out, _ = run([*argv, "--jams", "--json", str(path)], capsys)
    assert status == 0
    data = json.loads(path.read_text())
    x = spec.parse(".0...00", HALF)
    orbit = spec.orbit(x, HALF, 1, 5, boundary)
    assert [s["config"] for s in data["states"]] == [[str(q) for q in s] for s in orbit]
    assert [s["t"] for s in data["states"]] == list(range(6))
    assert data["provenance"]["version"] == __version__
    assert data["provenance"]["command"] == "blank-traffic " + " ".join(
        [*argv, "--jams", "--json", str(path)]
    )
    assert (data["a"], data["v"], data["steps"], data["boundary"]) == ("1/2", "1", 5, boundary)
    for entry, state in zip(data["states"], orbit, strict=True):
        found = [(j["n"], j["m"]) for j in entry.get("jams", [])]
        assert found == list(spec.jams(state, boundary))
        for jam in entry.get("jams", []):
            if boundary == "line":
                assert jam["basin"]["printed"] == spec.basin_by_theorem(
                    state, jam["n"], jam["m"], HALF
                )
    if boundary == "line":
        first = {(j["n"], j["m"]): j for j in data["jams_at_t0"]}
        assert first[(5, 6)]["lifetime"] == spec.lifetime(x, 5, 6, HALF) == 4
        assert first[(5, 6)]["basin_weight"]["printed"] == 4
        assert first[(5, 6)]["joining_sites"] == [5, 6]


def test_signed_reproduces_fig2(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(["simulate", "--signed", FIG2[0], "--a", "1/2", "--steps", "6"], capsys)
    assert status == 0 and err == ""
    assert out.splitlines() == list(FIG2)


def test_signed_literal_stops_where_the_printed_rules_break(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """E3: the rules as printed give velocity 2 > v at t = 1; the run stops there, status 1."""
    path = tmp_path / "fig2.json"
    argv = ["simulate", "--signed", "--reading", "literal", FIG2[0], "--a", "1/2", "--steps", "6"]
    status, out, err = run([*argv, "--json", str(path)], capsys)
    assert status == 1
    assert out.splitlines() == [FIG2[0], ". 1 . . . 2 . . . 0 a a a . a a . . . . ."]
    assert err.count("\n") == 1 and "stopped after t = 1" in err and "E3" in err
    data = json.loads(path.read_text())
    assert len(data["states"]) == 2 and data["reading"] == "literal"
    assert data["states"][1]["particles"][1] == [5, "2"]
    assert "stopped after t = 1" in data["stopped"]


def test_signed_refuses_a_ring(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(
        ["simulate", "--signed", "1 . -1", "--a", "1/2", "--boundary", "ring"], capsys
    )
    assert status == 2 and err.count("\n") == 1 and "line" in err


def test_config_file_and_stdin(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "x.txt"
    path.write_text("01..1.\n")
    status, out, _ = run(
        ["simulate", "--config-file", str(path), "--a", "1/2", "--steps", "3"], capsys
    )
    assert status == 0 and out.splitlines() == ["01..1.", "a.1..0", "1..1.0", ".1..0a"]
    monkeypatch.setattr("sys.stdin", io.StringIO("0 1 . .\n 1 .\n"))
    status, out, _ = run(["simulate", "--config-file", "-", "--a", "1/2", "--steps", "3"], capsys)
    assert status == 0 and out.splitlines() == ["01..1.", "a.1..0", "1..1.0", ".1..0a"]
    status, _, err = run(["simulate", "01.", "--config-file", str(path), "--a", "1/2"], capsys)
    assert status == 2 and "not both" in err
    status, _, err = run(
        ["simulate", "--config-file", str(tmp_path / "no.txt"), "--a", "1"], capsys
    )
    assert status == 2 and err.count("\n") == 1 and "cannot read it" in err


def test_a_large_configuration_from_a_file_equals_the_spec(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """30000 sites from a file (the engine steps them; the rows equal the spec's)."""
    import random

    rng = random.Random(1234)
    text = "".join(rng.choice("..0") for _ in range(30_000))
    path = tmp_path / "big.txt"
    path.write_text(text)
    status, out, _ = run(
        ["simulate", "--config-file", str(path), "--a", "1/2", "--steps", "2"], capsys
    )
    assert status == 0
    orbit = spec.orbit(spec.parse(text, HALF), HALF, 1, 2)
    assert out.splitlines() == [spec.render(s, HALF) for s in orbit]


@pytest.mark.parametrize("boundary", ["ring", "line"])
def test_states_on_the_engine_equal_the_spec(boundary: str) -> None:
    x = spec.parse("01..1.0.a..0...1." * 3, HALF)
    mine = list(diagram.states(x, HALF, Fraction(1), 40, boundary, engine_from=1))
    assert mine == list(spec.orbit(x, HALF, 1, 40, boundary))
    assert list(diagram.states(x, HALF, Fraction(1), 40, boundary)) == mine


class Closing(io.StringIO):
    """A reader that goes away after a few rows (as ``| head`` does)."""

    def __init__(self, rows: int) -> None:
        super().__init__()
        self.rows = rows

    def write(self, text: str) -> int:
        if self.getvalue().count("\n") >= self.rows:
            raise BrokenPipeError
        return super().write(text)


def test_long_runs_stream_their_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    """10^9 steps of a small ring: the first rows come out at once and nothing is kept (a
    run that stored its states first would not get there: orbit(10^9) needs ~100 GB)."""
    out = Closing(rows=3000)
    monkeypatch.setattr("sys.stdout", out)
    monkeypatch.setattr(os, "dup2", lambda *a: None)  # keep the test runner's stdout
    argv = ["simulate", "01..1.", "--a", "1/2", "--steps", "1e9", "--max-work", "1e10"]
    assert main(argv) == 0
    rows = out.getvalue().splitlines()
    assert len(rows) == 3000
    assert rows[:4] == ["01..1.", "a.1..0", "1..1.0", ".1..0a"]
    assert rows[-1] == spec.render(spec.orbit(spec.parse("01..1.", HALF), HALF, 1, 2999)[-1], HALF)


def test_interrupted_json_leaves_the_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "run.json"
    path.write_text("old\n")

    class Interrupting(io.StringIO):
        def write(self, text: str) -> int:
            if self.getvalue().count("\n") >= 3:
                raise KeyboardInterrupt
            return super().write(text)

    monkeypatch.setattr("sys.stdout", Interrupting())
    argv = ["simulate", "01..1.", "--a", "1/2", "--steps", "1e8", "--json", str(path)]
    assert main([*argv, "--max-work", "1e10"]) == 130
    assert path.read_text() == "old\n"
    assert sorted(os.listdir(tmp_path)) == ["run.json"]
    assert capsys.readouterr().err == "blank-traffic: interrupted\n"


def test_png_goes_through_the_plotting_module(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("matplotlib")
    pytest.importorskip("blank_traffic.support.plot")
    path = tmp_path / "fig.png"
    status, _, err = run(
        ["simulate", "01..1.", "--a", "1/2", "--steps", "3", "--png", str(path)], capsys
    )
    assert status == 0, err
    assert path.stat().st_size > 0


def test_png_into_a_missing_folder_is_refused_first(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(
        ["simulate", "01..1.", "--a", "1/2", "--png", "/nonexistent/x.png"], capsys
    )
    assert status == 2 and out == "" and err.count("\n") == 1


def test_fast_parse_equals_the_spec() -> None:
    import random

    rng = random.Random(1234)
    for _ in range(300):
        compact = "".join(rng.choice(".01a") for _ in range(rng.randrange(0, 12)))
        spaced = " ".join(
            rng.choice([".", "0", "1", "a", "1/3", "2/3", "-1", "x", "01"])
            for _ in range(rng.randrange(1, 8))
        )
        for text in (compact, spaced):
            try:
                expected: object = spec.parse(text, HALF)
            except spec.ModelError as err:
                expected = str(err)
            try:
                got: object = diagram.parse(text, HALF)
            except spec.ModelError as err:
                got = str(err)
            assert got == expected, text


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize(("rows_to", "shown"), [(io.StringIO, True), (Terminal, False)])
def test_progress_bar_on_stderr_when_rows_go_to_a_file(
    rows_to: type, shown: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    err, out = Terminal(), rows_to()
    monkeypatch.setattr("sys.stderr", err)
    monkeypatch.setattr("sys.stdout", out)
    monkeypatch.setattr("blank_traffic.cli.PROGRESS_DELAY", 0.0)
    assert main(["simulate", "01..1.", "--a", "1/2", "--steps", "200"]) == 0
    assert len(out.getvalue().splitlines()) == 201
    assert ("simulate [" in err.getvalue() and "100% 200/200" in err.getvalue()) is shown
    assert (err.getvalue() == "") is not shown


def test_a_compact_configuration_over_several_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "x.txt"
    path.write_text("01..\n1.\n\n")
    status, out, _ = run(
        ["simulate", "--config-file", str(path), "--a", "1/2", "--steps", "1"], capsys
    )
    assert status == 0 and out.splitlines() == ["01..1.", "a.1..0"]
