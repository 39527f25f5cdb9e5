"""Files the project writes: checked before the work starts, written so that a path never
loses what it named, and every JSON output records where it came from (version, the exact
command line, the paper).

The writer rules (docs/DESIGN.md, Outputs): a regular file or a new path is written
atomically (a temporary file in the same folder, fsync, rename; through a symbolic link
the link's target is replaced and the link kept); a character device, a FIFO or a socket
is written in place (the output is staged in a temporary file first, so it arrives whole
and an error such as a full device is one line); ``-`` and ``/dev/stdout`` write to
standard output (and what the command would print there goes to stderr, so that the
output can be piped into ``jq``); a folder, a block device and an unwritable path are
refused before any work; two outputs naming one path are refused before the run; a
picture's name must end in its format's suffix.
"""

from __future__ import annotations

import json
import os
import shlex
import shutil
import socket
import stat
import sys
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from blank_traffic.spec import ModelError

PAPER = (
    'M. Blank, "Hysteresis phenomenon in deterministic traffic flows", '
    "J. Stat. Phys. 120 (2005) 627, arXiv:math/0408240"
)

#: The command line being run, set by ``blank_traffic.cli.main``; None outside the CLI.
_COMMAND: list[str] | None = None

#: Names of standard output: written to the stream ``sys.stdout`` (not reopened).
STDOUT_NAMES = frozenset({"-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"})
#: Names of the process's own open files (``/dev/stderr``, ``/dev/fd/N``): written in place.
_FD_PREFIXES = ("/dev/fd/", "/proc/self/fd/")
_FD_NAMES = frozenset({"/dev/stderr", "/dev/stdin"})

#: The stream standard output had when it was handed to an output (``reserve_stdout``).
_STDOUT: IO[str] | None = None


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


# --- what a path names --------------------------------------------------------------------


def is_stdout(path: str | os.PathLike[str]) -> bool:
    """``-`` or a name of standard output (``/dev/stdout``, ``/dev/fd/1``)."""
    return os.fspath(path) in STDOUT_NAMES


def path_name(path: object, option: str = "output") -> str:
    """``path`` as a nonempty str (a str or an os.PathLike of one), or a ModelError."""
    try:
        name = os.fspath(path)  # type: ignore[call-overload]
    except TypeError:
        name = None
    if not isinstance(name, str):
        raise ModelError(f"{option} must be a file name (a str), got {type(path).__name__}")
    if not name.strip():  # Path("") is the current folder
        raise ModelError(f"{option} is empty; give the name of the file to write, or - for stdout")
    if "\0" in name:
        raise ModelError(f"{option}: a file name cannot hold a NUL character")
    return name


def kind_of(path: str | os.PathLike[str], option: str = "output") -> str:
    """What writing ``path`` means: "stdout", "stream" (a character device, a FIFO, an
    open file of the process: written in place), "socket" (a Unix socket: connected to),
    or "file" (a regular file or a new path: written atomically).  A folder, a block
    device and an empty name are refused (ModelError naming ``option``)."""
    name = path_name(path, option)
    if name in STDOUT_NAMES:
        return "stdout"
    if name in _FD_NAMES or name.startswith(_FD_PREFIXES):
        return "stream"
    try:
        mode = os.stat(name).st_mode
    except FileNotFoundError:
        return "file"  # a new path, or a symbolic link to one
    except OSError as err:
        raise ModelError(f"{option} {name}: cannot write there: {err.strerror or err}") from None
    if stat.S_ISDIR(mode):
        raise ModelError(f"{option} {name}: is a folder; give a file name")
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        return "stream"
    if stat.S_ISSOCK(mode):
        return "socket"
    if stat.S_ISREG(mode):
        return "file"
    raise ModelError(
        f"{option} {name}: is a block device or another special file; give a file name"
    )


def check_writable(path: str | os.PathLike[str], option: str) -> None:
    """Refuse, before any work, an empty name, a folder, a block device, or a path whose
    folder is missing or not writable (the writer rules: the module docstring)."""
    kind = kind_of(path, option)
    name = path_name(path, option)
    if kind == "stdout":
        return
    if kind in ("stream", "socket"):
        if not os.access(name, os.W_OK):
            raise ModelError(f"{option} {name}: is not writable")
        return
    target = Path(os.path.realpath(name))  # through a symbolic link: its target
    shown = name if target == Path(name).absolute() else f"{name} (-> {target})"
    try:
        folder = target.parent
        if not folder.is_dir():
            raise ModelError(
                f"{option} {shown}: the folder {folder} does not exist; create it first"
            )
        if not os.access(folder, os.W_OK | os.X_OK):
            raise ModelError(f"{option} {shown}: the folder {folder} is not writable")
        if target.exists() and not os.access(target, os.W_OK):
            raise ModelError(f"{option} {shown}: the file exists and is not writable")
        # os.access trusts the mode bits (and root passes it); only creating the temporary
        # file proves it can be (a read-only file system, /proc, a name too long)
        fd, probe = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as err:
        raise ModelError(f"{option} {shown}: cannot write there: {err.strerror or err}") from None


def identity(path: str | os.PathLike[str]) -> object:
    """What ``path`` names, so that two names of one file compare equal: "stdout", the
    (device, inode) of an existing file, else the resolved path."""
    name = os.fspath(path)
    if name in STDOUT_NAMES:
        return "stdout"
    try:
        info = os.stat(name)
        return (info.st_dev, info.st_ino)
    except OSError:
        return os.path.realpath(name)


def check_distinct(outputs: Iterable[tuple[str, str | os.PathLike[str] | None]]) -> None:
    """Refuse two outputs (option, path) that name one path (or both stdout)."""
    seen: dict[object, tuple[str, str]] = {}
    for option, path in outputs:
        if path is None:
            continue
        key = identity(path)
        if key in seen:
            first, first_path = seen[key]
            raise ModelError(
                f"{first} {first_path} and {option} {os.fspath(path)} name the same "
                "path; give each output its own"
            )
        seen[key] = (option, os.fspath(path))


def check_picture(path: str | os.PathLike[str], option: str, formats: Iterable[str]) -> str:
    """The format of a picture, from its name's suffix, which must be one of ``formats``
    (checked before the run, not after it)."""
    name = path_name(path, option)
    suffix = Path(name).suffix.lower().lstrip(".")
    allowed = list(formats) if isinstance(formats, (list, tuple)) else None
    if not allowed or not all(isinstance(f, str) for f in allowed):
        raise ModelError(
            f"formats must be a nonempty list of suffixes such as ['png'], got {formats!r:.40}"
        )
    if suffix not in allowed:
        got = f"the suffix .{suffix}" if suffix else "no suffix"
        raise ModelError(
            f"{option} {name}: a picture's name must end in "
            f"{' or '.join('.' + f for f in allowed)} (it has {got}); rename it"
        )
    return suffix


def check_outputs(
    files: Iterable[tuple[str, str | os.PathLike[str] | None]],
    pictures: dict[str, Iterable[str]] | None = None,
) -> None:
    """Every output of a command, before any work: each writable, pictures (options in
    ``pictures``, with their formats) named with their suffix, no two naming one path."""
    pairs = [(option, path) for option, path in files if path is not None]
    for option, path in pairs:
        if pictures is not None and option in pictures:
            check_picture(path, option, pictures[option])
        check_writable(path, option)
    check_distinct(pairs)


# --- standard output as an output ---------------------------------------------------------


@contextmanager
def reserve_stdout(active: bool) -> Iterator[None]:
    """While an output goes to standard output (``active``): what the command prints goes
    to stderr, and the outputs to the stream stdout was."""
    global _STDOUT
    if not active:
        yield
        return
    saved, _STDOUT = _STDOUT, sys.stdout
    real = sys.stdout
    sys.stdout = sys.stderr
    try:
        yield
    finally:
        if sys.stdout is sys.stderr:
            sys.stdout = real
        _STDOUT = saved


#: The options of the commands that name an output file.
OUTPUT_OPTIONS = ("json", "png", "svg", "report")


def claims_stdout(args: object) -> bool:
    """Whether a parsed command line sends one of its outputs to standard output."""
    return any(
        isinstance(getattr(args, option, None), str) and is_stdout(getattr(args, option))
        for option in OUTPUT_OPTIONS
    )


def _stdout() -> IO[str]:
    return _STDOUT if _STDOUT is not None else sys.stdout


# --- writing --------------------------------------------------------------------------------


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[str]:
    """A temporary path to write the whole output to; when the block ends without an
    error it is delivered by the writer rules: renamed onto a regular file (or the target
    of a symbolic link), so the file is the old one or the complete new one; copied into a
    device, FIFO, socket or stdout.  On an error it is removed and nothing is delivered."""
    name = path_name(path)
    kind = kind_of(name, "output")
    if kind == "file":
        target = Path(os.path.realpath(name))
        folder: str | None = str(target.parent)
        prefix, suffix = f".{target.name}.", target.suffix
    else:
        target, folder, prefix, suffix = Path(name), None, ".blank-traffic.", Path(name).suffix
    try:
        fd, temp = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=folder)
    except OSError as err:
        raise ModelError(f"cannot write {name}: {err.strerror or err}") from None
    os.close(fd)
    try:
        if kind == "file":
            os.chmod(temp, _mode_for(target))
        yield temp
        _deliver(temp, target, kind, name)
    finally:
        if os.path.exists(temp):
            os.unlink(temp)


def _deliver(temp: str, target: Path, kind: str, name: str) -> None:
    try:
        if kind == "file":
            _fsync(temp)
            os.replace(temp, target)
            _fsync_folder(target.parent)
        elif kind == "stdout":
            _copy_to_stdout(temp)
        elif kind == "socket":
            with open(temp, "rb") as source, socket.socket(socket.AF_UNIX) as conn:
                conn.connect(name)
                with conn.makefile("wb") as sink:
                    shutil.copyfileobj(source, sink)
        else:
            with open(temp, "rb") as source, open(name, "wb") as sink:
                shutil.copyfileobj(source, sink)
                sink.flush()
    except OSError as err:
        raise ModelError(f"cannot write {name}: {err.strerror or err}") from None


def _copy_to_stdout(temp: str) -> None:
    stream = _stdout()
    stream.flush()
    raw = getattr(stream, "buffer", None)
    with open(temp, "rb") as source:
        if raw is not None:
            shutil.copyfileobj(source, raw)
            raw.flush()
        else:  # a text stream without bytes underneath (a StringIO)
            stream.write(source.read().decode("utf-8", errors="replace"))
    stream.flush()


def _fsync(path: str) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_folder(folder: Path) -> None:
    """The rename itself on disk (best effort: some file systems refuse a folder's fsync)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _mode_for(target: Path) -> int:
    """The mode a new file gets from the umask (mkstemp's 0600 would hide outputs), or the
    mode of the file being replaced."""
    if target.exists():
        return target.stat().st_mode & 0o777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` by the writer rules (a regular file atomically, flushed to
    disk before the rename)."""
    if not isinstance(text, str):
        raise ModelError(f"the text to write to {path} must be a str, got {type(text).__name__}")
    try:
        with atomic_path(path) as temp, open(temp, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
    except OSError as err:
        raise ModelError(f"cannot write {path}: {err.strerror or err}") from None


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Write ``data`` as indented JSON to ``path`` by the writer rules."""
    try:
        text = json.dumps(data, indent=2, allow_nan=False)
    except (TypeError, ValueError) as err:  # a set, an object, NaN: not JSON
        raise ModelError(f"the data for {path} is not JSON ({err})") from None
    write_text(path, text + "\n")
