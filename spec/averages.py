"""Sections 2-3: densities (e:den-fin), distances L(x, i, t), space and time average
velocities, the critical densities gamma_1, gamma_2 and the fundamental diagram (e:00)."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from math import floor, gcd

from .errors import ClaimViolation, ModelError
from .jams import count_particles, w
from .limits import (
    MAX_MEMORY,
    SPEC_MAX_UPDATES,
    SPEC_QUICK_UPDATES,
    check_memory,
    check_work,
    count_text,
)
from .model import (
    as_config,
    check_admissible,
    check_boundary,
    check_site,
    check_steps,
    particle_sites,
    state_bytes,
    step_unchecked,
)
from .notation import Config
from .params import RationalLike, positive, shown, to_fraction, whole


def density(x: Sequence[object], n: int | None = None, m: int | None = None) -> Fraction:
    """(e:den-fin) rho(x[n, m]) = N_p(x[n, m]) / (m - n + 1); by default the whole tuple."""
    config = as_config(x)
    lo = 0 if n is None else check_site(n, "n")
    hi = len(config) - 1 if m is None else check_site(m, "m")
    if hi < lo:
        raise ModelError(f"segment x[{lo}, {hi}] is empty; the density needs n <= m")
    return Fraction(count_particles(config, lo, hi), hi - lo + 1)


def travel(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    steps: int = 1,
    boundary: str = "ring",
    *,
    max_work: int | None = None,
) -> tuple[int, ...]:
    """L(x, i, t) for t = ``steps``: the distance each particle covers, in initial site order.

    Each particle moves by the integer part of its own velocity ((e:maps), sigma), so its
    distance is the sum of those parts along the orbit.  The run costs ``steps`` x L site
    updates; beyond ``max_work`` (default ``limits.SPEC_MAX_UPDATES``, a few seconds of spec time)
    it is refused before the first step, with the estimate.
    """
    check_boundary(boundary)
    count = check_steps(steps)
    acc, vmax = positive(a, "a"), positive(v, "v")
    state = check_admissible(x, vmax, boundary)
    what = f"travel: {shown(count)} steps of {len(state)} sites"
    check_work(count * max(1, len(state)), what, max_work)
    return distances(state, acc, vmax, count, boundary)


def distances(
    state: Config, acc: Fraction, vmax: Fraction, count: int, boundary: str
) -> tuple[int, ...]:
    """The loop of ``travel`` on checked arguments (no work limit: the caller bounds it)."""
    owner = {site: r for r, site in enumerate(particle_sites(state))}
    covered = [0] * len(owner)
    for _ in range(count):
        moved = {}
        for site, rank in owner.items():
            d = floor(state[site])
            covered[rank] += d
            moved[(site + d) % len(state) if boundary == "ring" else site + d] = rank
        owner = moved
        state = step_unchecked(state, acc, vmax, boundary)
    return tuple(covered)


def space_average_velocity(x: Sequence[object]) -> Fraction:
    """V^space over the whole window or ring: the mean of [x_i] over the particles."""
    config = as_config(x)
    moves = [floor(xi) for xi in config if xi >= 0]
    if not moves:
        raise ModelError("the configuration has no particles; V^space needs at least one")
    return Fraction(sum(moves), len(moves))


def time_average_velocity(
    x: Sequence[object],
    a: RationalLike,
    v: RationalLike = 1,
    *,
    max_steps: int | None = None,
    max_memory: int | None = None,
) -> Fraction:
    """lim L(x, i, t)/t on a ring, exactly; checked equal for every particle (Lemma 2.2).

    The orbit of a ring is eventually periodic: x(t0 + p) = x(t0).  Over one period the
    particles advance r L sites in all, so particle i then stands where particle i + r
    stood; after K = N / gcd(N, r) periods every particle has covered K r L / N sites.

    Every visited state is kept until one repeats, at most ``max_steps`` of them (default
    ``limits.SPEC_MAX_UPDATES // L``, and no more than ``limits.MAX_MEMORY`` holds); a ModelError
    says so when the orbit has not repeated by then.  With an explicit ``max_steps``
    keeping them must fit in ``max_memory`` bytes (default ``limits.MAX_MEMORY``),
    checked before the first step.

    The search costs about L site updates a step, and its length grows with the
    denominator of a: a particle at rest needs ceil(v / a) steps to reach v, so a ring
    that starts from rest has a transient of that order.  When ceil(v / a) alone exceeds
    the default cap, the default search stops after ``limits.SPEC_QUICK_UPDATES`` site updates
    (well under a second) instead of spending the whole cap on an orbit that is not
    expected to repeat within it, and the refusal says so; pass ``max_steps`` to search
    as far as it needs.  (The paper's examples, a = 1/2 on rings of a few dozen sites,
    are far from either cap.)
    """
    acc, vmax = positive(a, "a"), positive(v, "v")
    state = check_admissible(x, vmax, "ring")
    count = len(particle_sites(state))
    if count == 0:
        raise ModelError("the ring has no particles; the time average velocity needs one")
    per_state = state_bytes(state) + 100  # the tuple and its dict entry
    rest = -(-vmax // acc)  # ceil(v / a): the steps from rest to v
    if max_steps is None:  # by default the cap also keeps the table within MAX_MEMORY
        default = max(1, min(SPEC_MAX_UPDATES // len(state), MAX_MEMORY // per_state))
        cap = default if rest <= default else min(default, max(1, SPEC_QUICK_UPDATES // len(state)))
    else:
        default = max(1, SPEC_MAX_UPDATES // len(state))
        cap = whole(max_steps, "max_steps", least=1)
        check_memory(cap * per_state, f"time_average_velocity: {cap} states", max_memory)
    seen: dict[Config, int] = {}
    t = 0
    while state not in seen:
        if t >= cap:
            slow = (
                f"; at a = {acc} a particle needs ceil(v/a) = {count_text(rest)} steps to "
                "reach v from rest, more than the default cap"
                if max_steps is None and rest > default
                else ""
            )
            raise ModelError(
                f"max_steps: the orbit did not repeat within {cap} steps (default "
                f"SPEC_MAX_UPDATES // L = {default}){slow}; pass a larger max_steps"
            )
        seen[state] = t
        state = step_unchecked(state, acc, vmax, "ring")
        t += 1
    period = t - seen[state]
    total = sum(distances(state, acc, vmax, period, "ring"))
    if total % len(state):
        raise ClaimViolation(f"over a period the particles covered {total}, not a multiple of L")
    r = total // len(state)
    periods = count // gcd(count, r)  # gcd(N, 0) = N: one period when no one moves
    covered = set(distances(state, acc, vmax, periods * period, "ring"))
    if len(covered) != 1:
        raise ClaimViolation(f"Lemma 2.2: particles covered different distances {covered}")
    return Fraction(covered.pop(), periods * period)


def gamma1(a: RationalLike, v: RationalLike = 1) -> Fraction:
    """Lemma 3.1: gamma_1 = (1 + w v)^{-1}, w = ceil(1/a)."""
    return 1 / (1 + w(0, a) * positive(v, "v"))


def gamma2(v: RationalLike = 1) -> Fraction:
    """(ineq:vel-low): gamma_2 = (1 + v)^{-1}."""
    return 1 / (1 + positive(v, "v"))


def fundamental_diagram(
    rho: RationalLike, a: RationalLike, v: RationalLike = 1
) -> frozenset[Fraction]:
    """(e:00) FD(rho) = min{v, (1/rho - 1)/w}, together with v where gamma_1 <= rho <= gamma_2.

    The indicator term contributes v on [gamma_1, gamma_2] and nothing elsewhere (read
    literally, 1_[..](rho) v would add the velocity 0 outside; docs/ERRATA.md, E9).
    """
    density_ = to_fraction(rho, "rho")
    vmax = positive(v, "v")
    if not 0 <= density_ <= 1:
        raise ModelError(f"rho must lie in [0, 1], got {density_}")
    lower = vmax if density_ == 0 else min(vmax, (1 / density_ - 1) / w(0, a))
    upper = {vmax} if gamma1(a, vmax) <= density_ <= gamma2(vmax) else set()
    return frozenset({lower, *upper})
