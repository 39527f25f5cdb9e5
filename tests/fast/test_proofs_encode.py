"""Every z3 encoding of proofs/ evaluated at concrete inputs equals the spec, exactly."""

from __future__ import annotations

import random
from fractions import Fraction
from math import ceil, floor, trunc

import pytest
import z3
from blank_traffic.proofs import encode as enc
from blank_traffic.proofs import lifetimes as lt

from blank_traffic import spec

RNG_SEED = 1234
CASES = 150


def random_line(rng: random.Random, length: int, v: int, den: int = 6) -> spec.Config:
    """An admissible line window (e:adm-pos) with velocities in [0, v], multiples of 1/den."""
    x = [
        spec.HOLE if rng.random() < 0.4 else Fraction(rng.randint(0, den * v), den)
        for _ in range(length)
    ]
    sites = [i for i, xi in enumerate(x) if xi >= 0]
    for i, j in zip(sites, sites[1:], strict=False):
        if i + x[i] >= j:
            x[i] = Fraction(rng.randint(0, den * (j - i) - 1), den)
    return tuple(x)


def random_signed(rng: random.Random, size: int, v: int) -> spec.Particles:
    while True:
        sites = sorted(rng.sample(range(3 * size + 3), size))
        parts = tuple((i, Fraction(rng.randint(-4 * v, 4 * v), 4)) for i in sites)
        if spec.signed_admissible(parts, v):
            return parts


def particles(x: spec.Config) -> list[tuple[int, Fraction]]:
    return [(i, xi) for i, xi in enumerate(x) if xi >= 0]


def random_acc(rng: random.Random) -> Fraction:
    return Fraction(rng.randint(1, 9), rng.randint(1, 9))


def test_integer_parts_and_weight() -> None:
    rng = random.Random(RNG_SEED)
    for _ in range(CASES):
        v = rng.choice([1, 2, 3])
        z = Fraction(rng.randint(-12 * v, 12 * v), 12)
        assert enc.as_fraction(enc.floor_bounded(enc.real(z), v)) == floor(z)
        assert enc.as_fraction(enc.trunc_bounded(enc.real(z), v)) == trunc(z)
        a = random_acc(rng)
        w_max = ceil(1 / a)
        y = Fraction(rng.randint(0, 12), 12)
        assert enc.as_fraction(enc.ceil_weight(enc.real(y), enc.real(a), w_max)) == spec.w(y, a)


def test_adm_pos_matches_spec() -> None:
    rng = random.Random(RNG_SEED)
    for _ in range(CASES):
        v = rng.choice([1, 2, 3])
        length = rng.randint(1, 6)
        x = tuple(
            spec.HOLE if rng.random() < 0.4 else Fraction(rng.randint(0, 4 * v), 4)
            for _ in range(length)
        )
        if not particles(x):
            continue
        got = z3.is_true(z3.simplify(enc.adm_pos(enc.concrete_window(particles(x)), v)))
        assert got == spec.is_admissible(x, v, "line")


def test_step_window_is_spec_step() -> None:
    """(e:maps) T = A o sigma on the line: sites and velocities of every particle."""
    rng = random.Random(RNG_SEED)
    for _ in range(CASES):
        v = rng.choice([1, 2, 3])
        a = random_acc(rng)
        x = random_line(rng, rng.randint(1, 7), v)
        if not particles(x):
            continue
        got = enc.evaluate(enc.step_window(enc.concrete_window(particles(x)), enc.real(a), v))
        assert got == particles(spec.step(x, a, v, "line")), (x, a, v)
        moved = enc.sigma_sites(enc.concrete_window(particles(x)), v)
        assert [int(enc.as_fraction(s)) for s in moved] == [
            i for i, _ in particles(spec.sigma(x, "line"))
        ]


@pytest.mark.parametrize("reading", spec.READINGS)
def test_signed_step_window_is_spec_signed_step(reading: str) -> None:
    rng = random.Random(RNG_SEED)
    for _ in range(CASES):
        v = rng.choice([1, 2, 3])
        a = random_acc(rng)
        x = random_signed(rng, rng.randint(1, 5), v)
        got = enc.evaluate(enc.signed_step_window(enc.concrete_window(x), enc.real(a), v, reading))
        assert got == [tuple(p) for p in spec.signed_step(x, a, v, reading)], (x, a, v)
        adm = z3.is_true(z3.simplify(enc.signed_adm(enc.concrete_window(x), v)))
        assert adm == spec.signed_admissible(x, v)


def random_jam_window(rng: random.Random, length: int, a: Fraction) -> spec.Config:
    x = list(random_line(rng, length, 1, den=8))
    x[-1] = Fraction(rng.randint(0, 7), 8)
    if length > 1 and x[-2] >= 0:
        x[-2] = min(x[-2], Fraction(7, 8))
    return tuple(x)


def a_in_range(rng: random.Random, w: int) -> Fraction:
    if w == 1:
        return Fraction(1)
    low, high = Fraction(1, w), Fraction(1, w - 1)
    return low + Fraction(rng.randint(0, 9), 10) * (high - low)


def test_lifetime_and_basin_encodings_are_the_spec() -> None:
    """spec.lifetime and spec.lifetime_by_theorem under every cond of BASIN_CONDITIONS."""
    rng = random.Random(RNG_SEED)
    for _ in range(CASES):
        w = rng.randint(1, 4)
        a = a_in_range(rng, w)
        length = rng.randint(1, 6)
        x = random_jam_window(rng, length, a)
        n, m = next(j for j in spec.jams(x) if j[1] == length - 1)
        win, acc = enc.concrete_window(particles(x)), enc.real(a)
        life, ended = lt.lifetime_terms(win, acc, w * length)
        assert z3.is_true(z3.simplify(ended))
        assert enc.as_fraction(life) == spec.lifetime(x, n, m, a)
        assert z3.is_true(z3.simplify(lt.jam_window(win, m)))
        assert enc.as_fraction(lt.jam_start(win)) == n
        basin_weight = lt.theorem_basin_weight(win, m, acc, w)
        assert enc.as_fraction(basin_weight) == spec.lifetime_by_theorem(x, n, m, a)
        basin_weight = lt.theorem_basin_weight(win, m, acc, w, "shifted")
        assert enc.as_fraction(basin_weight) == spec.lifetime_by_theorem(x, n, m, a, "shifted")
        assert enc.as_fraction(
            lt.corrected_basin_weight(win, m, acc, w)
        ) == spec.lifetime_by_theorem(x, n, m, a, "corrected")


def test_a_range_is_ceil_of_one_over_a() -> None:
    for a in [Fraction(p, q) for q in range(1, 9) for p in range(1, q + 1)]:
        for w in range(1, 10):
            holds = z3.is_true(z3.simplify(lt.a_range(enc.real(a), w)))
            assert holds == (ceil(1 / a) == w), (a, w)


def test_short_horizon_sees_an_unfinished_jam() -> None:
    """The encoding reports J(t) still alive when the horizon is too short (spec: None)."""
    x, a = spec.parse("0", "1/2"), Fraction(1, 2)
    life, ended = lt.lifetime_terms(enc.concrete_window(particles(x)), enc.real(a), 1)
    assert not z3.is_true(z3.simplify(ended))
    assert spec.lifetime(x, 0, 0, a, horizon=1) is None


def test_corrected_theorem_beyond_the_z3_bound() -> None:
    """The corrected statement against the spec on longer random windows (not a proof)."""
    rng = random.Random(RNG_SEED)
    for _ in range(CASES):
        w = rng.randint(1, 6)
        a = a_in_range(rng, w)
        x = random_jam_window(rng, rng.randint(6, 14), a)
        n, m = next(j for j in spec.jams(x) if j[1] == len(x) - 1)
        life = spec.lifetime_by_theorem(x, n, m, a, "corrected")
        assert spec.lifetime(x, n, m, a) == life, (spec.render(x, a, " "), a)


def test_fd_expressions_are_the_spec() -> None:
    """The sympy expressions of fd-branches, at concrete (rho, v, w), are the spec's."""
    from blank_traffic.proofs.algebra import fd_expressions

    rho, v, s, lower, gamma1, gamma2 = fd_expressions()
    for a in [Fraction(1), Fraction(1, 2), Fraction(2, 5), Fraction(1, 4)]:
        w = ceil(1 / a)
        for vmax in [Fraction(1), Fraction(2), Fraction(3, 2)]:
            at = {v: vmax, s: w - 1}
            assert Fraction(str(gamma1.subs(at))) == spec.gamma1(a, vmax)
            assert Fraction(str(gamma2.subs(at))) == spec.gamma2(vmax)
            for density in [Fraction(1, 10), Fraction(1, 3), Fraction(1, 2), Fraction(4, 5)]:
                branch = min(vmax, Fraction(str(lower.subs({**at, rho: density}))))
                assert branch in spec.fundamental_diagram(density, a, vmax)
                assert branch == min(spec.fundamental_diagram(density, a, vmax))
