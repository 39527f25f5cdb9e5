"""Every witness of docs/ERRATA.md, replayed by the spec (E1-E3 are in
tests/fast/test_paper_examples.py, with Fig. 2)."""

from __future__ import annotations

import itertools
from fractions import Fraction

import pytest
from blank_traffic.spec import (
    HOLE,
    basin_by_dynamics,
    basin_by_theorem,
    fundamental_diagram,
    is_admissible,
    jam_history,
    jams,
    lifetime,
    lifetime_by_theorem,
    n_holes,
    parse,
    signed_admissible,
    signed_step,
    weight,
)
from blank_traffic.spec.jams import at

HALF, THIRD = Fraction(1, 2), Fraction(1, 3)


def test_e4_literal_floor_puts_two_particles_on_one_site() -> None:
    pair = ((0, Fraction(0)), (1, Fraction(-1, 2)))
    assert signed_admissible(pair)
    after = signed_step(pair, HALF, 1, "literal")
    assert [site for site, _ in after] == [0, 0]
    assert not signed_admissible(after)
    assert signed_step(pair, HALF, 1, "figure") == ((0, 0), (1, 0))


def test_e5_footnote_example_the_stopped_particle_is_j_of_1() -> None:
    x = parse(".1.a", HALF)
    history = [(state, jam) for state, jam in jam_history(x, 3, 3, HALF, 1, 10)]
    assert [jam for _, jam in history] == [(3, 3), (2, 2), (2, 2)]
    assert history[1][0] == parse("..01", HALF)  # the footnote's ..01
    assert lifetime(x, 3, 3, HALF) == 3
    assert basin_by_theorem(x, 3, 3, HALF) == 0 and weight(x, 0, 3, HALF) == 3
    assert basin_by_dynamics(x, 3, 3, HALF) == (1, 3)


def test_e6_theorem_2_1_at_a_equal_one() -> None:
    x = parse("0.0", 1)
    assert n_holes(x, 2, 2) + 1 == weight(x, 2, 2, 1) == 1  # (eq:life-time-h) holds at k = 2
    assert basin_by_theorem(x, 2, 2, 1) is None  # ... but x_{k-2} < 1 - 2a = -1 never does
    assert lifetime_by_theorem(x, 2, 2, 1) == weight(x, 0, 2, 1) == 2  # BA: the left tail
    assert lifetime(x, 2, 2, 1) == 1
    assert basin_by_dynamics(x, 2, 2, 1) == (2,)


@pytest.mark.parametrize(
    ("text", "a", "jam", "life", "theorem_k", "theorem_w"),
    [
        ("0..0", HALF, (3, 3), 2, -1, 4),  # E7.1: x_0 = 0 = 1 - 2a fails the strict <
        ("0.0", THIRD, (2, 2), 3, -4, 6),  # E7.2: (eq:life-time-h) skips its zero at a jump
    ],
)
def test_e7_theorem_2_1_is_false_for_a_below_one(
    text: str, a: Fraction, jam: tuple[int, int], life: int, theorem_k: int, theorem_w: int
) -> None:
    x = parse(text, a)
    assert lifetime(x, *jam, a) == life
    assert basin_by_dynamics(x, *jam, a) == (jam[1],)  # nobody ever joins the jam
    assert basin_by_theorem(x, *jam, a) == theorem_k
    assert weight(x, theorem_k, jam[1], a) == theorem_w != life


def test_e7_1_non_strict_inequality_is_no_repair() -> None:
    """With <= in (eq:life-cond), `0..0` would be right, but `a.0` would then be wrong:
    k = 1 satisfies (eq:life-time-h) and x_0 = a <= 1 - a, x_{-1} <= 1 - 2a, yet the
    particle at site 0 joins and the life-time is 4 = W(x[-2, 2]), not W(x[1, 2]) = 2."""
    x = parse("a.0", HALF)
    assert n_holes(x, 1, 2) + 1 == weight(x, 1, 2, HALF) == 2
    assert lifetime(x, 2, 2, HALF) == 4 == weight(x, basin_by_theorem(x, 2, 2, HALF), 2, HALF)
    assert basin_by_dynamics(x, 2, 2, HALF) == (0, 2)


def zero_velocity_lines(size: int) -> list[tuple[Fraction, ...]]:
    return [
        tuple(Fraction(0) if here else HOLE for here in pattern)
        for pattern in itertools.product([False, True], repeat=size)
    ]


@pytest.mark.parametrize(("a", "wrong"), [(HALF, 168), (THIRD, 196), (Fraction(1), 380)])
def test_theorem_2_1_census(a: Fraction, wrong: int) -> None:
    """E7: all line configurations of 1..8 sites with velocities 0, every jam: 1024 jams,
    and the number of them on which Theorem 2.1 as printed gives the wrong life-time."""
    total = failures = 0
    for size in range(1, 9):
        for x in zero_velocity_lines(size):
            for n, m in jams(x):
                total += 1
                failures += lifetime_by_theorem(x, n, m, a) != lifetime(x, n, m, a)
    assert (total, failures) == (1024, wrong)


def test_e8_single_site_basin_needs_k_at_most_n() -> None:
    a = THIRD
    x = parse("0 0 2/3", a)
    assert n_holes(x, 2, 2) + 1 == weight(x, 2, 2, a) == 1  # k = m solves the relations
    assert all(at(x, 2 - i) < 1 - i * a for i in (1, 2))
    assert lifetime(x, 0, 2, a) == 7
    assert basin_by_theorem(x, 0, 2, a) == -6 and weight(x, -6, 2, a) == 7


def test_e9_indicator_term_contributes_nothing_outside() -> None:
    assert fundamental_diagram(Fraction(1, 10), HALF) == {1}
    assert fundamental_diagram(Fraction(2, 5), HALF) == {Fraction(3, 4), 1}
    assert fundamental_diagram(Fraction(2, 3), HALF) == {Fraction(1, 4)}


def small_windows(a: Fraction, size: int) -> list[tuple[Fraction, ...]]:
    """Every admissible line window of ``size`` sites with velocities 0, a, 1 - a, 1/2, 1."""
    values = sorted({Fraction(0), a, 1 - a, HALF, Fraction(1)})
    out = []
    for pattern in itertools.product([HOLE, *values], repeat=size):
        if is_admissible(pattern, 1, "line"):
            out.append(tuple(pattern))
    return out


@pytest.mark.parametrize("a", [HALF, THIRD, Fraction(1)])
def test_corrected_theorem_2_1_on_every_small_window(a: Fraction) -> None:
    """E7: the corrected Theorem 2.1 (cond "corrected") gives the life-time of every jam
    of every admissible window of 1..5 sites with the velocities of ``small_windows``; the
    theorem as printed does not."""
    printed_wrong = 0
    for size in range(1, 6):
        for x in small_windows(a, size):
            for n, m in jams(x):
                assert lifetime_by_theorem(x, n, m, a, "corrected") == lifetime(x, n, m, a)
                printed_wrong += lifetime_by_theorem(x, n, m, a) != lifetime(x, n, m, a)
    assert printed_wrong > 0
