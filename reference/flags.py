"""The flags of the conformance vectors: a description of each, and the predicate that
assigns it, computed from the test's input and its expected results (the spec's).

Only the provenance flags (Fig2, Fig4, PaperExample) are given by hand, to the examples
printed in the paper.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from fractions import Fraction
from math import ceil, floor
from typing import Any

from blank_traffic.spec import HOLE, Config, Particles
from blank_traffic.spec.jams import at, lifetime_bound
from blank_traffic.spec.model import particle_sites

from blank_traffic import spec

from .codec import decode_config, decode_particles, encode_config, encode_particles

DESCRIPTIONS = {
    "RingWrap": "ring: in x or a recorded T^k x a particle is about to move across site L-1 to 0",
    "LoneParticleOnRing": "ring with one particle: it is its own successor one period on",
    "LineGrowsRight": "line: T x is longer than x (a particle moves past the window's end)",
    "LastParticleOnLine": "line: the window ends with a particle (nothing ahead, room v)",
    "NoParticles": "no particle at all (every site a hole, or no site)",
    "EmptyConfig": "the configuration has no sites",
    "aAbove1": "a > 1",
    "aEqualsV": "a = v",
    "VBelow1": "v < 1: no particle ever moves",
    "IntegerA": "integer a and integer velocities: deterministic Nagel-Schreckenberg",
    "UnitFractionA": "a = 1/w < 1 and integer velocities: the slow-to-start model",
    "Rule184": "v = 1, a >= 1, velocities 0 and 1: elementary cellular automaton 184",
    "RationalV": "v is not an integer",
    "JamLeaderLeaves": "a jam's leading particle reaches velocity 1 in the first step",
    "JamJoins": "line, v >= 1: a particle from behind joins a jam (its basin holds more)",
    "BetweenCriticalDensities": "ring, v = 1: gamma_1 <= rho <= gamma_2, both branches of (e:00)",
    "TheoremPrintedWrong": "line, v = 1, a <= 1: Theorem 2.1 as printed gives a wrong life-time",
    "Fig2": "a row of Fig. 2 (ex:model-dyn), a = 1/2, v = 1",
    "Fig4": "a row of Fig. 4 (ex:BA-dyn), or the variant described after it",
    "PaperExample": "a configuration printed in the paper",
    "E1": "signed: the floor of (e:dyn-adm1) and truncation give different steps (ERRATA E1)",
    "E2": "signed: (e:adm-cor1) only where (e:adm) fails differs from everywhere (ERRATA E2)",
    "E3": "signed: (e:adm-cor2) without the minus sign differs (ERRATA E3)",
    "E4": "signed: the literal reading's step is not admissible (ERRATA E4)",
    "E5": "line: J(t + 1) is a particle that arrived behind the leaving leader (ERRATA E5)",
    "E6": "line, a = v = 1: Theorem 2.1 as printed gives a wrong life-time (ERRATA E6)",
    "E7": "line, v = 1, a < 1: Theorem 2.1 as printed gives a wrong life-time (ERRATA E7)",
    "E8": "line: k = m solves (eq:life-time-h), (eq:life-cond) for a jam n < m (ERRATA E8)",
    "E9": "ring, v = 1: rho outside [gamma_1, gamma_2], the indicator adds nothing (ERRATA E9)",
    "E10": "v >= 2: two neighbours' distances differ by more than w v (ERRATA E10)",
    "E11": "line, a < 1: a basin of a 0-led jam has m - k + 1 != w M + M sites (ERRATA E11)",
    "E12": "line: N_p(x[0, m]) != ceil(W(x[0, m])/w) at a particle m (ERRATA E12)",
    "NonCanonicalInput": "the input spells a hole -1, or a velocity as 0/1 or not in lowest terms",
    "WRoundsUp": "1/a is not an integer: w = ceil(1/a) of (e:weight) differs from floor(1/a)",
}

#: What kind of check each flag marks (as wycheproof's bug types): an erratum of the paper
#: (docs/ERRATA.md), a value printed in the paper (a known answer), or an edge case.
ERRATUM, EDGE_CASE, KNOWN_ANSWER = "erratum", "edgeCase", "knownAnswer"
KINDS = {
    name: (
        ERRATUM
        if name[0] == "E" and name[1:].isdigit() or name == "TheoremPrintedWrong"
        else KNOWN_ANSWER
        if name in ("Fig2", "Fig4", "PaperExample")
        else EDGE_CASE
    )
    for name in DESCRIPTIONS
}

Test = dict[str, Any]
Predicate = Callable[[str, Fraction, Fraction, Test], bool]


def config_of(test: Test) -> Config:
    return decode_config(test["input"]["x"])


def velocities(test: Test) -> list[Fraction]:
    return [xi for xi in config_of(test) if xi >= 0]


def orbit_states(test: Test) -> list[Config]:
    exp = test["expected"]
    return [config_of(test), decode_config(exp["T"]), *(decode_config(e["x"]) for e in exp["Tk"])]


def ring_wrap(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    if boundary != "ring":
        return False
    states = orbit_states(test)
    return any(i + floor(s[i]) >= len(s) for s in states for i in particle_sites(s))


def grows(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    return boundary == "line" and len(test["expected"]["T"].split()) > len(config_of(test))


def last_particle(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    x = config_of(test)
    return boundary == "line" and bool(x) and x[-1] >= 0


def integer_velocities(test: Test) -> bool:
    return all(z.denominator == 1 for z in velocities(test))


def leader_leaves(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    x, tx = config_of(test), decode_config(test["expected"]["T"])
    size = len(x)
    return any(tx[m % size if boundary == "ring" else m] >= 1 for _, m in jams_of(test))


def jams_of(test: Test) -> list[tuple[int, int]]:
    return [(n, m) for n, m in test["expected"].get("jams", [])]


def joins(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    return any(
        len(d.get("basinByDynamics", [])) > d["jam"][1] - d["jam"][0] + 1
        for d in test["expected"].get("jamDetails", [])
    )


def between(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    rho = test["expected"].get("density")
    return rho is not None and spec.gamma1(a, v) <= Fraction(rho) <= spec.gamma2(v)


def printed_wrong(test: Test) -> bool:
    return any(
        "weightPrinted" in d and d["weightPrinted"] != d["lifetime"]
        for d in test["expected"].get("jamDetails", [])
    )


def signed_variant_differs(switch: str) -> Predicate:
    """The figure reading with one of its three choices undone gives another step."""

    def predicate(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
        if boundary != "signed":
            return False
        particles: Particles = decode_particles(test["input"]["x"])
        figure = spec.RULES["figure"]
        variant = replace(figure, **{switch: not getattr(figure, switch)})
        return spec.signed_step(particles, a, v, variant) != spec.signed_step(
            particles, a, v, figure
        )

    return predicate


def e4(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    return boundary == "signed" and not test["expected"]["literal"]["admissible"]


def e5(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    """Some J(t + 1) is led by the particle at m(t) - 1 that was not there at time t."""
    if boundary != "line" or v < 1:
        return False
    x = config_of(test)
    for n, m in jams_of(test):
        history = list(spec.jam_history(x, n, m, a, v, lifetime_bound(m, a)))
        for (state, (_, lead)), (_, (_, nxt)) in zip(history, history[1:], strict=False):
            if nxt == lead - 1 and at(state, nxt) == HOLE:
                return True
    return False


def e8(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    if boundary != "line" or v != 1 or a > 1:
        return False
    x = config_of(test)
    return any(
        n < m
        and spec.n_holes(x, m, m) + 1 == spec.weight(x, m, m, a)
        and all(at(x, m - i) < 1 - i * a for i in (1, 2))
        for n, m in jams_of(test)
    )


def e9(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    rho = test["expected"].get("density")
    return rho is not None and not between(boundary, a, v, test)


def e10(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    bound = spec.w(0, a) * v
    return v >= 2 and any(
        right - left > bound
        for entry in test["expected"]["travel"]
        for left, right in zip(entry["L"], entry["L"][1:], strict=False)
    )


def e11(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    if boundary != "line" or v != 1 or a >= 1:
        return False
    x, w = config_of(test), spec.w(0, a)
    for d in test["expected"]["jamDetails"]:
        (_, m), k = d["jam"], d["basinPrinted"]
        if x[m] != 0 or k is None or d["weightPrinted"] != d["lifetime"]:
            continue
        if m - k + 1 != (w + 1) * spec.n_particles(x, k, m):
            return True
    return False


def e12(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    x, w = config_of(test), spec.w(0, a)
    return any(
        spec.n_particles(x, n, m) != ceil(Fraction(weight, w))
        for n, m, weight in test["expected"].get("weights", [])
        if x[m] >= 0
    )


def non_canonical(boundary: str, a: Fraction, v: Fraction, test: Test) -> bool:
    text = test["input"]["x"]
    if boundary == "signed":
        return encode_particles(decode_particles(text)) != text
    return encode_config(decode_config(text)) != text


PREDICATES: dict[str, Predicate] = {
    "RingWrap": ring_wrap,
    "LoneParticleOnRing": lambda b, a, v, t: b == "ring" and len(velocities(t)) == 1,
    "LineGrowsRight": grows,
    "LastParticleOnLine": last_particle,
    "NoParticles": lambda b, a, v, t: b != "signed" and not velocities(t),
    "EmptyConfig": lambda b, a, v, t: t["input"]["x"] == "",
    "aAbove1": lambda b, a, v, t: a > 1,
    "aEqualsV": lambda b, a, v, t: a == v,
    "VBelow1": lambda b, a, v, t: v < 1,
    "IntegerA": lambda b, a, v, t: b != "signed" and a.denominator == 1 and integer_velocities(t),
    "UnitFractionA": lambda b, a, v, t: (
        b != "signed" and a < 1 and a.numerator == 1 and integer_velocities(t)
    ),
    "Rule184": lambda b, a, v, t: (
        b != "signed" and v == 1 and a >= 1 and all(z in (0, 1) for z in velocities(t))
    ),
    "RationalV": lambda b, a, v, t: v.denominator != 1,
    "JamLeaderLeaves": lambda b, a, v, t: b != "signed" and leader_leaves(b, a, v, t),
    "JamJoins": joins,
    "BetweenCriticalDensities": between,
    "TheoremPrintedWrong": lambda b, a, v, t: b == "line" and printed_wrong(t),
    "E1": signed_variant_differs("truncate"),
    "E2": signed_variant_differs("correct_always"),
    "E3": signed_variant_differs("negate_cor2"),
    "E4": e4,
    "E5": e5,
    "E6": lambda b, a, v, t: b == "line" and a == 1 and v == 1 and printed_wrong(t),
    "E7": lambda b, a, v, t: b == "line" and a < 1 and v == 1 and printed_wrong(t),
    "E8": e8,
    "E9": e9,
    "E10": lambda b, a, v, t: b != "signed" and e10(b, a, v, t),
    "E11": e11,
    "E12": lambda b, a, v, t: b == "line" and e12(b, a, v, t),
    "NonCanonicalInput": non_canonical,
    "WRoundsUp": lambda b, a, v, t: b != "signed" and (1 / a).denominator != 1,
}

#: Flags given by provenance (the paper's examples), not computed.
GIVEN = ("Fig2", "Fig4", "PaperExample")
assert set(PREDICATES) | set(GIVEN) == set(DESCRIPTIONS)


#: The predicates that apply only to signed tests, and every one that applies to them (the
#: others read nonnegative configurations).
SIGNED_ONLY = ("E1", "E2", "E3", "E4")
SIGNED = ("aAbove1", "aEqualsV", "VBelow1", "RationalV", "NonCanonicalInput", *SIGNED_ONLY)


def flags_of(boundary: str, a: Fraction, v: Fraction, test: Test) -> list[str]:
    """Every computed flag whose predicate holds on ``test``."""
    names = SIGNED if boundary == "signed" else [n for n in PREDICATES if n not in SIGNED_ONLY]
    return sorted(name for name in names if PREDICATES[name](boundary, a, v, test))
