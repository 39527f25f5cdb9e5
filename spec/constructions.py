"""The start families of the experiments: the paper's constructions on a ring of L sites.

Each function returns one spatial period (a ring, ``boundary="ring"``) as a spec
configuration, exactly.  A density ``rho`` is honoured exactly: ``rho * L`` must be a whole
number for the deterministic constructions (``free``, ``jammed``, ``perturbed``); the random
families take N = round(rho L) particles (half up) and say so.  Sites are 0..L-1; a segment
x[n, m] of the paper with n, m >= 1 is read on the sites n..m of the ring.

- ``free``: proof of Theorem 3.1 (t:FD), the upper branch (docs/ERRATA.md, E30);
- ``jammed``: proof of Theorem 4.2 (t:stability), the block of M particles at rest;
- ``random``: N particles at rest on N sites drawn uniformly (seeded);
- ``random_velocities``: as ``random``, then admissible velocities drawn on the grid;
- ``perturbed``: ``free`` with the perturbation of the proof of Theorem 4.1 (t:instability).
"""

from __future__ import annotations

import random as _random
from collections.abc import Iterator
from fractions import Fraction
from math import floor

from .averages import gamma1, gamma2
from .errors import ModelError
from .model import check_admissible
from .notation import HOLE, Config
from .params import RationalLike, positive, shown, to_fraction, whole

#: The start families, by the names the command line uses.
FAMILIES = ("free", "jammed", "random", "random-velocities", "perturbed")


#: Longest ring a construction builds: a spec configuration takes about 100 bytes a site.
MAX_LENGTH = 10**8


def check_length(length: object) -> int:
    """A ring length L: a whole number (an int or any Integral, e.g. numpy.int64; not a
    bool) from 1 to ``MAX_LENGTH``."""
    size = whole(length, "length", 1)
    if size > MAX_LENGTH:
        raise ModelError(
            f"length {shown(size)}: a spec configuration of more than {MAX_LENGTH} sites "
            "does not fit in memory; use a shorter ring"
        )
    return size


def check_seed(seed: object) -> int:
    """A seed of the random families: a whole number >= 0 (None, True and a negative
    number are refused: ``random.Random`` would take the clock, 1, or |seed|)."""
    return whole(seed, "seed", 0)


def check_density(rho: RationalLike) -> Fraction:
    """A density in (0, 1] as an exact Fraction (0 excluded: the ring needs a particle)."""
    density = to_fraction(rho, "rho")
    if not 0 < density <= 1:
        raise ModelError(f"rho must lie in (0, 1], got {density}; a ring needs a particle")
    return density


def exact_count(rho: RationalLike, length: int) -> int:
    """N = rho L particles, refusing a density that L sites cannot hold exactly."""
    density, size = check_density(rho), check_length(length)
    count = density * size
    if count.denominator != 1:
        raise ModelError(
            f"rho = {density} on L = {size} sites gives {count} particles, not a whole "
            f"number; use rho = N/{size} for a whole N (e.g. {round(count)}/{size})"
        )
    return int(count)


def rounded_count(rho: RationalLike, length: int) -> int:
    """N = round(rho L), halves rounded up, at least 1 (the random families)."""
    density, size = check_density(rho), check_length(length)
    count = floor(density * size + Fraction(1, 2))
    if count < 1:
        raise ModelError(
            f"rho = {density} on L = {size} sites rounds to no particle; use a longer ring "
            f"(L >= {floor(1 / (2 * density)) + 1}) or a larger rho"
        )
    return count


def integer_v(v: RationalLike, family: str) -> int:
    """v as a whole number, which the free construction needs: a particle with velocity v
    moves [v] sites ((e:maps), sigma), so for v not whole it is not free at velocity v."""
    vmax = positive(v, "v")
    if vmax.denominator != 1:
        raise ModelError(
            f"v = {vmax}: the {family} start needs a whole v (a free particle moves [v] < v "
            "sites per step); use v = 1, 2, ..."
        )
    return int(vmax)


def free(rho: RationalLike, length: int, v: RationalLike = 1) -> Config:
    """The upper-branch configuration of the proof of Theorem 3.1 (t:FD) on L sites.

    The proof places particles of velocity 1 at even sites of a period 2l, all of them
    free for ever.  Here: N = rho L particles with velocity v at the sites 0, (v + 1),
    2 (v + 1), ..., (N - 1)(v + 1) (the even sites 0, 2, ..., 2(N - 1) when v = 1), holes
    elsewhere.  Every particle has v holes ahead of it, so T moves the whole pattern by v
    sites and V = v (the upper branch of (e:00)).

    Defined exactly when v is a whole number, rho L = N is a whole number >= 1 and
    (v + 1) N <= L, i.e. 0 < rho <= gamma_2 = 1/(1 + v) (ineq:vel-low) with rho L whole;
    refused otherwise.  The paper's own recipe (occupied even sites 0, 2, ..., [2 l gamma])
    has density about gamma/2, not [2 l gamma]/(2 l): docs/ERRATA.md, E30; this function
    places [2 l gamma] particles, which is the density the proof states.
    """
    vmax = integer_v(v, "free")
    size = check_length(length)
    count = exact_count(rho, size)
    if (vmax + 1) * count > size:
        raise ModelError(
            f"rho = {Fraction(count, size)}: the free start is defined only up to gamma_2 = "
            f"1/(1 + v) = {gamma2(vmax)} (each particle needs v = {vmax} holes ahead); "
            "use a smaller rho or the random start"
        )
    out = [HOLE] * size
    for k in range(count):
        out[k * (vmax + 1)] = Fraction(vmax)
    return tuple(out)


def jammed(rho: RationalLike, length: int) -> Config:
    """The block configuration of the proof of Theorem 4.2 (t:stability) on L sites.

    The proof's main period x[1, N + M] is N holes then M particles at rest; on a ring the
    two orders are rotations of each other, and this function writes the M = rho L
    particles (velocity 0) at the sites 0..M-1 and the N = L - M holes after them.
    Defined for 0 < rho <= 1 with rho L whole.  The proof says the block "evidently
    satisfies the conditions of Lemma 3.3" once gamma_1 < M/(N + M) < gamma_2; on the
    ring it ends on the lower branch V = (1/rho - 1)/w of (e:00) exactly when
    N <= w (M - 1), and on the upper branch V = v for w (M - 1) < N < w M, densities
    just above gamma_1 (docs/ERRATA.md, E31; checked for M <= 8 in the tests).
    """
    size = check_length(length)
    count = exact_count(rho, size)
    return tuple([Fraction(0)] * count + [HOLE] * (size - count))


def random_sites(count: int, length: int, rng: _random.Random) -> list[int]:
    """``count`` distinct sites of 0..length-1, every such set equally likely, sorted."""
    return sorted(rng.sample(range(length), count))


def random(rho: RationalLike, length: int, seed: int) -> Config:
    """Random sites at rest: N = round(rho L) particles (velocity 0) on N sites drawn
    uniformly among the L-choose-N sets by ``random.Random(seed)``.

    The Bernoulli product measure of density rho conditioned on its particle number (the
    canonical ensemble): on a finite ring a Bernoulli draw has a binomial number of
    particles, so its point would sit at a density other than the one the sweep asks
    for; conditioned on N = round(rho L) every ring of the sweep has the density N/L
    exactly, and given N the Bernoulli measure is uniform on the site sets, as here.
    Rounding: halves up; N = 0 is refused.  Velocities 0 are admissible on any sites.
    """
    size = check_length(length)
    count = rounded_count(rho, size)
    rng = _random.Random(check_seed(seed))
    out = [HOLE] * size
    for site in random_sites(count, size, rng):
        out[site] = Fraction(0)
    return tuple(out)


def velocity_grid(a: RationalLike) -> int:
    """q, the denominator of a: the velocities of the random family are k/q within [0, v]."""
    return positive(a, "a").denominator


def random_velocities(
    rho: RationalLike, length: int, seed: int, a: RationalLike, v: RationalLike = 1
) -> Config:
    """Random sites (as ``random``, the same sites for the same seed) with random
    admissible velocities on the grid of multiples of 1/q, q the denominator of a.

    "Uniform" here: given the sites, each particle's velocity is drawn independently and
    uniformly from its admissible grid values {k/q : k >= 0, k/q <= v, i + k/q < i_+}
    (e:adm-pos), i.e. k = 0..min(v q, (i_+ - i) q - 1), i_+ the next particle's site
    (unwrapped on the ring).  The constraint of each particle involves only its own gap,
    so the draw is exact and every draw is admissible.  This is the uniform measure on
    admissible configurations with these sites, not the uniform measure on all
    admissible configurations with N particles (which would weight a site set by the
    product of its grid sizes).  Velocities are drawn after the sites, from the same
    ``random.Random(seed)``, in increasing site order.
    """
    acc, vmax = positive(a, "a"), positive(v, "v")
    q = velocity_grid(acc)
    size = check_length(length)
    count = rounded_count(rho, size)
    rng = _random.Random(check_seed(seed))
    sites = random_sites(count, size, rng)
    top = floor(vmax * q)
    out = [HOLE] * size
    for k, site in enumerate(sites):
        ahead = (sites[k + 1] if k + 1 < count else sites[0] + size) - site
        out[site] = Fraction(rng.randint(0, min(top, ahead * q - 1)), q)
    return tuple(out)


def running_densities(x: Config, start: int) -> Iterator[tuple[int, Fraction]]:
    """The particle sites k > start (k <= L - 1) with S_{k, start} = rho(x[start + 1, k]),
    in increasing order (the sequence of the proof of Theorem 4.1), lazily."""
    particles = 0
    for k in range(start + 1, len(x)):
        if x[k] >= 0:
            particles += 1
            yield k, Fraction(particles, k - start)


def first_local_maximum(x: Config, start: int, threshold: Fraction) -> int | None:
    """The first particle site k > start where S_{., start} has a weak local maximum
    with S_{k, start} > threshold, or None (see ``instability_sites``).

    That is the first k with S_k > threshold and S_k >= the next term (or no next term):
    the term before needs no check, for were it above S_k, the top of the ascent before
    it would be an earlier weak local maximum, higher still."""
    here: tuple[int, Fraction] | None = None
    for k, s in running_densities(x, start):
        if here is not None and here[1] > threshold and s <= here[1]:
            return here[0]
        here = (k, s)
    if here is not None and here[1] > threshold:
        return here[0]
    return None


def instability_sites(x: Config, a: RationalLike, v: RationalLike = 1) -> list[int]:
    """The sites the proof of Theorem 4.1 (t:instability) stops at, on a ring of L sites.

    The proof, with l = 0: over the particle sites k > l, S_{k,l} = rho(x[l + 1, k]);
    n_1 is the first local maximum of S_{., l} with S > gamma_1; then l = n_1 and so on
    (Fig. 5); from the n_i it keeps a subsequence with gaps |n~_i - n~_{i+1}| >= 2^i, a
    set of zero density; finally y_j = 0 for j <= 0 and y = x but velocity 0 at the n~_i.

    Finite reading (the choices the proof leaves open):
    - k runs over the particle sites 1..L-1 of the ring; site 0 plays the part of the
      sites j <= 0 (see ``perturbation``);
    - a local maximum is weak: S_k >= S at the particle sites just before and after it in
      the current run (the first and last terms need only their one neighbour); "the
      first local maximum with S > gamma_1" is the first such k, plateaus included;
    - the subsequence is greedy: n~_1 = n_1, n~_{i+1} = the first n_j >= n~_i + 2^i.
    Returns the n~_i.  On L sites at most log2(L) + 1 of them: a set of density
    O(log L / L), the finite counterpart of the proof's zero density.
    """
    config = check_admissible(x, v, "ring")  # a site is a hole (-1) or a velocity >= 0
    threshold = gamma1(a, v)
    found: list[int] = []
    start = 0
    while (pick := first_local_maximum(config, start, threshold)) is not None:
        found.append(pick)
        start = pick
    kept: list[int] = []
    for n in found:
        if not kept or n - kept[-1] >= 2 ** len(kept):
            kept.append(n)
    return kept


def perturbation(x: Config, a: RationalLike, v: RationalLike = 1) -> Config:
    """y of the proof of Theorem 4.1 on the ring: velocity 0 at the sites of
    ``instability_sites`` and at site 0 (the proof's y_j = 0 for j <= 0), if these hold
    particles.  Holes stay holes: on a ring the half-line of particles at rest j <= 0
    has no room, and filling holes would change the density; only velocities change, so
    y has the density of x exactly and is admissible ((e:adm-pos): a velocity 0 never
    reaches the next particle)."""
    config = check_admissible(x, v, "ring")
    sites = {0, *instability_sites(config, a, v)}
    return tuple(Fraction(0) if i in sites and e != HOLE else e for i, e in enumerate(config))


def perturbed(rho: RationalLike, length: int, a: RationalLike, v: RationalLike = 1) -> Config:
    """``free`` with the perturbation of the proof of Theorem 4.1 (t:instability).

    Defined where ``free`` is (v whole, rho L whole, 0 < rho <= gamma_2).  For a <= 1/2
    every even site of the free block is a weak local maximum of S with S = 1/2 >
    gamma_1, so the particles at rest are those at sites 0, 2, 4, 8, 16, ... (powers of
    two below 2N, v = 1).  The theorem (v = 1, a < 1) says y is ultimately jammed when
    rho > gamma_1: on the ring it ends on the lower branch of (e:00).
    """
    return perturbation(free(rho, length, v), a, v)


def start(
    family: str,
    rho: RationalLike,
    length: int,
    a: RationalLike,
    v: RationalLike = 1,
    seed: int = 0,
) -> Config:
    """The configuration of the named start family (``FAMILIES``); ``seed`` for the random
    ones (checked, and ignored by the others).  Every parameter is checked whatever the
    family uses: a and v positive rationals, the seed a whole number >= 0."""
    if not isinstance(family, str) or family not in FAMILIES:
        raise ModelError(f"start must be one of {', '.join(FAMILIES)}, got {shown(family)}")
    positive(a, "a")
    positive(v, "v")
    check_seed(seed)
    if family == "free":
        return free(rho, length, v)
    if family == "jammed":
        return jammed(rho, length)
    if family == "random":
        return random(rho, length, seed)
    if family == "random-velocities":
        return random_velocities(rho, length, seed, a, v)
    return perturbed(rho, length, a, v)


__all__ = [
    "FAMILIES",
    "free",
    "instability_sites",
    "jammed",
    "perturbation",
    "perturbed",
    "random",
    "random_velocities",
    "start",
]
