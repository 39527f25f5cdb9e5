"""Section 4 (s:stability) of the paper: Theorem 4.1 (t:instability) and its construction,
Theorem 4.2 (t:stability) and its block configuration, the jam that grows linearly."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from blank_traffic.paper.claims import (
    Claim,
    Domain,
    Instance,
    Variant,
)
from blank_traffic.spec import (
    HOLE,
    Config,
    gamma1,
    gamma2,
    is_admissible,
    jams,
    n_particles,
    w,
)

from .common import (
    A_BELOW_1,
    CYCLE_FORM,
    HALF,
    JAM_FORM,
    LINE,
    LINE_FORM,
    OFF_BY_ONE,
    RING,
    STRONGER,
    THIRD,
    V1,
    F,
    basin,
    below_one,
    history,
    is_one,
    jam_of,
    leader_at_rest_with_basin,
    line_domain,
    lower_branch,
    members,
    ring_velocity,
    ultimately_jammed,
    with_sensitivity,
)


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
    for i, (segment, ba) in enumerate(zip(built.segments, built.basins, strict=True)):
        wider = segment | ({built.picks[i - 1]} if i else set())
        out = out and ba is not None and wider <= ba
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


def not_a_centre(inst: Instance) -> bool:
    """y differs from the block configuration (which is jammed by construction)."""
    size = len(inst.config)
    return all(
        block(h, p, 2) != inst.config
        for h, p, _ in stability_centres(inst.a, inst.v, size)
        if 2 * (h + p) == size
    )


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


CLAIMS: tuple[Claim, ...] = (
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
)

#: claim id -> (nonvacuous, variant)
SENSITIVITY: dict[str, tuple[Callable[[Instance], bool], Variant]] = {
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
}
CLAIMS = with_sensitivity(CLAIMS, SENSITIVITY)
