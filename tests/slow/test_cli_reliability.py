"""Issue 10's command lines for ``simulate`` and the top level: each reproducer is refused
cheaply with exactly one line on stderr and exit status 2 (in-process through main(argv));
Ctrl-C ends a run with one line and status 130 within a second; a closed pipe is quiet."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from blank_traffic.cli import main

RING = ["simulate", "--random", "10", "30", "--a", "1/2"]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ([*RING, "--v", "4611686018427387904"], "exceeds the int64 limit"),
        ([*RING, "--v", "1e30"], "exceeds the int64 limit"),
        (["simulate", "--random", "1", "9223372036854775808", "--a", "1/2"], "exceeds 2^62"),
        (["simulate", "--random", "1000000000", "1000000000", "--a", "1/2"], "GiB of memory"),
        (["simulate", "--random", "3", "10", "--a", "1/2", "--seed", "-1"], "--seed must be"),
        ([*RING, "--steps", "1000000000000"], "more than --max-work"),
        (["simulate", "01..1.", "--a", "1/2", "--steps", "1000000000000"], "more than --max-work"),
        (["simulate", "01..1.", "--a", "1e999999999"], "exponent of at most 3 digits"),
        (["simulate", "01..1.", "--a", "1e-999999999"], "exponent of at most 3 digits"),
        (["simulate", "01..1.", "--a", "1/2", "--v", "1e99999999"], "exponent of at most 3"),
        (["simulate", "01..1.", "--a", "1/" + "9" * 150], "more than 100 digits"),
        (["simulate", "01..1.", "--a", "9" * 300], "positive rational"),
        (["simulate", "01..1.", "--a", "\u0663"], "positive rational"),  # Arabic-Indic 3
        (["simulate", "01..1.", "--a", "\uff11/2"], "positive rational"),  # full-width 1
        (["simulate", "01..1.", "--a", "1/2", "--steps", "\u0663"], "steps must be"),
        (["simulate", "01..1.", "--a", "1/2", "--steps", "9" * 40], "steps must be"),
        (["simulate", "01..1.", "--a", "nan"], "positive rational"),
        (["simulate", "01..1.", "--a", "inf"], "positive rational"),
        (["simulate", "01..1.", "--a=-1/2"], "a must be positive"),
        (["simulate", "01..1.", "--a", "-1/2"], "expected one argument"),
        (["simulate", "01..1.", "--a", "1/0"], "cannot read"),
        (["simulate", "01..1.", "--a", "1/2", "--json", "/nonexistent/x.json"], "does not exist"),
        (["simulate", "01..1.", "--a", "1/2", "--max-memory", "lots"], "a size such as"),
        (["simulate", "--random", "5", "3", "--a", "1/2"], "0 <= N <= L"),
        (["simulate", "--random", "0", "0", "--a", "1/2"], "L >= 1"),
        (["simulate", "--random", "3", "--a", "1/2"], "expected 2 arguments"),
        (["simulate", "--a", "1/2"], "non-empty CONFIG"),
        (["simulate", "01..1."], "--a"),
        (["simulate", "01..1.", "--a", "1/2", "--boundary", "torus"], "invalid choice"),
        (["simulate", "01..1.", "--a", "1/2", "--reading", "typeset"], "invalid choice"),
        (["simulate", "--signed", "1 . -1", "--a", "1/2", "--jams"], "drop --signed"),
        (["simulate", "--signed", "1 -1", "--a", "1/2"], "violate (e:adm)"),
        (["simulate", "--signed", "1 . 2", "--a", "1/2"], "exceeds v"),
        (["simulate", "0 . -1", "--a", "1/2"], "negative velocity"),
        (["examples", "fig5"], "no example named 'fig5'"),
        (["nosuch"], "invalid choice"),
        (["simulate", "01..1.", "--a", "1/2", "--frobnicate"], "unrecognized arguments"),
    ],
)
def test_bad_input_is_one_line_and_status_2_and_cheap(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    start = time.monotonic()
    assert main(argv) == 2
    seconds = time.monotonic() - start
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and captured.err.startswith("blank-traffic: error: ")
    assert message in captured.err
    assert "Traceback" not in captured.err
    assert seconds < 2.0, f"{argv}: {seconds:.2f} s to refuse"


def test_a_lifted_limit_runs(capsys: pytest.CaptureFixture[str]) -> None:
    """--max-work lifts the refusal: the same long run, allowed, starts (and here ends)."""
    argv = [*RING, "--steps", "100000"]
    assert main([*argv, "--max-work", "1000"]) == 2
    assert "more than --max-work" in capsys.readouterr().err
    assert main([*argv, "--max-work", "1e7"]) == 0
    assert "steps      100000" in capsys.readouterr().out


def start(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "blank_traffic", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.mark.parametrize(
    "args",
    [
        ("simulate", "01..1.", "--a", "1/2", "--steps", "1e9", "--max-work", "1e12"),
        (
            "simulate",
            "--random",
            "200000",
            "600000",
            "--a",
            "1/3",
            "--steps",
            "1e7",
            "--max-work",
            "1e13",
        ),
    ],
    ids=["spec-diagram", "engine-random"],
)
def test_ctrl_c_ends_a_run_with_one_line_and_status_130(args: tuple[str, ...]) -> None:
    proc = start(*args)
    try:
        if args[1] == "--random":
            time.sleep(6.0)  # imports, numba compilation, the random state, then the run
        else:
            assert proc.stdout is not None
            proc.stdout.readline()  # rows are coming
        assert proc.poll() is None, "the run ended before it could be interrupted"
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=10)
        seconds = time.monotonic() - sent
    finally:
        proc.kill()
    assert proc.returncode == 130
    assert err == "blank-traffic: interrupted\n"
    assert seconds < 1.0, f"{seconds:.2f} s from SIGINT to exit"


def test_a_closed_pipe_is_quiet() -> None:
    """``blank-traffic simulate ... | head -1``: no BrokenPipeError, no traceback."""
    proc = start("simulate", "01..1.", "--a", "1/2", "--steps", "1e7", "--max-work", "1e9")
    assert proc.stdout is not None and proc.stderr is not None
    assert proc.stdout.readline() == "01..1.\n"
    proc.stdout.close()
    proc.wait(timeout=30)
    err = proc.stderr.read()
    proc.stderr.close()
    assert err == "" and proc.returncode == 0


def test_help_and_version_are_status_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0 and main(["simulate", "--help"]) == 0
    assert os.linesep in capsys.readouterr().out


def test_jams_on_a_large_input_are_refused_with_an_estimate(
    tmp_path: object, capsys: pytest.CaptureFixture[str]
) -> None:
    from pathlib import Path

    path = Path(str(tmp_path)) / "big.txt"
    path.write_text("0." * 20_000)
    argv = ["simulate", "--config-file", str(path), "--a", "1/2", "--boundary", "line", "--jams"]
    start = time.monotonic()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--jams on this input is" in err and "--max-work" in err
    assert time.monotonic() - start < 5.0
