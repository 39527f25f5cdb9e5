"""Every repository path cited in a docstring, the README or docs/*.md resolves inside the
repository, written from its root (docs/DESIGN.md, never the bare file name).  A token
counts as a citation when it contains a "/" or when a file of that name exists somewhere
in the repository; names of files a command writes (report.json) are neither."""

from __future__ import annotations

import ast
import re
import subprocess
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXTENSIONS = "md|json|py|toml|cff|tex|txt|yml|yaml|sh|cfg|ini"
#: A path-like token: segments of letters, digits, '_', '.', '-' joined by '/', ending in a
#: known extension; not part of a URL, an absolute path or an id such as ring.json#1.
PATH = re.compile(rf"(?<![\w/.:-])((?:[\w.-]+/)*[\w-][\w.-]*\.(?:{EXTENSIONS}))(?![\w/#-])")


def tracked_files() -> list[Path]:
    """The repository's files (git's list, else every file outside hidden directories)."""
    done = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode == 0 and done.stdout.strip():
        return [ROOT / line for line in done.stdout.splitlines() if (ROOT / line).exists()]
    return [
        p
        for p in ROOT.rglob("*")
        if p.is_file() and not any(part.startswith(".") for part in p.relative_to(ROOT).parts)
    ]


FILES = tracked_files()
#: Generated files (build/, gitignored) exist only after a command ran: citing one fails.
FILE_SET = set(FILES)
NAMES = {p.name for p in FILES}


def docstrings(path: Path) -> list[str]:
    """The module, class and function docstrings of a Python file."""
    tree = ast.parse(path.read_text())
    nodes = [tree, *(n for n in ast.walk(tree) if isinstance(n, (ast.ClassDef, ast.FunctionDef)))]
    return [doc for node in nodes if (doc := ast.get_docstring(node, clean=False))]


@cache
def sources() -> list[tuple[Path, str]]:
    """(file, text) of every place a citation may stand (read once per process)."""
    out = [(p, p.read_text()) for p in FILES if p.suffix == ".md" and p.parent == ROOT]
    out += [(p, p.read_text()) for p in FILES if p.suffix == ".md" and p.parent == ROOT / "docs"]
    out += [(p, p.read_text()) for p in FILES if p.name == "README.md" and p.parent != ROOT]
    for p in FILES:
        if p.suffix == ".py":
            out += [(p, doc) for doc in docstrings(p)]
    return out


def citations(text: str) -> list[str]:
    """The repository paths ``text`` cites (see the module docstring)."""
    found = []
    for token in PATH.findall(text):
        token = token.rstrip(".")
        if "/" in token or Path(token).name in NAMES:
            found.append(token)
    return found


def test_the_pattern_finds_what_it_should() -> None:
    text = "see DESIGN.md, docs/ERRATA.md and `proofs/manifest.json`; writes report.json"
    assert citations(text) == ["DESIGN.md", "docs/ERRATA.md", "proofs/manifest.json"]
    assert citations("https://example.org/x/README.md and /etc/x.json") == []


@pytest.mark.parametrize("path", sorted({p for p, _ in sources()}), ids=lambda p: str(p.name))
def test_every_cited_path_resolves(path: Path) -> None:
    bad = sorted(
        {
            cited
            for where, text in sources()
            if where == path
            for cited in citations(text)
            if ROOT / cited not in FILE_SET
        }
    )
    assert not bad, f"{path.relative_to(ROOT)} cites {bad}: write them from the repository root"
