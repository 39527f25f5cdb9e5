"""One source for every rule (issue 9, section 4): Theorem 2.1's readings as data in the
spec, one unchecked T, sigma refusing a collision, one wording of each admissibility
error, replays without z3, and docstrings and return types where they are promised."""

from __future__ import annotations

import ast
import itertools
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
from blank_traffic.spec.jams import at
from blank_traffic.spec.model import shift, step_unchecked

from blank_traffic import impl, spec

ROOT = Path(__file__).resolve().parents[2]
HALF, THIRD = Fraction(1, 2), Fraction(1, 3)


def windows(a: Fraction, size: int) -> list[tuple[Fraction, ...]]:
    """Every admissible line window of ``size`` sites with velocities 0, a, 1 - a, 1/2, 1."""
    values = sorted({Fraction(0), a, 1 - a, HALF, Fraction(1)})
    return [
        tuple(x)
        for x in itertools.product([spec.HOLE, *values], repeat=size)
        if spec.is_admissible(x, 1, "line")
    ]


def literal_basin(x: tuple[Fraction, ...], n: int, m: int, a: Fraction, c: tuple[int, int]):
    """Theorem 2.1's algorithm word for word: every k from n down to where N_h + 1 > W for
    good, each N_h(x[k, m]) and W(x[k, m]) counted afresh (quadratic, the test's oracle)."""
    tail = spec.weight(x, 0, m, a) + 1
    for k in range(n, min(n, 0) - tail - 1, -1):
        if spec.n_holes(x, k, m) + 1 != spec.weight(x, k, m, a):
            continue
        if all(at(x, k - i) < 1 - ci * a for i, ci in zip((1, 2), c, strict=True)):
            return k
    return None


def literal_corrected(x: tuple[Fraction, ...], n: int, m: int, a: Fraction) -> int:
    """The corrected theorem of docs/ERRATA.md (E7) word for word."""
    sites = [i for i in range(n + 1) if x[i] >= 0]
    for k in reversed(sites):
        left = [q for q in sites if q < k]
        if not left or spec.n_holes(x, left[-1], m) + spec.w(x[left[-1]], a) > spec.weight(
            x, k, m, a
        ):
            return k
    raise AssertionError("a jam has a particle at n")


def test_the_table_of_readings() -> None:
    assert list(spec.BASIN_CONDITIONS) == ["printed", "shifted", "corrected"]
    assert spec.BASIN_CONDITIONS["printed"].look_back == (1, 2)  # (eq:life-cond): 1 - i a
    assert spec.BASIN_CONDITIONS["shifted"].look_back == (1, 0)
    assert spec.BASIN_CONDITIONS["corrected"].look_back is None
    x = spec.parse("0.0", THIRD)
    with pytest.raises(spec.ModelError, match="cond must be one of 'printed'"):
        spec.basin_by_theorem(x, 2, 2, THIRD, cond="typo")
    with pytest.raises(spec.ModelError, match="cond must be one of"):
        spec.lifetime_by_theorem(x, 2, 2, THIRD, cond=["printed"])  # type: ignore[arg-type]
    variant = spec.BasinCondition("(eq:life-cond) with <=, not a reading of ours", (1, 2))
    assert spec.basin_by_theorem(x, 2, 2, THIRD, cond=variant) == -4


@pytest.mark.parametrize(
    ("a", "sizes"),
    [(HALF, 5), (THIRD, 4), (Fraction(1), 5), (Fraction(1, 5), 4), (Fraction(3, 2), 4)],
)
def test_basins_are_the_theorem_word_for_word(a: Fraction, sizes: int) -> None:
    """The one-pass search of spec.basin_by_theorem against the literal algorithm on every
    jam of every small window, for each reading; and lifetime_by_theorem is W of it."""
    jams_seen = 0
    for size in range(1, sizes + 1):
        for x in windows(a, size):
            for n, m in spec.jams(x):
                jams_seen += 1
                for cond in ("printed", "shifted"):
                    c = spec.BASIN_CONDITIONS[cond].look_back
                    assert c is not None
                    k = spec.basin_by_theorem(x, n, m, a, cond)
                    assert k == literal_basin(x, n, m, a, c), (spec.render(x, a, " "), cond)
                    w = spec.weight(x, 0 if k is None else k, m, a)
                    assert spec.lifetime_by_theorem(x, n, m, a, cond) == w
                k = spec.basin_by_theorem(x, n, m, a, "corrected")
                assert k == literal_corrected(x, n, m, a)
                assert spec.lifetime_by_theorem(x, n, m, a, "corrected") == spec.weight(x, k, m, a)
    assert jams_seen > 100


def test_basin_by_theorem_is_linear_in_one_over_a() -> None:
    """a = 10^-9: the literal walk would take 10^9 steps of 10^9 counts; the one-pass
    search is exact (k = 1 - w, W = w = the life-time, the leader needs w steps)."""
    a = Fraction(1, 10**9)
    x = spec.parse("0", a)
    assert spec.basin_by_theorem(x, 0, 0, a) == 1 - 10**9
    assert spec.lifetime_by_theorem(x, 0, 0, a) == 10**9
    assert spec.basin_by_theorem(x, 0, 0, a, "corrected") == 0


def test_lifetime_by_theorem_defaults_to_the_printed_reading() -> None:
    x = spec.parse("0.0", THIRD)  # E7.2
    assert spec.lifetime_by_theorem(x, 2, 2, THIRD) == 6
    assert (
        spec.lifetime_by_theorem(x, 2, 2, THIRD, "corrected") == 3 == spec.lifetime(x, 2, 2, THIRD)
    )


def test_sigma_refuses_two_particles_meeting() -> None:
    """(e:maps) sigma is defined where no two particles meet; shift raises there."""
    with pytest.raises(spec.NotAdmissible, match="site 0: velocity 1 carries the particle"):
        shift((Fraction(1), Fraction(0)), "line")
    with pytest.raises(spec.NotAdmissible) as err:  # passing the next one
        shift((Fraction(2), Fraction(0), spec.HOLE), "line")
    assert err.value.site == 0
    with pytest.raises(spec.NotAdmissible) as err:  # across the ring's seam
        shift((Fraction(0), spec.HOLE, Fraction(2)), "ring")
    assert err.value.site == 2
    with pytest.raises(spec.NotAdmissible):
        spec.sigma((Fraction(1), Fraction(0)), "line")
    lone = (Fraction(3), spec.HOLE)  # a lone particle laps the ring: nobody to meet
    assert shift(lone, "ring") == (spec.HOLE, Fraction(3))


def test_one_unchecked_step() -> None:
    x = spec.parse("01..1.", HALF)
    assert step_unchecked(x, HALF, Fraction(1), "ring") == spec.step(x, HALF)
    source = (ROOT / "spec").glob("*.py")
    written = [p.name for p in source if "accelerate_unchecked(shift(" in p.read_text()]
    assert written == ["model.py"]  # only inside step_unchecked itself
    assert (ROOT / "spec" / "model.py").read_text().count("accelerate_unchecked(shift(") == 1


def test_from_arrays_says_what_the_spec_says() -> None:
    """Issue 9: a 3-site ring, the next particle of site 2 is site 0 (not 3)."""
    with pytest.raises(spec.NotAdmissible) as got:
        impl.Ring.from_arrays([0, 2], [1, 1], 3, 1, 1)
    x = (Fraction(1), spec.HOLE, Fraction(1))
    with pytest.raises(spec.NotAdmissible) as expected:
        spec.check_admissible(x, 1, "ring")
    assert str(got.value) == str(expected.value)
    assert str(got.value).startswith("site 2: velocity 1 but the next particle is at site 0")


def test_replay_needs_no_z3() -> None:
    """proofs/replay.py replays a counterexample with z3 made unimportable."""
    code = (
        "import sys\n"
        "sys.modules['z3'] = None\n"
        "from blank_traffic.proofs.replay import REPLAYS, replay\n"
        "cx = {'config': '0 . 0', 'a': '1/3', 'v': '1', 'boundary': 'line', 'jam': [2, 2]}\n"
        "assert replay('thm-2.1', cx) and replay('thm-2.1-shifted-cond:a<1/2', cx)\n"
        "assert not replay('thm-2.1-corrected', cx)\n"
        "print(len(REPLAYS), 'z3' in sys.modules and sys.modules['z3'] is not None)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, cwd=ROOT
    )
    assert done.returncode == 0, done.stderr
    count, imported = done.stdout.split()
    assert int(count) >= 10 and imported == "False"


MY_MODULES = [
    *sorted((ROOT / "spec").glob("*.py")),
    *sorted((ROOT / "impl").glob("*.py")),
    *(ROOT / "proofs" / name for name in ("lifetimes.py", "replay.py", "encode.py", "witness.py")),
]


def public_functions(tree: ast.Module) -> list[ast.FunctionDef]:
    """Top-level functions and methods of top-level classes, not starting with '_'."""
    found = []
    for node in tree.body:
        members = node.body if isinstance(node, ast.ClassDef) else [node]
        for item in members:
            if isinstance(item, ast.FunctionDef) and not item.name.startswith("_"):
                found.append(item)
    return found


@pytest.mark.parametrize("path", MY_MODULES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_every_public_function_has_a_docstring(path: Path) -> None:
    tree = ast.parse(path.read_text())
    missing = [f.name for f in public_functions(tree) if not ast.get_docstring(f)]
    assert not missing, f"{path.name}: no docstring on {missing}"


@pytest.mark.parametrize("path", MY_MODULES[-4:], ids=lambda p: p.name)
def test_every_proofs_function_has_a_return_type(path: Path) -> None:
    tree = ast.parse(path.read_text())
    untyped = [
        node.name
        for node in ast.walk(tree)
        if isinstance(node, (ast.FunctionDef, ast.Lambda)) is True
        and isinstance(node, ast.FunctionDef)
        and node.returns is None
    ]
    assert not untyped, f"{path.name}: no return type on {untyped}"
