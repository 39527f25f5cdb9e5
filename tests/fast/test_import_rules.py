"""Import rules over every source file (imports inside functions counted, issue 16): every
import points down the layers (``LAYERS``), so no folder imports another that imports it back;
library code never imports a command-line module; no module reaches into another package's
private names; the floors import only what lies below them; the spec imports only the
standard library and itself."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Source directory -> the package it installs as (pyproject.toml package-dir).
PACKAGES = {
    "blank_traffic": "blank_traffic",
    "spec": "blank_traffic.spec",
    "support": "blank_traffic.support",
    "paper": "blank_traffic.paper",
    "impl": "blank_traffic.impl",
    "proofs": "blank_traffic.proofs",
    "search": "blank_traffic.search",
    "reference": "blank_traffic.reference",
    "experiments": "blank_traffic.experiments",
}
#: The layers from the ground up: a module may import its own layer and those before it,
#: never one after it (``paper`` is the paper as data, above spec and support and below every
#: engine; ``blank_traffic`` is the face: the command line, examples, diagram and
#: the public re-export of the strategies; its root ``__init__`` holds only ``__version__``,
#: and every package's parent, so importing it is no edge).
LAYERS = (
    "spec",
    "support",
    "paper",
    "impl",
    "proofs",
    "experiments",
    "search",
    "reference",
    "blank_traffic",
)


def sources() -> list[tuple[str, Path]]:
    out = []
    for folder, package in PACKAGES.items():
        paths = sorted((ROOT / folder).glob("*.py")) + sorted((ROOT / folder).glob("*/*.py"))
        for path in paths:
            inner = package if path.parent == ROOT / folder else f"{package}.{path.parent.name}"
            name = inner if path.stem == "__init__" else f"{inner}.{path.stem}"
            out.append((name, path))
    return out


def imports(module: str, path: Path) -> list[tuple[str, list[str], int]]:
    """(imported module, names taken from it, line) for every import in the file."""
    package = module if path.stem == "__init__" else module.rsplit(".", 1)[0]  # of ``from .``
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(alias.name, [], node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                anchor = ".".join(parts[: len(parts) - node.level + 1])
                base = f"{anchor}.{base}" if base else anchor
            names = [alias.name for alias in node.names]
            found.append((base, names, node.lineno))
            # ``from . import cli`` names a module, not a value
            found += [(f"{base}.{n}", [], node.lineno) for n in names if n == "cli"]
    return found


def is_cli(module: str) -> bool:
    """The command line: the package blank_traffic.cli and ``python -m blank_traffic``."""
    return module in ("blank_traffic.cli", "blank_traffic.__main__") or module.startswith(
        "blank_traffic.cli."
    )


def layer_of(module: str) -> str | None:
    """The source folder of a blank_traffic module (None: the root package, or not ours)."""
    if module == "blank_traffic" or not module.startswith("blank_traffic."):
        return None
    second = module.split(".")[1]
    return next((f for f, p in PACKAGES.items() if p == f"blank_traffic.{second}"), "blank_traffic")


def top(module: str) -> str:
    """The package a blank_traffic module belongs to (blank_traffic.search, ...)."""
    parts = module.split(".")
    return ".".join(parts[:2]) if len(parts) > 1 and module != "blank_traffic" else module


SOURCES = sources()


def shown(path: Path) -> Path:
    return path.relative_to(ROOT) if path.is_relative_to(ROOT) else path


def test_the_rules_see_every_layer() -> None:
    names = {name for name, _ in SOURCES}
    assert {"blank_traffic.spec", "blank_traffic.cli.search", "blank_traffic.proofs.run"} <= names
    assert set(LAYERS) == set(PACKAGES)
    assert len(SOURCES) > 60


@pytest.mark.parametrize(("module", "path"), SOURCES, ids=[n for n, _ in SOURCES])
def test_every_import_points_down(module: str, path: Path) -> None:
    here = layer_of(module) or "blank_traffic"  # the root package counts as the face
    bad = []
    for target, _, line in imports(module, path):
        there = layer_of(target)
        if there is not None and LAYERS.index(there) > LAYERS.index(here):
            bad.append((target, line))
    assert not bad, f"{shown(path)} ({here}) imports a layer above it: {bad}"


@pytest.mark.parametrize(("module", "path"), SOURCES, ids=[n for n, _ in SOURCES])
def test_library_code_never_imports_the_command_line(module: str, path: Path) -> None:
    if is_cli(module):
        return
    bad = [(m, line) for m, _, line in imports(module, path) if is_cli(m)]
    assert not bad, f"{shown(path)} imports a command-line module: {bad}"


@pytest.mark.parametrize(("module", "path"), SOURCES, ids=[n for n, _ in SOURCES])
def test_no_private_names_across_packages(module: str, path: Path) -> None:
    bad = []
    for target, names, line in imports(module, path):
        if not target.startswith("blank_traffic") or top(target) == top(module):
            continue
        private = [p for p in target.split(".") if p.startswith("_") and not p.startswith("__")]
        private += [n for n in names if n.startswith("_") and not n.startswith("__")]
        if private:
            bad.append((target, private, line))
    assert not bad, f"{shown(path)} reaches into private names: {bad}"


#: What each floor may import besides the standard library and itself (its optional
#: extras are imported inside functions, after extras.require names the missing one).
FLOORS = {
    "blank_traffic.spec": set(),
    "blank_traffic.support": {
        "blank_traffic",  # its __init__: __version__ only
        "blank_traffic.spec",
        "hypothesis",  # strategies (the test extra), public as blank_traffic.strategies
        "numpy",
        "matplotlib",
        "dask",
        "distributed",
    },
    #: The paper as data: the spec and support, never an engine (paper/__init__.py).
    "blank_traffic.paper": {"blank_traffic", "blank_traffic.spec", "blank_traffic.support"},
}


def floor_violations(floor: str, sources: list[tuple[str, Path]]) -> list[str]:
    """The imports of ``floor``'s modules in ``sources`` that reach above it: a root name
    counts only for third-party roots (``blank_traffic`` itself is judged by its package)."""
    stdlib = sys.stdlib_module_names
    out = []
    for module, path in sources:
        if top(module) != floor:
            continue
        for target, _, line in imports(module, path):
            root = target.split(".")[0]
            ok = root in stdlib or top(target) == floor or top(target) in FLOORS[floor]
            ok = ok or (root != "blank_traffic" and root in FLOORS[floor])
            if not ok:
                out.append(f"{shown(path)}:{line} imports {target}")
    return out


@pytest.mark.parametrize("floor", sorted(FLOORS))
def test_the_floors_import_only_what_is_below_them(floor: str) -> None:
    assert floor_violations(floor, SOURCES) == []


def test_the_floor_rule_can_fail(tmp_path: Path) -> None:
    """The paper importing an engine or the search, even inside a function, is caught."""
    bad = tmp_path / "registry.py"
    bad.write_text(
        "from blank_traffic.spec import HOLE\n"
        "def f():\n    from blank_traffic.search import exhaustive\n"
        "    import blank_traffic.impl.units\n"
    )
    found = floor_violations("blank_traffic.paper", [("blank_traffic.paper.registry", bad)])
    assert [v.split(" imports ")[1] for v in found] == [
        "blank_traffic.search",
        "blank_traffic.impl.units",
    ]


def test_the_spec_imports_only_the_standard_library_and_itself() -> None:
    stdlib = sys.stdlib_module_names
    for module, path in SOURCES:
        if top(module) != "blank_traffic.spec":
            continue
        for target, _, line in imports(module, path):
            root = target.split(".")[0]
            assert root in stdlib or top(target) == "blank_traffic.spec", (path.name, target, line)


def test_the_rules_can_fail(tmp_path: Path) -> None:
    """A library file that imports a command line, a private engine module and a layer above
    its own (inside a function) is caught; so is the edge that closed the cycle before."""
    bad = tmp_path / "engines.py"
    bad.write_text(
        "def f():\n    from blank_traffic.cli.search import describe\n"
        "    from blank_traffic.impl import _numpy\n"
        "    from blank_traffic.reference import trace\n"
    )
    found = imports("blank_traffic.search.engines", bad)
    assert ("blank_traffic.cli.search", ["describe"], 2) in found
    assert ("blank_traffic.impl", ["_numpy"], 3) in found
    with pytest.raises(AssertionError, match="command-line module"):
        test_library_code_never_imports_the_command_line("blank_traffic.search.engines", bad)
    with pytest.raises(AssertionError, match="private names"):
        test_no_private_names_across_packages("blank_traffic.search.engines", bad)
    with pytest.raises(AssertionError, match="a layer above it"):
        test_every_import_points_down("blank_traffic.search.engines", bad)
    old = tmp_path / "figures.py"
    old.write_text("def f():\n    from blank_traffic.search.ring_laws import fd_ring\n")
    with pytest.raises(AssertionError, match="a layer above it"):
        test_every_import_points_down("blank_traffic.experiments.figures", old)
