"""Run every `blank-traffic` command of the README in one installed environment.

Usage: python .ci/readme_commands.py BINDIR bare|full README

The commands are the README's lines that start with ``$ blank-traffic`` (a trailing ``\\``
continues a line, ``#`` starts a comment), plus ``--help`` of every subcommand; the files they
read (``my_conjectures.py``, ``ring.txt``) are made from the README in a fresh directory.

- ``full`` (every extra installed): each command ends with status 0 or 1 (1: the search found
  a counterexample, as the README says), within its timeout, with no traceback.
- ``bare`` (no extra): a command that needs only the spec behaves as in ``full``; every other
  one exits 2 with one line on stderr naming the extra to install, and prints nothing on
  stdout.  Which commands need which extra is the table ``NEEDS`` below: the first matching
  pattern decides.

Skipped: placeholders (a ``...`` argument, ``./my-adapter``) and ``make``.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

#: (pattern on the command line, extra it needs in a bare install); first match wins.
NEEDS = [
    (r"--help", None),
    (r"^prove --list", None),
    (r"^prove\b", "proofs"),
    (r"--random\b", "engine"),
    (r"--(png|svg)\b", "plot"),
    (r"^(fd|hysteresis|atlas)\b", "engine"),
    (r"--engine random", "test"),
    (r"^(examples|simulate|search)\b", None),
]
SUBCOMMANDS = (
    "simulate",
    "examples",
    "prove",
    "search",
    "fd",
    "hysteresis",
    "atlas",
    "conformance",
)
TIMEOUT = 300


def readme_commands(readme: str) -> list[list[str]]:
    """The README's ``$ blank-traffic ...`` lines as argument lists (without the program)."""
    out = []
    lines = readme.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        i += 1
        if not line.startswith("$ blank-traffic "):
            continue
        while line.rstrip().endswith("\\") and i < len(lines):
            line = line.rstrip()[:-1] + " " + lines[i].strip()
            i += 1
        words = shlex.split(line[2:], comments=True)
        if "..." in words:
            continue
        out.append(words[1:])
    return out


def conjecture_module(readme: str) -> str:
    """The Python block after "Put this in `my_conjectures.py`"."""
    tail = readme.split("my_conjectures.py`", 1)[1]
    return tail.split("```python\n", 1)[1].split("```", 1)[0]


def extra_needed(words: list[str]) -> str | None:
    text = " ".join(words)
    for pattern, extra in NEEDS:
        if re.search(pattern, text):
            return extra
    raise SystemExit(f"readme-commands: no rule in NEEDS for: blank-traffic {text}")


def run(binary: Path, words: list[str], cwd: Path) -> tuple[int, str, str]:
    try:
        done = subprocess.run(
            [str(binary), *words], cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT
        )
    except subprocess.TimeoutExpired:
        return -1, "", f"timed out after {TIMEOUT} s"
    return done.returncode, done.stdout, done.stderr


def problem(kind: str, extra: str | None, status: int, out: str, err: str) -> str | None:
    """What is wrong with one command's outcome, or None."""
    if "Traceback" in err or "Traceback" in out:
        return f"a traceback: {err.strip().splitlines()[-1] if err.strip() else out[-200:]}"
    if kind == "full" or extra is None:
        return None if status in (0, 1) else f"exit status {status}: {err.strip()[-300:]}"
    lines = err.strip().splitlines()
    if status != 2:
        return f"exit status {status} without the {extra} extra, expected 2"
    if len(lines) != 1 or f"pip install 'blank-traffic[{extra}]'" not in lines[0]:
        return f"expected one line naming blank-traffic[{extra}], got: {err.strip()[:300]}"
    if out:
        return f"printed to stdout without the {extra} extra: {out[:100]!r}"
    return None


def main() -> int:
    bindir, kind, readme_path = Path(sys.argv[1]).resolve(), sys.argv[2], Path(sys.argv[3])
    readme = readme_path.read_text(encoding="utf-8")
    commands = readme_commands(readme) + [["prove", "--list"], ["--help"]]
    commands += [[c, "--help"] for c in SUBCOMMANDS]
    binary = bindir / "blank-traffic"
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        cwd = Path(tmp)
        (cwd / "my_conjectures.py").write_text(conjecture_module(readme), encoding="utf-8")
        (cwd / "ring.txt").write_text("0 1 . . 1 . . 0 . a . .\n", encoding="utf-8")
        for words in commands:
            extra = extra_needed(words)
            status, out, err = run(binary, words, cwd)
            wrong = problem(kind, extra, status, out, err)
            shown = "blank-traffic " + shlex.join(words)
            if wrong:
                failures += 1
                print(f"readme-commands ({kind}): FAIL {shown}: {wrong}")
            else:
                print(f"readme-commands ({kind}): ok   {shown} (exit {status})")
    print(f"readme-commands ({kind}): {len(commands) - failures} of {len(commands)} ok")
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
