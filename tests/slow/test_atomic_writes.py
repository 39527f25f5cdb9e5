"""Fault tests for every file the project writes (issue 10, section 2; docs/RELIABILITY.md).

A writer is killed with SIGKILL at seeded random points while it replaces a file; after
each kill the file must be the old one or the complete new one, and nothing may be left
beside it but the writer's own temporary files, named ``.NAME.*`` (``atomic_path``'s
prefix).  A SIGKILL cannot be cleaned up after, so such stale temporaries are allowed;
they are hidden files, never read by the project, and a later successful write still
replaces NAME atomically (the decision is recorded in docs/RELIABILITY.md).

Writers covered: ``blank_traffic.support.output.write_json``, ``write_text`` and ``atomic_path``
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
from blank_traffic.support import output

SEED = 20261213
OLD = '{"old": true}\n'

#: A child that writes a large file with one of the shared helpers; it prints "ready"
#: once imported, so the kill lands in the writing, not in the start-up.
WRITER = r"""
import sys
from blank_traffic.support import output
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
    from blank_traffic.cli import main
    from blank_traffic.cli import prove as prove_cli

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


# --- the writer rules (issue 17, item 1; docs/DESIGN.md, Outputs) --------------------------
#
# Every fault is made in a temporary folder: a private character device is made with
# os.mknod (as root; skipped otherwise), never a real /dev path; standard output is tested
# through "-" in-process and through /dev/stdout in a child whose stdout is a pipe.

import socket  # noqa: E402
import stat  # noqa: E402
import threading  # noqa: E402

ROOT = os.geteuid() == 0
needs_root = pytest.mark.skipif(not ROOT, reason="os.mknod of a device needs root")


def _device(folder: Path, name: str, major: int, minor: int, kind: int = stat.S_IFCHR) -> Path:
    path = folder / name
    os.mknod(path, 0o666 | kind, os.makedev(major, minor))
    return path


def test_a_regular_file_is_replaced_whole(tmp_path: Path) -> None:
    target = tmp_path / "out.json"
    target.write_text(OLD)
    target.chmod(0o640)
    output.write_json(target, {"new": True})
    assert json.loads(target.read_text()) == {"new": True}
    assert stat.S_IMODE(target.stat().st_mode) == 0o640  # the mode of the file replaced
    assert os.listdir(tmp_path) == ["out.json"]


def test_through_a_symlink_the_target_is_replaced_and_the_link_kept(tmp_path: Path) -> None:
    (tmp_path / "data").mkdir()
    real = tmp_path / "data" / "real.json"
    real.write_text(OLD)
    link = tmp_path / "link.json"
    link.symlink_to(real)
    output.write_json(link, {"new": True})
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert json.loads(real.read_text()) == {"new": True}
    assert sorted(os.listdir(tmp_path / "data")) == ["real.json"]  # the temporary beside it
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to(tmp_path / "data" / "new.json")
    output.write_json(dangling, [1])
    assert dangling.is_symlink() and json.loads((tmp_path / "data" / "new.json").read_text()) == [1]


def test_a_fifo_is_written_in_place(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    output.check_writable(fifo, "--json")
    output.write_json(fifo, {"through": "the fifo"})
    reader.join(timeout=30)
    assert stat.S_ISFIFO(fifo.stat().st_mode), "the FIFO was replaced by a file"
    assert json.loads(got[0]) == {"through": "the fifo"}
    assert os.listdir(tmp_path) == ["pipe"]


def test_a_socket_is_written_in_place(tmp_path: Path) -> None:
    path = tmp_path / "sock"
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(path))
    server.listen(1)
    got: list[bytes] = []

    def serve() -> None:
        conn, _ = server.accept()
        with conn:
            chunks = []
            while chunk := conn.recv(65536):
                chunks.append(chunk)
            got.append(b"".join(chunks))

    thread = threading.Thread(target=serve)
    thread.start()
    output.write_json(path, {"through": "the socket"})
    thread.join(timeout=30)
    server.close()
    assert stat.S_ISSOCK(path.stat().st_mode)
    assert json.loads(got[0]) == {"through": "the socket"}


@needs_root
def test_a_character_device_is_written_in_place(tmp_path: Path) -> None:
    null = _device(tmp_path, "null", 1, 3)  # the device of /dev/null, made privately here
    output.check_writable(null, "--json")
    output.write_json(null, {"into": "the device"})
    assert stat.S_ISCHR(null.stat().st_mode), "the device was replaced by a file"
    assert os.listdir(tmp_path) == ["null"]


@needs_root
def test_a_full_device_fails_with_no_space_left(tmp_path: Path) -> None:
    full = _device(tmp_path, "full", 1, 7)  # the device of /dev/full
    output.check_writable(full, "--json")  # writable: the failure comes with the data
    with pytest.raises(ModelError, match="No space left on device"):
        output.write_json(full, {"too": "much"})
    assert stat.S_ISCHR(full.stat().st_mode)
    assert os.listdir(tmp_path) == ["full"]


@needs_root
def test_the_cli_on_a_full_device_is_one_line_and_status_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from blank_traffic.cli import main

    full = _device(tmp_path, "full", 1, 7)
    code = main(["fd", "--length", "6", "--densities", "1/3", "--json", str(full)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "No space left on device" in err
    assert stat.S_ISCHR(full.stat().st_mode)


@needs_root
def test_a_block_device_is_refused_unopened(tmp_path: Path) -> None:
    block = _device(tmp_path, "disk", 7, 0, stat.S_IFBLK)
    with pytest.raises(ModelError, match="block device"):
        output.check_writable(block, "--json")
    with pytest.raises(ModelError, match="block device"):
        output.write_json(block, {})
    assert stat.S_ISBLK(block.stat().st_mode)


def test_a_folder_is_refused_before_any_work(tmp_path: Path) -> None:
    with pytest.raises(ModelError, match="is a folder"):
        output.check_writable(tmp_path, "--json")
    with pytest.raises(ModelError, match="is a folder"):
        output.write_json(tmp_path, {})
    with pytest.raises(ModelError, match="does not exist"):
        output.check_writable(tmp_path / "missing" / "x.json", "--json")
    with pytest.raises(ModelError, match="empty"):
        output.check_writable("", "--json")


UNWRITABLE = r"""
import os, sys
from blank_traffic.support import output
from blank_traffic.spec import ModelError
os.setgid(65534); os.setuid(65534)
try:
    output.check_writable(sys.argv[1], "--json")
except ModelError as err:
    print(err)
"""


def test_an_unwritable_folder_is_refused(tmp_path: Path) -> None:
    import tempfile

    # a folder nobody can reach (pytest's own tmp_path is private to its user)
    base = Path(tempfile.mkdtemp(prefix="bt-ro-", dir=tmp_path if not ROOT else None))
    base.chmod(0o755)
    folder = base / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    if not ROOT:
        with pytest.raises(ModelError, match="not writable"):
            output.check_writable(folder / "x.json", "--json")
        return
    # root passes every permission check: the check runs as nobody in a child
    done = subprocess.run(
        [sys.executable, "-c", UNWRITABLE, str(folder / "x.json")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    if "Permission denied" in done.stderr and "blank_traffic" in done.stderr:
        pytest.skip("nobody cannot read the installed package here")
    try:
        assert "is not writable" in done.stdout, (done.stdout, done.stderr)
        assert os.listdir(folder) == []
    finally:
        folder.chmod(0o755)
        folder.rmdir()
        base.rmdir()


def test_dash_writes_to_stdout_and_the_prints_go_to_stderr(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from blank_traffic.cli import main

    assert main(["fd", "--length", "6", "--densities", "1/3", "--json", "-"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["kind"] == "blank-traffic fd"  # stdout holds the JSON alone
    assert err.startswith("fd: a = 1/2")
    assert os.listdir(tmp_path) == []


def test_dev_stdout_into_a_pipe_reaches_the_reader(tmp_path: Path) -> None:
    """/dev/stdout of a child whose stdout is a pipe (what `| jq .` gives): the JSON
    arrives on the pipe; /dev/stdout is not touched (it is the child's own name)."""
    done = subprocess.run(
        [sys.executable, "-m", "blank_traffic", "prove", "num-part", "--json", "/dev/stdout"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    if "z3" in done.stderr and done.returncode == 2:
        pytest.skip("prove needs z3")
    assert done.returncode == 0, done.stderr
    assert "checks" in json.loads(done.stdout)
    assert "num-part" in done.stderr  # the table went to stderr
    assert os.listdir(tmp_path) == []


def test_two_outputs_on_one_path_are_refused_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from blank_traffic.cli import main

    real = tmp_path / "x.png"
    (tmp_path / "alias.png").symlink_to(real)
    real.write_text(OLD)
    os.link(real, tmp_path / "hard.png")
    for second in (real, tmp_path / "alias.png", tmp_path / "hard.png"):
        argv = ["fd", "--length", "6", "--json", str(real), "--png", str(second)]
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "name the same path" in err
    assert main(["prove", "num-part", "--json", "-", "--json", "/dev/stdout"]) in (0, 2)
    capsys.readouterr()
    assert main(["fd", "--length", "6", "--json", "-", "--svg", "/dev/stdout"]) == 2
    assert "must end in .svg" in capsys.readouterr().err  # stdout has no suffix
    assert real.read_text() == OLD


@pytest.mark.parametrize("name", ["pic.jpg", "noext", "pic.svg", "pic.png.txt", "-"])
def test_a_pictures_suffix_is_checked_before_the_run(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from blank_traffic.cli import main

    for argv in (
        ["fd", "--length", "6", "--png", name],
        ["simulate", "01..1.", "--a", "1/2", "--png", name],
        ["atlas", "--max-length", "3", "--png", name],
    ):
        os.chdir(tmp_path)
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "must end in .png" in err
    assert os.listdir(tmp_path) == []
