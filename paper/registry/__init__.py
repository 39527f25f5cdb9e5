"""Every claim of the paper that has a finite form, as data (issue 8, section 1).

Finite forms (docs/CLAIMS.md repeats them per claim):

- ``ring``: the configuration is one period of a space-periodic configuration of Z (the
  paper's numerics, footnote on space periodic configurations); densities are exact and the
  orbit is eventually periodic, so limits in time are read on the eventual cycle.
- ``line``: the configuration is the window of Z from site 0, every other site a hole; a
  jam's life-time and basin are then finite and computed by the spec.
- "ultimately jammed" on a ring (Section 3), the paper's definition: some jam of x itself
  (t = 0, spec.jams on the ring) has an infinite life-time, J(t) tracked on the ring as
  spec.jam_history tracks it on the line (docs/ERRATA.md E5); its copies in every period of
  space are then jams with infinite BA arbitrarily far to the right.  It is decided from the
  jams' life-times (``ring_lifetime``: the pair (phase of the eventual cycle, leading site)
  repeats within t0 + P L steps), never from V(x), so Theorem 3.1 (b) is not "V = 1 implies
  V = 1" (issue 18).  (On every v = 1 ring searched it agrees with "some state of the
  eventual cycle has a jam" and with V(x) < 1: tests/test_search_sensitivity.py.)  A
  space-periodic ultimately jammed configuration is regular (the footnote after
  (e:def-reg-holes)), so Reg(x) = 0 in every ring finite form.
- The full ring (rho = 1, no hole) has no jam at all (e:jam-def2) and V = 0: Section 3-4 ring
  claims include it (it refutes Theorem 3.1 (b) as printed, docs/ERRATA.md E16) or say in
  their domain (``Domain.excluded``) that they leave it out and why.

Predicates are written with the spec only.  Theorem 2.1's three readings (printed, shifted
condition, corrected) come from ``basin`` below.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from fractions import Fraction
from functools import lru_cache
from math import ceil, floor

from blank_traffic.paper.claims import (
    ADM_PRESERVATION,
    GRID_A,
    ORDER_KEPT,
    Claim,
    Domain,
    Instance,
    Variant,
    theorem_2_1_path,
)
from blank_traffic.spec import (
    HOLE,
    Config,
    ModelError,
    basin_by_theorem,
    density,
    fundamental_diagram,
    gamma1,
    gamma2,
    is_admissible,
    jam_history,
    jams,
    lifetime,
    lifetime_by_theorem,
    n_particles,
    sigma,
    signed_admissible,
    signed_step,
    step,
    travel,
    w,
    weight,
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


# --- Theorem 2.1's readings -------------------------------------------------------------------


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


def theorem_2_1(cond: str) -> Callable[[Instance], bool]:
    """(e:life-time) tau(J) = W(BA(J)), BA by the reading ``cond``."""

    def holds(inst: Instance) -> bool:
        n, m = jam_of(inst)
        return lifetime(inst.config, n, m, inst.a) == basin_weight(inst.config, n, m, inst.a, cond)

    holds.__name__ = f"theorem_2_1_{cond}"
    return holds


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


# --- Sections 1-2 -----------------------------------------------------------------------------


def adm_preserved(inst: Instance) -> bool:
    """(e:adm-pos), (e:maps): T x is admissible."""
    return is_admissible(step(inst.config, inst.a, inst.v, inst.boundary), inst.v, inst.boundary)


def sigma_keeps_particles(inst: Instance) -> bool:
    """(e:maps): sigma moves every particle without collision (none lost, spec.sigma)."""
    try:
        moved = sigma(inst.config, inst.boundary)
    except ModelError:
        return False
    return n_particles(moved, 0, len(moved) - 1) == n_particles(inst.config, 0, len(inst.config))


def segment_count(x: Config, lo: int, hi: int, boundary: str) -> int:
    """N_p(x[lo, hi]); on a ring the sites are read modulo the period."""
    if boundary == "ring":
        return sum(1 for i in range(lo, hi + 1) if x[i % len(x)] >= 0)
    return n_particles(x, lo, hi)


def mass_conserved(constant: int) -> Callable[[Instance], bool]:
    """(eq:mass-cons) |N_p(x[lo, hi]) - N_p((T x)[lo, hi])| <= constant for every segment:
    on the line every [lo, hi] with -1 <= lo <= hi <= len(T x); on a ring every segment
    shorter than the period."""

    def holds(inst: Instance) -> bool:
        x = inst.config
        y = step(x, inst.a, inst.v, inst.boundary)
        if inst.boundary == "ring":
            pairs = [(lo, lo + d) for lo in range(len(x)) for d in range(len(x) - 1)]
        else:
            pairs = [(lo, hi) for lo in range(-1, len(y) + 1) for hi in range(lo, len(y) + 1)]
        return all(
            abs(segment_count(x, lo, hi, inst.boundary) - segment_count(y, lo, hi, inst.boundary))
            <= constant
            for lo, hi in pairs
        )

    holds.__name__ = f"mass_conserved_{constant}"
    return holds


def num_part(inst: Instance) -> bool:
    """(eq:num-part) N_p(x[k, m]) = ceil(W(x[k, m]) / w) for every k <= m, m the jam's leader
    (k from -1 to m on the line)."""
    _, m = jam_of(inst)
    ww = w(0, inst.a)
    return all(
        n_particles(inst.config, k, m) == ceil(F(weight(inst.config, k, m, inst.a), ww))
        for k in range(-1, m + 1)
    )


def vel_lim(bound: Callable[[Fraction, Fraction], Fraction]) -> Callable[[Instance], bool]:
    """Lemma 2.2: for neighbours i_- < i_+ and every t <= H, with H = 2 (len(x) + ceil(v/a)),
    0 <= (i_+ + L(x, i_+, t)) - (i_- + L(x, i_-, t)) <= i_+ - i_- + bound(a, v); L summed
    step by step (spec.travel of one step from each state of the orbit)."""
    from blank_traffic.spec import orbit

    def holds(inst: Instance) -> bool:
        x = inst.config
        sites = [i for i, xi in enumerate(x) if xi >= 0]
        extra = bound(inst.a, inst.v)
        horizon = 2 * (len(x) + ceil(inst.v / inst.a))
        covered = [0] * len(sites)
        for state in orbit(x, inst.a, inst.v, horizon - 1, "line"):
            covered = [
                c + d
                for c, d in zip(covered, travel(state, inst.a, inst.v, 1, "line"), strict=True)
            ]
            for r in range(len(sites) - 1):
                gap = (sites[r + 1] + covered[r + 1]) - (sites[r] + covered[r])
                if not 0 <= gap <= sites[r + 1] - sites[r] + extra:
                    return False
        return True

    return holds


def jam_one_change(inst: Instance) -> bool:
    """Section 2: "only one such change at a time might happen ... a jam cannot split",
    read as: in each step of the jam's life at most one particle leaves (the leader), at most
    one joins, and every other particle of J(t) is in J(t+1)."""
    hist = history(inst)
    for (s0, j0), (s1, j1) in zip(hist, hist[1:], strict=False):
        before, after = members(s0, j0), members(s1, j1)
        left, joined = before - after, after - before
        if len(joined) > 1 or left - {max(before)}:
            return False
    return True


def jam_one_change_strict(inst: Instance) -> bool:
    """The same sentence read strictly: a leader leaving and a particle joining never happen
    in the same step."""
    hist = history(inst)
    for (s0, j0), (s1, j1) in zip(hist, hist[1:], strict=False):
        before, after = members(s0, j0), members(s1, j1)
        if (before - after) and (after - before):
            return False
    return True


def ba_first_hole(inst: Instance) -> bool:
    """Proof of Theorem 2.1: "if k < m then the first site k of x[k, m] is occupied by a
    hole" (k from (eq:life-time-h), (eq:life-cond); no claim when k = -infinity)."""
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    return k is None or k == m or at(inst.config, k) < 0


def ba_moves(cond: str, what: str, by: int = 1) -> Callable[[Instance], bool]:
    """Proof of Theorem 2.1, one step of the jam's life (J(1) not empty): ``what`` "shift":
    "the left boundary of the BA is shifted by 1 position to the right" (k(1) = k + 1, both
    finite); "weight": "the weight of the BA decreases by 1" (W(BA(J(1))) = W(BA(J)) - 1,
    left tails weighed as in the footnote).  ``by``: the 1 of both sentences (a variant
    changes it)."""

    def holds(inst: Instance) -> bool:
        hist = history(inst, 1)
        if len(hist) < 2:
            return True
        (x0, (n0, m0)), (x1, (n1, m1)) = hist[0], hist[1]
        if what == "weight":
            return (
                basin_weight(x1, n1, m1, inst.a, cond)
                == basin_weight(x0, n0, m0, inst.a, cond) - by
            )
        k0, k1 = basin(x0, n0, m0, inst.a, cond), basin(x1, n1, m1, inst.a, cond)
        return k0 is None or k1 is None or k1 == k0 + by

    holds.__name__ = f"ba_{what}_{cond}"
    return holds


def life_cond_automatic(inst: Instance, cases: tuple[int, ...] = (1, 2)) -> bool:
    """Proof of Theorem 2.1: "once we have found the solution ... for all subsequent time steps
    the inequalities (eq:life-cond) will be satisfied automatically": with k the printed
    basin (finite), x(t)_{k + t - i} < 1 - i a, i = 1, 2 (``cases``), at every t of the
    jam's life."""
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    if k is None:
        return True
    return all(
        at(state, k + t - i) < 1 - i * inst.a
        for t, (state, _) in enumerate(history(inst))
        for i in cases
    )


def departures(inst: Instance) -> list[int]:
    """The times t at which J(t)'s leading particle leaves (J(t+1) lacks it)."""
    hist = history(inst)
    out = []
    for t, ((s0, j0), (s1, j1)) in enumerate(zip(hist, hist[1:], strict=False)):
        if max(members(s0, j0)) not in members(s1, j1):
            out.append(t)
    return out


def leader_once_per_w(inst: Instance, extra: int = 0) -> bool:
    """Proof of Lemma 3.2: "the leading particle in the jam J is becoming free exactly once per
    w time steps": while J lives, successive departures of its leader are exactly w apart
    (w + ``extra``: a variant)."""
    times = departures(inst)
    return all(b - a == w(0, inst.a) + extra for a, b in zip(times, times[1:], strict=False))


def hole_sites(state: Config, right: int) -> list[int]:
    """The holes at sites 0..right - 1 of the line, in order (holes keep their order when
    v = 1: a particle moves by at most one site, onto the hole ahead of it)."""
    return [i for i in range(right) if at(state, i) < 0]


def hole_per_w(inst: Instance, extra: int = 0) -> bool:
    """Lemma 3.2 (l:hole-per), finite form on the line, v = 1: a hole right of J(0) = x[n, m],
    from the moment it meets the particle that led J(0), moves one site left exactly once per
    w steps for as long as particles of BA(J) (spec.basin_by_dynamics) are still to pass it:
    its j-th move after the meeting is at t0 + j w for j < |BA(J)|."""
    from blank_traffic.spec import basin_by_dynamics, orbit

    n, m = jam_of(inst)
    x, a = inst.config, inst.a
    count = len(basin_by_dynamics(x, n, m, a, inst.v))
    leader = ranks(x)[m]
    horizon = lifetime(x, n, m, a, inst.v) or 0
    horizon += len(x) + w(0, a) * (count + 1) + 2
    states = orbit(x, a, inst.v, horizon, "line")
    right = len(states[-1]) + 1
    holes = [hole_sites(s, right) for s in states]
    # hole rank -> its site at each t
    pos: dict[int, list[int]] = {r: [] for r in range(len(holes[0]))}
    for hs in holes:
        for r in pos:
            pos[r].append(hs[r] if r < len(hs) else right + r)
    leader_site = [next(s for s, q in ranks(st).items() if q == leader) for st in states]
    for track in pos.values():
        if track[0] <= m:
            continue
        meet = next(
            (t for t in range(horizon) if leader_site[t + 1] == track[t] > leader_site[t]),
            None,
        )
        if meet is None:
            continue
        moves = [t for t in range(meet, horizon) if track[t + 1] < track[t]]
        period = w(0, a) + extra  # extra: a variant's off-by-one
        expected = [t for t in (meet + j * period for j in range(count)) if t < horizon]
        if moves[: len(expected)] != expected:
            return False
    return True


def no_growth(inst: Instance) -> bool:
    """Section 1, a >= v: "traffic jams cannot grow in time": |J(t+1)| <= |J(t)| all along
    the jam's life."""
    lengths = [j[1] - j[0] + 1 for _, j in history(inst)]
    return all(b <= a for a, b in zip(lengths, lengths[1:], strict=False))


def only_free(inst: Instance) -> bool:
    """Section 1, a >= v = 1: "only free flowing particles or free flowing holes may show
    up": in every state of the eventual cycle every particle moves (velocity 1) or every
    hole moves (the site behind it holds a particle of velocity 1)."""
    for s in cycle(inst):
        size = len(s)
        particles_free = all(xi >= 1 for xi in s if xi >= 0)
        holes_free = all(s[(i - 1) % size] >= 1 for i in range(size) if s[i] < 0)
        if not (particles_free or holes_free):
            return False
    return True


# --- Section 3 on rings -----------------------------------------------------------------------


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
    tests/test_search_sensitivity.py holds it equal to spec.time_average_velocity."""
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


def fd_holds(inst: Instance) -> bool:
    """(e:00): V(x) is a value of FD(rho(x))."""
    return ring_velocity(inst) in fundamental_diagram(density(inst.config), inst.a, inst.v)


def ub_free(inst: Instance) -> bool:
    """Lemma 3.1: rho < gamma_1 -> only finite life-time jams: no jam in the eventual cycle."""
    return density(inst.config) >= gamma1(inst.a, inst.v) or not ultimately_jammed(inst)


def thm_3_1(part: str) -> Callable[[Instance], bool]:
    """Theorem 3.1 (t:FD) (a)-(d) on rings, v = 1."""

    def holds(inst: Instance) -> bool:
        rho, g1, g2 = density(inst.config), gamma1(inst.a, inst.v), gamma2(inst.v)
        vel = ring_velocity(inst)
        if part == "a":
            return rho >= g1 or vel == inst.v
        if part == "b":
            return not (rho > g1 and not ultimately_jammed(inst)) or vel == inst.v
        if part == "c":
            return not (rho > g1 and ultimately_jammed(inst)) or vel == lower_branch(inst)
        return rho <= g2 or vel == lower_branch(inst)

    holds.__name__ = f"thm_3_1_{part}"
    return holds


def vel_jammed(inst: Instance) -> bool:
    """Lemma 3.3 (l:vel-jammmed) with Reg = 0: ultimately jammed -> V = (1/rho - 1)/w."""
    return not ultimately_jammed(inst) or ring_velocity(inst) == lower_branch(inst)


def nec_in_many_jams(inst: Instance) -> bool:
    """Lemma 3.6 (l:nec-in-many-jams), second part: rho > gamma_2 -> ultimately jammed."""
    return density(inst.config) <= gamma2(inst.v) or ultimately_jammed(inst)


# --- Section 4 --------------------------------------------------------------------------------


def thm_4_1_count(inst: Instance) -> bool:
    """Proof of Theorem 4.1: the basin x[k, m] (Theorem 2.1) of a jam led by a particle of
    velocity 0 has N = m - k + 1 = w M + M sites, M its particles."""
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    if k is None or inst.config[m] != 0:
        return True
    count = n_particles(inst.config, k, m)
    return m - k + 1 == w(0, inst.a) * count + count


#: Theorem 4.1's free windows: sites fewer than max_sites for the finer grids.
FEWER_4_1 = ((F(1, 3), 2), (F(1, 4), 2))


def free_windows(a: Fraction, v: Fraction, max_sites: int) -> tuple[Instance, ...]:
    """Theorem 4.1's x on the line: every window of 1..L sites (L = max_sites, two fewer
    for a = 1/3, 1/4) whose sites are the paper's sites 1..L, each a hole or a particle of
    velocity 1 (so V(x) = 1: the upper branch), no two particles adjacent (admissible at
    v = 1), the last site a particle (trailing holes change neither S nor the dynamics).
    Leading holes are kept: the origin of S_{k,0} is the paper's site 0."""
    sites = max_sites - dict(FEWER_4_1).get(a, 0)
    out: list[Instance] = []

    def grow(prefix: tuple[Fraction, ...], size: int) -> None:
        if len(prefix) == size:
            if prefix[-1] >= 0:
                out.append(Instance(prefix, a, v, "line"))
            return
        grow((*prefix, HOLE), size)
        if not prefix or prefix[-1] < 0:
            grow((*prefix, F(1)), size)

    for size in range(1, sites + 1):
        grow((), size)
    return tuple(out)


@dataclass(frozen=True)
class Instability:
    """The construction of the proof of Theorem 4.1 on one window: the stopped sites
    (window indices of the n~_i), y, and per n~_i the particles of its segment
    [n~_{i-1} + 1, n~_i] and the basin of y's jam led there (None: no jam is led there)."""

    picks: tuple[int, ...]
    y: Config
    segments: tuple[frozenset[int], ...]
    basins: tuple[frozenset[int] | None, ...]


@lru_cache(maxsize=1 << 15)
def instability_construction(x: Config, a: Fraction, v: Fraction) -> Instability:
    """Theorem 4.1 (t:instability), its proof on a window of the paper's sites 1..L: the n_i
    (the first local maximum of S_{k,l} = rho(x[l + 1, k]) above gamma_1, then l = n_i, ...),
    the subsequence n~_i with gaps >= 2^i, y = x with velocity 0 at the n~_i
    (spec.constructions.instability_sites, site 0 playing the sites j <= 0); the basin of
    each jam of y led at n~_i by spec.basin_by_dynamics.  y_j = 0 for j <= 0 is left out:
    those particles lie behind every segment and a particle's motion never depends on the
    particles behind it (Section 3, the definition of ultimately jammed)."""
    from blank_traffic.spec import basin_by_dynamics
    from blank_traffic.spec.constructions import instability_sites

    picks = tuple(n - 1 for n in instability_sites((HOLE, *x), a, v))
    y = tuple(F(0) if i in picks else xi for i, xi in enumerate(x))
    led = {m: n for n, m in jams(y, "line")}
    segments, basins = [], []
    previous = 0
    for p in picks:
        segments.append(frozenset(i for i in range(previous, p + 1) if y[i] >= 0))
        basins.append(frozenset(basin_by_dynamics(y, led[p], p, a, v)) if p in led else None)
        previous = p + 1
    return Instability(picks, y, tuple(segments), tuple(basins))


def instability(inst: Instance) -> bool:
    """Theorem 4.1 (t:instability), its construction: "the site n~_i is the leading point of
    some jam in y ... the BA of this jam covers the entire segment [n~_{i-1} + 1, n~_i]",
    for every n~_i of the window."""
    built = instability_construction(inst.config, inst.a, inst.v)
    return all(
        basin is not None and segment <= basin
        for segment, basin in zip(built.segments, built.basins, strict=True)
    )


def instability_nontrivial(inst: Instance) -> bool:
    """Some segment [n~_{i-1} + 1, n~_i] holds a particle besides n~_i: its BA must reach
    past the particle the construction stopped (else the claim holds by construction)."""
    built = instability_construction(inst.config, inst.a, inst.v)
    return any(len(segment) > 1 for segment in built.segments)


def instability_one_site_more(inst: Instance) -> bool:
    """Variant of Theorem 4.1's claim, the segment's left end off by one: the BA covers
    [n~_{i-1}, n~_i], the particle stopped at n~_{i-1} included."""
    built = instability_construction(inst.config, inst.a, inst.v)
    out = True
    for i, (segment, basin) in enumerate(zip(built.segments, built.basins, strict=True)):
        wider = segment | ({built.picks[i - 1]} if i else set())
        out = out and basin is not None and wider <= basin
    return out


def block(holes: int, particles: int, periods: int) -> Config:
    """Theorem 4.2's configuration: ``periods`` periods of N holes then M zero particles."""
    return ((HOLE,) * holes + (F(0),) * particles) * periods


def stability_constants(rho: Fraction, a: Fraction, length: int) -> int:
    """Theorem 4.2: A = [((w + 1) rho - 1)/(w - 1) B] for B = ``length``."""
    ww = w(0, a)
    return int(((ww + 1) * rho - 1) / (ww - 1) * length) if ww > 1 else 0


def stability_centres(a: Fraction, v: Fraction, max_sites: int) -> list[tuple[int, int, int]]:
    """(N, M, A) of every block configuration of Theorem 4.2 with B = 2 (N + M) <= max_sites
    (k = 1), gamma_1 < M/(N+M) < gamma_2, A >= 1, that is itself ultimately jammed (the
    proof says it "evidently" is; the spec decides)."""
    out = []
    for period in range(2, max_sites // 2 + 1):
        for m_ in range(1, period):
            rho = F(m_, period)
            if not gamma1(a, v) < rho < gamma2(v):
                continue
            big_a = stability_constants(rho, a, 2 * period)
            centre = block(period - m_, m_, 2)
            if big_a >= 1 and ultimately_jammed(Instance(centre, a, v, "ring")):
                out.append((period - m_, m_, big_a))
    return out


def stability_construction(a: Fraction, v: Fraction, max_sites: int) -> tuple[Instance, ...]:
    """Theorem 4.2's neighbourhood on the ring of length B = 2 (N + M): every admissible
    ring that differs from the block configuration in at most A sites (each changed site set
    to a hole or to a velocity on the grid of multiples of 1/q in [0, v], q the denominator
    of a)."""
    from itertools import combinations, product

    q = a.denominator
    values = (HOLE, *(F(k, q) for k in range(int(v * q) + 1)))
    out: list[Instance] = []
    seen: set[Config] = set()
    for holes, particles, big_a in stability_centres(a, v, max_sites):
        centre = block(holes, particles, 2)
        for count in range(big_a + 1):
            for where in combinations(range(len(centre)), count):
                choices = [[z for z in values if z != centre[i]] for i in where]
                for new in product(*choices):
                    y = list(centre)
                    for i, z in zip(where, new, strict=True):
                        y[i] = z
                    ty = tuple(y)
                    if ty not in seen and is_admissible(ty, v, "ring"):
                        seen.add(ty)
                        out.append(Instance(ty, a, v, "ring"))
    return tuple(out)


def stability(inst: Instance) -> bool:
    """Theorem 4.2 (t:stability): y within A sites of x (in the ring of length B) is again
    ultimately jammed (the proof's aim: infinite life-time jams arbitrarily far right)."""
    return ultimately_jammed(inst)


def growth_construction(a: Fraction, v: Fraction, max_sites: int) -> tuple[Instance, ...]:
    """Section 4, "a single site perturbation ... can create a jam whose length grows
    linearly": free particles (velocity 1) on the even sites 0, 2, ..., 2K and velocity 0 at
    the last of them, the origin of the text, K = 1..12."""
    out = []
    for k in range(1, (max_sites - 1) // 2 + 1):
        x = [HOLE] * (2 * k + 1)
        for i in range(0, 2 * k + 1, 2):
            x[i] = F(1)
        x[2 * k] = F(0)
        out.append(Instance(tuple(x), a, v, "line", (2 * k, 2 * k)))
    return tuple(out)


def linear_growth(inst: Instance) -> bool:
    """ "after each iteration a new particle joins this jam from the left while only once per
    two iterations the leading particle leaves": for t < K each step one particle joins, and
    the leader leaves at every second step."""
    hist = history(inst)
    behind = n_particles(inst.config, 0, len(inst.config) - 1) - 1
    steps = list(zip(hist, hist[1:], strict=False))[:behind]
    leaves = []
    for (s0, j0), (s1, j1) in steps:
        before, after = members(s0, j0), members(s1, j1)
        if len(after - before) != 1:
            return False
        leaves.append(bool(before - after))
    return all(leaves[t] != leaves[t + 1] for t in range(len(leaves) - 1))


def lemma_3_7_construction(a: Fraction, v: Fraction, max_sites: int) -> tuple[Instance, ...]:
    """Lemma 3.8 (l:01--10): holes at sites <= 0, then blocks l_1 = 1 (particles, velocity 0),
    l_2 = w^1 (holes), l_3 = w^(1 + w) (particles), as far as l_3 <= 300 sites; the jam is
    B_3 (the window's site 0 is the paper's site 0, a hole)."""
    ww = w(0, a)
    l1, l2 = 1, ww
    l3 = ww ** (l1 + l2)
    if 1 + l1 + l2 + l3 > max_sites:
        return ()
    x = (HOLE,) + (F(0),) * l1 + (HOLE,) * l2 + (F(0),) * l3
    return (Instance(x, a, v, "line", (1 + l1 + l2, len(x) - 1)),)


def lemma_3_7(inst: Instance) -> bool:
    """ "all particles to the left of this jam lie in x[1, n_k] ... by Theorem 2.1 all these
    particles belong to the basin of attraction of this jam and hence will join it"."""
    from blank_traffic.spec import basin_by_dynamics

    n, m = jam_of(inst)
    left = {i for i in range(n) if inst.config[i] >= 0}
    return left <= set(basin_by_dynamics(inst.config, n, m, inst.a, inst.v))


# --- signed dynamics --------------------------------------------------------------------------


def signed_nonnegative_after(inst: Instance, reading: str) -> int:
    """The number of steps of the signed dynamics after which every velocity is >= 0; at most
    ceil(v/a) + 2 steps are run, and ceil(v/a) + 3 means "not within that" (also when a step
    leaves the admissible configurations, which the literal reading can, docs/ERRATA.md E4)."""
    particles = inst.particles or ()
    limit = ceil(inst.v / inst.a) + 2
    for t in range(limit + 1):
        if all(x >= 0 for _, x in particles):
            return t
        try:
            particles = signed_step(particles, inst.a, inst.v, reading)
        except ModelError:  # the step left X (docs/ERRATA.md E4): never all >= 0
            return limit + 1
    return limit + 1


def signed_nonnegative(reading: str) -> Callable[[Instance], bool]:
    """Section 1: "after a finite time (of order v/a) all particles will start moving in the
    same (positive) direction", finite form: every velocity is >= 0 after at most ceil(v/a)
    steps of the signed dynamics (reading ``reading``)."""

    def holds(inst: Instance) -> bool:
        return signed_nonnegative_after(inst, reading) <= ceil(inst.v / inst.a)

    holds.__name__ = f"signed_nonnegative_{reading}"
    return holds


def signed_adm(reading: str) -> Callable[[Instance], bool]:
    """ "after these corrections the configuration of particles becomes admissible" (e:adm)."""

    def holds(inst: Instance) -> bool:
        particles = inst.particles or ()
        return signed_admissible(signed_step(particles, inst.a, inst.v, reading), inst.v)

    holds.__name__ = f"signed_adm_{reading}"
    return holds


def signed_mass(inst: Instance, bound: int = 2) -> bool:
    """(eq:mass-cons) with velocities of both signs: every segment [lo, hi] of the sites
    involved changes its number of particles by at most 2 (``bound``) in one step."""
    before = inst.particles or ()
    after = signed_step(before, inst.a, inst.v, "figure")
    sites = [i for i, _ in before] + [i for i, _ in after]
    lo_all, hi_all = min(sites, default=0) - 1, max(sites, default=0) + 1

    def count(c: tuple[tuple[int, Fraction], ...], lo: int, hi: int) -> int:
        return sum(1 for i, _ in c if lo <= i <= hi)

    return all(
        abs(count(before, lo, hi) - count(after, lo, hi)) <= bound
        for lo in range(lo_all, hi_all + 1)
        for hi in range(lo, hi_all + 1)
    )


def signed_ok(inst: Instance) -> bool:
    return signed_admissible(inst.particles or (), inst.v)


# --- the registry -----------------------------------------------------------------------------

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


THM_2_1 = (
    "Let v = 1, a <= 1 and let J(0) := x[n, m] with n <= m be a jam. Then its basin of "
    "attraction BA(x[n, m]) is the minimal segment x[k, m], k <= n <= m for which relations "
    "(eq:life-time-h) N_h(x[k, m]) + 1 = W(x[k, m]), (eq:life-cond) x_{k-i} < 1 - ia, i = 1, 2 "
    "hold true ... Moreover, (e:life-time) tau(J) = W(BA(J))"
)
JAM_FORM = (
    f"{LINE_FORM}; one instance per jam x[n, m] of the window; life-time and basin as the spec "
    "computes them (spec.lifetime, docs/ERRATA.md E5)"
)

CLAIMS: tuple[Claim, ...] = (
    Claim(
        id="adm-preservation",
        label="(e:adm-pos), (e:maps)",
        sentence=(
            "Observe that after the application of the map A any configuration becomes admissible "
            "which ensures that the map T preserves the space of admissible configurations X."
        ),
        finite_form=f"{RING_FORM}; {LINE_FORM}; T x is admissible (e:adm-pos)",
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=adm_preserved,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("adm-preservation",),
        batch=ADM_PRESERVATION,
    ),
    Claim(
        id="order-and-collision",
        label="(e:maps) sigma",
        sentence=(
            "In other words all particles in an admissible configuration can be moved in arbitrary "
            "order by the distance equal to the corresponding velocities without collisions."
        ),
        finite_form=f"{RING_FORM}; {LINE_FORM}; sigma x keeps every particle (spec.sigma)",
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=sigma_keeps_particles,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("order-and-collision",),
        batch=ORDER_KEPT,
    ),
    Claim(
        id="mass-conservation",
        label="(eq:mass-cons), Lemma 2.1 (l:inv-den)",
        sentence="For any n, m we have |N_p(x[-n, m]) - N_p((T x)[-n, m])| <= 2",
        finite_form=(
            f"{LINE_FORM}: every segment [lo, hi] with -1 <= lo <= hi <= len(T x); {RING_FORM}: "
            "every segment shorter than the period"
        ),
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=mass_conserved(2),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("mass-conservation",),
    ),
    Claim(
        id="mass-conservation:sharp",
        label="(eq:mass-cons), footnote",
        sentence=(
            "If only nonnegative velocities are considered 1 (instead of 2) would suffice in the "
            "inequality (eq:mass-cons)"
        ),
        finite_form=f"as mass-conservation, with the constant 1 ({LINE_FORM}; {RING_FORM})",
        domain=Domain(boundaries=RING_AND_LINE, a_values=A_SMALL_V2, v_values=V12, max_sites=4),
        holds=mass_conserved(1),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("mass-conservation:sharp",),
    ),
    Claim(
        id="vel-lim",
        label="Lemma 2.2 (l:vel-lim), proof",
        sentence="0 <= (i_+ + L(x, i_+, t)) - (i_- + L(x, i_-, t)) <= i_+ - i_- + w v",
        finite_form=f"{LINE_FORM}; every pair of neighbours, every t <= 2 (len(x) + ceil(v/a))",
        domain=line_domain(A_SMALL_V2, V12, 4, a_ok=lambda a: True, v_ok=lambda v: True, jam=False),
        holds=vel_lim(lambda a, v: w(0, a) * v),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("vel-lim", "vel-lim:v=1"),
    ),
    Claim(
        id="vel-lim-corrected",
        label="Lemma 2.2 (l:vel-lim), w v replaced by ceil(v/a) v (docs/ERRATA.md E10)",
        sentence="0 <= (i_+ + L(x, i_+, t)) - (i_- + L(x, i_-, t)) <= i_+ - i_- + w v, with "
        "ceil(v/a) v in place of w v",
        finite_form=f"{LINE_FORM}; every pair of neighbours, every t <= 2 (len(x) + ceil(v/a))",
        domain=line_domain(A_SMALL_V2, V12, 4, a_ok=lambda a: True, v_ok=lambda v: True, jam=False),
        holds=vel_lim(lambda a, v: ceil(v / a) * v),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("vel-lim-corrected",),
    ),
    Claim(
        id="num-part",
        label="(eq:num-part)",
        sentence="From the definition of the weight function it follows that for k <= m we have "
        "N_p(x[k, m]) = ceil(W(x[k, m])/w).",
        finite_form=f"{JAM_FORM}; every k from -1 to m, m the jam's leader (docs/ERRATA.md E12)",
        domain=line_domain(A_WIDE, V1, 5, a_ok=lambda a: True),
        holds=num_part,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("num-part",),
    ),
    Claim(
        id="thm-2.1",
        label="Theorem 2.1 (t:life-time), (eq:life-time-h), (eq:life-cond), (e:life-time)",
        sentence=THM_2_1,
        finite_form=f"{JAM_FORM}; for k = -infinity BA is the left tail, W(x[0, m])",
        domain=line_domain(max_sites=8),
        holds=theorem_2_1("printed"),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("thm-2.1", "thm-2.1:a<1", "thm-2.1:a<1/2", *grid_checks("thm-2.1")),
        batch=theorem_2_1_path("printed"),
    ),
    Claim(
        id="thm-2.1-shifted-cond",
        label="Theorem 2.1 with (eq:life-cond) shifted: x_{k-1} < 1 - a, x_{k-2} < 1",
        sentence=THM_2_1 + " [with x_{k-1} < 1 - a, x_{k-2} < 1 in place of (eq:life-cond)]",
        finite_form=f"{JAM_FORM}; for k = -infinity BA is the left tail, W(x[0, m])",
        domain=line_domain(max_sites=8),
        holds=theorem_2_1("shifted"),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("thm-2.1-shifted-cond", "thm-2.1-shifted-cond:a<1/2"),
        batch=theorem_2_1_path("shifted"),
    ),
    Claim(
        id="thm-2.1-corrected",
        label="Theorem 2.1 corrected (docs/ERRATA.md E7): basin from late arrival",
        sentence=(
            "tau(J) = W(x[k, m]), k the largest particle site k <= n whose nearest particle q < k "
            "arrives late, N_h(x[q, m]) + w(x_q) > W(x[k, m])"
        ),
        finite_form=JAM_FORM,
        domain=line_domain(max_sites=5),
        holds=theorem_2_1("corrected"),
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("thm-2.1-corrected", *grid_checks("thm-2.1-corrected")),
        batch=theorem_2_1_path("corrected"),
    ),
    Claim(
        id="jam-one-change",
        label="Section 2, after (e:jam-def2)",
        sentence="However, only one such change at a time might happen, and, in particular, a jam "
        "cannot split into several new jams.",
        finite_form=(
            f"{JAM_FORM}; read as: per step at most the leader leaves J(t), at most one particle "
            "joins, every other particle of J(t) stays in J(t+1)"
        ),
        domain=line_domain(),
        holds=jam_one_change,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="jam-one-change:strict",
        label="Section 2, after (e:jam-def2), strict reading",
        sentence="However, only one such change at a time might happen",
        finite_form=(
            f"{JAM_FORM}; read strictly: the leader leaving and a particle joining never happen in "
            "the same step"
        ),
        domain=line_domain(),
        holds=jam_one_change_strict,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="ba-first-hole",
        label="Theorem 2.1, proof",
        sentence=(
            "Thus if k < m then the first site k of x[k, m] is occupied by a hole (i.e. x_k < 0)"
        ),
        finite_form=f"{JAM_FORM}; k by (eq:life-time-h), (eq:life-cond) as printed, when finite",
        domain=line_domain(),
        holds=ba_first_hole,
        engines=("exhaustive", "random"),
    ),
    *(
        Claim(
            id=f"ba-{what}:{cond}",
            label="Theorem 2.1, proof" + ("" if cond == "printed" else f" ({cond} basin)"),
            sentence={
                "shift": "the left boundary of the BA is shifted by 1 position to the right",
                "weight": "since after each iteration of the map T the weight of the BA "
                "decreases by 1",
            }[what],
            finite_form=f"{JAM_FORM}; one step of the jam's life (J(1) not empty), BA by the "
            f"{cond} reading of Theorem 2.1"
            + ("; both ends finite" if what == "shift" else "; left tails as the footnote"),
            domain=line_domain(),
            holds=ba_moves(cond, what),
            engines=("exhaustive", "random", *(("symbolic",) if checks else ())),
            symbolic=checks,
        )
        for what, cond, checks in (
            ("shift", "printed", ()),
            ("weight", "printed", ()),
            ("weight", "corrected", grid_checks("ba-weight:corrected")),
        )
    ),
    Claim(
        id="life-cond-automatic",
        label="Theorem 2.1, proof",
        sentence="Note also that once we have found the solution to the system (eq:life-time-h), "
        "(eq:life-cond) then for all subsequent time steps the inequalities (eq:life-cond) "
        "will be satisfied automatically",
        finite_form=(
            f"{JAM_FORM}; with k the printed basin (finite): x(t)_{{k+t-i}} < 1 - i a, i = 1, 2, "
            "at every t of the jam's life"
        ),
        domain=line_domain(),
        holds=life_cond_automatic,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="leader-once-per-w",
        label="Lemma 3.2 (l:hole-per), proof",
        sentence=(
            "according to the dynamics the leading particle in the jam J is becoming free exactly "
            "once per w time steps"
        ),
        finite_form=(
            f"{JAM_FORM}; while J lives, successive departures of its leader are exactly w apart"
        ),
        domain=line_domain((HALF, THIRD), a_ok=below_one),
        holds=leader_once_per_w,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="hole-per",
        label="Lemma 3.2 (l:hole-per)",
        sentence="Then each hole in x, located originally to the right of J(0), starting from the "
        "moment of time when this hole meets with the particle that was the leading one in "
        "the jam J(0) will start moving periodically by one position to the left exactly once "
        "per w time steps.",
        finite_form=f"{JAM_FORM}; 'never dissolves' read as: for as long as particles of BA(J) "
        "(spec.basin_by_dynamics) are still to pass the hole: its j-th move after the meeting "
        "is at t0 + j w, j < |BA(J)|",
        domain=line_domain((HALF, THIRD), a_ok=below_one, max_sites=4),
        holds=hole_per_w,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="a>=v:no-growth",
        label="Section 1 (Introduction), a >= v",
        sentence="It is known that in the case a >= v the asymptotic behavior is much simpler, in "
        "particular, only free flowing particles or free flowing holes may show up, and, "
        "moreover, traffic jams cannot grow in time.",
        finite_form=f"{JAM_FORM}; |J(t+1)| <= |J(t)| all along the jam's life",
        domain=line_domain((ONE, F(2), F(3, 2)), V12, 4, a_ok=lambda a: True, v_ok=lambda v: True),
        holds=no_growth,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="a>=v:only-free",
        label="Section 1 (Introduction), a >= v",
        sentence="only free flowing particles or free flowing holes may show up",
        finite_form=(
            f"{CYCLE_FORM}; in every state of the eventual cycle all particles have velocity 1 or "
            "every hole has a particle of velocity 1 behind it"
        ),
        domain=Domain(boundaries=RING, a_values=(ONE, F(2), F(3, 2)), v_values=V1, max_sites=6),
        holds=only_free,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="fd",
        label="(e:00), Theorem 3.1 (t:FD), Fig. 3",
        sentence="the limit 'time average velocity' V(x) for an admissible regular configuration x "
        "having a density rho is described by the following multivalued function (e:00)",
        finite_form=(
            f"{CYCLE_FORM}; V(x) is one of the values of FD(rho(x)) (spec.fundamental_diagram)"
        ),
        domain=ring_domain(instance_ok=has_particles, excluded=NO_EMPTY_RING),
        holds=fd_holds,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("fd-branches",),
    ),
    Claim(
        id="ub-free",
        label="Lemma 3.1 (l:ub-free)",
        sentence=(
            "Let v = 1, a <= 1, y in X and let rho_+(y) < gamma_1 := (1 + w v)^{-1}. Then there is "
            "a configuration x in y^ in which only finite life-time jams may be present."
        ),
        finite_form=f"{CYCLE_FORM}; rho < gamma_1 implies not ultimately jammed",
        domain=ring_domain(),
        holds=ub_free,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="vel-jammed",
        label="Lemma 3.3 (l:vel-jammmed)",
        sentence="Let v = 1, a < 1, x in X and let x be an ultimately jammed configuration. Then "
        "|V_pm(x) - (1/rho_mp(x) - 1) w^{-1}| <= (1/rho_mp(x) - 1) Reg(x).",
        finite_form=f"{CYCLE_FORM}; ultimately jammed implies V = (1/rho - 1)/w",
        domain=ring_domain(
            (HALF, THIRD), a_ok=below_one, instance_ok=has_particles, excluded=NO_EMPTY_RING
        ),
        holds=vel_jammed,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="nec-in-many-jams",
        label="Lemma 3.6 (l:nec-in-many-jams)",
        sentence="The assumption in Lemma 3.3 that the configuration x is ultimately jammed ... is "
        "always satisfied if (ineq:vel-low) rho_-(x) > gamma_2 := (1 + v)^{-1}.",
        finite_form=(
            f"{CYCLE_FORM}; rho > gamma_2 implies ultimately jammed (rings with at least one hole: "
            "the full ring has no jam at all, docs/ERRATA.md E16)"
        ),
        domain=ring_domain(instance_ok=has_holes_and_particles, excluded=NO_FULL_RING),
        holds=nec_in_many_jams,
        engines=("exhaustive", "random"),
    ),
    *(
        Claim(
            id=f"thm-3.1{part}",
            label=f"Theorem 3.1 (t:FD) ({part})",
            sentence=text,
            finite_form=f"{CYCLE_FORM}; {form}",
            domain=ring_domain(instance_ok=has_particles, excluded=NO_EMPTY_RING),
            holds=thm_3_1(part),
            engines=("exhaustive", "random"),
        )
        for part, text, form in (
            (
                "a",
                "(a) rho_+(x) < gamma_1 := (1 + w v)^{-1} then V(x) = v",
                "rho < gamma_1 -> V = 1",
            ),
            (
                "b",
                "(b) rho_-(x) > gamma_1 and x is not ultimately jammed (hence rho_-(x) < "
                "gamma_2) then V(x) = v",
                "rho > gamma_1, not ultimately jammed -> V = 1 (as printed: the full ring, "
                "rho = 1, has no jam and V = 0, docs/ERRATA.md E16)",
            ),
            (
                "c",
                "(c) rho_-(x) > gamma_1 and x is ultimately jammed then |V_pm(x) - (1/rho_mp(x) "
                "- 1) w^{-1}| <= (1/rho_mp(x) - 1) Reg(x)",
                "rho > gamma_1, ultimately jammed -> V = (1/rho - 1)/w",
            ),
            (
                "d",
                "(d) rho_-(x) = rho_+(x) = rho(x) > gamma_2 then V(x) = (1/rho(x) - 1) w^{-1}",
                "rho > gamma_2 -> V = (1/rho - 1)/w",
            ),
        )
    ),
    Claim(
        id="thm-3.1b:holes",
        label="Theorem 3.1 (t:FD) (b), rings with a hole (docs/ERRATA.md E16)",
        sentence=(
            "(b) rho_-(x) > gamma_1 and x is not ultimately jammed (hence rho_-(x) < gamma_2) then "
            "V(x) = v [for configurations with holes arbitrarily far right]"
        ),
        finite_form=(
            f"{CYCLE_FORM}; rho > gamma_1, not ultimately jammed -> V = 1, on rings with at least "
            "one hole; 'not ultimately jammed' is decided from the life-times of the jams of x, V "
            "from the cycle, so the check is not 'V = 1 implies V = 1'"
        ),
        domain=ring_domain(instance_ok=has_holes_and_particles, excluded=NO_FULL_RING),
        holds=thm_3_1("b"),
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="lemma-3.8",
        label="Lemma 3.8 (l:01--10), its construction",
        sentence=(
            "the block B_{k+1} corresponds to a jam of length l_{k+1} and ... all particles to the "
            "left of this jam lie in the segment x[1, n_k] ... Therefore by Theorem 2.1 all these "
            "particles belong to the basin of attraction of this jam and hence will join it"
        ),
        finite_form=(
            f"{LINE_FORM}; the construction's first blocks B_1 = 1 particle, B_2 = w holes, B_3 = "
            "w^(1+w) particles (when they fit in max_sites); every particle left of B_3 is in its "
            "basin (spec.basin_by_dynamics)"
        ),
        domain=Domain(
            boundaries=LINE,
            a_values=(HALF, THIRD, F(1, 4)),
            v_values=V1,
            max_sites=90,
            a_ok=below_one,
            v_ok=is_one,
            jam_claim=True,
            construction=lemma_3_7_construction,
        ),
        holds=lemma_3_7,
        engines=("exhaustive",),
    ),
    Claim(
        id="thm-4.1-count",
        label="Theorem 4.1 (t:instability), proof",
        sentence=(
            "by Theorem 2.1 we have N = W(y[n_i - N + 1, n_i]) + [W(y[n_i - N + 1, n_i])/w] = w M "
            "+ M"
        ),
        finite_form=(
            f"{JAM_FORM}; for jams led by a particle of velocity 0, N = m - k + 1 sites and M "
            "particles of the printed basin x[k, m]"
        ),
        domain=line_domain(A_BELOW_1, a_ok=below_one),
        holds=thm_4_1_count,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("thm-4.1-count",),
    ),
    Claim(
        id="thm-4.1",
        label="Theorem 4.1 (t:instability), its construction",
        sentence=(
            "Since tilde n_i is the point of a local maximum, the site tilde n_i is the leading "
            "point of some jam in y. Our claim is that the BA of this jam covers the entire "
            "segment [tilde n_{i-1} + 1, tilde n_i]."
        ),
        finite_form=(
            f"{LINE_FORM}; every free window of the paper's sites 1..L (holes and particles of "
            "velocity 1, so V = 1; leading holes kept, the last site a particle; L = max_sites, "
            "two fewer for a = 1/3, 1/4); the n_i and n~_i of the proof with the local maxima of "
            f"S_{{k,l}} above gamma_1 (spec.constructions.instability_sites); y = x with velocity "
            "0 at every n~_i; for every i, n~_i leads a jam of y whose basin "
            f"(spec.basin_by_dynamics) holds every particle of [n~_{{i-1}} + 1, n~_i]"
        ),
        domain=Domain(
            boundaries=LINE,
            a_values=A_BELOW_1,
            v_values=V1,
            max_sites=16,
            a_ok=below_one,
            v_ok=is_one,
            construction=free_windows,
            fewer_sites=FEWER_4_1,
        ),
        holds=instability,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="thm-4.2",
        label="Theorem 4.2 (t:stability), its block configuration and constants A, B",
        sentence=(
            "Choose positive integers N, M large enough such that gamma_1 < M/(N+M) < gamma_2 and "
            "consider a spatially periodic configuration x whose main period x[1, N+M] consists of "
            "N consecutive holes and M consecutive particles having zero velocities ... A := "
            "[((w+1) rho - 1)/(w - 1) B] ... B := 2k(N+M) ... if a configuration y differs from x "
            "at most at A sites in any segment of length B then y is also regular"
        ),
        finite_form=(
            f"{CYCLE_FORM}; k = 1: every admissible ring of length B = 2(N+M) <= max_sites that "
            "differs from the block configuration x in at most A sites (changed sites on the grid "
            "of multiples of 1/q), x itself ultimately jammed and A >= 1, is ultimately jammed"
        ),
        domain=Domain(
            boundaries=RING,
            a_values=(THIRD, HALF),
            v_values=V1,
            max_sites=10,
            a_ok=below_one,
            v_ok=is_one,
            construction=stability_construction,
        ),
        holds=stability,
        engines=("exhaustive", "random"),
    ),
    Claim(
        id="jam-growth",
        label="Section 4, after Theorem 4.2",
        sentence=(
            "after each iteration a new particle joins this jam from the left while only once per "
            "two iterations the leading particle leaves the jam, which proves its linear growth"
        ),
        finite_form=(
            f"{LINE_FORM}; velocity 1 on the even sites 0..2K, 0 at site 2K (2K + 1 <= max_sites); "
            "for t < K one particle joins per step and the leader leaves at every second step"
        ),
        domain=Domain(
            boundaries=LINE,
            a_values=(HALF,),
            v_values=V1,
            max_sites=25,
            jam_claim=True,
            construction=growth_construction,
        ),
        holds=linear_growth,
        engines=("exhaustive",),
    ),
    *(
        Claim(
            id=f"signed-nonnegative:{reading}",
            label="Section 1, before (e:adm-pos)",
            sentence=(
                "Due to the constant acceleration after a finite time (of order v/a) all particles "
                "will start moving in the same (positive) direction."
            ),
            finite_form="signed configurations (spec.signed_step, reading "
            f"'{reading}') of at most max_sites particles in a window of 2 max_sites sites; "
            "every velocity is >= 0 after at most ceil(v/a) steps",
            domain=Domain(
                boundaries=LINE,
                a_values=(HALF, THIRD, ONE),
                v_values=V12,
                max_sites=2,
                signed=True,
                instance_ok=signed_ok,
            ),
            holds=signed_nonnegative(reading),
            engines=("exhaustive", "random"),
        )
        for reading in ("figure", "literal")
    ),
    *(
        Claim(
            id=f"signed-adm-preservation:{reading}",
            label="(e:adm) after (e:dyn-adm1)-(e:adm-cor2)",
            sentence=(
                "It is straightforward to check that after these corrections the configuration of "
                "particles becomes admissible."
            ),
            finite_form=(
                f"signed configurations (spec.signed_step, reading '{reading}'); the step is "
                "admissible (e:adm)"
            ),
            domain=Domain(
                boundaries=LINE,
                a_values=(HALF, THIRD, ONE),
                v_values=V1,
                max_sites=2,
                signed=True,
                instance_ok=signed_ok,
            ),
            holds=signed_adm(reading),
            engines=("exhaustive", "random", "symbolic"),
            symbolic=(f"signed-adm-preservation:{reading}", f"signed-collision:{reading}"),
        )
        for reading in ("figure", "literal")
    ),
)

CLAIMS += (
    Claim(
        id="mass-conservation:signed",
        label="(eq:mass-cons), footnote: velocities of both signs",
        sentence=(
            "but in order to be valid in the original setting with velocities of both signs we put "
            "2 here"
        ),
        finite_form=(
            "signed configurations (spec.signed_step, reading 'figure'); every segment of the "
            "sites involved changes its number of particles by at most 2"
        ),
        domain=Domain(
            boundaries=LINE,
            a_values=(HALF, THIRD, ONE),
            v_values=V1,
            max_sites=2,
            signed=True,
            instance_ok=signed_ok,
        ),
        holds=signed_mass,
        engines=("exhaustive", "random", "symbolic"),
        symbolic=("mass-conservation:signed",),
    ),
)


# --- what counts as a real test, and the sensitivity variants (issue 18, section 3) ---------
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


def two_departures(inst: Instance) -> bool:
    return len(departures(inst)) >= 2


def holes_to_pass(inst: Instance) -> bool:
    """BA(J) holds two particles or more and a hole lies right of J: some hole must move
    twice after meeting the leader."""
    from blank_traffic.spec import basin_by_dynamics

    n, m = jam_of(inst)
    count = len(basin_by_dynamics(inst.config, n, m, inst.a, inst.v))
    return count >= 2 and any(z < 0 for z in inst.config[m + 1 :])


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


def not_a_centre(inst: Instance) -> bool:
    """y differs from the block configuration (which is jammed by construction)."""
    size = len(inst.config)
    return all(
        block(h, p, 2) != inst.config
        for h, p, _ in stability_centres(inst.a, inst.v, size)
        if 2 * (h + p) == size
    )


def negative_velocity(inst: Instance) -> bool:
    return any(z < 0 for _, z in inst.particles or ())


def both(*predicates: Callable[[Instance], bool]) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        return all(p(inst) for p in predicates)

    return holds


def everything(_: Instance) -> bool:
    return True


# the variants' predicates


def theorem_2_1_plus_one(cond: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        n, m = jam_of(inst)
        return (
            lifetime(inst.config, n, m, inst.a) == basin_weight(inst.config, n, m, inst.a, cond) + 1
        )

    return holds


def num_part_floor(inst: Instance) -> bool:
    _, m = jam_of(inst)
    ww = w(0, inst.a)
    return all(
        n_particles(inst.config, k, m) == weight(inst.config, k, m, inst.a) // ww
        for k in range(-1, m + 1)
    )


def jam_never_changes(inst: Instance) -> bool:
    hist = history(inst)
    return all(
        members(s0, j0) == members(s1, j1)
        for (s0, j0), (s1, j1) in zip(hist, hist[1:], strict=False)
    )


def ba_first_two_holes(inst: Instance) -> bool:
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    return k is None or k == m or (at(inst.config, k) < 0 and at(inst.config, k + 1) < 0)


def strict_decrease(inst: Instance) -> bool:
    lengths = [j[1] - j[0] + 1 for _, j in history(inst)]
    return all(b < a for a, b in zip(lengths, lengths[1:], strict=False))


def only_free_particles(inst: Instance) -> bool:
    return all(all(z >= 1 for z in s if z >= 0) for s in cycle(inst))


def fd_lower_only(inst: Instance) -> bool:
    rho = density(inst.config)
    return ring_velocity(inst) == min(inst.v, (1 / rho - 1) / w(0, inst.a))


def lower_branch_w_plus_one(inst: Instance) -> Fraction:
    return (1 / density(inst.config) - 1) / (w(0, inst.a) + 1)


def thm_3_1_variant(part: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        rho, g1, g2 = density(inst.config), gamma1(inst.a, inst.v), gamma2(inst.v)
        if part == "a":  # gamma_1 replaced by gamma_2
            return rho >= g2 or ring_velocity(inst) == inst.v
        if part == "b":  # conclusion strengthened: no particle below v at t = 0
            return not (rho > g1 and not ultimately_jammed(inst)) or not not_free(inst)
        if part == "c":  # w replaced by w + 1
            return not (rho > g1 and ultimately_jammed(inst)) or ring_velocity(
                inst
            ) == lower_branch_w_plus_one(inst)
        return rho < g2 or ring_velocity(inst) == lower_branch(inst)  # > made >=

    return holds


def lemma_3_8_negated(inst: Instance) -> bool:
    from blank_traffic.spec import basin_by_dynamics

    n, m = jam_of(inst)
    left = {i for i in range(n) if inst.config[i] >= 0}
    return not left & set(basin_by_dynamics(inst.config, n, m, inst.a, inst.v))


def thm_4_1_count_plus_one(inst: Instance) -> bool:
    n, m = jam_of(inst)
    k = basin(inst.config, n, m, inst.a, "printed")
    if k is None or inst.config[m] != 0:
        return True
    count = n_particles(inst.config, k, m)
    return m - k + 1 == w(0, inst.a) * count + count + 1


def stability_same_velocity(inst: Instance) -> bool:
    return ultimately_jammed(inst) and ring_velocity(inst) == lower_branch(inst)


def growth_every_step(inst: Instance) -> bool:
    hist = history(inst)
    behind = n_particles(inst.config, 0, len(inst.config) - 1) - 1
    steps = list(zip(hist, hist[1:], strict=False))[:behind]
    return all(bool(members(s0, j0) - members(s1, j1)) for (s0, j0), (s1, j1) in steps)


def signed_one_step_sooner(reading: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        return signed_nonnegative_after(inst, reading) <= ceil(inst.v / inst.a) - 1

    return holds


def signed_adm_and_nonnegative(reading: str) -> Callable[[Instance], bool]:
    def holds(inst: Instance) -> bool:
        after = signed_step(inst.particles or (), inst.a, inst.v, reading)
        return signed_admissible(after, inst.v) and all(z >= 0 for _, z in after)

    return holds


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

#: claim id -> (nonvacuous, variant)
SENSITIVITY: dict[str, tuple[Callable[[Instance], bool], Variant]] = {
    "adm-preservation": (
        crowded,
        Variant(
            name="margin+1",
            kind=OFF_BY_ONE,
            text="T x satisfies i + [x_i] + 1 < i_+ (one more site)",
            holds=lambda i: admissible_with_margin(
                step(i.config, i.a, i.v, i.boundary), i.boundary
            ),
        ),
    ),
    "order-and-collision": (
        crowded,
        Variant(
            name="move+1",
            kind=OFF_BY_ONE,
            text="every particle can be moved rear first by [x_i] + 1 sites "
            "without collision (i + [x_i] + 1 < i_+)",
            holds=lambda i: admissible_with_margin(i.config, i.boundary),
        ),
    ),
    "mass-conservation": (
        some_particle_moves,
        Variant(
            name="bound-0",
            kind=OFF_BY_ONE,
            text="the bound 2 replaced by 0 (the sharp bound 1 holds: mass-conservation:sharp)",
            holds=mass_conserved(0),
        ),
    ),
    "mass-conservation:sharp": (
        some_particle_moves,
        Variant(
            name="bound-0",
            kind=OFF_BY_ONE,
            text="the bound 1 replaced by 0",
            holds=mass_conserved(0),
        ),
    ),
    "vel-lim": (
        two_particles,
        Variant(
            name="bound-1",
            kind=OFF_BY_ONE,
            text="w v replaced by w v - 1",
            holds=vel_lim(lambda a, v: w(0, a) * v - 1),
        ),
    ),
    "vel-lim-corrected": (
        two_particles,
        Variant(
            name="bound-1",
            kind=OFF_BY_ONE,
            text="ceil(v/a) v replaced by ceil(v/a) v - 1",
            holds=vel_lim(lambda a, v: ceil(v / a) * v - 1),
        ),
    ),
    "num-part": (
        lambda i: n_particles(i.config, 0, jam_of(i)[1]) >= 2,
        Variant(
            name="floor",
            kind=OFF_BY_ONE,
            text="ceil(W/w) replaced by floor(W/w)",
            holds=num_part_floor,
        ),
    ),
    **{
        cid: (
            particle_behind,
            Variant(
                name="tau+1",
                kind=OFF_BY_ONE,
                text="tau(J) = W(BA(J)) + 1",
                holds=theorem_2_1_plus_one(cond),
            ),
        )
        for cid, cond in (
            ("thm-2.1", "printed"),
            ("thm-2.1-shifted-cond", "shifted"),
            ("thm-2.1-corrected", "corrected"),
        )
    },
    "jam-one-change": (
        lives_a_step,
        Variant(
            name="strict",
            kind=STRONGER,
            text="the leader leaving and a particle joining never happen in "
            "the same step (jam-one-change:strict, docs/ERRATA.md E15)",
            holds=jam_one_change_strict,
        ),
    ),
    "jam-one-change:strict": (
        lives_a_step,
        Variant(
            name="no-change",
            kind=STRONGER,
            text="no particle leaves or joins in any step",
            holds=jam_never_changes,
        ),
    ),
    "ba-first-hole": (
        basin_inside,
        Variant(
            name="two-holes",
            kind=OFF_BY_ONE,
            text="the first two sites k, k + 1 of x[k, m] are holes",
            holds=ba_first_two_holes,
        ),
    ),
    "ba-shift:printed": (
        both(lives_a_step, basin_inside),
        Variant(
            name="shift-2",
            kind=OFF_BY_ONE,
            text="shifted by 2 positions",
            holds=ba_moves("printed", "shift", 2),
        ),
    ),
    "ba-weight:printed": (
        lives_a_step,
        Variant(
            name="weight-2",
            kind=OFF_BY_ONE,
            text="the weight decreases by 2",
            holds=ba_moves("printed", "weight", 2),
        ),
    ),
    "ba-weight:corrected": (
        lives_a_step,
        Variant(
            name="weight-2",
            kind=OFF_BY_ONE,
            text="the weight decreases by 2",
            holds=ba_moves("corrected", "weight", 2),
        ),
    ),
    "life-cond-automatic": (
        both(lives_a_step, basin_inside),
        Variant(
            name="i<=3",
            kind=ADDED,
            text="the inequalities for i = 1, 2, 3",
            holds=lambda i: life_cond_automatic(i, (1, 2, 3)),
        ),
    ),
    "leader-once-per-w": (
        two_departures,
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="departures w + 1 apart",
            holds=lambda i: leader_once_per_w(i, 1),
        ),
    ),
    "hole-per": (
        holes_to_pass,
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="the hole moves once per w + 1 steps",
            holds=lambda i: hole_per_w(i, 1),
        ),
    ),
    "a>=v:no-growth": (
        both(lives_a_step, particle_behind),
        Variant(
            name="strict",
            kind=STRICT,
            text="|J(t+1)| < |J(t)|",
            holds=strict_decrease,
        ),
    ),
    "a>=v:only-free": (
        both(has_holes_and_particles, not_free),
        Variant(
            name="particles-only",
            kind=DROPPED,
            text="only free flowing particles (the free holes dropped): "
            "every particle has velocity 1 in every state of the cycle",
            holds=only_free_particles,
        ),
    ),
    "fd": (
        both(has_particles, not_free),
        Variant(
            name="no-upper",
            kind=DROPPED,
            text="the indicator term dropped: V = min{v, (1/rho - 1)/w}",
            holds=fd_lower_only,
            enlarged=RING_ENLARGED,
        ),
    ),
    "ub-free": (
        both(rho_below_gamma1, not_free),
        Variant(
            name="gamma2",
            kind=MOVED,
            text="rho < gamma_2 (in place of gamma_1) implies not ultimately jammed",
            holds=lambda i: density(i.config) >= gamma2(i.v) or not ultimately_jammed(i),
            enlarged=ring_enlarged("the full ring was searched already"),
        ),
    ),
    "vel-jammed": (
        ultimately_jammed,
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="V = (1/rho - 1)/(w + 1)",
            holds=lambda i: (
                not ultimately_jammed(i) or ring_velocity(i) == lower_branch_w_plus_one(i)
            ),
            enlarged=RING_ENLARGED,
        ),
    ),
    "nec-in-many-jams": (
        rho_above_gamma2,
        Variant(
            name=">=",
            kind=LOOSE,
            text="rho >= gamma_2 implies ultimately jammed",
            holds=lambda i: density(i.config) < gamma2(i.v) or ultimately_jammed(i),
            enlarged=RING_ENLARGED_HOLES,
        ),
    ),
    "thm-3.1a": (
        both(rho_below_gamma1, not_free),
        Variant(
            name="gamma2",
            kind=MOVED,
            text="rho < gamma_2 (in place of gamma_1) -> V = 1 (rho <= gamma_1 "
            "would survive: both branches meet there, V = 1)",
            holds=thm_3_1_variant("a"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "thm-3.1b": (
        both(rho_above_gamma1, lambda i: not ultimately_jammed(i), not_free),
        Variant(
            name="free-at-0",
            kind=STRONGER,
            text="not ultimately jammed -> x has no particle slower than v at t = 0",
            holds=thm_3_1_variant("b"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "thm-3.1b:holes": (
        both(rho_above_gamma1, lambda i: not ultimately_jammed(i), not_free),
        Variant(
            name="free-at-0",
            kind=STRONGER,
            text="not ultimately jammed -> x has no particle slower than v at "
            "t = 0 (killed only by rings whose jams all dissolve)",
            holds=thm_3_1_variant("b"),
            enlarged=RING_ENLARGED_HOLES,
        ),
    ),
    "thm-3.1c": (
        both(rho_above_gamma1, ultimately_jammed),
        Variant(
            name="w+1",
            kind=OFF_BY_ONE,
            text="V = (1/rho - 1)/(w + 1)",
            holds=thm_3_1_variant("c"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "thm-3.1d": (
        rho_above_gamma2,
        Variant(
            name=">=",
            kind=LOOSE,
            text="rho >= gamma_2 -> V = (1/rho - 1)/w",
            holds=thm_3_1_variant("d"),
            enlarged=RING_ENLARGED,
        ),
    ),
    "lemma-3.8": (
        particle_behind,
        Variant(
            name="negated",
            kind="conclusion negated (two instances, the construction has no free parameter)",
            text="no particle left of B_3 is in its basin",
            holds=lemma_3_8_negated,
        ),
    ),
    "thm-4.1-count": (
        leader_at_rest_with_basin,
        Variant(name="N+1", kind=OFF_BY_ONE, text="N = w M + M + 1", holds=thm_4_1_count_plus_one),
    ),
    "thm-4.1": (
        instability_nontrivial,
        Variant(
            name="left-end-1",
            kind=OFF_BY_ONE,
            text="the BA covers [n~_{i-1}, n~_i] (the particle stopped at n~_{i-1} too)",
            holds=instability_one_site_more,
            enlarged=(
                "free windows of up to 16 sites (14 at a = 1/3, 1/4) from the paper's site 1, were "
                "windows of up to 7 sites starting with a particle, where n_1 was always the first "
                "site (nonvacuous 0); the variant is refuted at 3 sites"
            ),
        ),
    ),
    "thm-4.2": (
        not_a_centre,
        Variant(
            name="same-V",
            kind=STRONGER,
            text="y is ultimately jammed with V(y) = (1/rho(y) - 1)/w",
            holds=stability_same_velocity,
        ),
    ),
    "jam-growth": (
        lambda i: len(i.config) >= 5,
        Variant(
            name="every-step",
            kind=OFF_BY_ONE,
            text="the leader leaves at every step (once per 1, not 2)",
            holds=growth_every_step,
        ),
    ),
    **{
        f"signed-nonnegative:{r}": (
            negative_velocity,
            Variant(
                name="steps-1",
                kind=OFF_BY_ONE,
                text="after at most ceil(v/a) - 1 steps",
                holds=signed_one_step_sooner(r),
            ),
        )
        for r in ("figure", "literal")
    },
    **{
        f"signed-adm-preservation:{r}": (
            negative_velocity,
            Variant(
                name="nonnegative",
                kind=STRONGER,
                text="the step is admissible and every velocity is >= 0",
                holds=signed_adm_and_nonnegative(r),
            ),
        )
        for r in ("figure", "literal")
    },
    "mass-conservation:signed": (
        negative_velocity,
        Variant(
            name="bound-1",
            kind=OFF_BY_ONE,
            text="the bound 2 replaced by 1 (the nonnegative case's)",
            holds=lambda i: signed_mass(i, 1),
        ),
    ),
}

CLAIMS = tuple(
    replace(c, nonvacuous=SENSITIVITY[c.id][0], variant=SENSITIVITY[c.id][1])
    if c.id in SENSITIVITY
    else c
    for c in CLAIMS
)

BY_ID: dict[str, Claim] = {c.id: c for c in CLAIMS}

#: Statements with no finite form, and why (docs/CLAIMS.md lists them).
NO_FINITE_FORM: tuple[tuple[str, str], ...] = (
    (
        "Lemma 3.4 (l:reg-necessity) and Corollary 3.5",
        "they need Reg(x) > 0, i.e. defects growing linearly along infinitely many holes; every "
        "space-periodic configuration is regular and a finite window has no infinite life-time "
        "jam, so no finite configuration satisfies the hypothesis",
    ),
    (
        "Lemma 3.7 (l:reg-prop) (a)-(c)",
        "Reg-bar(x) = limsup |G_k|/m_k over infinitely many gaps between infinite life-time jams; "
        "on a ring |G_k| is bounded while m_k grows, so Reg-bar = Reg = 0 and (a)-(c) hold "
        "trivially; a finite window has no infinite life-time jam",
    ),
    (
        "Lemma 4.1 (l:reg-density)",
        "a limit along the blocks of an infinite configuration with a density; on a ring block "
        "lengths are bounded (the limit is 0 trivially) and no finite window can contradict a "
        "limit",
    ),
    (
        "Lemma 3.6 (l:nec-in-many-jams), first part ('is a necessary one')",
        "a statement about which hypotheses a proof needs, not about configurations",
    ),
    (
        "Lemma 3.8 (l:01--10), its conclusion rho_- = 0, rho_+ = 1, V_- = 0, V_+ = 1",
        "lower and upper limits along blocks of lengths w^(n_k), the fourth block already has "
        "w^(1 + w + w^(1+w)) sites; the construction's jam claim is checked (lemma-3.8)",
    ),
    (
        "Appendix (a), (b) on the segments I_i(t)",
        "the segments lie between jams with infinite life-times; on the line every jam dissolves "
        "and the spec tracks jams J(t) on the line only (spec.jam_history), so there is no jam "
        "J_i(t) on a ring to follow",
    ),
    (
        "Lemma 2.1 (l:inv-den), rho_pm(T x) = rho_pm(x)",
        "a limit of densities of x[1, n]; its finite content is (eq:mass-cons), checked as "
        "mass-conservation",
    ),
)


def iter_claims() -> Iterator[Claim]:
    yield from CLAIMS
