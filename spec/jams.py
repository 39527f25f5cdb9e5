"""Section 2: jams (e:jam-def1)-(e:jam-def2), weights (e:weight), (eq:weight-seg), life-times
(e:life-def) and basins of attraction (Theorem 2.1, (eq:life-time-h), (eq:life-cond)).

Segments x[n, m] are read on the line: the tuple is the window of Z from site 0 and every
other site is a hole, so n may be negative.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from math import ceil

from .errors import ModelError
from .limits import SPEC_MAX_UPDATES
from .model import (
    as_config,
    check_admissible,
    check_boundary,
    check_site,
    check_steps,
    entries,
    particle_sites,
    step_unchecked,
)
from .notation import HOLE, Config
from .params import RationalLike, positive, to_fraction

JamSegment = tuple[int, int]


def at(x: Config, i: int) -> Fraction:
    """x_i on the line: a hole outside the window."""
    return x[i] if 0 <= i < len(x) else HOLE


def w(z: RationalLike, a: RationalLike) -> int:
    """(e:weight) w(z) = ceil((1 - z)/a) if z >= 0, else 0; w(0) is the paper's w = ceil(1/a)."""
    acc = positive(a, "a")
    zz = to_fraction(z, "z")
    return ceil((1 - zz) / acc) if zz >= 0 else 0


def count_particles(x: Config, n: int, m: int) -> int:
    """N_p(x[n, m]) on a configuration already read: only the window's sites can hold one."""
    return sum(1 for i in range(max(n, 0), min(m, len(x) - 1) + 1) if x[i] >= 0)


def n_particles(x: Sequence[object], n: int, m: int) -> int:
    """N_p(x[n, m]) (e:den-fin), x read on the line; zero for an empty segment (m < n)."""
    return count_particles(as_config(x), check_site(n, "n"), check_site(m, "m"))


def n_holes(x: Sequence[object], n: int, m: int) -> int:
    """N_h(x[n, m]): the number of holes in the segment, x read on the line."""
    lo, hi = check_site(n, "n"), check_site(m, "m")
    return max(0, hi - lo + 1) - count_particles(as_config(x), lo, hi)


def segment_weight(x: Config, n: int, m: int, acc: Fraction) -> int:
    """(eq:weight-seg) W(x[n, m]) on a configuration already read, n <= m."""
    return w(0, acc) * count_particles(x, n, m - 1) + w(at(x, m), acc)


def weight(x: Sequence[object], n: int, m: int, a: RationalLike) -> int:
    """(eq:weight-seg) W(x[n, m]) = w N_p(x[n, m-1]) + w(x_m), for n <= m."""
    config = as_config(x)
    lo, hi = check_site(n, "n"), check_site(m, "m")
    if lo > hi:
        raise ModelError(f"segment x[{lo}, {hi}] is empty; W needs n <= m")
    return segment_weight(config, lo, hi, positive(a, "a"))


def is_jam_site(z: Fraction) -> bool:
    """(e:jam-def1): 0 <= x_i < 1."""
    return 0 <= z < 1


def jams(x: Sequence[object], boundary: str = "line") -> tuple[JamSegment, ...]:
    """(e:jam-def1)-(e:jam-def2): all (n, m) with 0 <= x_i < 1 on [n, m], x_{n-1} < 0,
    |x_{m+1}| >= 1.  On a ring n is in 0..L-1 and m = n + length - 1 may pass L - 1.

    The walk right from n needs no bound: it stops at a hole, and there is one before
    n + L - 1 (on the ring that site is n - 1, a hole; on the line every site past the
    window is one)."""
    check_boundary(boundary)
    config = as_config(x)
    size = len(config)

    def site(i: int) -> Fraction:
        return config[i % size] if boundary == "ring" else at(config, i)

    found = []
    for n in range(size):
        if not (is_jam_site(site(n)) and site(n - 1) < 0):
            continue
        m = n
        while is_jam_site(site(m + 1)):
            m += 1
        if abs(site(m + 1)) >= 1:
            found.append((n, m))
    return tuple(found)


def check_jam(x: Config, n: object, m: object) -> tuple[int, int]:
    """(n, m) when x[n, m] is a jam of x on the line, (e:jam-def1)-(e:jam-def2)."""
    lo, hi = check_site(n, "n"), check_site(m, "m")
    found = jams(x, "line")
    if (lo, hi) not in found:
        raise ModelError(
            f"x[{lo}, {hi}] is not a jam (e:jam-def1)-(e:jam-def2); the jams here are {list(found)}"
        )
    return lo, hi


def lifetime_bound(m: int, a: Fraction) -> int:
    """For v >= 1, J(t) outlives no more than w (m + 1) steps: its leading particle reaches
    velocity 1 within w steps (nothing blocks it), so m(t) drops by one at least every w
    steps, and no particle on the line is ever left of site 0."""
    return w(0, a) * (m + 1)


def jam_history(
    x: Sequence[object], n: int, m: int, a: RationalLike, v: RationalLike, horizon: int
) -> Iterator[tuple[Config, JamSegment]]:
    """(x(t), J(t)) for t = 0, 1, ... while J(t) is not empty, at most up to t = horizon.

    J(t) is tracked as in the proof of Theorem 2.1: J(t+1) is the jam whose leading
    particle is at m(t) while that particle's velocity stays below 1, and otherwise at
    m(t) - 1, whichever particle is there (docs/ERRATA.md, E5).  The arguments are checked
    here, before the first pair is asked for.
    """
    acc, vmax = positive(a, "a"), positive(v, "v")
    limit = check_steps(horizon, "horizon")
    state = check_admissible(x, vmax, "line")
    _, lead = check_jam(state, n, m)
    return follow_jam(state, lead, acc, vmax, limit)


def follow_jam(
    state: Config, lead: int, acc: Fraction, vmax: Fraction, horizon: int
) -> Iterator[tuple[Config, JamSegment]]:
    """The loop of ``jam_history`` on checked arguments; ``lead`` is m(0)."""
    for _t in range(horizon + 1):
        start = lead
        while is_jam_site(at(state, start - 1)):
            start -= 1
        yield state, (start, lead)
        state = step_unchecked(state, acc, vmax, "line")
        if not is_jam_site(state[lead]):
            lead -= 1
            if not is_jam_site(at(state, lead)):
                return


def lifetime(
    x: Sequence[object],
    n: int,
    m: int,
    a: RationalLike,
    v: RationalLike = 1,
    horizon: int | None = None,
) -> int | None:
    """The life-time of the jam J = x[n, m] (e:life-def), boundary "line": the number of
    applications of T after which J(t) is empty, i.e. min{t : |J(t)| = 0}.

    This is the reading Theorem 2.1 needs; (e:life-def) as printed, sup{t > 0: |J(t)| > 0},
    is one less (docs/ERRATA.md, E5).  ``horizon`` defaults to the proven bound w (m + 1),
    so for v >= 1 the default never gives None; a smaller horizon gives None when J
    outlives it.  For v < 1 no particle ever reaches velocity 1 (and none moves: sigma
    moves a particle [x_i] = 0 sites), so every jam outlives any horizon: None, decided
    without running the horizon out (issue 17, item 11).  With the default horizon the
    work is capped (``within_work``); an explicit horizon is followed however far it is.
    """
    acc = positive(a, "a")
    check_site(n, "n")
    lead = check_site(m, "m")
    raw = entries(x)
    if positive(v, "v") < 1:  # every [x_i] = 0: no particle moves and J(t) = J for ever
        jam_history(raw, n, lead, acc, v, 0 if horizon is None else horizon)  # the checks
        return None
    if horizon is None:
        limit = lifetime_bound(lead, acc)
        history = within_work(jam_history(raw, n, lead, acc, v, limit), len(raw), limit)
    else:
        limit = check_steps(horizon, "horizon")
        history = jam_history(raw, n, lead, acc, v, limit)
    count = sum(1 for _ in history)
    return count if count <= limit else None


def within_work(
    history: Iterator[tuple[Config, JamSegment]], size: int, bound: int
) -> Iterator[tuple[Config, JamSegment]]:
    """``history`` (of a jam that ends within ``bound`` steps, the proven bound), refused
    with a ModelError once it has cost ``limits.SPEC_MAX_UPDATES`` site updates: for a tiny a the
    bound w (m + 1) is huge, and so may be the life-time."""
    cap = max(1, SPEC_MAX_UPDATES // max(1, size))
    for t, pair in enumerate(history):
        if t > cap:
            raise ModelError(
                f"horizon: J(t) is still alive after {cap} steps (SPEC_MAX_UPDATES // L) and may "
                f"live up to w (m + 1) = {bound}; pass horizon= to follow it that far"
            )
        yield pair


# --- Theorem 2.1: the basin of attraction, as printed and as corrected ----------------------


@dataclass(frozen=True)
class BasinCondition:
    """One reading of Theorem 2.1's basin BA(J) = x[k, m] of a jam J = x[n, m].

    ``look_back`` (c_1, c_2): k is the largest k <= n with (eq:life-time-h)
    N_h(x[k, m]) + 1 = W(x[k, m]) and x_{k-i} < 1 - c_i a for i = 1, 2 (the printed
    (eq:life-cond) is c = (1, 2)); None for k = -infinity (the footnote).
    ``look_back`` None: the corrected theorem (docs/ERRATA.md, E7), where k is the largest
    particle site k <= n whose nearest particle q < k, if any, arrives too late,
    N_h(x[q, m]) + w(x_q) > W(x[k, m]).
    """

    statement: str
    look_back: tuple[int, int] | None


#: The readings of Theorem 2.1 (t:life-time); ``basin_by_theorem(..., cond=name)``.
BASIN_CONDITIONS = {
    "printed": BasinCondition(
        "Theorem 2.1 as printed: (eq:life-time-h) and (eq:life-cond) x_{k-i} < 1 - i a", (1, 2)
    ),
    "shifted": BasinCondition(
        "(eq:life-time-h) and x_{k-1} < 1 - a, x_{k-2} < 1: right for 1/2 <= a <= 1 only "
        "(docs/ERRATA.md, E7)",
        (1, 0),
    ),
    "corrected": BasinCondition(
        "the corrected Theorem 2.1: the largest particle site k <= n whose left neighbour q "
        "has N_h(x[q, m]) + w(x_q) > W(x[k, m]) (docs/ERRATA.md, E7)",
        None,
    ),
}


def basin_condition(cond: object) -> BasinCondition:
    """The BasinCondition of ``cond``: a name in BASIN_CONDITIONS, or a BasinCondition."""
    if isinstance(cond, BasinCondition):
        return cond
    if isinstance(cond, str) and cond in BASIN_CONDITIONS:
        return BASIN_CONDITIONS[cond]
    names = ", ".join(repr(name) for name in BASIN_CONDITIONS)
    raise ModelError(f"cond must be one of {names} (or a spec.BasinCondition), got {cond!r}")


def basin_by_equation(
    x: Config, n: int, m: int, acc: Fraction, look_back: tuple[int, int]
) -> int | None:
    """The largest k <= n with (eq:life-time-h) and x_{k-i} < 1 - c_i a, i = 1, 2, or None.

    N_h(x[k, m]) and W(x[k, m]) are updated site by site as k moves left (a particle adds
    w to W, a hole 1 to N_h), so the window costs one pass.  Left of site 0 every site is
    a hole: W stays W(x[0, m]) and N_h grows by one per site, so there the equation holds
    at exactly one k, computed directly (no walk of length ~ 1/a).
    """
    wa = w(0, acc)

    def look_back_holds(k: int) -> bool:
        return all(at(x, k - i) < 1 - c * acc for i, c in zip((1, 2), look_back, strict=True))

    holes = (m - n + 1) - count_particles(x, n, m)
    weight_k = segment_weight(x, n, m, acc)
    k = n
    while True:
        if holes + 1 == weight_k and look_back_holds(k):
            return k
        if k <= 0:
            break
        k -= 1
        if x[k] >= 0:
            weight_k += wa
        else:
            holes += 1
    tail = holes + 1 - weight_k  # N_h(x[k, m]) = holes - k for k <= 0
    return tail if tail < 0 and look_back_holds(tail) else None


def basin_corrected(x: Config, n: int, m: int, acc: Fraction) -> int:
    """The corrected Theorem 2.1 (v = 1, 0 < a <= 1; docs/ERRATA.md, E7): the largest
    particle site k <= n such that the nearest particle q < k, if any, arrives too late,
    N_h(x[q, m]) + w(x_q) > W(x[k, m]).  Then tau(J) = W(x[k, m]).

    N_h(x[q, m]) + w(x_q) is the step at which q, driving freely, reaches the site behind
    the particles of x[k, m]; W(x[k, m]) is the step at which the last of them leaves.
    Every site of the jam n..m holds a particle, so N_p(x[k, m]) is a count of sites."""
    wa, lead = w(0, acc), w(x[m], acc)
    sites = [i for i in particle_sites(x) if i <= n]
    for j in range(len(sites) - 1, 0, -1):
        count = (m - n) + (len(sites) - j)  # N_p(x[k, m]), k = sites[j]
        weight_k = wa * (count - 1) + lead
        q = sites[j - 1]
        if (m - q + 1) - (count + 1) + w(x[q], acc) > weight_k:
            return sites[j]
    return sites[0]  # no particle before it: the jam's own site n is one


def basin_by_theorem(
    x: Sequence[object], n: int, m: int, a: RationalLike, cond: str | BasinCondition = "printed"
) -> int | None:
    """Theorem 2.1's basin BA(J) = x[k, m] of the jam J = x[n, m] (boundary "line"): its
    first site k, under the reading ``cond`` (a name in BASIN_CONDITIONS, or a
    BasinCondition).  "printed": the largest k <= n with (eq:life-time-h)
    N_h(x[k, m]) + 1 = W(x[k, m]) and (eq:life-cond) x_{k-i} < 1 - i a, i = 1, 2, exactly
    as printed; None for k = -infinity (the footnote).  "shifted" and "corrected": see
    BASIN_CONDITIONS and docs/ERRATA.md, E7 ("corrected" never gives None).

    Linear in the size of x, whatever a (``basin_by_equation``)."""
    rule = basin_condition(cond)
    acc = positive(a, "a")
    config = as_config(x)
    check_admissible(config, max([Fraction(1), *(xi for xi in config if xi >= 0)]), "line")
    lo, hi = check_jam(config, n, m)
    if rule.look_back is None:
        return basin_corrected(config, lo, hi, acc)
    return basin_by_equation(config, lo, hi, acc, rule.look_back)


def lifetime_by_theorem(
    x: Sequence[object], n: int, m: int, a: RationalLike, cond: str | BasinCondition = "printed"
) -> int:
    """(e:life-time) tau(J) = W(BA(J)) with BA from ``basin_by_theorem`` under ``cond``; for
    k = -infinity BA is the whole left tail (the footnote), whose weight on the line is
    W(x[0, m])."""
    k = basin_by_theorem(x, n, m, a, cond)  # checks x, n and m
    return weight(x, min(n, 0) if k is None else k, m, a)


def basin_by_dynamics(
    x: Sequence[object], n: int, m: int, a: RationalLike, v: RationalLike = 1
) -> tuple[int, ...]:
    """BA(J) found by running T: the sorted initial sites of every particle that belongs
    to J(t) for some t >= 0 (J(t) tracked as in ``lifetime``)."""
    acc = positive(a, "a")
    initial = check_admissible(x, v, "line")
    sites = particle_sites(initial)
    members: set[int] = set()
    bound = lifetime_bound(check_site(m, "m"), acc)
    history = jam_history(initial, n, m, acc, v, bound)
    for state, (start, lead) in within_work(history, len(initial), bound):
        ranks = {s: r for r, s in enumerate(particle_sites(state))}
        members.update(ranks[s] for s in range(start, lead + 1))
    return tuple(sorted(sites[r] for r in members))
