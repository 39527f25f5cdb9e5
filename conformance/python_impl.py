#!/usr/bin/env python3
"""Conformance adapter for this project (docs/CONFORMANCE.md), with two engines.

``--engine impl`` (default): blank_traffic.impl answers what the fast engine computes (T,
T^k, the distances L(x, i, t), the time-average velocity on rings); the spec answers the
rest (jams, life-times, basins, weights, the fundamental diagram, the signed rules).

``--engine plain``: T (e:maps), T^k, the distances, the time-average velocity, jams
(e:jam-def1)-(e:jam-def2), life-times (e:life-def) read as in docs/ERRATA.md E5, basins by
the dynamics and weights (eq:weight-seg) are written out below from docs/CONFORMANCE.md
alone (exact Fractions, stdlib), the rest is the spec's.  The mutation study
(conformance/mutants.py) makes its wrong adapters from this engine by single edits.

    blank-traffic conformance -- python conformance/python_impl.py [--engine plain]
"""

from __future__ import annotations

import argparse
import json
import sys
from fractions import Fraction
from functools import cache
from math import ceil, floor
from typing import Any

from blank_traffic.reference.codec import (
    decode_config,
    decode_particles,
    encode_config,
    encode_particles,
)

from blank_traffic import spec

# --- the plain engine ----------------------------------------------------------------------

Config = tuple  # one entry per site: None for a hole, else the velocity (a Fraction >= 0)


def read_config(text: str) -> Config:
    """A configuration from its tokens: ``.`` or ``-1`` a hole, else a rational >= 0."""
    out: list[Fraction | None] = []
    for token in text.split():
        if token in (".", "-1"):
            out.append(None)
            continue
        z = Fraction(token)
        if z < 0:
            raise ValueError(f"negative velocity {token!r}")
        out.append(z)
    return tuple(out)


def write_config(x: Config) -> str:
    return " ".join("." if z is None else str(z) for z in x)


@cache
def step(x: Config, a: Fraction, v: Fraction, boundary: str) -> Config:
    """T = A o sigma (e:maps): every particle moves by the floor of its velocity, then its
    velocity becomes min(x_i + a, v, the holes in front of it after the move)."""
    size = len(x)
    sites = [i for i, z in enumerate(x) if z is not None]
    moved = [i + floor(x[i]) for i in sites]
    if boundary == "line":
        size = max([size, *(j + 1 for j in moved)])
    out: list[Fraction | None] = [None] * size
    for k, (i, j) in enumerate(zip(sites, moved, strict=True)):
        if k + 1 < len(moved):
            room = moved[k + 1] - j - 1
        elif boundary == "ring":
            room = moved[0] + size - j - 1
        else:
            room = v
        out[j % size] = min(x[i] + a, room, v)
    return tuple(out)


def steps(x: Config, a: Fraction, v: Fraction, boundary: str, k: int) -> Config:
    for _ in range(k):
        x = step(x, a, v, boundary)
    return x


def travel(x: Config, a: Fraction, v: Fraction, boundary: str, k: int) -> list[int]:
    """L(x, i, k): the sites each particle moves in k steps, in initial site order."""
    where = [i for i, z in enumerate(x) if z is not None]
    covered = [0] * len(where)
    for _ in range(k):
        for r, i in enumerate(where):
            d = floor(x[i])
            covered[r] += d
            where[r] = (i + d) % len(x) if boundary == "ring" else i + d
        x = step(x, a, v, boundary)
    return covered


def time_average_velocity(x: Config, a: Fraction, v: Fraction) -> Fraction:
    """lim L(x, i, t)/t on a ring (the same for every particle, Lemma 2.2): the orbit is
    eventually periodic; over one period p it moves the N particles D sites in all, and
    then every particle's limit is D / (N p)."""
    seen: dict[Config, int] = {}
    orbit: list[Config] = []
    while x not in seen:
        if len(orbit) > 10**6:
            raise ValueError("no period within 10^6 steps")
        seen[x] = len(orbit)
        orbit.append(x)
        x = step(x, a, v, "ring")
    cycle = orbit[seen[x] :]
    moved = sum(floor(z) for state in cycle for z in state if z is not None)
    return Fraction(moved, len(cycle) * sum(1 for z in x if z is not None))


def jammed(z: Fraction | None) -> bool:
    """(e:jam-def1): a particle with velocity below 1."""
    return z is not None and z < 1


def at(x: Config, i: int) -> Fraction | None:
    """x_i on the line: a hole outside the window."""
    return x[i] if 0 <= i < len(x) else None


def jams(x: Config, boundary: str) -> list[list[int]]:
    """(e:jam-def1)-(e:jam-def2): maximal runs x[n, m] of jammed particles behind a hole,
    with |x_{m+1}| >= 1 in front (a hole, -1, or a velocity >= 1)."""
    size = len(x)

    def site(i: int) -> Fraction | None:
        if boundary == "ring":
            return x[i % size]
        return at(x, i)

    found = []
    for n in range(size):
        if jammed(site(n)) and site(n - 1) is None:
            m = n
            while jammed(site(m + 1)):
                m += 1
            ahead = site(m + 1)
            if ahead is None or ahead >= 1:
                found.append([n, m])
    return found


def w(z: Fraction | None, a: Fraction) -> int:
    """(e:weight): w(z) = ceil((1 - z)/a) for a velocity z >= 0, 0 for a hole."""
    return 0 if z is None else ceil((1 - z) / a)


def weight(x: Config, n: int, m: int, a: Fraction) -> int:
    """(eq:weight-seg) W(x[n, m]) = w N_p(x[n, m - 1]) + w(x_m), w = ceil(1/a)."""
    count = sum(1 for i in range(max(n, 0), min(m, len(x))) if x[i] is not None)
    return ceil(1 / a) * count + w(at(x, m), a)


def jam_history(x: Config, n: int, m: int, a: Fraction, v: Fraction):
    """(x(t), first site, m(t)) of J(t) while it is not empty, up to t = w (m + 1): J(t + 1)
    is led by m(t) while that particle stays jammed, else by whatever particle is at
    m(t) - 1 (docs/ERRATA.md, E5)."""
    bound = w(Fraction(0), a) * (m + 1)
    lead = m
    for _ in range(bound + 1):
        start = lead
        while jammed(at(x, start - 1)):
            start -= 1
        yield x, start, lead
        after = step(x, a, v, "line")
        if not jammed(after[lead]):
            lead -= 1
            if not jammed(at(after, lead)):
                return
        x = after


def lifetime(x: Config, n: int, m: int, a: Fraction, v: Fraction) -> int | None:
    """min{t : |J(t)| = 0} (docs/ERRATA.md, E5), None past w (m + 1) steps."""
    bound = w(Fraction(0), a) * (m + 1)
    count = sum(1 for _ in jam_history(x, n, m, a, v))
    return count if count <= bound else None


def basin_by_dynamics(x: Config, n: int, m: int, a: Fraction, v: Fraction) -> list[int]:
    """The initial sites of every particle that is ever in J(t)."""
    sites = [i for i, z in enumerate(x) if z is not None]
    members: set[int] = set()
    for state, start, lead in jam_history(x, n, m, a, v):
        ranks = {s: r for r, s in enumerate(i for i, z in enumerate(state) if z is not None)}
        members.update(ranks[s] for s in range(start, lead + 1))
    return sorted(sites[r] for r in members)


class Unsupported(Exception):
    """The op is not implemented (the adapter answers unsupported)."""


def answer_plain(req: dict[str, Any]) -> Any:
    """The plain engine's answer, the spec's for the ops it does not write out."""
    op = req["op"]
    a, v = Fraction(req["a"]), Fraction(req["v"])
    if op == "time_average_velocity":
        return str(time_average_velocity(read_config(req["x"]), a, v))
    if op in ("step", "steps", "travel", "jams", "lifetime", "basin_by_dynamics", "weight"):
        x, boundary = read_config(req["x"]), req["boundary"]
        if op in ("step", "steps"):
            return write_config(steps(x, a, v, boundary, req.get("k", 1)))
        if op == "travel":
            return travel(x, a, v, boundary, req["k"])
        if op == "jams":
            return jams(x, boundary)
        n, m = req["n"], req["m"]
        if op == "lifetime":
            return lifetime(x, n, m, a, v)
        if op == "basin_by_dynamics":
            return basin_by_dynamics(x, n, m, a, v)
        return weight(x, n, m, a)
    if op == "basin":
        x = tuple(-1 if z is None else z for z in read_config(req["x"]))
        return spec.basin_by_theorem(x, req["n"], req["m"], a, req["cond"])
    return answer_spec(req)


# --- the impl engine and the spec -------------------------------------------------------------


def answer_spec(req: dict[str, Any]) -> Any:
    """The spec's answer to the ops neither engine writes out."""
    op = req["op"]
    a, v = Fraction(req["a"]), Fraction(req["v"])
    if op == "fundamental_diagram":
        return sorted(str(z) for z in spec.fundamental_diagram(Fraction(req["rho"]), a, v))
    if op in ("signed_step", "signed_steps"):
        state = decode_particles(req["x"])
        for _ in range(req.get("k", 1)):
            state = spec.signed_step(state, a, v, req["reading"])
        return encode_particles(state)
    x, boundary = decode_config(req["x"]), req["boundary"]
    if op == "jams":
        return [list(j) for j in spec.jams(x, boundary)]
    n, m = req.get("n"), req.get("m")
    if op == "lifetime":
        return spec.lifetime(x, n, m, a, v)
    if op == "basin_by_dynamics":
        return list(spec.basin_by_dynamics(x, n, m, a, v))
    if op == "basin":
        return spec.basin_by_theorem(x, n, m, a, req["cond"])
    if op == "weight":
        return spec.weight(x, n, m, a)
    raise Unsupported(op)


def answer_impl(req: dict[str, Any], backend: str) -> Any:
    """blank_traffic.impl for T, T^k, distances and the time-average velocity."""
    from blank_traffic import impl

    op = req["op"]
    if op not in ("step", "steps", "travel", "time_average_velocity"):
        return answer_spec(req)
    a, v = Fraction(req["a"]), Fraction(req["v"])
    x, boundary = decode_config(req["x"]), req["boundary"]
    if op in ("step", "steps"):
        return encode_config(impl.run(x, a, v, req.get("k", 1), boundary, backend=backend))
    if op == "travel":
        chain = impl.state(x, a, v, boundary, backend).run(req["k"])
        return [int(d) for d in chain.travel]
    return str(impl.time_average_velocity(x, a, v, backend=backend))


KNOWN_OPS = (
    "step steps jams travel time_average_velocity fundamental_diagram lifetime "
    "basin_by_dynamics basin weight signed_step signed_steps"
).split()


def respond(line: str, engine: str = "impl", backend: str = "numpy") -> dict[str, Any]:
    """The response to one request line (an error response for anything it cannot do)."""
    try:
        req = json.loads(line)
        ident = req["id"]
    except (ValueError, KeyError, TypeError):
        return {"id": None, "error": "not a request"}
    try:
        if req.get("op") not in KNOWN_OPS:
            raise Unsupported(req.get("op"))
        result = answer_plain(req) if engine == "plain" else answer_impl(req, backend)
        return {"id": ident, "result": result}
    except Unsupported:
        return {"id": ident, "unsupported": True}
    except (spec.ModelError, ValueError, ZeroDivisionError, KeyError, TypeError) as err:
        return {"id": ident, "error": f"{type(err).__name__}: {err}"}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--backend",
        default="numpy",
        choices=["auto", "numba", "numpy"],
        help="impl kernels (default numpy: no compile time at start-up)",
    )
    parser.add_argument(
        "--engine",
        default="impl",
        choices=["impl", "plain"],
        help="impl: this project's engine; plain: the dynamics written out in this file",
    )
    args = parser.parse_args()
    for line in sys.stdin:
        print(json.dumps(respond(line, args.engine, args.backend)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
