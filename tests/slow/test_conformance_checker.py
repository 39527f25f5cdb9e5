"""The conformance checker's output, exit statuses and limits (issue 20; issue 17, item 4),
driven by small fake adapters: each failure's input and replay line, streaming,
--max-failures, the summary by op, Node-style stderr, a no-op adapter, --require, a stray
line, two lines per answer, a slow hang given up within its bound, hostile answers, and
the one-line refusals of bad arguments and broken vector files."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest
from blank_traffic.reference import conformance as C

from blank_traffic.cli import main

#: A fake adapter: answers step from the spec (light to import, so restarts are quick) and
#: says unsupported to the rest; ``before`` runs first for every request, ``emit`` prints.
FAKE = """
import json, sys, time
from blank_traffic import spec
from blank_traffic.reference.codec import decode_config, encode_config
{prelude}
for line in sys.stdin:
    req = json.loads(line)
    {before}
    if req["op"] == "step":
        x = spec.step(decode_config(req["x"]), req["a"], req["v"], req["boundary"])
        out = {{"id": req["id"], "result": encode_config(x)}}
    else:
        out = {{"id": req["id"], "unsupported": True}}
    {emit}
"""
EMIT = "print(json.dumps(out), flush=True)"


def fake(tmp_path: Path, prelude: str = "", before: str = "pass", emit: str = EMIT) -> list[str]:
    path = tmp_path / "fake.py"
    path.write_text(FAKE.format(prelude=prelude, before=before, emit=emit))
    return [sys.executable, str(path)]


def conformance(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["conformance", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def answer_step(value: str) -> str:
    """A ``before`` hook: answer step with the Python expression ``value``."""
    return (
        "if req['op'] == 'step': "
        f"print(json.dumps({{'id': req['id'], 'result': {value}}}), flush=True); continue"
    )


WRONG_STEP = answer_step("req['x']")


def test_a_failure_shows_its_input_and_a_replay_that_reproduces_it(capsys, tmp_path: Path) -> None:
    """Every FAIL block has the input (boundary, a, v, x) and a replay line; failures
    come before the summary (streamed), and the report keeps each failing request."""
    command = fake(tmp_path, before=WRONG_STEP)
    report = tmp_path / "report.json"
    code, out, _ = conformance(capsys, "--only", "Fig4", "--report", str(report), "--", *command)
    assert code == 1
    blocks = out.split("FAIL ")[1:]
    assert blocks and all('input: boundary "line", a "1/2", v "1", x ' in b for b in blocks)
    replays = [ln.split("replay: ", 1)[1] for ln in out.splitlines() if "replay: " in ln]
    assert len(replays) == len(blocks) == 9
    assert out.index("FAIL ") < out.index("op (requests)")  # failures first, then summary
    answer = subprocess.run(replays[0], shell=True, capture_output=True, text=True, check=True)
    response = json.loads(answer.stdout)
    sent = json.loads(replays[0].split("echo ", 1)[1].split(" | ")[0].strip("'"))
    assert response == {"id": sent["id"], "result": sent["x"]}  # the wrong answer, replayed
    tests = json.loads(report.read_text())["tests"]
    failing = [r for t in tests for r in t["requests"] if r["status"] == "wrong"]
    assert failing and all(r["request"]["op"] == "step" and "x" in r["request"] for r in failing)
    assert all(t["input"]["boundary"] == "line" for t in tests)


def test_max_failures_stops_the_run(capsys, tmp_path: Path) -> None:
    code, out, _ = conformance(
        capsys, "--only", "Fig4", "--max-failures", "2", "--", *fake(tmp_path, before=WRONG_STEP)
    )
    assert code == 1 and out.count("FAIL ") == 2
    assert "stopped after 2 failing tests (--max-failures); 7 tests not run" in out


def test_the_summary_by_op_localises_the_bug(capsys, tmp_path: Path) -> None:
    code, out, _ = conformance(capsys, "--only", "Fig4", "--", *fake(tmp_path, before=WRONG_STEP))
    rows = {
        ln.split()[0]: ln.split()[1:]
        for ln in out.split("op (requests)")[1].splitlines()[1:]
        if ln.strip() and not ln[0].isdigit()
    }
    header = out.split("op (requests)")[1].splitlines()[0].split()
    assert dict(zip(header, rows["step"], strict=True))["wrong"] == "9"
    assert dict(zip(header, rows["jams"], strict=True))["unsupported"] == "9"
    assert code == 1


NODE_CRASH = """if req['op'] == 'jams':
        sys.stderr.write(
            "/tmp/adapter.js:12\\n    throw new Error('boom');\\n    ^\\n\\n"
            "Error: boom\\n    at step (/tmp/adapter.js:12:11)\\n"
            "    at Interface.<anonymous> (/tmp/adapter.js:40:5)\\n\\nNode.js v20.11.0\\n"
        )
        sys.exit(1)"""


def test_a_node_style_crash_shows_the_error_line(capsys, tmp_path: Path) -> None:
    """Node ends its stderr with "Node.js v20.x": the checker shows the lines from the one
    that names the error."""
    code, out, _ = conformance(capsys, "--only", "Fig4", "--", *fake(tmp_path, before=NODE_CRASH))
    assert code == 1
    crash = next(ln for ln in out.splitlines() if "jams: crash" in ln)
    assert "Error: boom" in crash and "Node.js v20.11.0" in crash
    assert "throw new Error" not in crash  # only from the line naming the error
    assert C.error_lines("a\nb\nc\nd") == ["b", "c", "d"]  # no error named: the last three
    long = "ValueError: x\n" + "\n".join(f"  at {i}" for i in range(20)) + "\nNode.js v20"
    assert C.error_lines(long) == [
        "ValueError: x",
        "...",
        "  at 17",
        "  at 18",
        "  at 19",
        "Node.js v20",
    ]


def test_an_adapter_that_supports_nothing_fails(capsys, tmp_path: Path) -> None:
    noop = tmp_path / "noop.py"
    noop.write_text(
        "import json, sys\nfor line in sys.stdin:\n"
        "    print(json.dumps({'id': json.loads(line)['id'], 'unsupported': True}), flush=True)\n"
    )
    code, out, _ = conformance(capsys, "--only", "Fig4", "--", sys.executable, str(noop))
    assert code == 1 and "no request passed" in out and "--require" in out


def test_require_fails_an_unsupported_op(capsys, tmp_path: Path) -> None:
    """The step-only adapter passes, unless --require names an op it does not answer."""
    command = fake(tmp_path)
    code, out, _ = conformance(capsys, "--only", "Fig4", "--require", "step", "--", *command)
    assert code == 0, out[-1500:]
    code, out, _ = conformance(capsys, "--only", "Fig4", "--require", "step,jams", "--", *command)
    assert code == 1 and "jams: required: unsupported, but --require names this op" in out
    assert "steps:0: required" not in out
    code, out, _ = conformance(capsys, "--only", "Fig4", "--require-all", "--", *command)
    assert code == 1 and "steps:0: required" in out


def test_a_stray_line_is_skipped_and_said_once(capsys, tmp_path: Path) -> None:
    command = fake(tmp_path, prelude="print('debug: starting up', flush=True)")
    code, out, _ = conformance(capsys, "--only", "Fig4", "--", *command)
    assert code == 0, out[-1500:]
    assert out.count("diagnostics belong on stderr") == 1
    assert "skipped 1 lines" in out and "debug: starting up" in out


def test_two_lines_per_answer_cost_no_timeout(capsys, tmp_path: Path) -> None:
    """Each answer printed twice (or after a debug line): the copies are skipped at once,
    matched by id, with no request waiting for its timeout."""
    twice = "print('working...', flush=True); print(json.dumps(out), flush=True); " + EMIT
    report = tmp_path / "r.json"
    code, out, _ = conformance(
        capsys, "--only", "Fig4", "--report", str(report), "--", *fake(tmp_path, emit=twice)
    )
    assert code == 0, out[-1500:]
    statuses = {r["status"] for t in json.loads(report.read_text())["tests"] for r in t["requests"]}
    assert statuses == {"pass", "unsupported"}
    requests = sum(len(t["requests"]) for t in json.loads(report.read_text())["tests"])
    assert f"skipped {2 * requests - 1} lines" in out or f"skipped {2 * requests} lines" in out


def test_a_hanging_adapter_is_given_up_within_its_bound(capsys, tmp_path: Path) -> None:
    """Every answer hangs: the startup allowance is spent once (not renewed by the
    restarts), --max-timeouts timeouts in a row end the run, and the bound is said."""
    hang = tmp_path / "hang.py"
    hang.write_text("import time\ntime.sleep(600)\n")
    adapter = C.Adapter([sys.executable, str(hang)], timeout=0.2, startup=0.3, max_timeouts=2)
    try:
        status, _, _ = adapter.ask({"id": "a", "op": "step"})
        assert status == C.TIMEOUT and adapter.startup_left == 0.0 and not adapter.gave_up
        status, _, _ = adapter.ask({"id": "b", "op": "step"})
        assert status == C.TIMEOUT and adapter.gave_up and adapter.restarts == 2
    finally:
        adapter.stop()
    assert C.give_up_bound(10, 30, 3) == 63  # the defaults: about a minute
    code, out, _ = conformance(
        capsys,
        "--only",
        "Fig4",
        "--timeout",
        "0.2",
        "--startup-timeout",
        "0.3",
        "--max-timeouts",
        "2",
        "--",
        sys.executable,
        str(hang),
    )
    assert code == 1 and "gave up: the adapter kept failing (2 timeouts" in out
    assert "9 tests not run" in out or "8 tests not run" in out
    assert "a hanging adapter is given up within 2.7 s" in out


HOSTILE = {
    "exponent": ("'1e999999999'", "step: expected"),
    "long integer": ("'1' + '0' * 5000", "step: garbage: an unreadable response (an integer"),
    "float": ("'0.5'", "step: expected"),
}


@pytest.mark.parametrize("name", list(HOSTILE))
def test_hostile_answers_are_wrong_not_fatal(capsys, tmp_path: Path, name: str) -> None:
    """A token such as 1e999999999 is refused before any arithmetic (Fraction would try
    10^999999999); decimals are not the protocol's rationals."""
    value, shown = HOSTILE[name]
    before = answer_step(value)
    code, out, _ = conformance(capsys, "--only", "Fig4", "--", *fake(tmp_path, before=before))
    assert code == 1 and out.count("FAIL ") == 9 and shown in out


@pytest.mark.parametrize(
    "payload",
    [
        "'{\"id\": ' + json.dumps(req['id']) + ', \"result\": ' + '[' * 10**5 + ']' * 10**5 + '}'",
        "'{\"id\": ' + json.dumps(req['id']) + ', \"result\": [[' + '7' * 5000 + ', 0]]}'",
    ],
    ids=["deeply nested", "5000-digit integer"],
)
def test_unreadable_responses_are_garbage_not_fatal(capsys, tmp_path: Path, payload: str) -> None:
    before = f"if req['op'] == 'jams': print({payload}, flush=True); continue"
    report = tmp_path / "r.json"
    code, out, _ = conformance(
        capsys, "--only", "Fig4", "--report", str(report), "--", *fake(tmp_path, before=before)
    )
    assert code == 1
    tests = json.loads(report.read_text())["tests"]
    jams = [r for t in tests for r in t["requests"] if ":jams" in r["id"]]
    assert len(jams) == 9 and {r["status"] for r in jams} == {"garbage"}
    assert "unreadable response" in jams[0]["message"]
    assert all(
        r["status"] == "pass" for t in tests for r in t["requests"] if r["id"].endswith(":step")
    )


def test_response_reading_is_bounded() -> None:
    assert C.load_response(b"[" * 1000 + b"]" * 1000)[0] is None
    assert C.load_response(b"[" * 10 + b"]" * 10)[0] == [[[[[[[[[[]]]]]]]]]]
    assert C.load_response(b"9" * 4301)[0] is None and C.load_response(b"9" * 4300)[0] == int(
        "9" * 4300
    )
    for bad in ("1e999999999", "0.5", " 1", "1/0x", "--1", "1/" + "1" * 1001):
        with pytest.raises(ValueError):
            C.parse_rational(bad)
    assert C.parse_rational("2/4") == C.parse_rational("1/2")
    assert not C.same("rational", "1/2", "1/0", None)


@pytest.mark.parametrize(
    "args",
    [
        ("--timeout", "nan"),
        ("--timeout", "inf"),
        ("--timeout", "1e309"),
        ("--timeout", "0"),
        ("--startup-timeout", "nan"),
        ("--startup-timeout", "inf"),
        ("--require", "stepz"),
        ("--max-failures", "0"),
    ],
)
def test_bad_numbers_are_one_line_errors(capsys, args: tuple[str, str]) -> None:
    code, _, err = conformance(capsys, *args, "--", "true")
    assert code == 2 and err.count("\n") == 1 and args[0] in err


@pytest.mark.parametrize("content", ['{"model": "x", "testGr', "{}", "[]", '{"testGroups": [{}]}'])
def test_broken_vector_files_are_one_line_errors(capsys, tmp_path: Path, content: str) -> None:
    root = Path(__file__).resolve().parents[2] / "vectors"
    for name in ("ring.json", "line.json", "signed.json"):
        (tmp_path / name).write_bytes((root / name).read_bytes())
    (tmp_path / "line.json").write_text(content)
    code, _, err = conformance(capsys, "--vectors", str(tmp_path), "--", "true")
    assert code == 2 and err.count("\n") == 1 and "line.json" in err, err


def test_progress_only_on_a_terminal(capsys, tmp_path: Path, monkeypatch) -> None:
    """No progress line when stderr is not a terminal (a CI log); on a terminal a line
    that is rewritten in place ("\\r"), cleared before a failure is printed."""
    code, _, err = conformance(capsys, "--only", "Fig4", "--", *fake(tmp_path))
    assert code == 0 and err == ""

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    screen = Terminal()
    monkeypatch.setattr(sys, "stderr", screen)
    code = main(["conformance", "--only", "Fig4", "--", *fake(tmp_path, before=WRONG_STEP)])
    assert code == 1
    text = screen.getvalue()
    assert "\r9/9 tests, 9 failing" in text and "\r\033[K" in text
