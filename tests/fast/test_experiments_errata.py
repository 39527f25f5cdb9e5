"""The witnesses of docs/ERRATA.md E30-E31 (the constructions on the ring), replayed."""

from __future__ import annotations

from fractions import Fraction

from blank_traffic.spec import HOLE, density, gamma1, gamma2, parse, time_average_velocity
from blank_traffic.spec.constructions import free, jammed

HALF = Fraction(1, 2)


def paper_free(ell: int, gamma: Fraction) -> tuple[Fraction, ...]:
    """The proof of Theorem 3.1 read as printed: velocity 1 at the even sites
    0, 2, ..., [2 l gamma] of a period 2 l, holes elsewhere."""
    top = int(2 * ell * gamma)
    return tuple(Fraction(1) if i % 2 == 0 and i <= top else HOLE for i in range(2 * ell))


def test_e30_printed_free_recipe_has_half_the_density() -> None:
    printed = paper_free(4, Fraction(3, 8))
    assert printed == parse("1.1.....", HALF)
    claimed = Fraction(int(2 * 4 * Fraction(3, 8)), 2 * 4)
    assert claimed == Fraction(3, 8) and density(printed) == Fraction(1, 4)
    assert density(paper_free(100, Fraction(2, 5))) == Fraction(41, 200)
    # the fix places [2 l gamma] particles: the density the proof states
    assert density(free(Fraction(3, 8), 8)) == Fraction(3, 8)


def test_e31_block_just_above_gamma1_ends_free() -> None:
    x = parse("00...", HALF)
    assert x == jammed(Fraction(2, 5), 5)
    assert gamma1(HALF) < density(x) < gamma2()
    assert time_average_velocity(x, HALF) == 1
    # every M has the witness N = w M - 1 (w = 2 here): M/(3M - 1) > 1/3, V = 1
    for m in range(2, 12):
        y = jammed(Fraction(m, 3 * m - 1), 3 * m - 1)
        assert time_average_velocity(y, HALF) == 1
