"""A user's conjecture cannot break the search (issue 17, items 2 and 3): what it raises is
shown as its own, with the instance and the replay; a result that is not a bool is an error,
never read by truthiness; a budget stops a claim that loops or sleeps; an empty domain is an
error; a search too large for --max-work is refused before it starts."""

from __future__ import annotations

import sys
import textwrap
from fractions import Fraction as F
from pathlib import Path

import pytest
from blank_traffic.paper.claims import Claim, Domain
from blank_traffic.search import engines
from blank_traffic.search.registry import BY_ID
from blank_traffic.spec import ModelError

from blank_traffic.cli import main

MODULE = """
import sys
import time
from fractions import Fraction as F

from blank_traffic.paper.claims import Claim, Domain


def ok(inst):
    return True


def raises(inst):
    return {}[inst.boundary]


def exits(inst):
    sys.exit(0)


def exits_3(inst):
    sys.exit(3)


def interrupts_nothing(inst):
    raise GeneratorExit


def loops(inst):
    while True:
        pass


def sleeps(inst):
    time.sleep(30)
    return True


SEEN = set()


def flaky(inst):
    # fails the first time it meets an instance and holds when asked again (state kept
    # between calls): what a random claim does, but every time
    if repr(inst) in SEEN:
        return True
    SEEN.add(repr(inst))
    return False


def two_args(inst, other):
    return True


def particles_at_most_two(inst):
    return sum(1 for z in inst.config if z >= 0) <= 2


def ok_claim_holds(inst):
    return True


BIG = Claim("big", "", "", "", Domain(("line",), (F(1),), (F(1),), 40), ok, ("exhaustive",))
NO_ENGINES = Claim("x", "", "", "", Domain(("line",), (F(1),), (F(1),), 2), ok, ())
BAD_ENGINE = Claim("x", "", "", "", Domain(("line",), (F(1),), (F(1),), 2), ok, ("magic",))
NO_BOUNDARIES = Claim("x", "", "", "", Domain((), (F(1),), (F(1),), 2), ok, ("exhaustive",))
BAD_BOUNDARY = Claim("x", "", "", "", Domain(("torus",), (F(1),), (F(1),), 2), ok, ("exhaustive",))
NO_A = Claim("x", "", "", "", Domain(("line",), (), (F(1),), 2), ok, ("exhaustive",))
ZERO_A = Claim("x", "", "", "", Domain(("line",), (F(0),), (F(1),), 2), ok, ("exhaustive",))
ZERO_SITES = Claim("x", "", "", "", Domain(("line",), (F(1),), (F(1),), 0), ok, ("exhaustive",))
EMPTY = Claim(
    "empty", "", "", "", Domain(("line",), (F(1),), (F(1),), 3, instance_ok=lambda i: False),
    ok, ("exhaustive",),
)
GOOD = Claim("good", "", "", "", Domain(("ring",), (F(1, 2),), (F(1),), 4), ok, ("exhaustive",))
"""

#: Results that are not a bool, each as the body of a claim.
NON_BOOLS = {
    "str_false": '"False"',
    "str_empty": '""',
    "none": "None",
    "int_0": "0",
    "int_1": "1",
    "float": "0.0",
    "fraction": "F(1, 2)",
    "list": "[]",
    "tuple": "(False,)",
    "generator": "(x for x in ())",
    "exception": "ValueError('no')",
    "type": "bool",
    "instance": "inst",
}

#: What a claim may raise, each as a statement.
RAISES = {
    "zero_division": "1 / 0",
    "key_error": "{}['k']",
    "type_error": "len(inst)",
    "attribute_error": "inst.nothing",
    "recursion": "(lambda f: f(f))(lambda f: f(f))",
    "assertion": "assert False, 'no'",
    "model_error": "__import__('blank_traffic.spec').spec.parse('x?', 1)",
    "memory_error": "raise MemoryError",
    "stop_iteration": "next(iter(()))",
    "base_exception": "raise BaseException('odd')",
}


@pytest.fixture
def claims_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    text = MODULE
    for name, body in NON_BOOLS.items():
        text += f"\n\ndef returns_{name}(inst):\n    return {body}\n"
    for name, statement in RAISES.items():
        text += f"\n\ndef raises_{name}(inst):\n    {statement}\n    return True\n"
    (tmp_path / "uclaims.py").write_text(text, encoding="utf-8")
    (tmp_path / "usyntax.py").write_text("def f(:\n", encoding="utf-8")
    (tmp_path / "uimport.py").write_text("import no_such_module_zz\n", encoding="utf-8")
    (tmp_path / "uraise.py").write_text("raise RuntimeError('at import')\n", encoding="utf-8")
    (tmp_path / "uexit.py").write_text("import sys\nsys.exit(0)\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("uclaims", "usyntax", "uimport", "uraise", "uexit"):
        sys.modules.pop(name, None)
    return tmp_path


def search(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(["search", *argv])
    out, err = capsys.readouterr()
    assert "Traceback (most recent call last)" not in err, err
    return status, out, err


def last_line(err: str) -> str:
    return err.strip().splitlines()[-1]


@pytest.mark.parametrize("name", sorted(NON_BOOLS))
@pytest.mark.parametrize("engine", ["exhaustive", "random"])
def test_a_result_that_is_not_a_bool_is_an_error(
    claims_dir: Path, capsys: pytest.CaptureFixture[str], name: str, engine: str
) -> None:
    status, out, err = search(
        capsys, "--claim", f"uclaims:returns_{name}", "--engine", engine, "--max-sites", "3"
    )
    assert status == 4, (out, err)
    line = last_line(err)
    assert line.startswith(f"blank-traffic: error: claim uclaims:returns_{name} returned ")
    assert "not a bool" in line and "replay: blank-traffic simulate" in line
    assert "verdict" not in out


@pytest.mark.parametrize("name", sorted(RAISES))
@pytest.mark.parametrize("engine", ["exhaustive", "random"])
def test_what_a_claim_raises_is_shown_as_the_claims(
    claims_dir: Path, capsys: pytest.CaptureFixture[str], name: str, engine: str
) -> None:
    status, out, err = search(
        capsys, "--claim", f"uclaims:raises_{name}", "--engine", engine, "--max-sites", "3"
    )
    assert status == 4, (out, err)
    assert "Traceback of the claim" in err
    assert "uclaims.py" in err  # the claim's own frame
    line = last_line(err)
    assert line.startswith(f"blank-traffic: error: claim uclaims:raises_{name} raised ")
    assert " on " in line and "(a = " in line and "replay: blank-traffic simulate" in line


@pytest.mark.parametrize("name", ["exits", "exits_3"])
def test_sys_exit_in_a_claim_does_not_end_the_search_silently(
    claims_dir: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    status, _, err = search(capsys, "--claim", f"uclaims:{name}", "--max-sites", "2")
    assert status == 4
    assert "called sys.exit(" in last_line(err)


@pytest.mark.parametrize(
    ("ref", "words"),
    [
        ("usyntax:f", ["cannot import usyntax", "SyntaxError"]),
        ("uimport:f", ["cannot import uimport", "no_such_module_zz"]),
        ("uraise:f", ["cannot import uraise", "RuntimeError", "at import"]),
        ("uexit:f", ["cannot import uexit", "sys.exit"]),
        ("no_such_module_zz:f", ["cannot import no_such_module_zz"]),
        (".uclaims:ok", ["not an absolute module name"]),
        ("..x:ok", ["not an absolute module name"]),
        ("a b:ok", ["not an absolute module name"]),
        ("uclaims:nothing", ["uclaims:nothing is nothing"]),
        ("uclaims:F", ["not a Python function of one Instance"]),
        ("uclaims:two_args", ["not a Python function of one Instance"]),
        ("builtins:len", ["builtin_function_or_method"]),
        ("uclaims", ["expected MODULE:NAME"]),
        (":ok", ["expected MODULE:NAME"]),
        ("uclaims:", ["expected MODULE:NAME"]),
        ("uclaims:NO_ENGINES", ["engines must be a non-empty tuple"]),
        ("uclaims:BAD_ENGINE", ["engines must be a non-empty tuple"]),
        ("uclaims:NO_BOUNDARIES", ["boundaries must be a non-empty tuple"]),
        ("uclaims:BAD_BOUNDARY", ["boundaries must be a non-empty tuple"]),
        ("uclaims:NO_A", ["a_values must be a non-empty tuple"]),
        ("uclaims:ZERO_A", ["a_values must be a non-empty tuple"]),
        ("uclaims:ZERO_SITES", ["max_sites must be a whole number"]),
        ("uclaims:EMPTY", ["its domain holds no instance"]),
        ("uclaims:BIG", ["estimated at over", "--max-work"]),
    ],
)
def test_claims_that_cannot_run_are_refused_in_one_line(
    claims_dir: Path, capsys: pytest.CaptureFixture[str], ref: str, words: list[str]
) -> None:
    status, out, err = search(capsys, "--claim", ref)
    assert status == 2, (out, err)
    line = last_line(err)
    assert line.startswith("blank-traffic: error: ")
    for word in words:
        assert word in line, line


def test_a_nondeterministic_claim_is_named_not_blamed_on_a_fast_path(
    claims_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status, _, err = search(capsys, "--claim", "uclaims:flaky", "--max-sites", "4")
    assert status == 2
    assert "same answer for the same instance" in err and "fast path" not in err


@pytest.mark.parametrize(("name", "engine"), [("loops", "exhaustive"), ("sleeps", "random")])
def test_the_budget_stops_a_claim_that_loops_or_sleeps(
    claims_dir: Path, capsys: pytest.CaptureFixture[str], name: str, engine: str
) -> None:
    status, out, _ = search(
        capsys, "--claim", f"uclaims:{name}", "--engine", engine, "--budget", "0.3"
    )
    assert status == 3
    assert "verdict  unknown" in out and "while the claim was" in out


def test_a_good_user_claim_still_runs(claims_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = search(capsys, "--claim", "uclaims:GOOD")
    assert status == 0 and "no counterexample in this domain" in out
    status, out, _ = search(capsys, "--claim", "uclaims:particles_at_most_two", "--max-sites", "4")
    assert status == 1 and "counterexample  0 0 0" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["thm-2.1", "--max-sites", "3", "--a", "1/1000"],
        ["adm-preservation", "--max-sites", "40"],
        ["thm-2.1", "--max-sites", "8", "--max-work", "1000"],
        ["fd", "--engine", "random", "--examples", "1000000000", "--max-sites", "12"],
    ],
)
def test_a_search_too_large_is_refused_before_it_starts(
    capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    status, out, err = search(capsys, *argv)
    assert status == 2 and not out
    assert "site-steps" in err and "--max-work" in err and len(err.strip().splitlines()) == 1


def test_max_work_lifts_the_limit(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = search(capsys, "thm-2.1", "--max-sites", "4", "--max-work", "1")
    assert status == 2 and "estimated at" in err
    status, out, _ = search(capsys, "thm-2.1", "--max-sites", "4", "--max-work", "100000")
    assert status == 1 and "counterexample" in out


@pytest.mark.parametrize(
    ("argv", "word"),
    [
        (["thm-2.1", "--examples", "5"], "--examples"),
        (["thm-2.1", "--seed", "3"], "--seed"),
        (["fd", "--engine", "random", "--scheduler", "tcp://127.0.0.1:1"], "--scheduler"),
        (["thm-2.1", "--check-manifest"], "--check-manifest"),
    ],
)
def test_options_the_engine_would_ignore_are_refused(
    capsys: pytest.CaptureFixture[str], argv: list[str], word: str
) -> None:
    status, _, err = search(capsys, *argv)
    assert status == 2 and word in err


@pytest.mark.parametrize(
    "options",
    [
        {"a_values": [0]},
        {"a_values": ["-1/2"]},
        {"a_values": []},
        {"v_values": ["x"]},
        {"budget": 0},
        {"budget": -1},
        {"budget": float("nan")},
        {"budget": float("inf")},
        {"budget": True},
        {"budget": "1"},
        {"seed": None},
        {"seed": "x"},
        {"seed": 1.5},
        {"seed": -1},
        {"seed": True},
        {"examples": 0},
        {"examples": -3},
        {"examples": 2.0},
        {"max_sites": 0},
        {"max_sites": 2.5},
        {"max_sites": True},
        {"max_work": 0},
    ],
)
def test_the_engines_api_refuses_bad_parameters(options: dict[str, object]) -> None:
    with pytest.raises(ModelError):
        engines.run(BY_ID["fd"], "random", **options)  # type: ignore[arg-type]


def test_the_engines_api_reads_a_as_text() -> None:
    claim = BY_ID["thm-2.1"]
    as_text = engines.run(claim, "exhaustive", max_sites=4, a_values=["1/2"])
    exact = engines.run(claim, "exhaustive", max_sites=4, a_values=[F(1, 2)])
    assert (as_text.verdict, as_text.counterexample) == (exact.verdict, exact.counterexample)


def test_a_user_claim_object_keeps_its_domain(
    claims_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from blank_traffic.search.user import Guarded, load

    claim = load("uclaims:GOOD", None)
    assert isinstance(claim.holds, Guarded) and claim.domain.max_sites == 4
    assert claim.domain.boundaries == ("ring",)


def test_module_text_is_valid_python() -> None:
    compile(textwrap.dedent(MODULE), "uclaims.py", "exec")
    assert isinstance(Claim, type) and isinstance(Domain, type)
