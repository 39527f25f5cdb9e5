#!/usr/bin/env python3
"""The mutation study of docs/CONFORMANCE.md: deliberately wrong adapters, each made from
conformance/python_impl.py (its plain engine) by one edit of the kinds a second
implementer gets wrong, and the vectors that catch each.

Each mutant is (name, bug, old text, new text); the old text must occur exactly once in
conformance/python_impl.py, so a mutant cannot silently stop applying when that file
changes.  Run one as an adapter, or the whole study in-process (no subprocess):

    blank-traffic conformance -- python conformance/mutants.py gap_minus_1
    python conformance/mutants.py --list
    python conformance/mutants.py --study [--vectors DIR]     (the table of docs/CONFORMANCE.md)
"""

from __future__ import annotations

import argparse
import json
import sys
import types
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
SOURCE = HERE / "python_impl.py"


@dataclass(frozen=True)
class Mutant:
    """One wrong adapter: conformance/python_impl.py with ``old`` replaced by ``new`` (once)."""

    name: str
    bug: str
    old: str
    new: str


ROOM = "            room = moved[k + 1] - j - 1"
NEW_VELOCITY = "        out[j % size] = min(x[i] + a, room, v)"

MUTANTS = (
    # --- the step map T = A o sigma (e:maps)
    Mutant(
        "velocity_before_move",
        "the velocity is updated (x_i + a, capped by v) before the move",
        "    moved = [i + floor(x[i]) for i in sites]",
        "    moved = [i + floor(min(x[i] + a, v)) for i in sites]",
    ),
    Mutant(
        "gap_before_move",
        "the room in front is measured before the move",
        ROOM,
        "            room = sites[k + 1] - i - 1",
    ),
    Mutant("gap_minus_1", "the room in front is one hole too few", ROOM, ROOM[:-1] + "2"),
    Mutant("gap_plus_1", "the room in front counts the next particle's site", ROOM, ROOM[:-4]),
    Mutant(
        "ring_last_not_wrapped",
        "ring: the last particle's room is v (its successor one period on is ignored)",
        "            room = moved[0] + size - j - 1",
        "            room = v",
    ),
    Mutant(
        "ring_lone_particle_free",
        "ring: a lone particle has nobody ahead (room v instead of L - 1)",
        '        elif boundary == "ring":',
        '        elif boundary == "ring" and len(moved) > 1:',
    ),
    Mutant(
        "ring_site_not_wrapped",
        "ring: a particle that crosses site L - 1 stops at L - 1 instead of wrapping",
        NEW_VELOCITY,
        "        out[min(j, size - 1)] = min(x[i] + a, room, v)",
    ),
    Mutant(
        "floor_of_acceleration",
        "the new velocity is floor(x_i + a)",
        NEW_VELOCITY,
        "        out[j % size] = min(floor(x[i] + a), room, v)",
    ),
    Mutant(
        "min_before_adding_a",
        "min{x_i, room, v} + a instead of min{x_i + a, room, v}",
        NEW_VELOCITY,
        "        out[j % size] = min(x[i], room, v) + a",
    ),
    Mutant(
        "no_cap_v",
        "the velocity is not capped by v",
        NEW_VELOCITY,
        "        out[j % size] = min(x[i] + a, room)",
    ),
    Mutant(
        "floats",
        "velocities in binary floating point",
        NEW_VELOCITY,
        "        out[j % size] = Fraction(min(float(x[i]) + float(a), room, float(v)))",
    ),
    Mutant(
        "line_leader_wall",
        "line: the leading particle stops at a wall at the window's end",
        "            room = v\n",
        "            room = size - j - 1\n",
    ),
    Mutant(
        "line_wraps",
        "line: the window is treated as a ring (not extended to the right)",
        '    if boundary == "line":\n        size = max(',
        '    if boundary == "ring-never":\n        size = max(',
    ),
    # --- T^k and L(x, i, k)
    Mutant(
        "k0_one_step",
        "steps with k = 0 does one step",
        "    for _ in range(k):\n        x = step(x, a, v, boundary)\n    return x",
        "    for _ in range(max(k, 1)):\n        x = step(x, a, v, boundary)\n    return x",
    ),
    Mutant(
        "steps_one_short",
        "steps does k - 1 steps",
        "    for _ in range(k):\n        x = step(x, a, v, boundary)\n    return x",
        "    for _ in range(k - 1):\n        x = step(x, a, v, boundary)\n    return x",
    ),
    Mutant(
        "travel_counts_velocity",
        "travel adds the velocity rounded up, not its integer part",
        "            d = floor(x[i])\n            covered[r] += d",
        "            d = floor(x[i])\n            covered[r] += ceil(x[i])",
    ),
    Mutant(
        "travel_one_short",
        "travel stops one step early",
        "    for _ in range(k):\n        for r, i in enumerate(where):",
        "    for _ in range(max(k - 1, 0)):\n        for r, i in enumerate(where):",
    ),
    # --- reading and writing
    Mutant(
        "rejects_minus1_hole",
        "-1 is not read as a hole (refused as a negative velocity)",
        '        if token in (".", "-1"):',
        '        if token == ".":',
    ),
    Mutant(
        "reads_only_lowest_terms",
        "a velocity not in lowest terms (2/4, 0/1) is read as a hole",
        "        z = Fraction(token)\n        if z < 0:",
        "        z = Fraction(token)\n        if str(z) != token:\n"
        "            out.append(None)\n            continue\n        if z < 0:",
    ),
    Mutant(
        "writes_decimals",
        "velocities written as decimals (0.5) instead of p/q",
        '    return " ".join("." if z is None else str(z) for z in x)',
        '    return " ".join("." if z is None else str(float(z)) for z in x)',
    ),
    # --- jams (e:jam-def1)-(e:jam-def2)
    Mutant(
        "jam_includes_velocity_1",
        "a particle of velocity 1 counts as jammed (<= 1 instead of < 1)",
        "    return z is not None and z < 1",
        "    return z is not None and z <= 1",
    ),
    Mutant(
        "jam_needs_hole_ahead",
        "a jam must have a hole in front (a fast particle in front is not accepted)",
        "            if ahead is None or ahead >= 1:",
        "            if ahead is None:",
    ),
    Mutant(
        "ring_jams_not_wrapped",
        "ring: jams are read as on the line (no jam across site L - 1 to 0)",
        '        if boundary == "ring":\n            return x[i % size]',
        '        if boundary == "ring" and 0 <= i < size:\n            return x[i % size]',
    ),
    # --- weights (eq:weight-seg), life-times (e:life-def), basins
    Mutant(
        "w_floor",
        "w = floor(1/a) instead of ceil(1/a)",
        "    return ceil(1 / a) * count + w(at(x, m), a)",
        "    return floor(1 / a) * count + w(at(x, m), a)",
    ),
    Mutant(
        "w_of_z_floor",
        "w(z) = floor((1 - z)/a) instead of ceil",
        "    return 0 if z is None else ceil((1 - z) / a)",
        "    return 0 if z is None else floor((1 - z) / a)",
    ),
    Mutant(
        "hole_weight_as_velocity",
        "w of a hole read as velocity -1: ceil(2/a) instead of 0",
        "    return 0 if z is None else ceil((1 - z) / a)",
        "    return ceil(2 / a) if z is None else ceil((1 - z) / a)",
    ),
    Mutant(
        "weight_counts_m",
        "W counts the particles of x[n, m] instead of x[n, m - 1]",
        "range(max(n, 0), min(m, len(x)))",
        "range(max(n, 0), min(m + 1, len(x)))",
    ),
    Mutant(
        "footnote_jam",
        "the footnote's reading of a jam (E5): a particle that arrives behind the leaving "
        "leader starts a new jam",
        "            if not jammed(at(after, lead)):",
        "            if not jammed(at(after, lead)) or at(x, lead) is None:",
    ),
    Mutant(
        "lifetime_as_printed",
        "(e:life-def) as printed, sup{t > 0 : |J(t)| > 0}: one less (E5)",
        "    return count if count <= bound else None",
        "    return count - 1 if count <= bound else None",
    ),
    Mutant(
        "lifetime_bound_floor",
        "the horizon w (m + 1) with w = floor(1/a): long-lived jams answered null",
        "    bound = w(Fraction(0), a) * (m + 1)\n    count",
        "    bound = floor(1 / a) * (m + 1)\n    count",
    ),
    Mutant(
        "basin_only_the_jam",
        "the basin by dynamics is J(0) alone (the particles that join later are left out)",
        "    for state, start, lead in jam_history(x, n, m, a, v):",
        "    for state, start, lead in list(jam_history(x, n, m, a, v))[:1]:",
    ),
)

BY_NAME = {m.name: m for m in MUTANTS}


def source(mutant: Mutant | None) -> str:
    """conformance/python_impl.py with the mutant's edit (the file itself for None); the old
    text must occur exactly once."""
    text = SOURCE.read_text(encoding="utf-8")
    if mutant is None:
        return text
    found = text.count(mutant.old)
    if found != 1:
        raise ValueError(
            f"mutant {mutant.name}: its old text occurs {found} times in {SOURCE.name}, "
            "not once; update the table in conformance/mutants.py"
        )
    return text.replace(mutant.old, mutant.new)


def load(mutant: Mutant | None) -> types.ModuleType:
    """The (mutated) adapter as a fresh module, its caches its own."""
    name = f"python_impl_{mutant.name if mutant else 'original'}"
    module = types.ModuleType(name)
    module.__file__ = str(SOURCE)
    sys.modules[name] = module  # dataclasses and typing look the module up by name
    exec(compile(source(mutant), f"<{name}>", "exec"), module.__dict__)
    return module


def failing(
    module: types.ModuleType, cases: Iterable[Any], stop_after: int | None = None
) -> Iterator[str]:
    """The ids (``file#tcId``) of the cases the module's plain engine fails, as the checker
    judges them (an exception is a failure, as a crash would be); after ``stop_after``
    of them, stop."""
    from blank_traffic.reference.conformance import same

    found = 0
    for case in cases:
        for request in case.requests:
            try:
                response = module.respond(json.dumps(request.body), "plain")
            except Exception:  # the adapter would crash
                ok = False
            else:
                boundary = request.body.get("boundary")
                if "result" in response:
                    ok = same(request.kind, request.expected, response["result"], boundary)
                else:
                    ok = bool(response.get("unsupported"))
            if not ok:
                yield f"{case.file}#{case.tc_id}"
                found += 1
                break
        if stop_after is not None and found >= stop_after:
            return


def study(
    vectors: dict[str, dict[str, Any]], mutants: Iterable[Mutant] = MUTANTS
) -> dict[str, list[str]]:
    """Every catching test of every mutant (the whole study; minutes)."""
    from blank_traffic.reference.conformance import cases

    todo = list(cases(vectors))
    return {m.name: list(failing(load(m), todo)) for m in mutants}


def table(results: dict[str, list[str]], total: int) -> list[str]:
    """The markdown detection table of docs/CONFORMANCE.md."""
    lines = [
        f"| mutant | bug | tests catching it (of {total}) | some of them |",
        "| --- | --- | ---: | --- |",
    ]
    for name, ids in results.items():
        shown = ", ".join(f"`{i}`" for i in spread(ids, 3))
        lines.append(f"| `{name}` | {BY_NAME[name].bug} | {len(ids)} | {shown} |")
    return lines


def spread(ids: list[str], count: int) -> list[str]:
    """``count`` ids spread over the list (first, middle, last)."""
    if len(ids) <= count:
        return ids
    return [ids[round(j * (len(ids) - 1) / (count - 1))] for j in range(count)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mutant", nargs="?", help="run this mutant as an adapter")
    parser.add_argument("--list", action="store_true", help="list the mutants")
    parser.add_argument("--study", action="store_true", help="print the detection table")
    parser.add_argument("--vectors", default=None, help="folder of the vectors (--study)")
    args = parser.parse_args(argv)
    if args.list:
        for m in MUTANTS:
            print(f"{m.name:26} {m.bug}")
        return 0
    if args.study:
        from blank_traffic.reference.vectors import load as load_vectors

        vectors = load_vectors(args.vectors)
        total = sum(doc["numberOfTests"] for doc in vectors.values())
        print("\n".join(table(study(vectors), total)))
        return 0
    if args.mutant not in BY_NAME:
        parser.error(f"mutant must be one of {', '.join(BY_NAME)} (or --list, --study)")
    module = load(BY_NAME[args.mutant])
    for line in sys.stdin:
        print(json.dumps(module.respond(line, "plain")), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
