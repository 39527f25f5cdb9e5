"""Signed configurations (Section 1, before the restriction to x_i >= 0) for the search:
every admissible placement (e:adm) of at most ``max_particles`` particles in a window of
2 max_particles sites, velocities on the grid of multiples of 1/q in [-v, v] (q the
denominator of a), in the order fewest sites spanned, fewest particles, lexicographic."""

from __future__ import annotations

from collections.abc import Iterator
from fractions import Fraction
from itertools import combinations, product

from blank_traffic.spec import signed_admissible

Particles = tuple[tuple[int, Fraction], ...]


def grid(a: Fraction, v: Fraction) -> tuple[Fraction, ...]:
    """The velocities k/q in [-v, v], q the denominator of a, in increasing order."""
    q = a.denominator
    top = int(v * q)
    return tuple(Fraction(k, q) for k in range(-top, top + 1))


def signed_configs(a: Fraction, v: Fraction, max_particles: int) -> Iterator[Particles]:
    """Admissible signed configurations (spec.signed_admissible), the first particle at
    site 0, at most ``max_particles`` particles within 2 max_particles sites."""
    values = grid(a, v)
    window = 2 * max_particles
    for span in range(1, window + 1):
        for count in range(1, min(span, max_particles) + 1):
            inner = range(1, span - 1)
            for middle in combinations(inner, max(0, count - 2)):
                sites = (0,) if count == 1 else (0, *middle, span - 1)
                if count == 1 and span != 1:
                    continue
                for speeds in product(values, repeat=count):
                    particles = tuple(zip(sites, speeds, strict=True))
                    if signed_admissible(particles, v):
                        yield particles


def max_steps_to_nonnegative(
    a: Fraction, v: Fraction, max_particles: int, reading: str
) -> tuple[int, Particles | None]:
    """The largest number of steps of the signed dynamics (``reading``) before every
    velocity is >= 0, over every configuration of ``signed_configs``, with a configuration
    that needs them (Section 1: "after a finite time (of order v/a)")."""
    from blank_traffic.paper.claims import Instance
    from blank_traffic.paper.registry.section1 import signed_nonnegative_after

    best, witness = 0, None
    for particles in signed_configs(a, v, max_particles):
        steps = signed_nonnegative_after(Instance((), a, v, "line", None, particles), reading)
        if steps > best:
            best, witness = steps, particles
    return best, witness
