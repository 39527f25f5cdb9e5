"""Section 2: jams (e:jam-def1)-(e:jam-def2), weights (e:weight), (eq:weight-seg), life-times
(e:life-def) and basins of attraction (Theorem 2.1, (eq:life-time-h), (eq:life-cond)).

Segments x[n, m] are read on the line: the tuple is the window of Z from site 0 and every
other site is a hole, so n may be negative.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from fractions import Fraction
from math import ceil

from .errors import ModelError
from .model import (
    accelerate_unchecked,
    as_config,
    check_admissible,
    check_boundary,
    check_steps,
    shift,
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


def n_particles(x: Config, n: int, m: int) -> int:
    """N_p(x[n, m]) (e:den-fin); zero for an empty segment (m < n)."""
    return sum(1 for i in range(n, m + 1) if at(x, i) >= 0)


def n_holes(x: Config, n: int, m: int) -> int:
    """N_h(x[n, m]): the number of holes in the segment."""
    return max(0, m - n + 1) - n_particles(x, n, m)


def weight(x: Sequence[object], n: int, m: int, a: RationalLike) -> int:
    """(eq:weight-seg) W(x[n, m]) = w N_p(x[n, m-1]) + w(x_m), for n <= m."""
    config = as_config(x)
    if n > m:
        raise ModelError(f"segment x[{n}, {m}] is empty; W needs n <= m")
    return w(0, a) * n_particles(config, n, m - 1) + w(at(config, m), a)


def is_jam_site(z: Fraction) -> bool:
    """(e:jam-def1): 0 <= x_i < 1."""
    return 0 <= z < 1


def jams(x: Sequence[object], boundary: str = "line") -> tuple[JamSegment, ...]:
    """(e:jam-def1)-(e:jam-def2): all (n, m) with 0 <= x_i < 1 on [n, m], x_{n-1} < 0,
    |x_{m+1}| >= 1.  On a ring n is in 0..L-1 and m = n + length - 1 may pass L - 1."""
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
        while m + 1 < n + size and is_jam_site(site(m + 1)):
            m += 1
        if abs(site(m + 1)) >= 1:
            found.append((n, m))
    return tuple(found)


def check_jam(x: Config, n: int, m: int) -> None:
    """x[n, m] must be a jam of x on the line, (e:jam-def1)-(e:jam-def2)."""
    if (n, m) not in jams(x, "line"):
        raise ModelError(
            f"x[{n}, {m}] is not a jam (e:jam-def1)-(e:jam-def2); the jams here are "
            f"{list(jams(x, 'line'))}"
        )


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
    m(t) - 1, whichever particle is there (docs/ERRATA.md, E5).
    """
    acc, vmax = positive(a, "a"), positive(v, "v")
    state = check_admissible(x, vmax, "line")
    check_jam(state, n, m)
    lead = m
    for _t in range(horizon + 1):
        start = lead
        while is_jam_site(at(state, start - 1)):
            start -= 1
        yield state, (start, lead)
        state = accelerate_unchecked(shift(state, "line"), acc, vmax, "line")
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
    outlives it.  For v < 1 no particle ever reaches velocity 1 and every jam outlives
    any horizon.
    """
    acc = positive(a, "a")
    limit = lifetime_bound(m, acc) if horizon is None else check_steps(horizon, "horizon")
    count = sum(1 for _ in jam_history(x, n, m, acc, v, limit))
    return count if count <= limit else None


def basin_by_theorem(x: Sequence[object], n: int, m: int, a: RationalLike) -> int | None:
    """Theorem 2.1's algorithm: the largest k <= n with (eq:life-time-h)
    N_h(x[k, m]) + 1 = W(x[k, m]) and (eq:life-cond) x_{k-i} < 1 - i a, i = 1, 2,
    exactly as printed; None for k = -infinity (the footnote)."""
    acc = positive(a, "a")
    config = as_config(x)
    check_admissible(config, max([Fraction(1), *(xi for xi in config if xi >= 0)]), "line")
    check_jam(config, n, m)
    tail = weight(config, 0, m, acc) + 1  # left of -tail, N_h + 1 > W for good
    for k in range(n, min(n, 0) - tail - 1, -1):
        if n_holes(config, k, m) + 1 != weight(config, k, m, acc):
            continue
        if all(at(config, k - i) < 1 - i * acc for i in (1, 2)):
            return k
    return None


def lifetime_by_theorem(x: Sequence[object], n: int, m: int, a: RationalLike) -> int:
    """(e:life-time) tau(J) = W(BA(J)) with BA from ``basin_by_theorem``; for k = -infinity
    BA is the whole left tail (the footnote), whose weight on the line is W(x[0, m])."""
    k = basin_by_theorem(x, n, m, a)
    return weight(x, min(n, 0) if k is None else k, m, a)


def basin_by_dynamics(
    x: Sequence[object], n: int, m: int, a: RationalLike, v: RationalLike = 1
) -> tuple[int, ...]:
    """BA(J) found by running T: the sorted initial sites of every particle that belongs
    to J(t) for some t >= 0 (J(t) tracked as in ``lifetime``)."""
    acc = positive(a, "a")
    initial = check_admissible(x, v, "line")
    sites = [i for i, xi in enumerate(initial) if xi >= 0]
    members: set[int] = set()
    for state, (start, lead) in jam_history(initial, n, m, acc, v, lifetime_bound(m, acc)):
        ranks = {s: r for r, s in enumerate(i for i, xi in enumerate(state) if xi >= 0)}
        members.update(ranks[s] for s in range(start, lead + 1))
    return tuple(sorted(sites[r] for r in members))
