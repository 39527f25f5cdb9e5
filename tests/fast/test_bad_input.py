"""Bad input gets one clear line that names the site or parameter and the fix."""

from __future__ import annotations

import subprocess
import sys
from fractions import Fraction

import pytest
from blank_traffic.spec import (
    HOLE,
    ModelError,
    NotAdmissible,
    check_admissible,
    density,
    fundamental_diagram,
    is_admissible,
    jams,
    lifetime,
    parse,
    signed_step,
    step,
)

from blank_traffic.cli import main


def one_line(err: pytest.ExceptionInfo[ModelError]) -> str:
    text = str(err.value)
    assert "\n" not in text
    return text


def test_inadmissible_configuration_names_the_site_and_the_bound() -> None:
    with pytest.raises(NotAdmissible) as err:
        step(parse(".11.", 1), "1/2")
    assert err.value.site == 1
    assert one_line(err).startswith("site 1: velocity 1 but the next particle is at site 2")
    assert "< 1" in str(err.value)


def test_velocity_above_v_names_the_site() -> None:
    with pytest.raises(NotAdmissible, match=r"site 3: velocity 2 is outside \[0, v\] = \[0, 1\]"):
        check_admissible(parse("0..2...", 1), v=1, boundary="line")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"a": 0}, "a must be positive, got 0"),
        ({"a": "-1/2"}, "a must be positive, got -1/2"),
        ({"a": "1/2", "v": 0}, "v must be positive, got 0"),
        ({"a": 0.1}, "pass the string '1/10' instead"),
        ({"a": "one half"}, "cannot read 'one half' as a number"),
        ({"a": True}, "is a bool"),
    ],
)
def test_bad_parameters(kwargs: dict, message: str) -> None:
    with pytest.raises(ModelError) as err:
        step(parse("0..", 1), **kwargs)
    assert message in one_line(err)


def test_small_binary_floats_are_exact_fractions() -> None:
    assert step(parse("0..", 1), 0.5) == step(parse("0..", 1), "1/2") == (Fraction(1, 2), -1, -1)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0x.", "site 1: cannot read token 'x'"),
        ("0 1/0 .", "site 1: cannot read token '1/0'"),
        ("0 -1 .", "site 1: negative velocity '-1'"),
    ],
)
def test_unparseable_tokens_name_the_site(text: str, message: str) -> None:
    with pytest.raises(ModelError) as err:
        parse(text, "1/2")
    assert message in one_line(err)


def test_other_bad_arguments() -> None:
    with pytest.raises(ModelError, match="boundary must be 'ring' or 'line'"):
        step(parse("0.", 1), 1, boundary="torus")
    with pytest.raises(ModelError, match="reading must be 'literal' or 'figure'"):
        signed_step(((0, 0),), 1, reading="typeset")
    with pytest.raises(ModelError, match=r"x\[0, 1\] is not a jam"):
        lifetime(parse("0.0", 1), 0, 1, "1/2")
    with pytest.raises(ModelError, match=r"rho must lie in \[0, 1\]"):
        fundamental_diagram(2, "1/2")
    with pytest.raises(ModelError, match="sites must increase strictly"):
        signed_step(((1, 0), (0, 0)), "1/2")


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "blank_traffic", *args], capture_output=True, text=True, check=False
    )


def test_cli_prints_the_space_time_diagram() -> None:
    done = run_cli("simulate", "01..1.", "--a", "1/2", "--steps", "3")
    assert done.returncode == 0
    assert done.stdout.splitlines() == ["01..1.", "a.1..0", "1..1.0", ".1..0a"]


def test_cli_line_boundary_pads_rows_to_one_width(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "1", "--a", "1", "--steps", "2", "--boundary", "line"]) == 0
    assert capsys.readouterr().out.splitlines() == ["1..", ".1.", "..1"]


def test_cli_uses_one_separator_for_the_whole_diagram(capsys: pytest.CaptureFixture[str]) -> None:
    """A decimal string on the command line is exact (0.1 = 1/10); once a row needs a
    token longer than one character, every row is space-separated."""
    assert main(["simulate", "0..", "--a", "0.1", "--steps", "2"]) == 0
    assert capsys.readouterr().out.splitlines() == ["0 . .", "a . .", "1/5 . ."]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["simulate", "11.", "--a", "1/2"], "site 0: velocity 1 but the next particle"),
        (["simulate", "0..", "--a", "0"], "a must be positive"),
        (["simulate", "0..", "--a", "1/2", "--v", "-1"], "v must be positive"),
        (["simulate", "0q.", "--a", "1/2"], "cannot read token 'q'"),
        (["simulate", "0..", "--a", "1/2", "--steps", "-3"], "steps must be a whole number"),
        (["simulate", "0..", "--a", "1/2", "--steps", "x"], "steps must be a whole number"),
    ],
)
def test_cli_errors_are_one_line_with_exit_status_2(args: list[str], message: str) -> None:
    done = run_cli(*args)
    assert done.returncode == 2
    assert done.stdout == ""
    assert message in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert "Traceback" not in done.stderr


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: parse("01 1", "1/2"), "cannot read token '01'"),
        (lambda: parse("-0", 1), "cannot read token '-0'"),
        (lambda: step(parse("0..", 1), "1/" + "9" * 200), "more than 100 digits"),
        (lambda: lifetime(parse("0", 1), 0, 0, "1/2", 1, -1), "horizon must be a whole number"),
        (lambda: jams(("a",)), "site 0: cannot read 'a'"),
        (lambda: jams((Fraction(-1, 2), 0)), "site 0: entry -1/2 is neither a hole"),
        (lambda: density((-5,)), "site 0: entry -5 is neither a hole"),
    ],
)
def test_malformed_values_are_model_errors(call: object, message: str) -> None:
    with pytest.raises(ModelError) as err:
        call()  # type: ignore[operator]
    assert message in one_line(err)


def test_cli_rejects_an_empty_configuration() -> None:
    done = run_cli("simulate", "  ", "--a", "1/2")
    assert done.returncode == 2 and "non-empty CONFIG" in done.stderr


def test_admissibility_judges_every_entry() -> None:
    """(e:adm-pos): x_i in [0, v] or -1; anything else is inadmissible, not a crash."""
    assert not is_admissible((Fraction(-1, 2), HOLE))
    with pytest.raises(NotAdmissible, match=r"site 0: velocity -1/2 is outside \[0, v\]"):
        check_admissible((Fraction(-1, 2), HOLE))
    with pytest.raises(NotAdmissible, match="next particle is at site 0; an admissible velocity"):
        check_admissible(parse("1.1", 1), v=1)  # on the ring site 0 follows site 2
