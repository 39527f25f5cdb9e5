"""The start families (spec/constructions.py) against their definitions in the paper."""

from __future__ import annotations

from fractions import Fraction

import pytest
from blank_traffic.spec import (
    HOLE,
    ModelError,
    density,
    fundamental_diagram,
    gamma1,
    gamma2,
    is_admissible,
    step,
    time_average_velocity,
)
from blank_traffic.spec.constructions import (
    FAMILIES,
    free,
    instability_sites,
    jammed,
    perturbation,
    perturbed,
    random,
    random_velocities,
    start,
)
from blank_traffic.spec.jams import w

HALF, THIRD = Fraction(1, 2), Fraction(1, 3)
ACCELERATIONS = (HALF, THIRD, Fraction(1, 4), Fraction(2, 3))


def lower(rho: Fraction, a: Fraction, v: int = 1) -> Fraction:
    """The lower branch of (e:00)."""
    return min(Fraction(v), (1 / rho - 1) / w(0, a))


def rotate(x: tuple, k: int) -> tuple:
    return x[-k:] + x[:-k] if k else x


@pytest.mark.parametrize("v", [1, 2, 3])
def test_free_is_the_upper_branch(v: int) -> None:
    """Proof of Theorem 3.1: every particle free for ever, V = v, density exact."""
    for length in (6, 12, 24):
        for count in range(1, length // (v + 1) + 1):
            rho = Fraction(count, length)
            x = free(rho, length, v)
            assert density(x) == rho
            assert is_admissible(x, v)
            sites = [i for i, e in enumerate(x) if e >= 0]
            assert sites == [k * (v + 1) for k in range(count)]
            assert all(x[i] == v for i in sites)
            # T moves the whole pattern v sites on: it stays free (all velocities v).
            assert step(x, HALF, v) == rotate(x, v)
            assert time_average_velocity(x, HALF, v) == v
            assert v in fundamental_diagram(rho, HALF, v)


def test_free_v1_is_even_sites() -> None:
    assert [i for i, e in enumerate(free(Fraction(2, 5), 10)) if e >= 0] == [0, 2, 4, 6]


def test_free_refuses_outside_its_domain() -> None:
    with pytest.raises(ModelError, match="gamma_2"):
        free(Fraction(3, 5), 10)
    with pytest.raises(ModelError, match="whole number"):
        free(Fraction(1, 3), 10)
    with pytest.raises(ModelError, match="whole v"):
        free(Fraction(1, 5), 10, Fraction(3, 2))
    with pytest.raises(ModelError, match="rho must lie"):
        free(0, 10)
    with pytest.raises(ModelError, match="length"):
        free(Fraction(1, 2), 0)
    # rho = gamma_2 exactly is the edge of the domain and allowed.
    assert density(free(gamma2(2), 9, 2)) == Fraction(1, 3)


def test_jammed_is_the_block_of_theorem_4_2() -> None:
    x = jammed(Fraction(3, 10), 10)
    assert x == tuple([Fraction(0)] * 3 + [HOLE] * 7)
    assert density(x) == Fraction(3, 10) and is_admissible(x)
    assert jammed(1, 4) == (0, 0, 0, 0)


@pytest.mark.parametrize("a", [*ACCELERATIONS, Fraction(3, 4)])
def test_jammed_ends_on_the_lower_branch_iff_few_holes(a: Fraction) -> None:
    """E31: M at rest then N holes ends on the lower branch iff N <= w (M - 1)
    (exhaustive for M <= 8, every N with gamma_1 < rho < 1); else V = 1."""
    ww = w(0, a)
    checked = 0
    for m in range(1, 9):
        for n in range(1, (ww + 1) * m):
            rho = Fraction(m, m + n)
            if rho <= gamma1(a):
                continue
            v_time = time_average_velocity(jammed(rho, m + n), a)
            if n <= ww * (m - 1):
                assert v_time == lower(rho, a) < 1, (m, n)
            else:
                assert v_time == 1 and gamma1(a) < rho <= gamma2(), (m, n)
            checked += 1
    assert checked > 50


def test_jammed_below_gamma1_dissolves() -> None:
    for length in (10, 20, 30):
        for count in range(1, length // 3 + 1):
            rho = Fraction(count, length)
            assert time_average_velocity(jammed(rho, length), HALF) == 1


def test_random_is_exactly_n_particles_at_rest_seeded() -> None:
    x = random(Fraction(3, 10), 20, seed=7)
    assert x == random(Fraction(3, 10), 20, seed=7)
    assert sum(e >= 0 for e in x) == 6 and all(e in (HOLE, 0) for e in x)
    assert is_admissible(x)
    # N = round(rho L), halves up: 0.25 * 10 = 2.5 -> 3.
    assert sum(e >= 0 for e in random(Fraction(1, 4), 10, 0)) == 3
    assert len({random(HALF, 12, s) for s in range(20)}) > 10
    with pytest.raises(ModelError, match="rounds to no particle"):
        random(Fraction(1, 100), 10, 0)


def test_random_sites_are_uniform() -> None:
    """Every one of the C(4, 2) = 6 site sets of 2 particles on 4 sites shows up, each
    about 1/6 of 6000 draws (a chi-square bound far beyond chance at this sample)."""
    counts: dict[tuple, int] = {}
    for seed in range(6000):
        x = random(HALF, 4, seed)
        counts[x] = counts.get(x, 0) + 1
    assert len(counts) == 6
    chi2 = sum((c - 1000) ** 2 / 1000 for c in counts.values())
    assert chi2 < 25  # 5 degrees of freedom: P(chi2 > 25) < 2e-4


@pytest.mark.parametrize("a, v", [(HALF, 1), (THIRD, 2), (Fraction(2, 3), 1), (HALF, 3)])
def test_random_velocities_on_the_grid_and_admissible(a: Fraction, v: int) -> None:
    q = a.denominator
    for seed in range(30):
        x = random_velocities(Fraction(2, 5), 15, seed, a, v)
        assert is_admissible(x, v)
        assert sum(e >= 0 for e in x) == 6
        assert all((e * q).denominator == 1 for e in x if e >= 0)
        # same sites as the random family for the same seed
        assert [e >= 0 for e in x] == [e >= 0 for e in random(Fraction(2, 5), 15, seed)]


def test_random_velocities_uniform_on_each_particles_grid() -> None:
    """Two particles on 3 sites, a = 1/2, v = 1: gaps 1 and 2, grids {0, 1/2} and
    {0, 1/2, 1}; every (site set, velocities) pair shows up about equally often."""
    seen: dict[tuple, int] = {}
    for seed in range(3000):
        x = random_velocities(Fraction(2, 3), 3, seed, HALF, 1)
        seen[x] = seen.get(x, 0) + 1
    assert len(seen) == 3 * 6  # 3 site sets, 2 * 3 velocity pairs each
    assert min(seen.values()) > 3000 / 18 * 0.6


def test_instability_sites_follow_the_proof() -> None:
    """On the free block (a = 1/2) every even site is a weak local maximum of S with
    S = 1/2 > gamma_1 = 1/3; the greedy subsequence with gaps >= 2^i keeps 2, 4, 8, 16,
    32 (18 particles at 0..34)."""
    x = free(Fraction(9, 20), 40)
    assert instability_sites(x, HALF) == [2, 4, 8, 16, 32]
    y = perturbed(Fraction(9, 20), 40, HALF)
    assert [i for i, e in enumerate(y) if e == 0] == [0, 2, 4, 8, 16, 32]
    assert density(y) == Fraction(9, 20) and is_admissible(y)
    # a = 1: gamma_1 = 1/2 and no S exceeds it; only site 0 is set to rest.
    assert instability_sites(x, 1) == []
    # ". . . 0 . 0 0 . . 0": S = 1/3, 2/5, 1/2, 4/9 at sites 3, 5, 6, 9; the first local
    # maximum above 1/3 is site 6; after it S_{9,6} = 1/3 is not above gamma_1.
    z = tuple(HOLE if c == "." else Fraction(0) for c in "...0.00..0")
    assert instability_sites(z, HALF) == [6]
    assert perturbation(z, HALF) == z  # site 0 is a hole: it stays one


@pytest.mark.parametrize("a", ACCELERATIONS)
def test_perturbed_ends_on_the_lower_branch_above_gamma1(a: Fraction) -> None:
    """Theorem 4.1 on the ring: above gamma_1 (by a margin, see docs/HYSTERESIS.md) the
    perturbed free block ends on the lower branch; the free one stays on the upper."""
    length = 40
    for count in range(1, length // 2 + 1):
        rho = Fraction(count, length)
        v_free = time_average_velocity(free(rho, length), a)
        v_pert = time_average_velocity(perturbed(rho, length, a), a)
        assert v_free == 1
        assert v_pert in fundamental_diagram(rho, a)
        if rho >= gamma1(a) + Fraction(1, 10):
            assert v_pert == lower(rho, a) < 1, rho


def test_start_dispatch_and_names() -> None:
    assert FAMILIES == ("free", "jammed", "random", "random-velocities", "perturbed")
    assert start("free", HALF, 4, HALF) == free(HALF, 4)
    assert start("random", HALF, 4, HALF, seed=3) == random(HALF, 4, 3)
    assert start("random-velocities", HALF, 4, HALF, 1, 3) == random_velocities(HALF, 4, 3, HALF)
    with pytest.raises(ModelError, match="start must be one of"):
        start("bernoulli", HALF, 4, HALF)
