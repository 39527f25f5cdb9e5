"""The conformance checker: run another implementation as a subprocess that speaks the
JSON-lines protocol of docs/CONFORMANCE.md and compare its answers with the vectors.

Each vector test becomes a few requests (one per expected result).  A test passes when
every request the adapter supports is answered correctly and at least one is supported;
it fails on a wrong answer, an error answer, a crash, a hang (per-request timeout), a
response with an unknown id, or an unsupported answer to an op named by ``--require``.
After a crash or a timeout the adapter is restarted and the next request goes to the
fresh process.  Lines on the adapter's standard output that are not JSON objects, and
responses to earlier requests, are skipped (said once): diagnostics belong on stderr.

The checker never trusts an answer's size: a line is read up to ``MAX_LINE`` bytes,
nesting and integers are bounded before json.loads, and every rational is matched
against a bounded pattern before any arithmetic (``1e999999999`` is refused, not
computed).  It gives up on an adapter after ``max_timeouts`` timeouts or
``max_restarts`` restarts in a row without one well-formed response; the startup
allowance is one budget for the whole run, never renewed by a restart, so a hanging
adapter is given up within ``give_up_bound`` seconds.
"""

from __future__ import annotations

import json
import os
import re
import select
import shlex
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from blank_traffic.spec import ModelError

from .codec import decode_config, decode_particles, strip_holes

PASS, FAIL, UNSUPPORTED = "pass", "fail", "unsupported"
#: How a single request can go wrong besides a wrong answer.
CRASH, TIMEOUT, GARBAGE, ERROR, WRONG = "crash", "timeout", "garbage", "error", "wrong"


@dataclass
class Request:
    """One question to the adapter and the vectors' answer, compared as ``kind``."""

    body: dict[str, Any]
    expected: Any
    kind: str  # config, particles, int, rational, jams, ints, rationals, sites


@dataclass
class Case:
    """One vector test: its file, tcId, flags and requests."""

    file: str
    tc_id: int
    comment: str
    flags: list[str]
    requests: list[Request]


@dataclass
class Outcome:
    request: Request
    status: str  # pass, unsupported, wrong, error, crash, timeout, garbage
    actual: Any = None
    message: str = ""


@dataclass
class CaseResult:
    case: Case
    outcomes: list[Outcome] = field(default_factory=list)

    @property
    def verdict(self) -> str:
        statuses = {o.status for o in self.outcomes}
        if statuses - {PASS, UNSUPPORTED}:
            return FAIL
        return PASS if PASS in statuses else UNSUPPORTED


# --- from vectors to requests -------------------------------------------------------------


def cases(vectors: dict[str, dict[str, Any]], only: str | None = None) -> Iterator[Case]:
    """Every test of every file as a Case (only those flagged ``only``, if given)."""
    for name, doc in vectors.items():
        for group in doc["testGroups"]:
            for test in group["tests"]:
                if only is not None and only not in test["flags"]:
                    continue
                yield Case(
                    name,
                    test["tcId"],
                    test["comment"],
                    test["flags"],
                    list(requests(name, group, test)),
                )


def requests(name: str, group: dict[str, Any], test: dict[str, Any]) -> Iterator[Request]:
    boundary, a, v = group["boundary"], group["a"], group["v"]
    x, exp = test["input"]["x"], test["expected"]
    base = f"{name}#{test['tcId']}"

    def req(op: str, expected: Any, kind: str, tag: str = "", **extra: Any) -> Request:
        body = {"id": f"{base}:{op}{tag}", "op": op}
        if boundary != "signed":
            body["boundary"] = boundary
        body |= {"a": a, "v": v, **extra, "x": x}
        return Request(body, expected, kind)

    if boundary == "signed":
        for reading in ("figure", "literal"):
            yield req("signed_step", exp[reading]["T"], "particles", f":{reading}", reading=reading)
        for entry in exp["figure"]["Tk"]:
            yield req(
                "signed_steps",
                entry["x"],
                "particles",
                f":{entry['k']}",
                reading="figure",
                k=entry["k"],
            )
        return
    yield req("step", exp["T"], "config")
    for entry in exp["Tk"]:
        yield req("steps", entry["x"], "config", f":{entry['k']}", k=entry["k"])
    yield req("jams", exp["jams"], "jams")
    for entry in exp["travel"]:
        yield req("travel", entry["L"], "ints", f":{entry['k']}", k=entry["k"])
    if exp.get("timeAverageVelocity") is not None:
        yield req("time_average_velocity", exp["timeAverageVelocity"], "rational")
    if "fundamentalDiagram" in exp:
        body_fd = {"id": f"{base}:fundamental_diagram", "op": "fundamental_diagram"}
        body_fd |= {"a": a, "v": v, "rho": exp["density"]}
        yield Request(body_fd, exp["fundamentalDiagram"], "rationals")
    for detail in exp.get("jamDetails", []):
        n, m = detail["jam"]
        tag = f":{n}:{m}"
        yield req("lifetime", detail["lifetime"], "int", tag, n=n, m=m)
        if "basinByDynamics" in detail:
            yield req("basin_by_dynamics", detail["basinByDynamics"], "ints", tag, n=n, m=m)
        conds = (
            ("corrected", "basinCorrected"),
            ("printed", "basinPrinted"),
            ("shifted", "basinShifted"),
        )
        for cond, key in conds:
            if key in detail:
                yield req("basin", detail[key], "int", f"{tag}:{cond}", n=n, m=m, cond=cond)
    for n, m, weight in exp.get("weights", []):
        yield req("weight", weight, "int", f":{n}:{m}", n=n, m=m)


#: Every op of the protocol (docs/CONFORMANCE.md), for --require.
OPS = (
    "step",
    "steps",
    "jams",
    "travel",
    "time_average_velocity",
    "fundamental_diagram",
    "lifetime",
    "basin_by_dynamics",
    "basin",
    "weight",
    "signed_step",
    "signed_steps",
)


def all_cases(vectors: dict[str, dict[str, Any]], only: str | None = None) -> list[Case]:
    """``cases`` as a list, a file whose tests cannot be read a one-line ModelError."""
    out: list[Case] = []
    for name in vectors:
        try:
            out += cases({name: vectors[name]}, only)
        except (KeyError, TypeError, ValueError, AttributeError) as err:
            raise ModelError(
                f"--vectors: {name} is not a vector file its tests cannot be read ({err!r:.80}); "
                "regenerate it with python tools/vectors.py --out DIR in a checkout"
            ) from None
    return out


# --- comparing ----------------------------------------------------------------------------

#: Digits allowed on either side of a rational's "/" in an answer (the vectors need a few).
MAX_DIGITS = 1000
RATIONAL = re.compile(rf"-?[0-9]{{1,{MAX_DIGITS}}}(/[0-9]{{1,{MAX_DIGITS}}})?")


def parse_rational(token: str, signed: bool = True) -> Fraction:
    """A rational "p" or "p/q" (not necessarily in lowest terms), matched before any
    arithmetic: decimals, exponents ("1e999999999"), blanks and overlong numbers are refused."""
    if not RATIONAL.fullmatch(token) or (not signed and token.startswith("-")):
        raise ValueError(f"not a rational p or p/q: {token[:40]!r}")
    return Fraction(token)  # ZeroDivisionError for q = 0


def parse_config(text: str) -> tuple[Fraction, ...]:
    """An answer's configuration: tokens ".", "-1" (holes) or a rational >= 0."""
    return tuple(
        Fraction(-1) if token in (".", "-1") else parse_rational(token, signed=False)
        for token in text.split(" ")
        if token
    )


def parse_particles(text: str) -> tuple[tuple[int, Fraction], ...]:
    """An answer's signed particles: site:velocity tokens."""
    out = []
    for token in text.split(" "):
        if not token:
            continue
        site, sep, velocity = token.partition(":")
        if not sep or not re.fullmatch(r"-?[0-9]{1,30}", site):
            raise ValueError(f"not a particle site:velocity: {token[:40]!r}")
        out.append((int(site), parse_rational(velocity)))
    return tuple(out)


def same(kind: str, expected: Any, actual: Any, boundary: str | None) -> bool:
    """Whether ``actual`` is ``expected`` as a value of ``kind`` (docs/CONFORMANCE.md)."""
    try:
        if kind == "config":
            got, want = parse_config(str_of(actual)), decode_config(expected)
            if boundary == "line":
                return strip_holes(got) == strip_holes(want)
            return got == want
        if kind == "particles":
            return parse_particles(str_of(actual)) == decode_particles(expected)
        if kind == "int":
            return actual is None if expected is None else is_int(actual) and actual == expected
        if kind == "ints":
            return isinstance(actual, list) and all(map(is_int, actual)) and actual == expected
        if kind == "jams":
            return (
                isinstance(actual, list)
                and all(isinstance(j, list) and len(j) == 2 and all(map(is_int, j)) for j in actual)
                and sorted(map(tuple, actual)) == sorted(map(tuple, expected))
            )
        if kind == "rational":
            return parse_rational(str_of(actual)) == Fraction(expected)
        if kind == "rationals":
            return isinstance(actual, list) and {parse_rational(str_of(z)) for z in actual} == {
                Fraction(z) for z in expected
            }
    except (ModelError, ValueError, ZeroDivisionError, TypeError):
        return False
    raise AssertionError(f"unknown kind {kind}")


def str_of(value: Any) -> str:
    if not isinstance(value, str):
        raise TypeError("expected a string")
    return value


def is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


# --- reading a response -------------------------------------------------------------------

#: Longest response line read (longer is garbage); deepest nesting and longest integer
#: accepted before json.loads (Python refuses ints over 4300 digits; 3.10 may not).
MAX_LINE = 1 << 24
MAX_DEPTH = 64
MAX_INT_DIGITS = 4300
LONG_INT = re.compile(rb"[0-9]{%d}" % (MAX_INT_DIGITS + 1))


def load_response(line: bytes) -> tuple[Any, str]:
    """(the JSON value, "") or (None, why it is not one), never raising and never parsing
    what is too deep or too long."""
    if line.count(b"[") + line.count(b"{") > MAX_DEPTH and depth(line) > MAX_DEPTH:
        return None, f"nested deeper than {MAX_DEPTH}"
    if LONG_INT.search(line):
        return None, f"an integer of over {MAX_INT_DIGITS} digits"
    try:
        return json.loads(line), ""
    except (UnicodeDecodeError, ValueError, RecursionError) as err:
        return None, f"not JSON ({str(err)[:60]})"


def depth(line: bytes) -> int:
    """The deepest nesting of brackets in ``line`` (brackets in strings counted too)."""
    level = most = 0
    for byte in line:
        if byte in b"[{":
            level += 1
            most = max(most, level)
        elif byte in b"]}":
            level -= 1
    return most


# --- the subprocess -----------------------------------------------------------------------


def error_lines(text: str, most: int = 6) -> list[str]:
    """The end of an adapter's stderr that explains a crash: the last lines up to (from the
    end backwards) the first one that names an error, at most ``most`` of them (the
    error line, then the last ones); the last 3 lines when none names one.  For Node the
    last line is "Node.js v20.x" and the error is a few lines up."""
    lines = [ln.rstrip()[:200] for ln in text.splitlines() if ln.strip()]
    for k in range(len(lines) - 1, -1, -1):
        if ERROR_WORDS.search(lines[k]):
            tail = lines[k:]
            return tail if len(tail) <= most else [tail[0], "...", *tail[-(most - 2) :]]
    return lines[-3:]


ERROR_WORDS = re.compile(
    r"error|exception|traceback|panic|fatal|abort|segmentation|assert|killed|terminate", re.I
)


class Adapter:
    """The implementation under test: one process at a time, restarted when it fails."""

    def __init__(
        self,
        command: list[str],
        timeout: float,
        startup: float = 30.0,
        max_restarts: int = 20,
        max_timeouts: int = 3,
    ) -> None:
        self.command = command
        self.timeout = timeout
        self.startup_left = startup  # one startup allowance for the whole run
        self.max_restarts = max_restarts
        self.max_timeouts = max_timeouts
        self.fresh = False
        self.proc: subprocess.Popen[bytes] | None = None
        self.buffer = b""
        self.restarts = 0
        self.failures_in_row = 0  # restarts since the last well-formed response
        self.timeouts_in_row = 0
        self.sent: set[str] = set()  # ids already asked (their late answers are skipped)
        self.skipped = 0  # stdout lines that were not a response to the request asked
        self.first_skipped = b""
        self.stderr = tempfile.TemporaryFile()

    @property
    def gave_up(self) -> bool:
        return self.failures_in_row > self.max_restarts or self.timeouts_in_row >= self.max_timeouts

    def start(self) -> None:
        try:
            self.proc = subprocess.Popen(
                self.command,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=self.stderr,
                bufsize=0,
            )
        except OSError as err:
            raise ModelError(
                f"cannot run {' '.join(self.command)!r}: {err.strerror or err}; "
                "give the adapter's command after --"
            ) from None
        self.buffer = b""
        self.fresh = True

    def stop(self) -> None:
        if self.proc is None:
            return
        proc, self.proc = self.proc, None
        for pipe in (proc.stdin, proc.stdout):
            try:
                if pipe is not None:
                    pipe.close()
            except OSError:
                pass
        try:
            proc.wait(timeout=1)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()

    def restart(self) -> None:
        if self.proc is not None:
            self.proc.kill()
        self.stop()
        self.restarts += 1
        self.failures_in_row += 1

    def stderr_tail(self) -> str:
        self.stderr.seek(0)
        text = self.stderr.read()[-65536:].decode("utf-8", "replace")
        self.stderr.seek(0)
        self.stderr.truncate()
        return " | ".join(error_lines(text))

    def ask(self, body: dict[str, Any]) -> tuple[str, Any, str]:
        """(status, result, message) for one request; status is "ok", UNSUPPORTED, ERROR,
        CRASH, TIMEOUT or GARBAGE."""
        if self.proc is None:
            self.start()
        assert self.proc is not None and self.proc.stdin is not None
        ident = body["id"]
        try:
            self.proc.stdin.write((json.dumps(body) + "\n").encode())
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError):
            return self.crashed()
        self.sent.add(ident)
        begun = time.monotonic()
        deadline = begun + self.timeout + (self.startup_left if self.fresh else 0.0)
        try:
            found = self.await_response(ident, deadline)
        finally:
            self.spend_startup(begun)
        if not isinstance(found, dict):
            return found
        self.failures_in_row = 0
        self.timeouts_in_row = 0
        if found.get("unsupported") is True:
            return UNSUPPORTED, None, ""
        if "error" in found:
            return ERROR, None, str(found["error"])[:200]
        if "result" not in found:
            shown = json.dumps(found)[:80]
            return GARBAGE, None, f"response has neither result, error nor unsupported: {shown}"
        return "ok", found["result"], ""

    def await_response(self, ident: str, deadline: float) -> dict[str, Any] | tuple[str, Any, str]:
        """The response object with id ``ident``, or (status, None, message) for a crash,
        a timeout, an overlong line or an unknown id; skips lines that are not JSON objects
        and answers to earlier requests."""
        while True:
            line = self.read_line(deadline)
            if line is None:
                return self.crashed()
            if line == b"\0timeout":
                self.restart()
                self.timeouts_in_row += 1
                note = f" (skipped lines so far: {self.skipped})" if self.skipped else ""
                return TIMEOUT, None, f"no response within {self.timeout:g} s{note}; restarted"
            if len(line) > MAX_LINE:
                self.restart()
                return GARBAGE, None, f"a line of over {MAX_LINE} bytes; adapter restarted"
            response, why = load_response(line)
            if response is None and line.startswith(b"{"):  # meant as the answer: unreadable
                self.failures_in_row = 0
                self.timeouts_in_row = 0
                return GARBAGE, None, f"an unreadable response ({why}): {line[:60]!r}"
            if not isinstance(response, dict):
                self.skip(line)
                continue
            got = response.get("id")
            if got == ident:
                return response
            if isinstance(got, str) and got in self.sent:
                self.skip(line)  # a late or repeated answer to an earlier request
                continue
            self.failures_in_row = 0
            self.timeouts_in_row = 0
            return GARBAGE, None, f"response with id {str(got)[:60]!r}, not {ident!r}"

    def skip(self, line: bytes) -> None:
        if not self.skipped:
            self.first_skipped = line[:80]
        self.skipped += 1

    def crashed(self) -> tuple[str, Any, str]:
        assert self.proc is not None
        code = self.proc.poll()
        if code is None:
            try:
                code = self.proc.wait(timeout=1)
            except subprocess.TimeoutExpired:
                code = None
        tail = self.stderr_tail()
        self.restart()
        how = "closed its output" if code is None else f"exited with status {code}"
        return CRASH, None, f"adapter {how}" + (f" ({tail})" if tail else "") + "; restarted"

    def read_line(self, deadline: float) -> bytes | None:
        """The next line of output, None at end of file, b"\\0timeout" at ``deadline``."""
        assert self.proc is not None and self.proc.stdout is not None
        fd = self.proc.stdout.fileno()
        while b"\n" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                return b"\0timeout"
            ready, _, _ = select.select([fd], [], [], left)
            if not ready:
                continue
            chunk = os.read(fd, 65536)
            if not chunk:
                return None
            self.buffer += chunk
            if len(self.buffer) > MAX_LINE:
                line, self.buffer = self.buffer, b""
                return line
        line, self.buffer = self.buffer.split(b"\n", 1)
        return line.strip()

    def spend_startup(self, begun: float) -> None:
        """A fresh process may spend what is left of the one startup allowance on its first
        answer; what it spends is gone for every later restart."""
        if self.fresh:
            self.fresh = False
            self.startup_left = max(0.0, self.startup_left - (time.monotonic() - begun))


def give_up_bound(timeout: float, startup: float, max_timeouts: int) -> float:
    """The longest a run can wait on an adapter that never answers: ``max_timeouts``
    timeouts in a row, plus the one startup allowance (each restart adds at most 1 s to
    reap the killed process)."""
    return max_timeouts * (timeout + 1) + startup


def run_case(adapter: Adapter, case: Case, require: frozenset[str] = frozenset()) -> CaseResult:
    result = CaseResult(case)
    for request in case.requests:
        if adapter.gave_up:
            break
        status, actual, message = adapter.ask(request.body)
        if status == "ok":
            boundary = request.body.get("boundary")
            ok = same(request.kind, request.expected, actual, boundary)
            status = PASS if ok else WRONG
        elif status == UNSUPPORTED and request.body["op"] in require:
            status, message = REQUIRED, "unsupported, but --require names this op"
        result.outcomes.append(Outcome(request, status, actual, message))
    return result


#: An unsupported answer to an op that --require names.
REQUIRED = "required"


@dataclass
class Run:
    """What ``check`` did: the results in order, the tests not run and why."""

    results: list[CaseResult]
    not_run: list[Case]
    stopped: str = ""  # why the run ended early ("" if it did not)
    skipped: int = 0  # adapter stdout lines that were not the response asked for
    first_skipped: bytes = b""
    seconds: float = 0.0


def check(
    command: list[str],
    vectors: dict[str, dict[str, Any]],
    only: str | None = None,
    timeout: float = 10.0,
    max_restarts: int = 20,
    startup: float = 30.0,
    max_timeouts: int = 3,
    max_failures: int | None = None,
    require: frozenset[str] = frozenset(),
    on_result: Callable[[CaseResult, int, int], None] | None = None,
) -> Run:
    """Run every case (``on_result(result, done, total)`` after each); stop early when
    the adapter is given up or after ``max_failures`` failing tests."""
    todo = all_cases(vectors, only)
    if only is not None and not todo:
        known = sorted({f for doc in vectors.values() for f in doc.get("flags", {})})
        raise ModelError(f"--only {only}: no test has that flag; flags are {', '.join(known)}")
    adapter = Adapter(command, timeout, startup, max_restarts, max_timeouts)
    run = Run([], [])
    begun = time.monotonic()
    failures = 0
    try:
        for k, case in enumerate(todo):
            if adapter.gave_up:
                run.not_run = todo[k:]
                run.stopped = (
                    f"gave up: the adapter kept failing ({adapter.timeouts_in_row} timeouts, "
                    f"{adapter.failures_in_row} restarts in a row without a response)"
                )
                break
            if max_failures is not None and failures >= max_failures:
                run.not_run = todo[k:]
                run.stopped = f"stopped after {failures} failing tests (--max-failures)"
                break
            result = run_case(adapter, case, require)
            run.results.append(result)
            failures += result.verdict == FAIL
            if on_result is not None:
                on_result(result, k + 1, len(todo))
    finally:
        adapter.stop()
        run.skipped, run.first_skipped = adapter.skipped, adapter.first_skipped
        run.seconds = time.monotonic() - begun
    return run


# --- reporting ----------------------------------------------------------------------------


def describe(outcome: Outcome) -> str:
    body = outcome.request.body
    what = body["id"].split(":", 1)[1]
    if outcome.status == WRONG:
        want, got = json.dumps(outcome.request.expected), json.dumps(outcome.actual)[:400]
        return f"{what}: expected {want}, actual {got}"
    return f"{what}: {outcome.status}: {outcome.message}"


def request_line(body: dict[str, Any]) -> str:
    """The input of a request in a few words: boundary, a, v, x (and k, n, m, ...)."""
    skip = {"id", "op"}
    return ", ".join(f"{key} {json.dumps(val)}" for key, val in body.items() if key not in skip)


def replay(body: dict[str, Any], command: list[str]) -> str:
    """A shell line that sends this one request to the adapter."""
    return f"echo {shlex.quote(json.dumps(body))} | {shlex.join(command)}"


def failure_lines(res: CaseResult, command: list[str]) -> list[str]:
    """The lines of one failing test: what it is, its input, each bad request, a replay."""
    bad = [o for o in res.outcomes if o.status not in (PASS, UNSUPPORTED)]
    tag = f"{res.case.file}#{res.case.tc_id}"
    lines = [f"FAIL {tag} ({res.case.comment}; {', '.join(res.case.flags)})"]
    lines.append(f"     input: {request_line(test_input(res.case))}")
    lines += [f"     {describe(o)}" for o in bad]
    lines.append(f"     replay: {replay(bad[0].request.body, command)}")
    return lines


def test_input(case: Case) -> dict[str, Any]:
    """boundary, a, v, x of a test (from its first request)."""
    body = case.requests[0].body
    keys = ("boundary", "a", "v", "x")
    return {key: body[key] for key in keys if key in body}


def summary_by_flag(results: list[CaseResult]) -> dict[str, dict[str, int]]:
    table: dict[str, dict[str, int]] = {}
    for res in results:
        for flag in res.case.flags or ["(none)"]:
            row = table.setdefault(flag, {PASS: 0, FAIL: 0, UNSUPPORTED: 0})
            row[res.verdict] += 1
    return dict(sorted(table.items()))


STATUSES = (PASS, UNSUPPORTED, WRONG, ERROR, CRASH, TIMEOUT, GARBAGE, REQUIRED)


def summary_by_op(results: list[CaseResult]) -> dict[str, dict[str, int]]:
    """Requests by op and status: where a bug is (a step bug fails every lifetime flag,
    but only the step, steps and lifetime ops)."""
    table: dict[str, dict[str, int]] = {}
    for res in results:
        for o in res.outcomes:
            row = table.setdefault(o.request.body["op"], dict.fromkeys(STATUSES, 0))
            row[o.status] += 1
    return {op: table[op] for op in OPS if op in table}


def report_lines(
    results: list[CaseResult], not_run: list[Case], verbose: bool, run: Run | None = None
) -> list[str]:
    """The summary printed after the streamed failures (by flag, by op, totals)."""
    lines = []
    if verbose:
        lines += [f"{r.verdict.upper()} {r.case.file}#{r.case.tc_id}" for r in results]
    lines.append("")
    lines.append(f"{'flag':26} {'tests':>6} {'pass':>6} {'fail':>6} {'unsupported':>11}")
    for flag, row in summary_by_flag(results).items():
        total = sum(row.values())
        lines.append(f"{flag:26} {total:6} {row[PASS]:6} {row[FAIL]:6} {row[UNSUPPORTED]:11}")
    lines.append("")
    shown = [s for s in STATUSES if any(r[s] for r in summary_by_op(results).values())]
    lines.append(f"{'op (requests)':26} " + " ".join(f"{s:>11}" for s in shown))
    for op, row in summary_by_op(results).items():
        lines.append(f"{op:26} " + " ".join(f"{row[s]:11}" for s in shown))
    counts = {v: sum(r.verdict == v for r in results) for v in (PASS, FAIL, UNSUPPORTED)}
    requests = [o for r in results for o in r.outcomes]
    statuses = {s: sum(o.status == s for o in requests) for s in STATUSES}
    lines.append("")
    lines.append(
        f"{len(results)} tests: {counts[PASS]} pass, {counts[FAIL]} fail, "
        f"{counts[UNSUPPORTED]} unsupported; {len(requests)} requests: "
        + ", ".join(f"{n} {s}" for s, n in statuses.items() if n)
    )
    if run is not None and run.skipped:
        lines.append(
            f"skipped {run.skipped} lines of the adapter's stdout that were not the response "
            f"asked for (the first: {run.first_skipped!r}); diagnostics belong on stderr"
        )
    if not_run:
        why = run.stopped if run is not None and run.stopped else "gave up"
        lines.append(f"{why}; {len(not_run)} tests not run")
    if not statuses[PASS]:
        lines.append(
            "no request passed: an adapter that answers nothing does not conform "
            "(exit status 1); --require OP,... names the ops a CI needs"
        )
    return lines


def exit_status(run: Run) -> int:
    """0 when every test run passed or was unsupported and at least one request passed,
    with nothing left unrun; 1 otherwise."""
    passed = any(o.status == PASS for r in run.results for o in r.outcomes)
    failed = any(r.verdict == FAIL for r in run.results)
    return 0 if passed and not failed and not run.not_run else 1


def report_json(
    results: list[CaseResult], not_run: list[Case], run: Run | None = None
) -> dict[str, Any]:
    from blank_traffic.support.output import provenance

    return {
        "provenance": provenance(),
        "tests": [
            {
                "file": r.case.file,
                "tcId": r.case.tc_id,
                "verdict": r.verdict,
                "flags": r.case.flags,
                "input": test_input(r.case),
                "requests": [
                    {
                        "id": o.request.body["id"],
                        "status": o.status,
                        **(
                            {
                                "request": o.request.body,
                                "expected": o.request.expected,
                                "actual": o.actual,
                                "message": o.message,
                            }
                            if o.status not in (PASS, UNSUPPORTED)
                            else {}
                        ),
                    }
                    for o in r.outcomes
                ],
            }
            for r in results
        ],
        "summaryByFlag": summary_by_flag(results),
        "summaryByOp": summary_by_op(results),
        "notRun": [f"{c.file}#{c.tc_id}" for c in not_run],
        "stopped": run.stopped if run is not None else "",
    }
