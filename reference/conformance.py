"""The conformance checker: run another implementation as a subprocess that speaks the
JSON-lines protocol of docs/CONFORMANCE.md and compare its answers with the vectors.

Each vector test becomes a few requests (one per expected result).  A test passes when
every request the adapter supports is answered correctly and at least one is supported;
it fails on a wrong answer, an error answer, a crash, a hang (per-request timeout) or a
line that is not a response.  After a crash, a timeout or garbage the adapter is
restarted and the next request goes to the fresh process.
"""

from __future__ import annotations

import json
import os
import select
import subprocess
import tempfile
import time
from collections.abc import Iterator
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


# --- comparing ----------------------------------------------------------------------------


def same(kind: str, expected: Any, actual: Any, boundary: str | None) -> bool:
    """Whether ``actual`` is ``expected`` as a value of ``kind`` (docs/CONFORMANCE.md)."""
    try:
        if kind == "config":
            got, want = decode_config(str_of(actual)), decode_config(expected)
            if boundary == "line":
                return strip_holes(got) == strip_holes(want)
            return got == want
        if kind == "particles":
            return decode_particles(str_of(actual)) == decode_particles(expected)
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
            return Fraction(str_of(actual)) == Fraction(expected)
        if kind == "rationals":
            return isinstance(actual, list) and {Fraction(str_of(z)) for z in actual} == {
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


# --- the subprocess -----------------------------------------------------------------------


class Adapter:
    """The implementation under test: one process at a time, restarted when it fails."""

    def __init__(self, command: list[str], timeout: float, startup: float = 30.0) -> None:
        self.command = command
        self.timeout = timeout
        self.startup = startup  # extra seconds for the first answer of a fresh process
        self.fresh = False
        self.proc: subprocess.Popen[bytes] | None = None
        self.buffer = b""
        self.restarts = 0
        self.failures_in_row = 0  # restarts since the last well-formed response
        self.stderr = tempfile.TemporaryFile()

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
        lines = self.stderr.read().decode("utf-8", "replace").strip().splitlines()
        self.stderr.seek(0)
        self.stderr.truncate()
        return lines[-1][:200] if lines else ""

    def ask(self, body: dict[str, Any]) -> tuple[str, Any, str]:
        """(status, result, message) for one request; status pass-through values are
        "ok", "unsupported", ERROR, CRASH, TIMEOUT, GARBAGE."""
        if self.proc is None:
            self.start()
        assert self.proc is not None and self.proc.stdin is not None
        try:
            self.proc.stdin.write((json.dumps(body) + "\n").encode())
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError):
            return self.crashed()
        line = self.read_line()
        if line is None:
            return self.crashed()
        if line == b"\0timeout":
            self.restart()
            return TIMEOUT, None, f"no response within {self.timeout:g} s; adapter restarted"
        try:
            response = json.loads(line)
        except (UnicodeDecodeError, json.JSONDecodeError):
            self.restart()
            return GARBAGE, None, f"not a JSON response: {line[:80]!r}; adapter restarted"
        if not isinstance(response, dict) or response.get("id") != body["id"]:
            self.restart()
            return GARBAGE, None, f"response without id {body['id']!r}: {line[:80]!r}; restarted"
        self.failures_in_row = 0
        if response.get("unsupported") is True:
            return UNSUPPORTED, None, ""
        if "error" in response:
            return ERROR, None, str(response["error"])[:200]
        if "result" not in response:
            return (
                GARBAGE,
                None,
                f"response has neither result, error nor unsupported: {line[:80]!r}",
            )
        return "ok", response["result"], ""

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

    def read_line(self) -> bytes | None:
        """The next line of output, None at end of file, b"\\0timeout" on a timeout."""
        assert self.proc is not None and self.proc.stdout is not None
        fd = self.proc.stdout.fileno()
        deadline = time.monotonic() + self.timeout + (self.startup if self.fresh else 0)
        self.fresh = False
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
            if len(self.buffer) > 1 << 24:
                return self.buffer[:200]
        line, self.buffer = self.buffer.split(b"\n", 1)
        return line.strip()


def run_case(adapter: Adapter, case: Case) -> CaseResult:
    result = CaseResult(case)
    for request in case.requests:
        status, actual, message = adapter.ask(request.body)
        if status == "ok":
            boundary = request.body.get("boundary")
            ok = same(request.kind, request.expected, actual, boundary)
            status = PASS if ok else WRONG
        result.outcomes.append(Outcome(request, status, actual, message))
    return result


def check(
    command: list[str],
    vectors: dict[str, dict[str, Any]],
    only: str | None = None,
    timeout: float = 10.0,
    max_restarts: int = 20,
    startup: float = 30.0,
) -> tuple[list[CaseResult], list[Case]]:
    """Run every case; (results, cases not run because the adapter failed more than
    ``max_restarts`` times in a row without one well-formed response)."""
    todo = list(cases(vectors, only))
    if only is not None and not todo:
        known = sorted({f for doc in vectors.values() for f in doc["flags"]})
        raise ModelError(f"--only {only}: no test has that flag; flags are {', '.join(known)}")
    adapter = Adapter(command, timeout, startup)
    results: list[CaseResult] = []
    try:
        for k, case in enumerate(todo):
            if adapter.failures_in_row > max_restarts:
                return results, todo[k:]
            results.append(run_case(adapter, case))
    finally:
        adapter.stop()
    return results, []


# --- reporting ----------------------------------------------------------------------------


def describe(outcome: Outcome) -> str:
    body = outcome.request.body
    what = body["id"].split(":", 1)[1]
    if outcome.status == WRONG:
        want, got = json.dumps(outcome.request.expected), json.dumps(outcome.actual)
        return f"{what}: expected {want}, actual {got}"
    return f"{what}: {outcome.status}: {outcome.message}"


def summary_by_flag(results: list[CaseResult]) -> dict[str, dict[str, int]]:
    table: dict[str, dict[str, int]] = {}
    for res in results:
        for flag in res.case.flags or ["(none)"]:
            row = table.setdefault(flag, {PASS: 0, FAIL: 0, UNSUPPORTED: 0})
            row[res.verdict] += 1
    return dict(sorted(table.items()))


def report_lines(results: list[CaseResult], not_run: list[Case], verbose: bool) -> list[str]:
    lines = []
    for res in results:
        tag = f"{res.case.file}#{res.case.tc_id}"
        if res.verdict == FAIL:
            bad = [o for o in res.outcomes if o.status not in (PASS, UNSUPPORTED)]
            lines.append(f"FAIL {tag} ({res.case.comment}; {', '.join(res.case.flags)})")
            lines += [f"     {describe(o)}" for o in bad]
        elif verbose:
            lines.append(f"{res.verdict.upper()} {tag}")
    lines.append("")
    lines.append(f"{'flag':26} {'tests':>6} {'pass':>6} {'fail':>6} {'unsupported':>11}")
    for flag, row in summary_by_flag(results).items():
        total = sum(row.values())
        lines.append(f"{flag:26} {total:6} {row[PASS]:6} {row[FAIL]:6} {row[UNSUPPORTED]:11}")
    counts = {v: sum(r.verdict == v for r in results) for v in (PASS, FAIL, UNSUPPORTED)}
    requests = [o for r in results for o in r.outcomes]
    statuses = {
        s: sum(o.status == s for o in requests)
        for s in (PASS, UNSUPPORTED, WRONG, ERROR, CRASH, TIMEOUT, GARBAGE)
    }
    lines.append("")
    lines.append(
        f"{len(results)} tests: {counts[PASS]} pass, {counts[FAIL]} fail, "
        f"{counts[UNSUPPORTED]} unsupported; {len(requests)} requests: "
        + ", ".join(f"{n} {s}" for s, n in statuses.items() if n)
    )
    if not_run:
        lines.append(f"gave up: the adapter kept failing; {len(not_run)} tests not run")
    return lines


def report_json(results: list[CaseResult], not_run: list[Case]) -> dict[str, Any]:
    from blank_traffic.output import provenance

    return {
        "provenance": provenance(),
        "tests": [
            {
                "file": r.case.file,
                "tcId": r.case.tc_id,
                "verdict": r.verdict,
                "flags": r.case.flags,
                "requests": [
                    {
                        "id": o.request.body["id"],
                        "status": o.status,
                        **(
                            {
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
        "notRun": [f"{c.file}#{c.tc_id}" for c in not_run],
    }
