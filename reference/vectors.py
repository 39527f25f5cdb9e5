"""Conformance vectors generated from the spec alone (``python tools/vectors.py``).

Three files, each a header and tests grouped by (boundary, a, v) in the manner of
C2SP/wycheproof: vectors/ring.json and vectors/line.json (the dynamics T of (e:maps), jams
(e:jam-def1)-(e:jam-def2), life-times (e:life-def) and basins (Theorem 2.1) on the line,
the exact time-average velocity on rings) and vectors/signed.json (the signed rules
(e:dyn-adm1)-(e:adm-cor2) under both readings of docs/ERRATA.md).  vectors/schema.json is
their JSON Schema.  Inputs come from ``random.Random(1234)`` and the edge sizes 0, 1, 2,
3, 5, 10, 33 (as ethereum/consensus-specs does), plus every example of the paper and
every witness of docs/ERRATA.md.  Flags are computed from each test by the predicates of
``reference.flags``, except the provenance flags (Fig2, Fig4, PaperExample).
"""

from __future__ import annotations

import json
import random
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any

from blank_traffic.paper import errata, figures
from blank_traffic.spec import HOLE, Config, ModelError, NotAdmissible, Particles

from blank_traffic import spec

from . import flags as F
from .codec import encode_config, encode_particles, rational

SEED = 1234
EDGE_SIZES = (0, 1, 2, 3, 5, 10, 33)
#: T^k x is recorded for these k (and T x itself); k = 0 is x itself.
STEPS = (0, 2, 3, 10)
#: L(x, i, k), the distance each particle covers, is recorded for these k.
TRAVEL_STEPS = (0, 1, 3, 10)
FILES = ("ring.json", "line.json", "signed.json")
SCHEMA = "schema.json"
#: The version of the hand-kept vectors/schema.json the files follow (its "version").
SCHEMA_VERSION = "2"
COMMAND = "python tools/vectors.py"
MODEL = "blank-traffic: M. Blank, J. Stat. Phys. 120 (2005) 627, arXiv:math/0408240"

A_VALUES = ("1/4", "1/3", "1/2", "3/5", "1", "3/2", "2", "3")
V_VALUES = ("1", "3/2", "2", "3")
#: v < 1: no particle ever moves; a few groups for the edge.
SLOW = (("1/4", "1/2"), ("1/2", "1/2"), ("1", "1/2"))
SIGNED_PARAMS = (("1/2", "1"), ("1/3", "1"), ("1", "1"), ("2", "1"), ("1/2", "2"), ("1", "3/2"))
RANDOM_PER_GROUP = 9
SIGNED_PER_GROUP = 40
#: Groups added with schema 2, drawn from a second stream (``SEED + 1``) so that the first
#: stream, and so every input drawn from it, stays as it was: rational a whose w =
#: ceil(1/a) is not 1/a (w = 2, 3, 2, 3), so that w = floor(1/a) fails many tests.
W_A_VALUES = ("2/3", "2/5", "3/4", "3/7")
W_V_VALUES = ("1", "2")
#: Groups whose inputs are spelled as docs/CONFORMANCE.md allows but the generator never
#: writes: ``-1`` for a hole, ``0/1``, fractions not in lowest terms (``2/4``, ``4/2``).
SPELLING_PARAMS = (("1/2", "1"), ("1/3", "1"), ("2/3", "1"), ("1", "1"), ("3/2", "2"), ("2/5", "2"))
SPELLING_PER_GROUP = 6


# --- Theorem 2.1's basins: the one place the vectors name a variant ----------------------


def basin(x: Config, n: int, m: int, a: Fraction, cond: str) -> int | None:
    """BA(x[n, m])'s first site k by Theorem 2.1 under ``cond`` (spec.BASIN_CONDITIONS:
    "printed", None for k = -infinity; "shifted"; "corrected", docs/ERRATA.md, E7)."""
    return spec.basin_by_theorem(x, n, m, a, cond)


# --- inputs -------------------------------------------------------------------------------


def velocity_values(a: Fraction, v: Fraction, rng: random.Random) -> list[Fraction]:
    """Velocities a configuration may hold: 0, multiples of a, 1 - a, 1/2, v, one random."""
    values = {Fraction(0), v, Fraction(1, 2), 1 - a}
    values.update(j * a for j in range(1, 8))
    q = rng.randint(2, 7)
    values.add(Fraction(rng.randint(0, int(v * q)), q))
    return sorted(z for z in values if 0 <= z <= v)


def make_admissible(x: list[Fraction], v: Fraction, boundary: str) -> Config:
    """Lower the velocity the spec names as offending to 0 until (e:adm-pos) holds."""
    while True:
        try:
            return spec.check_admissible(x, v, boundary)
        except NotAdmissible as err:
            x[err.site] = Fraction(0)


def random_config(
    rng: random.Random, size: int, count: int, a: Fraction, v: Fraction, boundary: str
) -> Config:
    """``count`` particles on ``size`` sites with random velocities, made admissible."""
    sites = set(rng.sample(range(size), min(count, size)))
    values = velocity_values(a, v, rng)
    slow = rng.random() < 0.3  # integer velocities only (NaSch, slow-to-start, Rule 184)
    pool = [z for z in values if z.denominator == 1] if slow else values
    x = [rng.choice(pool) if i in sites else HOLE for i in range(size)]
    return make_admissible(x, v, boundary)


def counts_for(rng: random.Random, size: int) -> list[int]:
    """Particle counts for one size: none or one (lone particle), dense, and random."""
    if size == 0:
        return [0]
    if size == max(EDGE_SIZES):  # long rings are slow to reach their cycle in the spec
        return sorted({1, size, rng.randint(1, size)})
    return sorted({1, size, rng.randint(0, size), rng.randint(1, max(1, size // 2))})


def random_inputs(
    rng: random.Random, a: Fraction, v: Fraction, boundary: str
) -> Iterator[tuple[Config, str]]:
    """(x, comment) for one group: every edge size, then random sizes 4..16."""
    for size in EDGE_SIZES:
        for count in counts_for(rng, size):
            yield random_config(rng, size, count, a, v, boundary), f"edge size {size}"
    for _ in range(RANDOM_PER_GROUP):
        size = rng.randint(4, 16)
        count = rng.randint(1, size)
        yield random_config(rng, size, count, a, v, boundary), "random"


# --- expected results ---------------------------------------------------------------------


def orbit_entries(x: Config, a: Fraction, v: Fraction, boundary: str) -> dict[str, Any]:
    states = spec.orbit(x, a, v, max(STEPS), boundary)
    return {
        "T": encode_config(states[1]),
        "Tk": [{"k": k, "x": encode_config(states[k])} for k in STEPS],
    }


def travel_entries(x: Config, a: Fraction, v: Fraction, boundary: str) -> list[dict[str, Any]]:
    return [{"k": k, "L": list(spec.travel(x, a, v, k, boundary))} for k in TRAVEL_STEPS]


def jam_details(x: Config, a: Fraction, v: Fraction) -> list[dict[str, Any]]:
    """Each jam's life-time and basins (line); basins only where Theorem 2.1 is stated,
    v = 1 and a <= 1."""
    out = []
    theorem = v == 1 and a <= 1
    for n, m in spec.jams(x, "line"):
        life = spec.lifetime(x, n, m, a, v)
        entry: dict[str, Any] = {"jam": [n, m], "lifetime": life}
        if v >= 1:
            entry["basinByDynamics"] = list(spec.basin_by_dynamics(x, n, m, a, v))
        if theorem:
            corrected = basin(x, n, m, a, "corrected")
            assert corrected is not None
            entry["basinCorrected"] = corrected
            entry["weightCorrected"] = spec.weight(x, corrected, m, a)
            entry["basinPrinted"] = basin(x, n, m, a, "printed")
            entry["weightPrinted"] = spec.lifetime_by_theorem(x, n, m, a, "printed")
            entry["basinShifted"] = basin(x, n, m, a, "shifted")
            entry["weightShifted"] = spec.lifetime_by_theorem(x, n, m, a, "shifted")
        out.append(entry)
    return out


def weight_rows(x: Config, a: Fraction) -> list[list[int]]:
    """[0, m, W(x[0, m])] (eq:weight-seg) for every site m of the window (at a hole m,
    w(x_m) = w(-1) = 0 by (e:weight))."""
    return [[0, m, spec.weight(x, 0, m, a)] for m in range(len(x))]


def dynamics_test(x: Config, a: Fraction, v: Fraction, boundary: str) -> dict[str, Any]:
    """The input and every expected result of one ring or line test."""
    expected: dict[str, Any] = orbit_entries(x, a, v, boundary)
    expected["jams"] = [list(j) for j in spec.jams(x, boundary)]
    expected["travel"] = travel_entries(x, a, v, boundary)
    particles = any(xi >= 0 for xi in x)
    if boundary == "ring":
        tav = spec.time_average_velocity(x, a, v) if particles else None
        expected["timeAverageVelocity"] = None if tav is None else rational(tav)
        if particles and v == 1:
            rho = spec.density(x)
            expected["density"] = rational(rho)
            expected["fundamentalDiagram"] = sorted(
                rational(z) for z in spec.fundamental_diagram(rho, a, v)
            )
    else:
        expected["jamDetails"] = jam_details(x, a, v)
        expected["weights"] = weight_rows(x, a)
    return {"input": {"x": encode_config(x)}, "expected": expected}


def signed_test(particles: Particles, a: Fraction, v: Fraction) -> dict[str, Any]:
    """One step under each reading; the figure reading also T^k (it keeps (e:adm))."""
    expected: dict[str, Any] = {}
    for reading in spec.READINGS:
        after = spec.signed_step(particles, a, v, reading)
        expected[reading] = {
            "T": encode_particles(after),
            "admissible": spec.signed_admissible(after, v),
        }
    state, orbit = particles, []
    for k in range(max(STEPS) + 1):
        if k:
            state = spec.signed_step(state, a, v, "figure")
        if k in STEPS:
            orbit.append({"k": k, "x": encode_particles(state)})
    expected["figure"]["Tk"] = orbit
    return {"input": {"x": encode_particles(particles)}, "expected": expected}


# --- the paper's examples and the errata's witnesses --------------------------------------


@dataclass(frozen=True)
class Example:
    """A configuration from the paper or docs/ERRATA.md, with where it is from."""

    text: str  # the paper's notation (spec.parse), or site:velocity for signed
    a: str
    v: str
    boundary: str  # "ring", "line" or "signed"
    comment: str
    flags: tuple[str, ...] = field(default=())  # provenance flags (not computable)


#: Fig. 2's rows t = 0..5 as inputs (paper.figures.FIG2): row 6 is the expected T of row 5
#: in both files, and an input of its own would add tests to the published vectors.
FIG2 = figures.FIG2[:6]
#: Fig. 4's rows while the jam lives (those with a bracket), the first cell at site 0.
FIG4 = {
    panel: ["." * first + row for first, row in rows if "[" in row]
    for panel, rows in (("left", figures.FIG4_LEFT), ("right", figures.FIG4_RIGHT))
}


def paper_examples() -> list[Example]:
    """Every example of the paper that is a configuration (the Fig. 4 rows without their
    brackets, the first cells at site 0)."""
    half = "1/2"
    out = [
        Example(
            row, half, "1", "ring", f"Section 1, the period-6 example, t = {t}", ("PaperExample",)
        )
        for t, row in enumerate(figures.PERIOD6)
    ]
    out.append(
        Example(
            figures.JAM_EXAMPLE,
            half,
            "1",
            "line",
            "Section 2, the example of jams after (e:jam-def2)",
            ("PaperExample",),
        )
    )
    for t, row in enumerate(FIG2):
        out.append(
            Example(
                row,
                half,
                "1",
                "signed",
                f"Fig. 2 (ex:model-dyn), row t = {t}",
                ("Fig2", "PaperExample"),
            )
        )
    for t, row in enumerate(FIG2[2:], start=2):
        out.append(
            Example(
                row,
                half,
                "1",
                "line",
                f"Fig. 2 (ex:model-dyn), row t = {t}, no negative velocity left",
                ("Fig2", "PaperExample"),
            )
        )
    for panel, rows in FIG4.items():
        for t, row in enumerate(rows):
            cells = figures.cells(row)
            out.append(
                Example(
                    cells,
                    half,
                    "1",
                    "line",
                    f"Fig. 4 (ex:BA-dyn), {panel} panel, t = {t}",
                    ("Fig4", "PaperExample"),
                )
            )
    out.append(
        Example(
            figures.FIG4_RIGHT_FASTER,
            half,
            "1",
            "line",
            "after Fig. 4: the right panel with velocity a at the first particle",
            ("Fig4", "PaperExample"),
        )
    )
    out.append(
        Example(
            figures.LINEAR_GROWTH,
            half,
            "1",
            "line",
            "end of Section 4 (Theorem 4.2's proof): free particles at even sites, one stopped",
            ("PaperExample",),
        )
    )
    return out


def errata_witnesses() -> list[Example]:
    """Every witness of docs/ERRATA.md and every counterexample of proofs/manifest.json
    (``paper.errata.WITNESSES``); those from Fig. 2 carry its provenance flag."""
    return [
        Example(
            w.text, w.a, w.v, w.boundary, w.comment, ("Fig2",) if w.text in figures.FIG2 else ()
        )
        for w in errata.WITNESSES
    ]


def example_config(ex: Example) -> Config | Particles:
    if ex.boundary == "signed":
        if ":" in ex.text:
            from .codec import decode_particles

            return decode_particles(ex.text)
        return spec.parse_signed(ex.text, ex.a)
    return spec.parse(ex.text, ex.a)


# --- assembling the files -----------------------------------------------------------------


Key = tuple[str, str, str]  # (boundary, a, v) as strings


def build_tests() -> dict[str, dict[Key, list[dict[str, Any]]]]:
    """Every test of every file, grouped; flags assigned, tcIds not yet."""
    rng = random.Random(SEED)
    files: dict[str, dict[Key, list[dict[str, Any]]]] = {name: {} for name in FILES}

    def add(boundary: str, a: str, v: str, test: dict[str, Any], comment: str, given=()) -> None:
        name = f"{boundary}.json"
        group = files[name].setdefault((boundary, a, v), [])
        for old in group:
            if old["input"] == test["input"]:
                old["comment"] = (
                    f"{old['comment']}; {comment}"
                    if comment not in old["comment"]
                    else old["comment"]
                )
                old["flags"] = sorted({*old["flags"], *given})
                return
        acc, vmax = Fraction(a), Fraction(v)
        computed = F.flags_of(boundary, acc, vmax, test)
        group.append({"comment": comment, "flags": sorted({*computed, *given}), **test})

    for ex in paper_examples() + errata_witnesses():
        acc, vmax = Fraction(ex.a), Fraction(ex.v)
        x = example_config(ex)
        if ex.boundary == "signed":
            test = signed_test(x, acc, vmax)
        else:
            test = dynamics_test(x, acc, vmax, ex.boundary)
        add(ex.boundary, rational(acc), rational(vmax), test, ex.comment, ex.flags)

    params = [(a, v) for a in A_VALUES for v in V_VALUES] + list(SLOW)
    for boundary in ("ring", "line"):
        for a, v in params:
            acc, vmax = Fraction(a), Fraction(v)
            for x, comment in random_inputs(rng, acc, vmax, boundary):
                add(boundary, a, v, dynamics_test(x, acc, vmax, boundary), comment)
    for a, v in SIGNED_PARAMS:
        acc, vmax = Fraction(a), Fraction(v)
        for particles, comment in random_signed(rng, acc, vmax):
            add("signed", a, v, signed_test(particles, acc, vmax), comment)
    more = random.Random(SEED + 1)  # schema 2's groups: the first stream is left as it was
    for boundary in ("ring", "line"):
        for a in W_A_VALUES:
            for v in W_V_VALUES:
                acc, vmax = Fraction(a), Fraction(v)
                for x, comment in random_inputs(more, acc, vmax, boundary):
                    add(boundary, a, v, dynamics_test(x, acc, vmax, boundary), comment)
    for boundary in ("ring", "line"):
        for a, v in SPELLING_PARAMS:
            acc, vmax = Fraction(a), Fraction(v)
            for j in range(SPELLING_PER_GROUP):
                size = more.randint(3, 12)
                x = random_config(more, size, more.randint(1, size), acc, vmax, boundary)
                test = dynamics_test(x, acc, vmax, boundary)
                test["input"]["x"] = respell(x, j)
                add(boundary, a, v, test, "input spelled with -1 holes, 0/1, unreduced fractions")
    for a, v in SIGNED_PARAMS[:2]:
        acc, vmax = Fraction(a), Fraction(v)
        for particles, _ in list(random_signed(more, acc, vmax))[8:12]:
            test = signed_test(particles, acc, vmax)
            test["input"]["x"] = " ".join(
                f"{i}:{2 * z.numerator}/{2 * z.denominator}" for i, z in particles
            )
            add("signed", a, v, test, "velocities spelled as unreduced fractions")
    return files


def respell(x: Config, salt: int) -> str:
    """``x`` in tokens the generator never writes but docs/CONFORMANCE.md allows: holes as
    ``-1`` (every other one, all of them when ``salt`` is 0), 0 as ``0/1``, p/q as
    (c p)/(c q) with c = 2 or 3 (so 1 may be ``2/2``, 1/2 ``2/4``)."""
    out = []
    for i, xi in enumerate(x):
        if xi == HOLE:
            out.append("-1" if salt == 0 or (i + salt) % 2 == 0 else ".")
        elif xi == 0:
            out.append("0/1" if (i + salt) % 3 else "0")
        else:
            c = 2 + (i + salt) % 2
            out.append(f"{c * xi.numerator}/{c * xi.denominator}")
    return " ".join(out)


def random_signed(rng: random.Random, a: Fraction, v: Fraction) -> Iterator[tuple[Particles, str]]:
    """Signed particles on windows of the edge sizes and random ones, made admissible."""
    sizes = [*EDGE_SIZES, *(rng.randint(2, 12) for _ in range(SIGNED_PER_GROUP - len(EDGE_SIZES)))]
    q = max(a.denominator, 2)
    grid = [Fraction(j, q) for j in range(-int(v * q), int(v * q) + 1)]
    for count in sizes:
        sites = sorted(rng.sample(range(-2 * count, 3 * count + 1), count))
        velocities = [rng.choice(grid) for _ in sites]
        yield make_signed_admissible(sites, velocities, v), f"{count} particles"


def make_signed_admissible(sites: list[int], vel: list[Fraction], v: Fraction) -> Particles:
    """Set the velocity of the particle the spec names as offending, and of its right
    neighbour, to 0 until (e:adm) holds."""
    while True:
        particles = tuple(zip(sites, vel, strict=True))
        try:
            spec.signed_step(particles, 1, v, "figure")
            return particles
        except NotAdmissible as err:
            k = sites.index(err.site)
            vel[k] = Fraction(0)
            if k + 1 < len(vel):
                vel[k + 1] = Fraction(0)


def flag_descriptions(used: set[str]) -> dict[str, dict[str, str]]:
    """Each flag used: its kind (erratum, edgeCase, knownAnswer) and description."""
    return {
        name: {"kind": F.KINDS[name], "description": F.DESCRIPTIONS[name]} for name in sorted(used)
    }


# --- stable tcIds ---------------------------------------------------------------------------

#: What names a test for its tcId: (boundary, a, v, input x as written).  Within a file a
#: test is its group and its input (``build_tests`` merges tests of equal input).
TestKey = tuple[str, str, str, str]


@dataclass
class Registry:
    """The tcIds already published in one file: by test key, and the largest ever given
    (``lastTcId``), so that an id is never reused after its test is removed."""

    ids: dict[TestKey, int] = field(default_factory=dict)
    last: int = 0


def registry_of(doc: dict[str, Any] | None) -> Registry:
    """The ids of a published file (an empty registry for None)."""
    if doc is None:
        return Registry()
    ids = {
        (g["boundary"], g["a"], g["v"], t["input"]["x"]): t["tcId"]
        for g in doc["testGroups"]
        for t in g["tests"]
    }
    return Registry(ids, max([doc.get("lastTcId", 0), *ids.values()]))


def document(
    name: str, groups: dict[Key, list[dict[str, Any]]], registry: Registry | None = None
) -> dict[str, Any]:
    """One file: the header and its groups.  A test keeps the tcId ``registry`` gives its
    key; a new test gets the next id after the largest ever given, in file order; tests are
    listed by tcId within their group, so a new one is appended to it."""
    from blank_traffic import __version__

    known = registry or Registry()
    last = known.last
    out_groups = []
    used: set[str] = set()
    count = 0
    for (boundary, a, v), tests in sorted(groups.items(), key=lambda kv: group_order(kv[0])):
        numbered = []
        for test in tests:
            key = (boundary, a, v, test["input"]["x"])
            tc = known.ids.get(key)
            if tc is None:
                last += 1
                tc = last
            used.update(test["flags"])
            numbered.append({"tcId": tc, **test})
        numbered.sort(key=lambda t: t["tcId"])
        count += len(numbered)
        out_groups.append({"boundary": boundary, "a": a, "v": v, "tests": numbered})
    return {
        "model": MODEL,
        "version": __version__,
        "generator": f"{COMMAND}   (blank_traffic.reference.vectors, seed {SEED})",
        "schema": SCHEMA,
        "schemaVersion": SCHEMA_VERSION,
        "numberOfTests": count,
        "lastTcId": last,
        "notes": NOTES[name],
        "flags": flag_descriptions(used),
        "testGroups": out_groups,
    }


def group_order(key: Key) -> tuple[str, Fraction, Fraction]:
    return key[0], Fraction(key[1]), Fraction(key[2])


NOTES = {
    "ring.json": (
        "boundary ring: x is one spatial period, sites 0..L-1. T is (e:maps), T^k its k-th "
        "iterate; jams (e:jam-def1)-(e:jam-def2) as [n, m] with 0 <= n < L and m possibly "
        "past L - 1; travel L(x, i, k) per particle in initial site order; "
        "timeAverageVelocity lim L(x, i, t)/t exactly (null without particles); for v = 1 "
        "density and fundamentalDiagram (e:00) at that density (docs/ERRATA.md, E9)."
    ),
    "line.json": (
        "boundary line: x is the window of Z from site 0, every other site a hole; T x is "
        "extended on the right just enough to hold every particle (trailing holes carry no "
        "information). jamDetails: lifetime = min{t : |J(t)| = 0} (docs/ERRATA.md, E5), "
        "null when J outlives w (m + 1) steps (always for v < 1); basinByDynamics the "
        "initial sites of every particle that ever belongs to J(t) (v >= 1); for v = 1, "
        "a <= 1 (Theorem 2.1) basinCorrected k with tau = weightCorrected = W(x[k, m]) "
        "(E7) and basinPrinted k by (eq:life-time-h), (eq:life-cond) as printed, null for "
        "k = -infinity, weightPrinted its weight (the left tail x[min(n, 0), m] for null); "
        "basinShifted, weightShifted the same with (eq:life-cond) shifted (E7, right for "
        "1/2 <= a <= 1 only); "
        "weights [0, m, W(x[0, m])] (eq:weight-seg) at every site m of the window (w(-1) = 0 "
        "at a hole)."
    ),
    "signed.json": (
        "signed velocities on Z: x is a list of site:velocity tokens. literal and figure "
        "are the two readings of (e:dyn-adm1)-(e:adm-cor2) (docs/ERRATA.md, E1-E4): T is "
        "one step, admissible whether (e:adm) holds after it; figure.Tk the figure "
        "reading's k-th iterate (it preserves (e:adm), so every iterate is defined)."
    ),
}


def dumps(doc: dict[str, Any]) -> str:
    """Indented header and groups, one line per test (small files, readable diffs)."""
    groups = doc["testGroups"]
    head = {k: val for k, val in doc.items() if k != "testGroups"}
    lines = [json.dumps(head, indent=1)[:-2] + ","]
    lines.append(' "testGroups": [')
    for g, group in enumerate(groups):
        meta = {k: val for k, val in group.items() if k != "tests"}
        lines.append("  " + json.dumps(meta)[:-1] + ', "tests": [')
        tests = group["tests"]
        for t, test in enumerate(tests):
            lines.append("   " + json.dumps(test) + ("," if t + 1 < len(tests) else ""))
        lines.append("  ]}" + ("," if g + 1 < len(groups) else ""))
    lines.append(" ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def render(
    files: dict[str, dict[Key, list[dict[str, Any]]]], previous: dict[str, dict[str, Any]] | None
) -> dict[str, str]:
    """The text of every vector file, the tcIds taken from ``previous`` (the published
    files, by name; None: ids from 1)."""
    docs = previous or {}
    return {name: dumps(document(name, files[name], registry_of(docs.get(name)))) for name in FILES}


def generate(previous: dict[str, dict[str, Any]] | None = None) -> dict[str, str]:
    """Every vector file's text (vectors/schema.json is kept by hand); tcIds from
    ``previous``, by default the shipped files."""
    if previous is None:
        previous = load() if all((default_dir() / name).is_file() for name in FILES) else {}
    return render(build_tests(), previous)


def write(out_dir: str | Path) -> list[Path]:
    """Generate into ``out_dir`` (which must exist), each file written atomically.  The
    tcIds already published are those of the files in ``out_dir`` when it has them all,
    else of the shipped ones."""
    from blank_traffic.support.output import write_text

    folder = Path(out_dir)
    if not folder.is_dir():
        raise ModelError(f"--out {folder}: not a folder; create it first")
    previous = load(folder) if all((folder / name).is_file() for name in FILES) else None
    paths = []
    for name, text in generate(previous).items():
        write_text(folder / name, text)
        (folder / name).chmod(0o644)  # data for everyone (the atomic temp file is 0600)
        paths.append(folder / name)
    return paths


# --- reading ------------------------------------------------------------------------------


def default_dir() -> Path:
    """The shipped vectors (package blank_traffic.vectors, the repository's vectors/)."""
    return Path(str(resources.files("blank_traffic.vectors")))


#: Largest vector file read (the shipped ones are under 2 MB).
MAX_FILE_BYTES = 64 << 20


def load(folder: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """Every vector file of ``folder`` (default: the shipped ones), by file name; a file
    that is missing, not JSON, or not a vector file is a one-line ModelError."""
    root = default_dir() if folder is None else Path(folder)
    out = {}
    for name in FILES:
        path = root / name
        where = f"--vectors {root}: {name}"
        fix = f"regenerate it with {COMMAND} --out DIR in a checkout, or give the shipped vectors"
        if not path.is_file():
            raise ModelError(f"{where} is missing; run {COMMAND} --out {root} in a checkout")
        if path.stat().st_size > MAX_FILE_BYTES:
            raise ModelError(f"{where} is over {MAX_FILE_BYTES >> 20} MB; {fix}")
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, ValueError, RecursionError) as err:
            raise ModelError(f"{where} is not JSON ({str(err)[:80]}); {fix}") from None
        problem = shape_problem(doc, name)
        if problem:
            raise ModelError(f"{where} is not a vector file: {problem}; {fix}")
        out[name] = doc
    return out


def shape_problem(doc: object, name: str) -> str:
    """What keeps ``doc`` from being read as the vector file ``name`` ("" if nothing): the
    structure the checker walks (vectors/schema.json says the rest)."""
    if not isinstance(doc, dict):
        return f"expected an object, got {type(doc).__name__}"
    groups = doc.get("testGroups")
    if not isinstance(groups, list):
        return "no testGroups list"
    boundaries = ("signed",) if name == "signed.json" else ("ring", "line")
    for g, group in enumerate(groups):
        if not isinstance(group, dict) or group.get("boundary") not in boundaries:
            return f"testGroups[{g}] has no boundary {' or '.join(boundaries)}"
        for key in ("a", "v"):
            if not isinstance(group.get(key), str) or not RATIONAL.match(group[key]):
                return f"testGroups[{g}].{key} is not a rational string"
        tests = group.get("tests")
        if not isinstance(tests, list):
            return f"testGroups[{g}] has no tests list"
        for t, test in enumerate(tests):
            ok = (
                isinstance(test, dict)
                and type(test.get("tcId")) is int
                and isinstance(test.get("input"), dict)
                and isinstance(test["input"].get("x"), str)
                and isinstance(test.get("expected"), dict)
                and isinstance(test.get("flags"), list)
            )
            if not ok:
                return f"testGroups[{g}].tests[{t}] lacks tcId, input.x, expected or flags"
    return ""


RATIONAL = re.compile(r"^-?[0-9]{1,30}(/[1-9][0-9]{0,29})?$")


# --- the schema ---------------------------------------------------------------------------


def schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the three vector files: vectors/schema.json,
    kept by hand and versioned (its "version" is ``SCHEMA_VERSION``)."""
    return json.loads((default_dir() / SCHEMA).read_text(encoding="utf-8"))
