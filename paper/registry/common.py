"""What the claims of every section share: the finite forms, the quick tiers' domains, the
jams' histories, the rings' facts (``ring_facts``: orbit, V over the eventual cycle, the
jams' life-times), the hypotheses that make an instance a real test (``Claim.nonvacuous``)
and the kinds of sensitivity variants (``Claim.variant``).  Written with the spec only."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from fractions import Fraction
from functools import lru_cache
from math import floor

from blank_traffic.paper.claims import (
    GRID_A,
    Claim,
    Domain,
    Instance,
    Variant,
)
from blank_traffic.spec import (
    HOLE,
    Config,
    ModelError,
    basin_by_theorem,
    density,
    gamma1,
    gamma2,
    jam_history,
    jams,
    lifetime_by_theorem,
    n_particles,
    signed_admissible,
    step,
    travel,
    w,
)

F = Fraction
HALF, THIRD, ONE = F(1, 2), F(1, 3), F(1)
RING_AND_LINE = ("ring", "line")
LINE = ("line",)
RING = ("ring",)

#: The finite forms, as quoted in every claim's ``finite_form``.
RING_FORM = "ring: one period of a space-periodic configuration"
LINE_FORM = "line: the window of Z from site 0, holes elsewhere"
CYCLE_FORM = (
    "ring: one period of a space-periodic configuration; V(x) is the exact time average "
    "velocity over the eventual cycle (tested against spec.time_average_velocity); "
    "'ultimately jammed' = some jam of x (t = 0) has an infinite life-time, J(t) tracked on "
    "the ring as spec.jam_history tracks it on the line (its copies are jams with infinite BA "
    "arbitrarily far right; Reg(x) = 0)"
)


def at(x: Config, i: int) -> Fraction:
    """x_i on the line (a hole outside the window)."""
    return x[i] if 0 <= i < len(x) else HOLE


def le_one(a: Fraction) -> bool:
    return a <= 1


def below_one(a: Fraction) -> bool:
    return a < 1


def is_one(v: Fraction) -> bool:
    return v == 1


def basin(x: Config, n: int, m: int, a: Fraction, cond: str) -> int | None:
    """The first site k of BA(x[n, m]) by Theorem 2.1 under the reading ``cond``: "printed"
    ((eq:life-time-h), (eq:life-cond) as printed), "shifted" ((eq:life-cond) read as
    x_{k-1} < 1 - a, x_{k-2} < 1) or "corrected" (docs/ERRATA.md, E7); None for
    k = -infinity (spec.basin_by_theorem)."""
    return basin_by_theorem(x, n, m, a, cond)


def basin_weight(x: Config, n: int, m: int, a: Fraction, cond: str) -> int:
    """W(BA(J)) by the reading ``cond``; for k = -infinity the whole left tail, whose weight
    on the line is W(x[0, m]) (the footnote to Theorem 2.1, spec.lifetime_by_theorem)."""
    return lifetime_by_theorem(x, n, m, a, cond)


def grid_checks(claim: str) -> tuple[str, ...]:
    """The every-length checks of ``claim`` (proofs/automata.py), one per a of the grid."""
    return tuple(f"{claim}:grid-a={a}" for a in GRID_A)


def jam_of(inst: Instance) -> tuple[int, int]:
    if inst.jam is None:
        raise ModelError("this claim is about a jam; the instance names none")
    return inst.jam


def history(inst: Instance, steps: int | None = None) -> list[tuple[Config, tuple[int, int]]]:
    """(x(t), J(t)) of the instance's jam while it lives (spec.jam_history)."""
    n, m = jam_of(inst)
    horizon = w(0, inst.a) * (m + 1) if steps is None else steps
    return list(jam_history(inst.config, n, m, inst.a, inst.v, horizon))


def ranks(state: Config) -> dict[int, int]:
    """Site -> rank of the particle there (particles keep their order, (e:maps))."""
    return {s: r for r, s in enumerate(i for i, xi in enumerate(state) if xi >= 0)}


def members(state: Config, segment: tuple[int, int]) -> set[int]:
    """The ranks of the particles of the segment."""
    rank = ranks(state)
    return {rank[s] for s in range(segment[0], segment[1] + 1)}


@dataclass(frozen=True)
class RingFacts:
    """What the Section 3 claims ask of one ring, computed once (``ring_facts``): the orbit
    x(0), ..., x(t0 + P - 1) with x(t0 + P) = x(t0), the exact time average velocity, the
    life-time of every jam of x (None: infinite) and whether the eventual cycle has a jam."""

    states: tuple[Config, ...]
    start: int
    velocity: Fraction | None
    lifetimes: tuple[tuple[tuple[int, int], int | None], ...]
    jam_in_cycle: bool

    @property
    def cycle(self) -> tuple[Config, ...]:
        return self.states[self.start :]

    def index(self, t: int) -> int:
        """The index in ``states`` of x(t), every t >= 0 (periodic from t0 on)."""
        if t < len(self.states):
            return t
        return self.start + (t - self.start) % (len(self.states) - self.start)

    def at(self, t: int) -> Config:
        """x(t) for every t >= 0."""
        return self.states[self.index(t)]


def is_jam_site(z: Fraction) -> bool:
    """(e:jam-def1): 0 <= x_i < 1."""
    return 0 <= z < 1


def ring_lifetime(states: RingFacts, n: int, m: int) -> int | None:
    """The life-time of the jam x[n, m] of the ring (the number of steps after which J(t) is
    empty, as spec.lifetime on the line), or None when it never ends.  J(t) is tracked as
    spec.jam_history tracks it on the line (docs/ERRATA.md E5): J(t + 1) is led at m(t)
    while that site holds a jam site, else at m(t) - 1 if that site does, else it is empty;
    sites modulo L.  From t0 on, (phase, m(t)) takes at most P L values, so a jam alive after
    t0 + P L steps lives forever."""
    size = len(states.states[0])
    period = len(states.states) - states.start
    sites = [tuple(is_jam_site(z) for z in s) for s in states.states]
    lead = m % size
    for t in range(states.start + period * size + 1):
        after = sites[states.index(t + 1)]
        if not after[lead]:
            lead = (lead - 1) % size
            if not after[lead]:
                return t + 1
    return None


@lru_cache(maxsize=1 << 16)
def ring_facts(config: Config, a: Fraction, v: Fraction) -> RingFacts:
    """The orbit of the ring until a state repeats (spec.step), V over its cycle, the jams'
    life-times (``ring_lifetime``); cached, since every Section 3 claim asks the same rings."""
    from blank_traffic.spec.model import step_unchecked

    seen: dict[Config, int] = {}
    states: list[Config] = []
    x = config
    while x not in seen:
        seen[x] = len(states)
        states.append(x)
        # the first step checks x (spec.step); T keeps X (adm-preservation), so the rest
        # skip the check
        x = step(x, a, v, "ring") if len(states) == 1 else step_unchecked(x, a, v, "ring")
    start = seen[x]
    count = n_particles(config, 0, len(config) - 1)
    cyc = states[start:]
    moved = sum(floor(z) for s in cyc for z in s if z >= 0)
    velocity = F(moved, len(cyc) * count) if count else None
    partial = RingFacts(tuple(states), start, velocity, (), any(jams(s, "ring") for s in cyc))
    lifetimes = tuple((j, ring_lifetime(partial, *j)) for j in jams(config, "ring"))
    return replace(partial, lifetimes=lifetimes)


def facts(inst: Instance) -> RingFacts:
    return ring_facts(inst.config, inst.a, inst.v)


def cycle(inst: Instance) -> list[Config]:
    """The states of the eventual cycle of T on the ring (the orbit is eventually periodic)."""
    return list(facts(inst).cycle)


def ring_velocity(inst: Instance) -> Fraction:
    """V(x) over the eventual cycle: every particle moves by the integer part of its
    velocity ((e:maps), spec.travel), so V = sum over one period of those parts / (P N);
    tests/slow/test_search_sensitivity.py holds it equal to spec.time_average_velocity."""
    velocity = facts(inst).velocity
    if velocity is None:
        raise ModelError("the ring has no particles; the time average velocity needs one")
    return velocity


def ultimately_jammed(inst: Instance) -> bool:
    """The paper's "ultimately jammed" on a ring (module docstring): some jam of x has an
    infinite life-time."""
    return any(life is None for _, life in facts(inst).lifetimes)


def has_jam(inst: Instance) -> bool:
    """Some particle of x is in a jam at t = 0 (with v = 1: some velocity below 1)."""
    return bool(jams(inst.config, inst.boundary))


def has_particles(inst: Instance) -> bool:
    """At least one particle (the ring of holes has no V); the full ring is kept."""
    return n_particles(inst.config, 0, len(inst.config) - 1) > 0


def has_holes_and_particles(inst: Instance) -> bool:
    return 0 < n_particles(inst.config, 0, len(inst.config) - 1) < len(inst.config)


def lower_branch(inst: Instance) -> Fraction:
    return (1 / density(inst.config) - 1) / w(0, inst.a)


def signed_ok(inst: Instance) -> bool:
    return signed_admissible(inst.particles or (), inst.v)


A_STANDARD = (HALF, THIRD, ONE)
A_WIDE = (HALF, THIRD, ONE, F(3, 2), F(2))
A_SMALL_V2 = (HALF, ONE, F(2))
A_BELOW_1 = (HALF, THIRD, F(1, 4))
V1 = (ONE,)
V12 = (ONE, F(2))

#: No further hypothesis on the instance: the Domain's own default, so that the exhaustive
#: engine recognises it and may use a claim's fast path (search.exhaustive.fast_path).
every: Callable[[Instance], bool] = Domain(
    boundaries=(), a_values=(), v_values=(), max_sites=1
).instance_ok


def line_domain(
    a_values: tuple[Fraction, ...] = A_STANDARD,
    v_values: tuple[Fraction, ...] = V1,
    max_sites: int = 5,
    a_ok: Callable[[Fraction], bool] = le_one,
    v_ok: Callable[[Fraction], bool] = is_one,
    jam: bool = True,
    instance_ok: Callable[[Instance], bool] | None = None,
) -> Domain:
    return Domain(
        boundaries=LINE,
        a_values=a_values,
        v_values=v_values,
        max_sites=max_sites,
        a_ok=a_ok,
        v_ok=v_ok,
        jam_claim=jam,
        instance_ok=every if instance_ok is None else instance_ok,
    )


#: The Section 3-4 ring claims' quick tier: rings of up to 8 sites (7 for a = 1/3, whose
#: grid is finer), so that every a < 1 searched meets at least three densities strictly
#: inside (gamma_1, gamma_2): 3/8, 2/5, 3/7 at a = 1/2; 2/7, 1/3, 2/5, 3/7 at a = 1/3
#: (issue 18; at a = 1 the interval is empty).  They were 5 sites (1 and 2 densities).
RING_SITES = 8
RING_FEWER = ((THIRD, 1),)

#: ``Domain.excluded`` of the ring claims that need a particle.
NO_EMPTY_RING = "the ring of holes (no particle: V(x) is undefined); the full ring is kept"


def ring_domain(
    a_values: tuple[Fraction, ...] = A_STANDARD,
    max_sites: int = RING_SITES,
    a_ok: Callable[[Fraction], bool] = le_one,
    instance_ok: Callable[[Instance], bool] | None = None,
    excluded: str = "",
) -> Domain:
    return Domain(
        boundaries=RING,
        a_values=a_values,
        v_values=V1,
        max_sites=max_sites,
        a_ok=a_ok,
        v_ok=is_one,
        instance_ok=every if instance_ok is None else instance_ok,
        fewer_sites=RING_FEWER,
        excluded=excluded,
    )


#: ``Domain.excluded`` of the claims that leave out the full ring (docs/ERRATA.md E16).
NO_FULL_RING = (
    "the ring of holes (no particle) and the full ring (rho = 1, no hole: it has no jam at "
    "all, (e:jam-def2), and V = 0, docs/ERRATA.md E16; the printed statement is checked with "
    "it by thm-3.1b)"
)
JAM_FORM = (
    f"{LINE_FORM}; one instance per jam x[n, m] of the window; life-time and basin as the spec "
    "computes them (spec.lifetime, docs/ERRATA.md E5)"
)


#
# ``Claim.nonvacuous``: the instance's hypothesis holds and the conclusion is not already
# implied by the way it was built.  ``Claim.variant``: the statement perturbed in a documented
# way, which the same quick-tier domain must refute (search.sensitivity).


def next_gaps(config: Config, boundary: str) -> list[int | None]:
    """For each particle, the distance to the next particle (ring: cyclic, a lone particle
    sees itself L sites ahead; line: None for the last)."""
    sites = [i for i, z in enumerate(config) if z >= 0]
    out: list[int | None] = []
    for r, i in enumerate(sites):
        if r + 1 < len(sites):
            out.append(sites[r + 1] - i)
        else:
            out.append(sites[0] + len(config) - i if boundary == "ring" else None)
    return out


def crowded(inst: Instance) -> bool:
    """Some particle has the next one within [v] + 1 sites: the gap rule of (e:adm-pos)
    decides how far it may go (a free particle is admissible after T by construction)."""
    reach = floor(inst.v) + 1
    return any(g is not None and g <= reach for g in next_gaps(inst.config, inst.boundary))


def admissible_with_margin(x: Config, boundary: str) -> bool:
    """(e:adm-pos) with one more site: i + [x_i] + 1 < i_+ for every particle."""
    velocities = [z for z in x if z >= 0]
    return all(
        g is None or floor(z) + 1 < g
        for z, g in zip(velocities, next_gaps(x, boundary), strict=True)
    )


def some_particle_moves(inst: Instance) -> bool:
    """Some particle moves in the step (else no segment can change its count)."""
    return any(travel(inst.config, inst.a, inst.v, 1, inst.boundary))


def two_particles(inst: Instance) -> bool:
    return n_particles(inst.config, 0, len(inst.config) - 1) >= 2


def particle_behind(inst: Instance) -> bool:
    """A particle lies left of the jam: whether it joins is the basin question."""
    n, _ = jam_of(inst)
    return n_particles(inst.config, 0, n - 1) > 0 if n > 0 else False


def lives_a_step(inst: Instance) -> bool:
    """J(1) is not empty: a step of the jam's life is examined."""
    return len(history(inst, 1)) >= 2


def basin_inside(inst: Instance) -> bool:
    """The printed basin's first site k is finite and k < m."""
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    return k is not None and k < m


def not_free(inst: Instance) -> bool:
    """Some particle moves slower than v at t = 0: V = v is not given by construction."""
    return any(0 <= z < inst.v for z in inst.config)


def rho_below_gamma1(inst: Instance) -> bool:
    return density(inst.config) < gamma1(inst.a, inst.v)


def rho_above_gamma1(inst: Instance) -> bool:
    return density(inst.config) > gamma1(inst.a, inst.v)


def rho_above_gamma2(inst: Instance) -> bool:
    return density(inst.config) > gamma2(inst.v)


def leader_at_rest_with_basin(inst: Instance) -> bool:
    n, m = jam_of(inst)
    return inst.config[m] == 0 and basin(inst.config, n, m, inst.a, "printed") is not None


def negative_velocity(inst: Instance) -> bool:
    return any(z < 0 for _, z in inst.particles or ())


def both(*predicates: Callable[[Instance], bool]) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        return all(p(inst) for p in predicates)

    return holds


def everything(_: Instance) -> bool:
    return True


OFF_BY_ONE = "off-by-one in a bound"
LOOSE = "strict inequality made loose"
STRICT = "loose inequality made strict"
DROPPED = "one case dropped"
ADDED = "one case added"
STRONGER = "conclusion strengthened"
MOVED = "threshold moved to the next critical density"


def ring_enlarged(full: str) -> str:
    """How a Section 3-4 ring claim's quick tier grew (issue 18); ``full``: what became of
    the full ring."""
    return (
        "rings of up to 8 sites (7 at a = 1/3), were 5, for three densities strictly inside "
        f"(gamma_1, gamma_2) at every a < 1; {full}.  The variant needed neither: it is "
        "refuted within 5 sites"
    )


RING_ENLARGED = ring_enlarged("the full ring added (E16)")
RING_ENLARGED_HOLES = ring_enlarged("the full ring excluded, the reason in the domain (E16)")


def with_sensitivity(
    claims: tuple[Claim, ...],
    sensitivity: dict[str, tuple[Callable[[Instance], bool], Variant]],
) -> tuple[Claim, ...]:
    """``claims`` with each one's ``nonvacuous`` and ``variant`` from ``sensitivity``."""
    return tuple(
        replace(c, nonvacuous=sensitivity[c.id][0], variant=sensitivity[c.id][1])
        if c.id in sensitivity
        else c
        for c in claims
    )
