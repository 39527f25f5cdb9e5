"""Files the project writes: checked before the work starts, written atomically, and
every JSON output records where it came from (version, the exact command line, the paper).
"""

from __future__ import annotations

import json
import os
import shlex
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from blank_traffic.spec import ModelError

PAPER = (
    'M. Blank, "Hysteresis phenomenon in deterministic traffic flows", '
    "J. Stat. Phys. 120 (2005) 627, arXiv:math/0408240"
)

#: The command line being run, set by ``blank_traffic.cli.main``; None outside the CLI.
_COMMAND: list[str] | None = None


def set_command(argv: list[str]) -> None:
    """Record the arguments of the running command (``blank-traffic`` and what follows)."""
    global _COMMAND
    _COMMAND = ["blank-traffic", *argv]


def provenance() -> dict[str, Any]:
    """What produced an output: software, version, the exact command line, the paper."""
    from blank_traffic import __version__

    command = _COMMAND if _COMMAND is not None else [Path(sys.argv[0]).name, *sys.argv[1:]]
    return {
        "software": "blank-traffic",
        "version": __version__,
        "command": shlex.join(command),
        "paper": PAPER,
    }


def check_writable(path: str | os.PathLike[str], option: str) -> None:
    """Refuse, before any work, an empty name or a path whose folder is missing or not
    writable."""
    if not str(path).strip():  # Path("") is the current folder
        raise ModelError(f"{option} is empty; give the name of the file to write")
    target = Path(path)
    try:
        if target.is_dir():
            raise ModelError(f"{option} {target}: is a folder; give a file name")
        folder = target.parent if str(target.parent) else Path(".")
        if not folder.is_dir():
            raise ModelError(
                f"{option} {target}: the folder {folder} does not exist; create it first"
            )
        if not os.access(folder, os.W_OK | os.X_OK):
            raise ModelError(f"{option} {target}: the folder {folder} is not writable")
        if target.exists() and not os.access(target, os.W_OK):
            raise ModelError(f"{option} {target}: the file exists and is not writable")
        # os.access trusts the mode bits; only creating the temporary file proves it can be
        # (a file system such as /proc, a name too long, a full inode table)
        fd, probe = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as err:
        raise ModelError(f"{option} {target}: cannot write there: {err.strerror or err}") from None


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[str]:
    """A temporary path beside ``path``; renamed onto it when the block ends without an
    error, removed otherwise, so ``path`` is always the old file or the complete new one."""
    target = Path(path)
    try:
        fd, temp = tempfile.mkstemp(
            prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent or Path(".")
        )
    except OSError as err:
        raise ModelError(f"cannot write {path}: {err.strerror or err}") from None
    os.close(fd)
    os.chmod(temp, _mode_for(target))
    try:
        yield temp
        os.replace(temp, target)
    except BaseException:
        if os.path.exists(temp):
            os.unlink(temp)
        raise


def _mode_for(target: Path) -> int:
    """The mode a new file gets from the umask (mkstemp's 0600 would hide outputs), or the
    mode of the file being replaced."""
    if target.exists():
        return target.stat().st_mode & 0o777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (flushed to disk before the rename)."""
    try:
        with atomic_path(path) as temp, open(temp, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
    except OSError as err:
        raise ModelError(f"cannot write {path}: {err.strerror or err}") from None


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Write ``data`` as indented JSON to ``path`` atomically."""
    write_text(path, json.dumps(data, indent=2) + "\n")
