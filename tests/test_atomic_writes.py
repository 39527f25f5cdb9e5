"""Fault tests for every file the project writes (issue 10, section 2; docs/RELIABILITY.md).

A writer is killed with SIGKILL at seeded random points while it replaces a file; after
each kill the file must be the old one or the complete new one, and nothing may be left
beside it but the writer's own temporary files, named ``.NAME.*`` (``atomic_path``'s
prefix).  A SIGKILL cannot be cleaned up after, so such stale temporaries are allowed;
they are hidden files, never read by the project, and a later successful write still
replaces NAME atomically (the decision is recorded in docs/RELIABILITY.md).

Writers covered: ``blank_traffic.output.write_json``, ``write_text`` and ``atomic_path``
(the shared helpers every command uses), and ``blank-traffic prove --json``.  A second
kind of fault, an error raised in the middle of writing (a full disk, a bug), is injected
in-process: the old file must survive it and no temporary may remain.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from blank_traffic.spec import ModelError

from blank_traffic import output

SEED = 20261213
OLD = '{"old": true}\n'

#: A child that writes a large file with one of the shared helpers; it prints "ready"
#: once imported, so the kill lands in the writing, not in the start-up.
WRITER = r"""
import sys
from blank_traffic import output
kind, path, size = sys.argv[1], sys.argv[2], int(sys.argv[3])
data = {"rows": [[i, str(i) * 3] for i in range(size)]}
print("ready", flush=True)
if kind == "json":
    output.write_json(path, data)
elif kind == "text":
    output.write_text(path, "line\n" * (size * 40))
else:  # atomic_path, written in chunks as matplotlib's savefig does
    with output.atomic_path(path) as temp, open(temp, "wb") as handle:
        for k in range(size // 10):
            handle.write(bytes([k % 256]) * 4000)
"""

SIZE = 50_000


def expected(kind: str) -> bytes:
    if kind == "json":
        data = {"rows": [[i, str(i) * 3] for i in range(SIZE)]}
        return (json.dumps(data, indent=2) + "\n").encode()
    if kind == "text":
        return ("line\n" * (SIZE * 40)).encode()
    return b"".join(bytes([k % 256]) * 4000 for k in range(SIZE // 10))


def start(kind: str, path: Path) -> subprocess.Popen[bytes]:
    child = subprocess.Popen(
        [sys.executable, "-c", WRITER, kind, str(path), str(SIZE)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
    )
    assert child.stdout is not None
    assert child.stdout.readline() == b"ready\n"
    return child


def leftovers(folder: Path, name: str) -> list[str]:
    """Files beside ``name`` that are not the writer's temporaries."""
    return sorted(f for f in os.listdir(folder) if f != name and not f.startswith(f".{name}."))


@pytest.mark.parametrize("kind", ["json", "text", "atomic_path"])
def test_killed_writer_leaves_the_old_or_the_new_file(kind: str, tmp_path: Path) -> None:
    target = tmp_path / ("out.json" if kind == "json" else "out.txt")
    new = expected(kind)
    # how long the write takes here, to spread the kills over it
    target.write_text(OLD)
    child = start(kind, target)
    t0 = time.monotonic()  # from "ready": the building of the data and the write
    child.wait(timeout=60)
    duration = time.monotonic() - t0
    assert target.read_bytes() == new
    rng = random.Random(f"{SEED}-{kind}")
    outcomes: set[str] = set()
    trials, scale = 8, 2 * duration
    for k in range(4 * trials):  # stratified: one kill in each eighth of [0, scale]
        target.write_text(OLD)
        child = start(kind, target)
        time.sleep(rng.uniform(k % trials, k % trials + 1) * scale / trials)
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=60)
        content = target.read_bytes()
        assert content in (OLD.encode(), new), f"{kind}: a torn file of {len(content)} bytes"
        outcomes.add("new" if content == new else "old")
        assert leftovers(tmp_path, target.name) == []
        if k % trials == trials - 1:
            if len(outcomes) == 2:
                break
            # the first write's time misjudged this one's (a loaded machine): every kill
            # landed on one side of the rename, so move the next round's to the other side
            scale = scale / 8 if outcomes == {"new"} else scale * 8
    assert outcomes == {"old", "new"}, outcomes


def test_an_error_while_writing_keeps_the_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "out.txt"
    target.write_text(OLD)
    with pytest.raises(RuntimeError), output.atomic_path(target) as temp:
        Path(temp).write_text("half")
        raise RuntimeError("the writer fails")
    assert target.read_text() == OLD
    assert os.listdir(tmp_path) == ["out.txt"]  # the temporary is removed

    def full_disk(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(ModelError, match="No space left"):
        output.write_json(target, {"new": True})
    assert target.read_text() == OLD
    assert os.listdir(tmp_path) == ["out.txt"]


def test_prove_json_is_written_atomically(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``prove --json``: an error while the report is serialized leaves the old report."""
    pytest.importorskip("z3")
    from blank_traffic.proofs import cli as prove_cli

    from blank_traffic.cli import main

    target = tmp_path / "report.json"
    target.write_text(OLD)

    def broken(*args: object, **kwargs: object) -> str:
        raise RuntimeError("serialization fails")

    monkeypatch.setattr(json, "dump", broken)
    monkeypatch.setattr(json, "dumps", broken)
    with pytest.raises(RuntimeError):
        main(["prove", "order-and-collision", "--json", str(target)])
    assert target.read_text() == OLD, "prove --json truncated the old report"
    assert leftovers(tmp_path, target.name) == []
    assert prove_cli is not None


def test_prove_json_killed_leaves_the_old_or_the_new_report(tmp_path: Path) -> None:
    pytest.importorskip("z3")
    target = tmp_path / "report.json"
    command = [
        sys.executable,
        "-m",
        "blank_traffic",
        "prove",
        "order-and-collision",
        "--json",
        str(target),
    ]
    t0 = time.monotonic()
    subprocess.run(command, capture_output=True, check=True, timeout=120)
    duration = time.monotonic() - t0
    complete = target.read_text()
    assert json.loads(complete)
    rng = random.Random(f"{SEED}-prove")
    for _ in range(3):
        target.write_text(OLD)
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(duration * 0.5, duration * 1.1))
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=60)
        content = target.read_text()
        assert content == OLD or json.loads(content), "a torn report"
        assert leftovers(tmp_path, target.name) == []
