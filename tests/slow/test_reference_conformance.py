"""The conformance checker: both adapters through it, and fake adapters that crash, hang,
print garbage or answer wrongly, each reported clearly while the run goes on."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from blank_traffic.cli import main

ROOT = Path(__file__).resolve().parents[2]
ADAPTERS = ROOT / "conformance"


def conformance(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["conformance", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_python_impl_passes_every_vector(capsys, tmp_path: Path) -> None:
    report = tmp_path / "report.json"
    code, out, _ = conformance(
        capsys, "--report", str(report), "--", sys.executable, str(ADAPTERS / "python_impl.py")
    )
    data = json.loads(report.read_text())
    assert code == 0, out[-2000:]
    assert len(data["tests"]) >= 2000
    assert all(t["verdict"] == "pass" for t in data["tests"])
    assert "unsupported" not in {r["status"] for t in data["tests"] for r in t["requests"]}
    assert data["provenance"]["command"].startswith("blank-traffic conformance")


def test_c_implementation_passes_the_step_tests(capsys, tmp_path: Path) -> None:
    cc = shutil.which("cc")
    if cc is None:
        pytest.skip("no C compiler (cc) on this machine")
    binary = tmp_path / "blank_step"
    subprocess.run([cc, "-O2", "-o", str(binary), str(ADAPTERS / "c" / "blank_step.c")], check=True)
    report = tmp_path / "report.json"
    code, out, _ = conformance(capsys, "--report", str(report), "--", str(binary))
    assert code == 0, out[-2000:]
    requests = [r for t in json.loads(report.read_text())["tests"] for r in t["requests"]]
    by_op: dict[str, set[str]] = {}
    for r in requests:
        by_op.setdefault(r["id"].split(":")[1], set()).add(r["status"])
    assert by_op.pop("step") == {"pass"} and by_op.pop("steps") == {"pass"}
    assert all(statuses == {"unsupported"} for statuses in by_op.values()), by_op


#: A fake adapter: answers step from the spec (light to import, so restarts are quick),
#: says unsupported to the rest, and misbehaves on "jams".
FAKE = """
import json, sys, time
from blank_traffic import spec
from blank_traffic.reference.codec import decode_config, encode_config
for line in sys.stdin:
    req = json.loads(line)
    if req["op"] == "jams":
        {misbehave}
    if req["op"] == "step":
        x = spec.step(decode_config(req["x"]), req["a"], req["v"], req["boundary"])
        out = {{"id": req["id"], "result": encode_config(x)}}
    else:
        out = {{"id": req["id"], "unsupported": True}}
    print(json.dumps(out), flush=True)
"""

MISBEHAVIOURS = {
    "crash": (
        "print('about to crash', file=sys.stderr, flush=True); sys.exit(3)",
        "crash",
        "exited with status 3 (about to crash)",
    ),
    "hang": ("time.sleep(60)", "timeout", "no response within 0.5 s"),
    # a line that is not JSON is skipped (said once), so a request never answered times out
    "garbage": (
        "print('hello, world', flush=True); continue",
        "timeout",
        "diagnostics belong on stderr",
    ),
    "wrong-id": (
        "print(json.dumps({'id': 'x', 'result': []}), flush=True); continue",
        "garbage",
        "response with id 'x'",
    ),
    "wrong": (
        "print(json.dumps({'id': req['id'], 'result': [[0, 0]]}), flush=True); continue",
        "wrong",
        "jams: expected",
    ),
}


@pytest.mark.parametrize("kind", list(MISBEHAVIOURS))
def test_a_misbehaving_adapter_is_reported_and_the_run_goes_on(
    capsys, tmp_path: Path, kind: str
) -> None:
    action, status, message = MISBEHAVIOURS[kind]
    fake = tmp_path / "fake.py"
    fake.write_text(FAKE.format(adapters=str(ADAPTERS), misbehave=action))
    report = tmp_path / "report.json"
    code, out, _ = conformance(
        capsys,
        "--only",
        "Fig4",
        "--timeout",
        "0.5",
        "--report",
        str(report),
        "--",
        sys.executable,
        str(fake),
    )
    assert code == 1
    tests = json.loads(report.read_text())["tests"]
    assert len(tests) == 9 and all(t["verdict"] == "fail" for t in tests)
    for t in tests:
        statuses = {r["id"].split(":", 1)[1]: r["status"] for r in t["requests"]}
        assert statuses.pop("jams") == status
        assert statuses.pop("step") == "pass"  # each test starts on a working process
        assert set(statuses.values()) == {"unsupported"}  # answered after the restart
    assert message in out
    assert "FAIL line.json#" in out and "Fig4" in out.split("flag")[-1]


def test_an_adapter_that_always_dies_is_given_up(capsys, tmp_path: Path) -> None:
    fake = tmp_path / "dead.py"
    fake.write_text("import sys; sys.exit(1)\n")
    code, out, _ = conformance(capsys, "--max-restarts", "3", "--", sys.executable, str(fake))
    assert code == 1
    assert "gave up: the adapter kept failing" in out
    assert "crash: adapter exited with status 1" in out


def test_bad_arguments_are_one_line_errors(capsys) -> None:
    code, _, err = conformance(capsys, "--", "/nonexistent/adapter")
    assert code == 2 and err.count("\n") == 1 and "cannot run" in err
    code, _, err = conformance(capsys, "--only", "NoSuchFlag", "--", "true")
    assert code == 2 and "no test has that flag" in err
    code, _, err = conformance(capsys)
    assert code == 2 and "needs the adapter's command" in err
    code, _, err = conformance(capsys, "--vectors", "/nonexistent", "--", "true")
    assert code == 2 and "ring.json is missing" in err
